// Target orbits: the Orbit class (a sailtraj.orbit.v1 table), the paper's SSO generator.
#include "bindings.h"
#include "sailtraj/lib/constants.h"
#include "sailtraj/scenarios/orbits/orbit_family.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj::python {
namespace {

OrbitTable GenerateSsoPy(const py::kwargs& kwargs) {
  // The mission's target_orbit.sso fields, checked by the field table; theta_s0 [rad] here.
  Mission m;
  double pitch_deg = kSsoPitchDeg;
  Kwargs k(kwargs, "sso");
  k.Field("a0", &m);
  if (const auto v = k.Checked("pitch_deg", Field("target_orbit.sso.pitch_deg")))
    pitch_deg = v->get<double>();
  k.Set("theta_s0", &m.sso.theta_s0);
  k.Field("synodic_periods", &m);
  // 0 = the fewest revolutions that fit, as `sailtraj sso --revolutions` takes it.
  if (const auto v = k.Checked("revolutions", Field("sso.revolutions")))
    m.sso.revolutions = v->get<int>();
  k.Field("samples", &m);
  SsoOptions o = m.sso;
  k.RejectUnknown();
  o.pitch = pitch_deg * kDegToRad;
  if (std::string e; !o.Validate(&e)) throw py::value_error("sso: " + e);
  SsoResult r;
  {
    py::gil_scoped_release release;
    r = GenerateSso(o);
  }
  if (!r.ok()) throw std::runtime_error("sso: the target orbit did not converge: " + r.message);
  return r.table;
}

py::dict FamilyPy(const py::kwargs& kwargs) {
  FamilyOptions o;
  int samples = 400;
  Kwargs k(kwargs, "family");
  // The field table's choices, ranges and messages (scenarios/formats/field_reader.h), as the
  // CLI's (which also takes l1, l2).
  if (const auto v = k.Checked("point", Field("family.point")))
    o.point = v->get<std::string>() == "L1" ? CollinearPoint::kL1 : CollinearPoint::kL2;
  // The field table's ranges and messages (scenarios/formats/field_reader.h), as the CLI's.
  if (const auto v = k.Checked("a0_max", Field("family.a0_max"))) o.a0_max = v->get<double>();
  if (const auto v = k.Checked("z0_min", Field("family.z0_min"))) o.z0_min = v->get<double>();
  if (const auto v = k.Checked("z0_max", Field("family.z0_max"))) o.z0_max = v->get<double>();
  if (const auto v = k.Checked("alpha_deg", Field("family.alpha_deg")))
    o.alpha_deg = v->get<double>();
  k.Set("theta_s0", &o.theta_s0);
  if (const auto v = k.Checked("steps", Field("family.steps"))) o.steps = v->get<int>();
  if (const auto v = k.Checked("max_step", Field("family.max_step"))) o.max_step = v->get<double>();
  if (const auto v = k.Checked("min_step", Field("family.min_step"))) o.min_step = v->get<double>();
  if (const auto v = k.Checked("samples", Field("family.samples"))) samples = v->get<int>();
  k.RejectUnknown();
  if (std::string e; !o.Validate(&e)) throw py::value_error("family: " + e);
  FamilyResult r;
  std::vector<OrbitTable> tables;
  {
    py::gil_scoped_release release;
    r = ContinueFamily(o);
    for (const FamilyMember& mem : r.members) tables.push_back(FamilyMemberTable(mem, samples));
  }
  py::list members;
  for (size_t i = 0; i < r.members.size(); ++i) {
    const FamilyMember& mem = r.members[i];
    py::dict d;
    d["parameter"] = mem.parameter;
    d["a0"] = mem.orbit.problem.model.a0;
    d["period"] = mem.orbit.problem.period;
    const State6d& tip = mem.orbit.tip();
    d["tip"] = VectorToArray(std::vector<double>(tip.data(), tip.data() + 6));
    d["stability_indices"] = mem.analysis.stability_indices;
    d["orbit"] = tables[i];
    members.append(d);
  }
  py::dict d;
  d["ok"] = r.ok();
  d["message"] = r.message;
  d["parameter"] = ToString(r.parameter);
  d["members"] = members;
  return d;
}

}  // namespace

