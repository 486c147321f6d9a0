// sailtraj.optimize: the minimum-time or minimum-apogee version of a feasible transfer
// (scenarios/optimize/transfer_optimizer.h), without the GIL; Ctrl-C and the progress callback
// stop it.
#include "bindings.h"
#include "sailtraj/lib/text_file.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/formats/design_record.h"
#include "sailtraj/scenarios/optimize/pair_optimizer.h"
#include "sailtraj/scenarios/optimize/transfer_optimizer.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj::python {
namespace {

py::dict NlpDict(const NlpSummary& s) {
  py::dict d;
  d["converged"] = s.converged;
  d["termination"] = s.termination;
  d["iterations"] = s.iterations;
  d["objective"] = s.objective;
  d["constraint_violation"] = s.constraint_violation;
  d["dual_infeasibility"] = s.dual_infeasibility;
  d["kkt_error"] = s.kkt_error;
  d["second_order_certified"] = s.second_order_certified;
  d["last_regularization"] = s.last_regularization;
  d["hessian_method"] = s.hessian_method;
  d["jacobian_evaluations"] = s.jacobian_evaluations;
  d["hessian_evaluations"] = s.hessian_evaluations;
  d["objective_s"] = s.objective_s;
  d["constraints_s"] = s.constraints_s;
  d["hessian_s"] = s.hessian_s;
  d["solver_s"] = s.solver_s;
  d["total_s"] = s.total_s;
  return d;
}

// An arrival offset argument [TU]: `fallback` when None, else checked against `field` of the
// table (TypeError / ValueError with its message).
double OffsetArg(const py::object& value, const char* field, double fallback) {
  if (value.is_none()) return fallback;
  return CheckPyField(Field(field), value).get<double>();
}

// The options, target orbit and arrival offset of one call, from its arguments and the
// solution's design block.
struct Setup {
  OptimizeOptions o;
  std::optional<OrbitTable> target;
  double offset = 0;
};

Setup SetUp(const Solution& start, const py::object& target_arg, const py::object& objective,
            const py::object& mission_arg, const py::object& hessian,
            const py::object& max_iterations, const py::object& max_meshes,
            const py::object& target_time_offset, bool refine_mesh) {
  Setup setup;
  OptimizeOptions& o = setup.o;
  // The field table's choices, ranges and messages (scenarios/formats/field_reader.h), as the
  // CLI's.
  FromString(CheckPyField(Field("optimize.objective"), objective).get<std::string>(), &o.objective);
  FromString(CheckPyField(Field("hessian"), hessian).get<std::string>(), &o.nlp.hessian);
  o.nlp.max_iterations = CheckPyField(Field("optimize.max_iterations"), max_iterations).get<int>();
  o.nlp_max_meshes = CheckPyField(Field("optimize.max_meshes"), max_meshes).get<int>();
  o.refine_mesh = refine_mesh;
  // Defaults from the file's design block, as the CLI takes them: its mission, its target
  // orbit file and the arrival's offset on it (spacecraft 2: half a period).
  std::optional<DesignRecord> rec;
  try {
    rec = DesignRecordOf(start);
  } catch (const std::exception& e) {
    throw py::value_error(std::string("solution: ") + e.what());
  }
  std::optional<Mission> storage;
  const Mission* mission = MissionOf(mission_arg, &storage);
  if (!mission && rec && rec->mission) mission = &*rec->mission;
  if (mission) {
    o.transfer = mission->transfer;
    o.verify = mission->VerifyOptionsOf();
  }
  ValidateSolution(start, "solution");
  std::optional<OrbitTable>& target = setup.target;
  if (!target_arg.is_none()) {
    target = TargetOf(target_arg, mission, "target");  // TypeError for a wrong type
  } else if (rec && (!rec->target_orbit_file.empty() || rec->target_orbit)) {
    // The orbit the file names (its file, its SSO parameters or its embedded table), as
    // verify() finds it.
    try {
      target = RecordedTargetOrbit(*rec);
    } catch (const DesignRecordIncomplete& e) {
      throw py::value_error("target: " + std::string(e.what()) + "; give the target orbit");
    }
  } else if (mission) {
    target = TargetOf(target_arg, mission);
  }
  setup.offset =
      OffsetArg(target_time_offset, "target_time_offset", rec ? rec->target_time_offset : 0.0);
  return setup;
}

// Ctrl-C and the progress callback reach the NLP's iterations and the Gauss-Newton solves.
void Connect(OptimizeOptions* o, InterruptibleCall* call, const py::object& progress) {
  o->transfer.solver.should_abort = [call] { return call->ShouldAbort(); };
  o->nlp.progress = [call, &progress](const NlpIterate& it) {
    py::gil_scoped_acquire gil;
    if (!progress.is_none()) {
      py::dict d;
      d["iteration"] = it.iteration;
      d["objective"] = it.objective;
      d["inf_pr"] = it.constraint_violation;
      d["inf_du"] = it.dual_infeasibility;
      call->Report(progress, d);
    }
    return !call->ShouldAbort();
  };
}

py::dict ResultDict(const OptimizeResult& r, TransferObjective objective) {
  py::dict d;
  d["ok"] = r.ok();
  d["reason"] = r.message;
  d["objective"] = ToString(objective);
  d["objective_before"] = r.objective_before;
  d["objective_after"] = r.objective_after;
  d["days_before"] = r.days_before;
  d["days_after"] = r.days_after;
  d["apogee_altitude_before_km"] = r.apogee_before_km;
  d["apogee_altitude_after_km"] = r.apogee_after_km;
  d["nlp"] = NlpDict(r.nlp);
  d["restore_iterations"] = r.restore_iterations;
  d["verified"] = r.verified;
  d["verify_failure"] = r.verify_failure;
  d["wall_s"] = r.wall_s;
  // As design_transfer's: without a verified optimum, solution is the verified continuation
  // point the NLP started from, and partial is True.
  d["solution"] = r.solution  ? py::cast(*r.solution)
                  : r.partial ? py::cast(*r.partial)
                              : py::none();
  d["partial"] = !r.ok() && r.partial.has_value();
  py::list meshes;
  for (const NlpMeshRecord& m : r.meshes) {
    py::dict md;
    md["segments"] = m.segments;
    md["iterations"] = m.iterations;
    md["converged"] = m.converged;
    md["second_order_certified"] = m.second_order_certified;
    md["objective"] = m.objective;
    md["max_mismatch_du"] = m.max_mismatch;
    md["flagged_segments"] = m.flagged;
    md["seconds"] = m.seconds;
    meshes.append(md);
  }
  d["meshes"] = meshes;
  return d;
}

py::dict OptimizePy(const Solution& start, const py::object& target_arg,
                    const py::object& objective, const py::object& mission_arg,
                    const py::object& hessian, const py::object& max_iterations,
                    const py::object& max_meshes, const py::object& target_time_offset,
                    bool refine_mesh, const py::object& progress) {
  Setup setup = SetUp(start, target_arg, objective, mission_arg, hessian, max_iterations,
                      max_meshes, target_time_offset, refine_mesh);
  OptimizeOptions& o = setup.o;
  const std::optional<OrbitTable>& target = setup.target;
  InterruptibleCall call;
  Connect(&o, &call, progress);
  OptimizeResult r;
  {
    py::gil_scoped_release release;
    r = OptimizeTransfer(start, target ? &*target : nullptr, setup.offset, o);
  }
  o.transfer.solver.should_abort = nullptr;
  o.nlp.progress = nullptr;
  call.Rethrow();
  if (r.bad_input()) throw py::value_error("optimize: " + r.message);
  return ResultDict(r, o.objective);
}

py::dict OptimizePairPy(const Solution& sc1, const Solution& sc2, const py::object& target_arg,
                        const py::object& mission_arg, const py::object& hessian,
                        const py::object& max_iterations, const py::object& max_meshes,
                        const py::object& sc2_time_offset, bool refine_mesh,
                        const py::object& progress) {
  // The mission, target orbit and options from spacecraft 1's file; spacecraft 2's arrival
  // offset from its own design block, else half the target orbit's period.
  Setup setup = SetUp(sc1, target_arg, py::str("min-time"), mission_arg, hessian, max_iterations,
                      max_meshes, py::none(), refine_mesh);
  ValidateSolution(sc2, "sc2");
  if (!setup.target)
    throw py::value_error(
        "target: no target orbit (give target, a mission or a file whose "
        "design block names one)");
  double offset = OffsetArg(sc2_time_offset, "sc2_time_offset", 0.5 * setup.target->period);
  if (sc2_time_offset.is_none()) {
    try {
      const std::optional<DesignRecord> rec2 = DesignRecordOf(sc2);
      if (rec2 && rec2->target_time_offset != 0) offset = rec2->target_time_offset;
    } catch (const std::exception& e) {
      throw py::value_error(std::string("sc2: ") + e.what());
    }
  }
  InterruptibleCall call;
  Connect(&setup.o, &call, progress);
  PairOptimizeResult r;
  {
    py::gil_scoped_release release;
    r = OptimizePair(sc1, sc2, *setup.target, offset, setup.o);
  }
  setup.o.transfer.solver.should_abort = nullptr;
  setup.o.nlp.progress = nullptr;
  call.Rethrow();
  if (r.bad_input()) throw py::value_error("optimize_pair: " + r.message);
  py::dict d;
  d["ok"] = r.ok();
  d["reason"] = r.message;
  d["sc1"] = ResultDict(r.sc1, setup.o.objective);
  d["sc2"] = ResultDict(r.sc2, setup.o.objective);
  d["bounded_runs"] = r.bounded_runs;
  d["departure_shift_days"] = r.departure_shift_days;
  d["sc1_alone_days"] = r.sc1_alone_days;
  d["sc2_alone_days"] = r.sc2_alone_days;
  d["sc1_alone_shift_days"] = r.sc1_alone_shift_days;
  d["sc2_alone_shift_days"] = r.sc2_alone_shift_days;
  d["wall_s"] = r.wall_s;
  return d;
}

}  // namespace

