// sailtraj.pole_sitter_transfer: the north-to-south pole-sitter transfer of the thesis's Ch. 7
// (scenarios/polesitter/pole_sitter_transfer.h) without the GIL, checked through the field
// table as the CLI's `sailtraj pole-sitter-transfer` (the same messages; ValueError/TypeError).
#include "bindings.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_transfer.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_transfer_io.h"

namespace sailtraj::python {
namespace {

py::object DictOf(const nlohmann::ordered_json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::dict PoleSitterTransferPy(const py::kwargs& kwargs) {
  Kwargs k(kwargs, "pole_sitter_transfer");
  PoleSitterTransferOptions o;
  py::object window = py::str("short");
  k.Set("window", &window);
  FromString(CheckPyField(Field("pole_sitter_transfer.window"), window).get<std::string>(),
             &o.window);
  if (auto v = k.Checked("beta0", Field("beta0")); v && v->get<double>() != 0)
    throw py::value_error("beta0: value " + v->dump() +
                          ": the hybrid transfers of Sec. 7.4.3 are not implemented yet; only 0 "
                          "(SEP) is solved");
  if (auto v = k.Checked("weight", Field("pole_sitter_transfer.weight")))
    o.weight = v->get<double>();
  if (auto v = k.Checked("segments", Field("segments"))) o.segments = v->get<int>();
  if (auto v = k.Checked("t_max_n", Field("pole_sitter_transfer.t_max_n")))
    o.t_max_n = v->get<double>();
  if (auto v = k.Checked("isp_s", Field("isp_s"))) o.isp_s = v->get<double>();
  if (auto v = k.Checked("m0_kg", Field("m0_kg"))) o.m_inj_kg = v->get<double>();
  if (auto v =
          k.Checked("min_earth_distance_au", Field("pole_sitter_transfer.min_earth_distance_au")))
    o.min_earth_distance_au = v->get<double>();
  if (o.window == PoleSitterTransferWindow::kLong) {  // as the CLI's defaults
    o.refine.objective_tolerance = 1e-4;
    o.refine.min_switch_fraction = 1e-2;
  }
  if (auto v = k.Checked("objective_tolerance", Field("dgeo.objective_tolerance")))
    o.refine.objective_tolerance = v->get<double>();
  if (auto v = k.Checked("switch_resolution", Field("dgeo.switch_resolution")))
    o.refine.min_switch_fraction = v->get<double>();
  k.RejectUnknown();
  if (std::string why; !o.Validate(&why)) throw py::value_error(why);
  InterruptibleCall call;
  o.refine.nlp.progress = [&](const NlpIterate&) { return !call.ShouldAbort(); };
  PoleSitterTransferResult r;
  {
    py::gil_scoped_release release;
    r = DesignPoleSitterTransfer(o);
  }
  call.Rethrow();
  if (r.status == Status::kInvalidInput) throw py::value_error(r.message);
  const nlohmann::ordered_json j = PoleSitterTransferToJson(r);
  py::dict d;
  d["format"] = j["format"].get<std::string>();
  d["converged"] = r.ok();
  d["problem"] = DictOf(j["problem"]);
  d["summary"] = DictOf(j["summary"]);
  d["meshes"] = DictOf(j["meshes"]);
  py::dict h;
  for (const auto& [key, values] : j["history"].items())
    h[py::str(key)] = VectorToArray(values.get<std::vector<double>>());
  d["history"] = h;
  return d;
}

}  // namespace

void BindPoleSitterTransfer(py::module_& m) {
  m.def("pole_sitter_transfer", &PoleSitterTransferPy,
        "The minimum-propellant SEP transfer from the North to the South pole-sitter (thesis "
        "Ch. 7); python/sailtraj/api.py documents the keywords. Returns a dict: converged, "
        "problem, summary, meshes, history (numpy arrays).");
}

}  // namespace sailtraj::python