void BindOrbits(py::module_& m) {
  using namespace py::literals;
  py::class_<OrbitTable>(m, "Orbit",
                         "A periodic sail orbit tabulated over one period (sailtraj.orbit.v1,\n"
                         "docs/orbit-format.md): t [TU], x [DU, DU/TU], the model and the\n"
                         "fixed SSF steering (cone/clock) that generates it.")
      .def_property_readonly(
          "t", [](const OrbitTable& o) { return ReadOnly(VectorToArray(o.t)); },
          "sample times (n,) [TU], 0 .. period (a read-only copy)")
      .def_property_readonly(
          "x", [](const OrbitTable& o) { return ReadOnly(RowsToArray(o.x, 6)); },
          "states (n, 6) [DU, DU/TU] (a read-only copy)")
      .def_property_readonly(
          "period", [](const OrbitTable& o) { return o.period; }, "[TU]")
      .def_property_readonly("period_days", [](const OrbitTable& o) { return TuToDays(o.period); })
      .def_property_readonly("revolutions", [](const OrbitTable& o) { return o.revolutions; })
      .def_property_readonly(
          "a0", [](const OrbitTable& o) { return o.model.a0; }, "[DU/TU^2]")
      .def_property_readonly(
          "theta_s0", [](const OrbitTable& o) { return o.model.theta_s0; },
          "Sun angle at t = 0 [rad]")
      .def_property_readonly("cone_deg", [](const OrbitTable& o) { return o.cone * kRadToDeg; })
      .def_property_readonly("clock_deg", [](const OrbitTable& o) { return o.clock * kRadToDeg; })
      .def_property_readonly(
          "monodromy_eigenvalues",
          [](const OrbitTable& o) {
            py::array_t<std::complex<double>> a(
                static_cast<py::ssize_t>(o.monodromy_eigenvalues.size()));
            auto m = a.mutable_unchecked<1>();
            for (size_t k = 0; k < o.monodromy_eigenvalues.size(); ++k)
              m(k) = o.monodromy_eigenvalues[k];
            return ReadOnly(a);
          },
          "eigenvalues of the monodromy matrix, a read-only complex array (n,) (empty when\n"
          "unknown)")
      .def(
          "state_at",
          [](const OrbitTable& o, double t) {
            if (!std::isfinite(t))
              throw py::value_error("t: value " + std::string(py::repr(py::float_(t))) +
                                    " is not a finite time [TU]");
            OrbitStateResult r;
            {
              py::gil_scoped_release release;
              r = OrbitStateAt(o, t);
            }
            if (!r.ok()) throw std::runtime_error("state_at: propagation failed");
            return VectorToArray(std::vector<double>(r.x.data(), r.x.data() + 6));
          },
          "The state (6,) at time t [TU] (modulo the period).", "t"_a)
      .def("save", &WriteOrbitFile, "Writes a sailtraj.orbit.v1 file (atomically).", "path"_a)
      .def_static(
          "load",
          [](const py::object& path) {
            RequireFile("path", path);
            return ReadOrbitFile(PathOf("path", path));
          },
          "Reads a sailtraj.orbit.v1 file; ValueError naming the field when malformed,\n"
          "FileNotFoundError when there is no such file.",
          "path"_a)
      .def("to_json", &OrbitToJson)
      .def(py::pickle([](const OrbitTable& o) { return OrbitToJson(o); },
                      [](const std::string& text) { return OrbitFromJson(text, "<pickle>"); }))
      .def_static(
          "from_json", [](const std::string& text) { return OrbitFromJson(text, "<string>"); },
          "text"_a)
      .def("__repr__", [](const OrbitTable& o) {
        return "<sailtraj.Orbit a0=" + std::to_string(o.model.a0) +
               " period=" + std::to_string(o.period) + " TU, " + std::to_string(o.t.size()) +
               " states>";
      });
  m.def("family", &FamilyPy,
        "Continues a vertical Lyapunov family (paper Sec. 3.1, Fig. 4). Natural (a0 = 0):\n"
        "point 'L2' or 'L1', tip height z0_min .. z0_max [DU]; sail-displaced (the SSO's):\n"
        "a0_max > 0 [DU/TU^2] with alpha_deg (pitch) and theta_s0 (0 or pi). steps intervals\n"
        "between members. Returns a dict: ok, message, parameter, members (each parameter, a0,\n"
        "period [TU], tip state, stability_indices and its Orbit, tabulated at `samples`).");
  m.def("sso", &GenerateSsoPy,
        "Generates the paper's target orbit (Sec. 3.1): the two-synodic-period sail-displaced\n"
        "L2 vertical Lyapunov orbit, continued in a0 from the natural three-revolution orbit.\n"
        "Keywords: a0 [DU/TU^2] = 0.1, pitch_deg = -35.26, theta_s0 [rad] = pi (0 or pi),\n"
        "synodic_periods = 2, revolutions = 3 (0: the fewest that fit), samples = 400. Returns an\n"
        "Orbit; RuntimeError when the continuation fails, ValueError for bad options. Takes a\n"
        "few seconds.");
}

}  // namespace sailtraj::python
