// sailtraj.pole_sitter: the hybrid sail/SEP pole-sitter of maximum final mass
// (scenarios/polesitter/pole_sitter_design.h) without the GIL, and its solution
// (sailtraj.polesitter.v1: arrays, save, read, verify).
#include <cmath>

#include "bindings.h"
#include "sailtraj/lib/text_file.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_checks.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_design.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_solution_io.h"

namespace sailtraj::python {
namespace {

py::dict StepDict(const PoleSitterDesignStep& s) {
  py::dict d;
  d["beta0"] = s.beta0;
  d["d_max_au"] = s.d_max > 0 ? py::cast(s.d_max) : py::none();
  d["segments"] = s.segments;
  d["converged"] = s.converged;
  d["iterations"] = s.iterations;
  d["wall_s"] = s.seconds;
  d["final_mass_kg"] = s.final_mass_kg;
  d["min_d_au"] = s.min_d;
  d["max_d_au"] = s.max_d;
  d["peak_thrust_mN"] = s.peak_thrust_mN;
  d["termination"] = s.termination;
  return d;
}

py::dict PoleSitterPy(const py::object& beta0, const py::object& d_max, const py::object& d_min,
                      const py::object& isp_s, const py::object& m0_kg, const py::object& segments,
                      const py::object& refine, const py::object& progress) {
  PoleSitterDesignOptions o;
  PoleSitterOptions& p = o.problem;
  // The field table's ranges and messages (scenarios/formats/field_reader.h), as the CLI's.
  p.beta0 = CheckPyField(Field("beta0"), beta0).get<double>();
  p.d_min = CheckPyField(Field("d_min"), d_min).get<double>();
  if (!d_max.is_none()) {
    p.d_max = CheckPyField(Field("d_max"), d_max).get<double>();
    if (!(p.d_max > p.d_min))
      throw py::value_error("d_max: value " + ShortestText(p.d_max) + " must be > d_min " +
                            ShortestText(p.d_min) + " AU (None: no bound)");
    o.d_start = std::min(o.d_start, p.d_max);
  }
  p.isp_s = CheckPyField(Field("isp_s"), isp_s).get<double>();
  p.m0_kg = CheckPyField(Field("m0_kg"), m0_kg).get<double>();
  p.segments = CheckPyField(Field("segments"), segments).get<int>();
  // Each mesh of the list as the CLI's --refine checks it.
  if (!py::isinstance<py::sequence>(refine) || py::isinstance<py::str>(refine))
    throw py::type_error("pole_sitter.refine: expected a list of integers, got " +
                         std::string(py::repr(refine)));
  int previous = p.segments;
  for (const py::handle item : refine) {
    const int n = CheckPyField(Field("pole_sitter.refine"), item).get<int>();
    if (n <= previous)
      throw py::value_error("pole_sitter.refine: value " + std::to_string(n) +
                            " must be > the previous mesh's " + std::to_string(previous) +
                            " segments");
    o.refine_segments.push_back(n);
    previous = n;
  }
  if (const std::string e = o.Validate(); !e.empty()) throw py::value_error(e);

  InterruptibleCall call;
  auto on_step = [&](const PoleSitterDesignStep& s) {
    py::gil_scoped_acquire gil;
    if (!progress.is_none()) call.Report(progress, StepDict(s));
  };
  auto on_iteration = [&](const NlpIterate&) { return !call.ShouldAbort(); };
  PoleSitterDesign design;
  {
    py::gil_scoped_release release;
    design = DesignPoleSitter(o, on_step, on_iteration);
  }
  call.Rethrow();
  py::dict d;
  d["converged"] = design.ok();
  d["message"] = design.message;
  py::list steps;
  for (const PoleSitterDesignStep& s : design.steps) steps.append(StepDict(s));
  d["steps"] = steps;
  d["iterations"] = design.total_iterations;
  d["wall_s"] = design.wall_s;
  // A stop by the callback keeps the last converged step's optimum, marked partial.
  d["partial"] = design.partial;
  if (design.ok() || design.partial) {
    PoleSitterSolution sol;
    sol.problem = p;
    sol.problem.segments = design.result.collocation->NumSegments();
    sol.result = design.result;
    sol.steps = design.steps;
    if (design.partial)  // the bound the kept optimum was solved for
      for (auto it = design.steps.rbegin(); it != design.steps.rend(); ++it)
        if (it->converged) {
          sol.problem.d_max = it->d_max;
          break;
        }
    d["solution"] = py::cast(sol);
  } else {
    d["solution"] = py::none();
  }
  return d;
}

}  // namespace

void BindPoleSitter(py::module_& m) {
  using namespace pybind11::literals;
  py::class_<PoleSitterSolution>(
      m, "PoleSitterSolution",
      "A pole-sitter optimum (sailtraj.polesitter.v1, docs/solution-format.md): node arrays in\n"
      "the Sun-Earth synodic frame, LU = 1 AU, TU = 1 year / (2 pi), mass in m0; derived columns\n"
      "d_au, thrust_mN, cone_deg, mass_kg for plotting.")
      .def_property_readonly("beta0", [](const PoleSitterSolution& s) { return s.problem.beta0; })
      .def_property_readonly("d_max_au",
                             [](const PoleSitterSolution& s) -> py::object {
                               return s.problem.d_max > 0 ? py::cast(s.problem.d_max) : py::none();
                             })
      .def_property_readonly("isp_s", [](const PoleSitterSolution& s) { return s.problem.isp_s; })
      .def_property_readonly("m0_kg", [](const PoleSitterSolution& s) { return s.problem.m0_kg; })
      .def_property_readonly("segments",
                             [](const PoleSitterSolution& s) { return s.problem.segments; })
      .def_property_readonly("converged",
                             [](const PoleSitterSolution& s) { return s.result.summary.converged; })
      .def_property_readonly("final_mass_kg",
                             [](const PoleSitterSolution& s) { return s.result.final_mass_kg; })
      .def_property_readonly(
          "propellant_fraction",
          [](const PoleSitterSolution& s) { return s.result.propellant_fraction; })
      .def_property_readonly("min_d_au", [](const PoleSitterSolution& s) { return s.result.min_d; })
      .def_property_readonly("max_d_au", [](const PoleSitterSolution& s) { return s.result.max_d; })
      .def_property_readonly("peak_thrust_mN",
                             [](const PoleSitterSolution& s) { return s.result.peak_thrust_mN; })
      .def_property_readonly(
          "t", [](const PoleSitterSolution& s) { return VectorToArray(s.result.t); },
          "node times [TU], 0 = the winter solstice")
      .def_property_readonly(
          "x", [](const PoleSitterSolution& s) { return RowsToArray(s.result.x, 7); },
          "(n, 7) states [r (LU), v (LU/TU), m (m0)]")
      .def_property_readonly(
          "u", [](const PoleSitterSolution& s) { return RowsToArray(s.result.u, 6); },
          "(n, 6) controls [sail normal n^(B), SEP force T^(B) (m0 LU/TU^2)] in the Sun-line "
          "frame")
      .def_property_readonly(
          "d_au", [](const PoleSitterSolution& s) { return VectorToArray(ColumnsOf(s).d_au); },
          "distance from the Earth along the polar axis at the nodes [AU]")
      .def_property_readonly(
          "thrust_mN",
          [](const PoleSitterSolution& s) { return VectorToArray(ColumnsOf(s).thrust_mN); },
          "SEP thrust |T| at the nodes [mN]")
      .def_property_readonly(
          "cone_deg",
          [](const PoleSitterSolution& s) { return VectorToArray(ColumnsOf(s).cone_deg); },
          "sail cone angle at the nodes [deg]")
      .def_property_readonly(
          "mass_kg",
          [](const PoleSitterSolution& s) { return VectorToArray(ColumnsOf(s).mass_kg); },
          "mass at the nodes [kg]")
      .def(
          "to_json", [](const PoleSitterSolution& s) { return PoleSitterToText(s); },
          "The sailtraj.polesitter.v1 text.")
      .def("save", &WritePoleSitterFile, "Writes a sailtraj.polesitter.v1 file (atomically).",
           "path"_a)
      .def_static(
          "load",
          [](const std::string& path) {
            try {
              return ReadPoleSitterFile(path);
            } catch (const PoleSitterFormatError& e) {
              throw py::value_error(e.what());
            }
          },
          "Reads a sailtraj.polesitter.v1 file; ValueError naming the field when malformed.",
          "path"_a)
      .def(py::pickle([](const PoleSitterSolution& s) { return PoleSitterToText(s); },
                      [](const std::string& text) {
                        return PoleSitterFromJson(nlohmann::json::parse(text), "<pickle>");
                      }))
      .def(
          "verify",
          [](const PoleSitterSolution& s) {
            PoleSitterVerifyReport r;
            {
              py::gil_scoped_release release;
              r = CheckPoleSitter(s);
            }
            py::dict d;
            d["passed"] = r.ok();
            py::list checks;
            for (const PoleSitterCheck& c : r.checks) {
              py::dict e;
              e["name"] = c.name;
              e["value"] = c.value;
              e["relation"] = c.relation;
              e["bound"] = c.bound;
              e["unit"] = c.unit;
              e["pass"] = c.pass;
              checks.append(e);
            }
            d["checks"] = checks;
            d["final_mass_kg"] = r.figures.norm_mass_final * s.problem.m0_kg;
            return d;
          },
          "Re-propagates the solution under its own controls (DOP853, rtol 1e-12) and checks the\n"
          "dynamics, the polar axis, d_max / d_min, the cone limit and the final mass (as\n"
          "`sailtraj verify`). Returns {passed, checks: [{name, value, relation, bound, unit,\n"
          "pass}], final_mass_kg (re-propagated with the mass flow -|T| / v_e)}.");

  m.def("pole_sitter", &PoleSitterPy,
        "The hybrid solar-sail / SEP pole-sitter of Ceriotti & McInnes (2011) of maximum final\n"
        "mass over one year (docs/pole-sitter.md): beta0 the sail lightness number at m0, d_max\n"
        "the bound on the distance from the Earth [AU] (None: none), d_min [AU], isp_s [s] (g0 =\n"
        "9.81), m0_kg [kg], segments of the GL7 mesh, refine a list of finer meshes. Solved by\n"
        "continuation in d_max from the inverse method's flat orbit at 0.012 AU (a step each\n"
        "0.2-2 s at 20 segments). progress(step: dict) sees each solve. Returns a dict: converged, "
        "message,\n"
        "steps (beta0, d_max_au, segments, converged, iterations, wall_s, final_mass_kg, ...),\n"
        "iterations, wall_s, solution (a PoleSitterSolution, None unless converged or partial),\n"
        "partial (progress returned False after a converged step: solution is that step's\n"
        "optimum, for its d_max). Bad input raises ValueError naming the field; Ctrl-C raises\n"
        "KeyboardInterrupt.",
        py::kw_only(), "beta0"_a, "d_max"_a = py::none(), "d_min"_a = 0.002, "isp_s"_a = 3200.0,
        "m0_kg"_a = 1000.0, "segments"_a = 20, "refine"_a = py::list(), "progress"_a = py::none());
}

}  // namespace sailtraj::python
