// sailtraj.dgeo_steady and sailtraj.dgeo_budget: the displaced-GEO analyses of the thesis's
// Ch. 3 (scenarios/dgeo/), checked through the field table as the CLI's `sailtraj dgeo`.
#include "bindings.h"
#include "sailtraj/scenarios/dgeo/dgeo_io.h"
#include "sailtraj/scenarios/dgeo/dgeo_mass_budget.h"
#include "sailtraj/scenarios/dgeo/dgeo_steady.h"

namespace sailtraj::python {
namespace {

// A small JSON object as a Python dict (through the json module: the same keys and values
// as the file).
py::object DictOf(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// The steady-state options common to both functions; the side flags only for dgeo_steady.
DgeoSteadyOptions SteadyOptionsOf(Kwargs& k, bool with_mission, DgeoSteadyOptions o) {
  if (auto v = k.Checked("h_km", Field("dgeo.h_km"))) o.h_km = v->get<double>();
  if (auto v = k.Checked("beta0", Field("beta0"))) o.beta0 = v->get<double>();
  if (auto v = k.Checked("isp_s", Field("isp_s"))) o.isp_s = v->get<double>();
  if (auto v = k.Checked("dt_days", Field("dgeo.dt_days"))) o.dt_days = v->get<double>();
  if (auto v = k.Checked("seasonal_switch", Field("dgeo.seasonal_switch")))
    o.seasonal_switch = v->get<bool>();
  if (with_mission) {
    if (auto v = k.Checked("m0_kg", Field("m0_kg"))) o.m0_kg = v->get<double>();
    if (auto v = k.Checked("days", Field("dgeo.days"))) o.days = v->get<double>();
    if (auto v = k.Checked("start_day", Field("dgeo.start_day"))) o.start_day = v->get<double>();
    if (auto v = k.Checked("south", Field("dgeo.south"))) o.south = v->get<bool>();
    if (o.south && o.seasonal_switch)
      throw py::value_error("south: the seasonal switch sets the side itself; give one of them");
  }
  return o;
}

py::dict DgeoSteadyPy(const py::kwargs& kwargs) {
  Kwargs k(kwargs, "dgeo_steady");
  const DgeoSteadyOptions o = SteadyOptionsOf(k, true, DgeoSteadyOptions());
  double fraction = 0.5, t_max = 0.2;
  if (auto v = k.Checked("mass_fraction", Field("dgeo.mass_fraction"))) fraction = v->get<double>();
  if (auto v = k.Checked("t_max_n", Field("dgeo.t_max_n"))) t_max = v->get<double>();
  k.RejectUnknown();
  if (std::string why; !o.Validate(&why)) throw py::value_error(why);
  DgeoSteadyReport r;
  {
    py::gil_scoped_release release;
    r = ReportDisplacedGeo(o, fraction, t_max);
  }
  if (!r.march.ok()) throw py::value_error(r.march.message);
  const nlohmann::json j = DgeoSteadyJson(r);
  py::dict d;
  d["format"] = j["format"].get<std::string>();
  d["options"] = DictOf(j["options"]);
  d["orbit"] = DictOf(j["orbit"]);
  d["summary"] = DictOf(j["summary"]);
  const DgeoSteadyResult& m = r.march;
  py::dict h;
  h["t_days"] = VectorToArray(m.t_days);
  h["chi_deg"] = VectorToArray(m.chi_deg);
  h["psi_deg"] = VectorToArray(m.psi_deg);
  h["side"] = py::array_t<int>(static_cast<py::ssize_t>(m.side.size()), m.side.data());
  h["sail_pitch_deg"] = VectorToArray(m.sail_pitch_deg);
  h["sail_cone_deg"] = VectorToArray(m.sail_cone_deg);
  h["sep_pitch_deg"] = VectorToArray(m.sep_pitch_deg);
  h["sep_acceleration_mm_s2"] = VectorToArray(m.sep_acceleration_mm_s2);
  h["thrust_n"] = VectorToArray(m.thrust_n);
  h["mass_kg"] = VectorToArray(m.mass_kg);
  d["history"] = h;
  return d;
}

py::dict DgeoBudgetPy(const py::kwargs& kwargs) {
  Kwargs k(kwargs, "dgeo_budget");
  DgeoBudgetOptions o;
  o.steady = SteadyOptionsOf(k, false, o.steady);
  if (!kwargs.contains("seasonal_switch")) o.steady.seasonal_switch = true;
  if (auto v = k.Checked("lifetime_years", Field("dgeo.lifetime_years")))
    o.lifetime_years = v->get<double>();
  if (auto v = k.Checked("t_max_n", Field("dgeo.t_max_n"))) o.t_max_n = v->get<double>();
  if (auto v = k.Checked("f_other", Field("dgeo.f_other"))) o.f_other = v->get<double>();
  if (auto v = k.Checked("eps_old", Field("dgeo.eps_old"))) o.eps_old = v->get<double>();
  if (auto v = k.Checked("eps_new", Field("dgeo.eps_new"))) o.eps_new = v->get<double>();
  k.RejectUnknown();
  DgeoBudget b;
  {
    py::gil_scoped_release release;
    b = ComputeDgeoBudget(o);
  }
  if (!b.ok()) throw py::value_error(b.message);
  return DictOf(DgeoBudgetJson(o, b));
}

py::dict DgeoTransferPy(const py::kwargs& kwargs) {
  Kwargs k(kwargs, "dgeo_transfer");
  DgeoTransferOptions o;
  // The field table's choices and messages (scenarios/formats/field_reader.h), as the CLI's;
  // kind="" is the default kind, as it always was.
  py::object kind = py::str("");
  k.Set("kind", &kind);
  if (!(py::isinstance<py::str>(kind) && kind.cast<std::string>().empty()))
    FromString(CheckPyField(Field("dgeo.kind"), kind).get<std::string>(), &o.kind);
  if (auto v = k.Checked("h_km", Field("dgeo.h_km"))) o.h_km = v->get<double>();
  if (auto v = k.Checked("keep_out_km", Field("dgeo.keep_out_km")))
    o.keep_out_km = v->get<double>();
  if (auto v = k.Checked("m0_kg", Field("m0_kg"))) o.m0_kg = v->get<double>();
  if (auto v = k.Checked("t_max_n", Field("dgeo.t_max_n"))) o.t_max_n = v->get<double>();
  if (auto v = k.Checked("isp_s", Field("isp_s"))) o.isp_s = v->get<double>();
  if (auto v = k.Checked("max_days", Field("dgeo.days"))) o.max_days = v->get<double>();
  if (auto v = k.Checked("guess_days", Field("dgeo.days"))) o.guess_days = v->get<double>();
  if (auto v = k.Checked("segments", Field("segments"))) o.segments = v->get<int>();
  if (auto v = k.Checked("objective_tolerance", Field("dgeo.objective_tolerance")))
    o.refine.objective_tolerance = v->get<double>();
  if (auto v = k.Checked("switch_resolution", Field("dgeo.switch_resolution")))
    o.refine.min_switch_fraction = v->get<double>();
  if (auto v = k.Checked("beta0", Field("beta0"))) o.beta0 = v->get<double>();
  if (auto v = k.Checked("sun_elevation_deg", Field("dgeo.sun_elevation_deg")))
    o.sun_elevation_deg = v->get<double>();
  if (auto v = k.Checked("beta0_step", Field("dgeo.beta0_step"))) o.beta0_step = v->get<double>();
  k.RejectUnknown();
  if (std::string why; !o.Validate(&why)) throw py::value_error(why);
  InterruptibleCall call;
  o.refine.nlp.progress = [&](const NlpIterate&) { return !call.ShouldAbort(); };
  DgeoTransferResult r;
  {
    py::gil_scoped_release release;
    r = DesignDgeoTransfer(o);
  }
  call.Rethrow();
  if (r.status == Status::kInvalidInput) throw py::value_error(r.message);
  const nlohmann::json j = DgeoTransferJson(r);
  py::dict d;
  d["format"] = j["format"].get<std::string>();
  d["converged"] = r.ok();
  d["options"] = DictOf(j["options"]);
  d["summary"] = DictOf(j["summary"]);
  d["meshes"] = DictOf(j["meshes"]);
  py::dict h;
  for (const auto& [key, values] : j["history"].items())
    h[py::str(key)] = VectorToArray(values.get<std::vector<double>>());
  d["history"] = h;
  if (j.contains("continuation")) d["continuation"] = DictOf(j["continuation"]);
  return d;
}

}  // namespace

void BindDgeo(py::module_& m) {
  m.def("dgeo_transfer", &DgeoTransferPy,
        "The minimum-propellant SEP transfer from GEO to a displaced GEO (thesis Sec. 4.2); "
        "python/sailtraj/api.py documents the keywords. Returns a dict: converged, options, "
        "summary, meshes, history (numpy arrays).");
  m.def("dgeo_steady", &DgeoSteadyPy,
        "The SEP or hybrid-sail control of an out-of-plane displaced GEO over a mission (thesis "
        "Ch. 3; python/sailtraj/api.py documents the keywords). Returns a dict: format, "
        "options, orbit, summary, history (numpy arrays).");
  m.def("dgeo_budget", &DgeoBudgetPy,
        "The displaced-GEO mass budget of thesis Eqs. 3.31-3.36 (one column of Table 3.2); "
        "python/sailtraj/api.py documents the keywords. Returns a dict of masses [kg].");
}

}  // namespace sailtraj::python