void BindOptimize(py::module_& m) {
  using namespace pybind11::literals;
  m.def(
      "optimize", &OptimizePy,
      "The optimal version of a feasible transfer (a transfer's HEO-stage solution or a\n"
      "pair's spacecraft 2) on the same Gauss-Lobatto transcription, solved by IPOPT:\n"
      "objective 'min-time' (transfer time; the departure epoch free, the one-day ballistic\n"
      "phase and the arrival fixed) or 'min-apogee' (the departure orbit's apogee, the\n"
      "launcher-mass objective). Every constraint of the mission (a Mission or a file path;\n"
      "None: the paper's) holds as an inequality. IPOPT starts from the last continuation point\n"
      "that re-propagates, inside a moving trust box (D133); segments where its optimum does\n"
      "not re-propagate to 1e-9 DU are bisected and IPOPT runs again, and a mesh with every\n"
      "segment bisected checks the objective (mesh refinement, D130). The optimum is re-solved by\n"
      "Gauss-Newton and, with a target orbit (`target`, or the mission's), the altitude\n"
      "back-off runs and the result is verified. hessian: 'exact' (the transcription's own\n"
      "second derivatives, default), 'differences' or 'limited-memory' (L-BFGS). Returns a\n"
      "dict: ok, reason, solution (the result when ok; when the NLP gave no verified optimum,\n"
      "the best verified point, a coarser mesh's optimum or the continuation's, with partial\n"
      "True; else None), partial, meshes (one\n"
      "dict per NLP solve:\n"
      "segments, iterations, converged, objective, max_mismatch_du, flagged_segments,\n"
      "seconds), days_before/after, apogee_altitude_before/after_km,\n"
      "objective_before/after [TU or DU], nlp (iterations, kkt_error, constraint_violation,\n"
      "dual_infeasibility, time split [s]), restore_iterations, verified, wall_s. An unusable\n"
      "start (not a transfer, not feasible for the mission) raises ValueError. The mission,\n"
      "target orbit and target_time_offset default to the file's design block. progress(it:\n"
      "dict) is called every NLP iteration; returning False stops the whole call (ok False,\n"
      "no solution); Ctrl-C raises KeyboardInterrupt.",
      "solution"_a, "target"_a = py::none(), py::kw_only(), "objective"_a = "min-time",
      "mission"_a = py::none(), "hessian"_a = "exact", "max_iterations"_a = 1000,
      "max_meshes"_a = 8, "target_time_offset"_a = py::none(), "refine_mesh"_a = true,
      "progress"_a = py::none());
  m.def("optimize_pair", &OptimizePairPy,
        "The quickest spacecraft-1 / spacecraft-2 pair with one launch: both depart at one\n"
        "epoch (the same perigee, inclination and argument of perigee, paper Sec. 7.4) and\n"
        "arrive at their own fixed points, so the pair's minimum time is the earlier of the two\n"
        "single-spacecraft min-time optima, the other spacecraft re-solved with its departure\n"
        "bounded there. sc1: a converged HEO-stage transfer; sc2: its `pair` solution (same\n"
        "departure epoch). Mission, target orbit and options as for optimize (from sc1's design\n"
        "block by default); sc2_time_offset: spacecraft 2's arrival offset [TU] (default: its\n"
        "design block's, else half the orbit's period). Returns a dict: ok, reason, sc1 and sc2\n"
        "(each as optimize returns it: a solution only when ok, or partial), bounded_runs,\n"
        "departure_shift_days, sc1/sc2_alone_days and sc1/sc2_alone_shift_days (each\n"
        "spacecraft's own optimum before the other bounded it), wall_s. Files that are not one\n"
        "launch raise ValueError.",
        "sc1"_a, "sc2"_a, "target"_a = py::none(), py::kw_only(), "mission"_a = py::none(),
        "hessian"_a = "exact", "max_iterations"_a = 1000, "max_meshes"_a = 8,
        "sc2_time_offset"_a = py::none(), "refine_mesh"_a = true, "progress"_a = py::none());
}

}  // namespace sailtraj::python
