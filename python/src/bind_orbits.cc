// Target orbits: the Orbit class (a sailtraj.orbit.v1 table), the paper's SSO generator.
#include "bindings.h"
#include "sailtraj/lib/constants.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj::python {
namespace {

OrbitTable GenerateSsoPy(const py::kwargs& kwargs) {
  SsoOptions o;
  double pitch_deg = kSsoPitchDeg;
  Kwargs k(kwargs, "sso");
  k.Set("a0", &o.a0);
  k.Set("pitch_deg", &pitch_deg);
  k.Set("theta_s0", &o.theta_s0);
  k.Set("synodic_periods", &o.synodic_periods);
  k.Set("revolutions", &o.revolutions);
  k.Set("samples", &o.samples);
  k.RejectUnknown();
  o.pitch = pitch_deg * kDegToRad;
  if (const std::string e = o.Validate(); !e.empty()) throw py::value_error("sso: " + e);
  SsoResult r;
  {
    py::gil_scoped_release release;
    r = GenerateSso(o);
  }
  if (!r.ok) throw std::runtime_error("sso: the target orbit did not converge: " + r.message);
  return r.table;
}

}  // namespace

void BindOrbits(py::module_& m) {
  using namespace py::literals;
  py::class_<OrbitTable>(m, "Orbit",
                         "A periodic sail orbit tabulated over one period (sailtraj.orbit.v1,\n"
                         "docs/orbit-format.md): t [TU], x [DU, DU/TU], the model and the\n"
                         "fixed SSF steering (cone/clock) that generates it.")
      .def_property_readonly(
          "t", [](const OrbitTable& o) { return VectorToArray(o.t); },
          "sample times (n,) [TU], 0 .. period")
      .def_property_readonly(
          "x", [](const OrbitTable& o) { return RowsToArray(o.x, 6); }, "states (n, 6) [DU, DU/TU]")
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
          "monodromy_eigenvalues", [](const OrbitTable& o) { return o.monodromy_eigenvalues; },
          "eigenvalues of the monodromy matrix (empty when unknown)")
      .def(
          "state_at",
          [](const OrbitTable& o, double t) {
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
      .def_static("load", &ReadOrbitFile,
                  "Reads a sailtraj.orbit.v1 file; ValueError naming the field when malformed.",
                  "path"_a)
      .def("to_json", &OrbitToJson)
      .def_static(
          "from_json", [](const std::string& text) { return OrbitFromJson(text, "<string>"); },
          "text"_a)
      .def("__repr__", [](const OrbitTable& o) {
        return "<sailtraj.Orbit a0=" + std::to_string(o.model.a0) +
               " period=" + std::to_string(o.period) + " TU, " + std::to_string(o.t.size()) +
               " states>";
      });
  m.def("sso", &GenerateSsoPy,
        "Generates the paper's target orbit (Sec. 3.1): the two-synodic-period sail-displaced\n"
        "L2 vertical Lyapunov orbit, continued in a0 from the natural three-revolution orbit.\n"
        "Keywords: a0 [DU/TU^2] = 0.1, pitch_deg = -35.26, theta_s0 [rad] = pi (0 or pi),\n"
        "synodic_periods = 2, revolutions = 3, samples = 400. Returns an Orbit; RuntimeError\n"
        "when the continuation fails, ValueError for bad options. Takes a few seconds.");
}

}  // namespace sailtraj::python
