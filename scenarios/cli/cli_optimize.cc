// sailtraj optimize: the minimum-time or minimum-apogee version of a feasible transfer
// (scenarios/optimize/transfer_optimizer.h). Exit 0 written (optimal, restored and verified),
// 1 the solver did not converge or the result fails verification (nothing written), 2 bad
// input (nothing written).
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/formats/design_record.h"
#include "sailtraj/scenarios/optimize/pair_optimizer.h"
#include "sailtraj/scenarios/optimize/transfer_optimizer.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj::cli {
namespace {

struct OptimizeArgs {
  std::string sol, out, objective = "min-time", mission, sso, hessian = "exact";
  std::string pair, pair_out;  // spacecraft 2 of the same launch, and its output
  std::string max_iterations, max_meshes, target_offset;
  bool no_refine = false, quiet = false;
};

// The figures of one optimisation on stdout; `who` prefixes each line ("" or "spacecraft 2: ").
void PrintResult(const OptimizeResult& r, const OptimizeOptions& o, const std::string& who) {
  std::cout << who << "objective " << ToString(o.objective) << ": " << r.objective_before << " -> "
            << r.objective_after << (o.objective == TransferObjective::kMinTime ? " TU" : " DU")
            << "\n"
            << who << "transfer time " << r.days_before << " -> " << r.days_after << " days\n"
            << who << "departure apogee altitude " << r.apogee_before_km << " -> "
            << r.apogee_after_km << " km\n"
            << who << "continuation: " << r.continuation_steps << " steps, "
            << r.continuation_iterations << " Gauss-Newton iterations\n"
            << who << "NLP from the verified start: " << r.nlp.termination << ", "
            << r.nlp.iterations << " iterations, KKT error " << r.nlp.kkt_error
            << ", constraint violation " << r.nlp.constraint_violation << ", dual infeasibility "
            << r.nlp.dual_infeasibility << ", " << r.nlp.total_s
            << " s; KKT-certified: " << (r.kkt_certified ? "yes" : "no")
            << ", second-order: " << (r.nlp.second_order_certified ? "yes" : "no") << " ("
            << r.nlp.regularized_iterations << " of " << r.nlp.iterations
            << " iterations needed an inertia correction)"
            << "\n"
            << who << "NLP meshes (D130):";
  for (const NlpMeshRecord& m : r.meshes) {
    std::ostringstream mesh;
    mesh.precision(3);
    mesh << " [" << m.segments << " segments, " << m.iterations << " iterations, ";
    if (m.converged)
      mesh << std::setprecision(12) << "objective " << m.objective << std::setprecision(3)
           << ", worst re-propagation " << m.max_mismatch << " DU"
           << (m.second_order_certified ? ", second-order certified" : "");
    else
      mesh << "not converged";
    std::cout << mesh.str() << "]";
  }
  std::cout << (r.meshes.empty() ? " none\n" : "\n") << who << "restore: " << r.restore_iterations
            << " Gauss-Newton iterations, max|F| " << r.restore.final_max_abs_residual
            << "; verify " << (r.verified ? "passed" : "FAILED " + r.verify_failure) << "; "
            << r.wall_s << " s in all\n"
            << who << r.message << "\n";
}

int RunOptimize(const OptimizeArgs& a) {
  OptimizeOptions o;
  // The field table's choices and messages (scenarios/formats/field_reader.h), as Python's.
  FromString(FlagField(Field("optimize.objective"), a.objective).get<std::string>(), &o.objective);
  FromString(FlagField(Field("hessian"), a.hessian).get<std::string>(), &o.nlp.hessian);
  if (!a.max_iterations.empty())
    o.nlp.max_iterations = FlagField(Field("optimize.max_iterations"), a.max_iterations).get<int>();
  if (!a.max_meshes.empty())
    o.nlp_max_meshes = FlagField(Field("optimize.max_meshes"), a.max_meshes).get<int>();
  o.refine_mesh = !a.no_refine;
  std::optional<DesignRecord> rec;
  const Solution sol = ReadSolutionArg("SOL", a.sol, &rec);
  // The mission: --mission, else the one the file's design block records, else the paper's.
  const Mission mission = !a.mission.empty() || !rec || !rec->mission
                              ? ReadMissionFlag("--mission", a.mission)
                              : *rec->mission;
  o.transfer = mission.transfer;
  o.verify = mission.VerifyOptionsOf();
  // The target orbit: --sso, else the one the design block names (its file, relative to the
  // solution's folder when not found as given, its SSO parameters or its embedded table, as
  // `verify` finds it), else the mission's.
  std::string sso_path = a.sso;
  std::optional<OrbitTable> target;
  if (sso_path.empty() && rec && (!rec->target_orbit_file.empty() || rec->target_orbit)) {
    std::string where;
    try {
      target =
          RecordedTargetOrbit(*rec, std::filesystem::path(a.sol).parent_path().string(), &where);
    } catch (const DesignRecordIncomplete& e) {
      throw InputError(std::string("--sso: ") + e.what() + "; give --sso FILE");
    }
    std::error_code ec;
    if (std::filesystem::is_regular_file(where, ec)) sso_path = where;  // a file: recorded
  } else {
    target = DesignTarget(mission, sso_path);
  }
  double offset = rec ? rec->target_time_offset : 0.0;
  if (!a.target_offset.empty())
    offset = a.target_offset == "P/2"
                 ? 0.5 * target->period
                 : FlagField(Field("target_time_offset"), a.target_offset).get<double>();
  // Spacecraft 2 of the same launch: its file, its arrival offset (its design block's, else
  // half the target orbit's period) and its output.
  std::optional<Solution> sc2;
  double sc2_offset = 0.5 * target->period;
  if (a.pair.empty() != a.pair_out.empty())
    throw InputError(a.pair.empty() ? "--pair-out: needs --pair SC2"
                                    : "--pair: needs --pair-out FILE for spacecraft 2's result");
  if (!a.pair.empty()) {
    if (o.objective != TransferObjective::kMinTime)
      throw InputError("--objective: '" + a.objective +
                       "' has no pair form with --pair (spacecraft 2's apogee is free in the "
                       "one-launch departure set); use min-time");
    std::optional<DesignRecord> rec2;
    sc2 = ReadSolutionArg("--pair", a.pair, &rec2);
    if (rec2 && rec2->target_time_offset != 0) sc2_offset = rec2->target_time_offset;
  }
  AtomicOutputFile out("--out", a.out);  // a bad path fails before the work
  std::optional<AtomicOutputFile> out2;
  if (sc2) out2.emplace("--pair-out", a.pair_out);
  // The design block names what this file was optimised and verified against.
  auto write = [&](Solution written, double time_offset, AtomicOutputFile* file,
                   const std::string& path) {
    if (written.design.contains("command")) {
      written.design["mission"] = nlohmann::json::parse(MissionToJson(mission));
      written.design["target_orbit_file"] = sso_path;
      written.design["target_time_offset"] = time_offset;
    }
    file->stream() << SolutionToText(written);
    file->Commit();
    std::cout << "wrote " << path << "\n";
  };
  auto print_progress = [&](const std::string& s) {
    if (!a.quiet) std::cerr << s << "\n";
  };

  // Ctrl-C: the running solve stops at its next iteration; nothing is written (exit 130).
  InstallInterruptHandler();
  o.transfer.solver.should_abort = [outer = o.transfer.solver.should_abort] {
    return InterruptRequested() || (outer && outer());
  };
  o.nlp.progress = [outer = o.nlp.progress](const NlpIterate& it) {
    return !InterruptRequested() && (!outer || outer(it));
  };
  auto interrupted = [&](const Outcome& r) {
    if (r.status != Status::kAborted || !InterruptRequested()) return false;
    std::cerr << "optimize: interrupted (" << r.message << "); nothing written, " << a.sol
              << " is unchanged\n";
    return true;
  };
  std::cerr << "optimize " << a.sol << (sc2 ? " with spacecraft 2 " + a.pair : "") << ": "
            << ToString(o.objective) << ", IPOPT with " << ToString(o.nlp.hessian)
            << " Hessian, mission '" << mission.name << "', transfer " << TransferDays(sol)
            << " days\n";
  if (sc2) {
    const PairOptimizeResult p = OptimizePair(sol, *sc2, *target, sc2_offset, o, print_progress);
    if (interrupted(p)) return kExitInterrupted;
    if (p.bad_input())
      throw InputError("SOL '" + a.sol + "' / --pair '" + a.pair + "': " + p.message);
    PrintResult(p.sc1, o, "spacecraft 1: ");
    PrintResult(p.sc2, o, "spacecraft 2: ");
    std::cout << "pair: " << p.sc1.days_before << " / " << p.sc2.days_before << " -> "
              << p.sc1.days_after << " / " << p.sc2.days_after
              << " days (spacecraft 1 / 2), one departure " << p.departure_shift_days
              << " days later, " << p.bounded_runs
              << " bounded runs (alone: " << p.sc1_alone_shift_days << " / "
              << p.sc2_alone_shift_days << " days later), " << p.wall_s << " s in all\n"
              << p.message << "\n";
    if (!p.ok()) {
      std::cerr << "optimize: " << p.message << "; nothing written\n";
      return kExitFailure;
    }
    write(*p.sc1.solution, offset, &out, a.out);
    write(*p.sc2.solution, sc2_offset, &*out2, a.pair_out);
    return kExitOk;
  }
  const OptimizeResult r = OptimizeTransfer(sol, &*target, offset, o, print_progress);
  if (interrupted(r)) return kExitInterrupted;
  if (r.bad_input()) throw InputError("SOL '" + a.sol + "': " + r.message);
  PrintResult(r, o, "");
  if (!r.ok()) {
    if (!r.partial) {
      std::cerr << "optimize: " << r.message << "; nothing written\n";
      return kExitFailure;
    }
    // No verified optimum: the best verified point (a coarser mesh's optimum or the
    // continuation's), marked partial.
    const std::string partial_path = PartialPath(a.out);
    AtomicOutputFile partial("--out", partial_path);
    write(*r.partial, offset, &partial, partial_path);
    std::cerr << "optimize: " << r.message << "; " << a.out << " not written, the verified point "
              << "is in " << partial_path << "\n";
    return kExitFailure;
  }
  write(*r.solution, offset, &out, a.out);
  // A partial file of an earlier run of the same OUT would now contradict it.
  std::error_code ec;
  if (std::filesystem::remove(PartialPath(a.out), ec))
    std::cout << "removed " << PartialPath(a.out) << " (an earlier run's partial point)\n";
  return kExitOk;
}

}  // namespace

void RegisterOptimizeCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<OptimizeArgs>();
  auto* sub = app.add_subcommand(
      "optimize",
      "Optimise a feasible transfer (a transfer's HEO-stage file or a pair's spacecraft 2) on "
      "the same Gauss-Lobatto transcription: a Gauss-Newton continuation to the fold, then "
      "IPOPT from there (KKT-certified when it converges): min-time (the transfer time, the "
      "departure epoch free, the ballistic day and the arrival fixed) or min-apogee (the "
      "departure orbit's apogee: the launcher-mass objective, `sailtraj mass`). All of the "
      "mission's constraints hold as inequalities. IPOPT starts from the last continuation point "
      "that re-propagates, inside a moving trust box (each variable within 0.05 of the box's "
      "centre; the box moves until the optimum touches no side); where its optimum does not "
      "re-propagate to 1e-9 DU, those segments are bisected and IPOPT runs again, until it does, "
      "and a mesh with every segment bisected checks that the objective settled (mesh "
      "refinement). The optimum is then re-solved by Gauss-Newton and verified. Exit 0 written "
      "(the NLP's verified optimum, or with --max-iterations 0 the continuation's verified "
      "point), 1 no verified optimum (the best verified point, a coarser mesh's optimum or the "
      "continuation's, in OUT.partial.json, OUT not written) or failed "
      "verification, 2 bad input (nothing written). With --pair SC2, the "
      "quickest pair with one launch: both depart at one epoch, the later of the two single "
      "optima bounded by the earlier; both files are written, or neither.");
  sub->add_option("SOL", args->sol, "feasible solution file (sailtraj.solution.v1)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--objective", args->objective, "min-time or min-apogee; default min-time")
      ->type_name("NAME");
  sub->add_option("--out", args->out, "output solution file")->required()->type_name("FILE");
  sub->add_option("--mission", args->mission,
                  "mission file (sailtraj.mission.v1); default: the one the solution's design "
                  "block records, else the paper's")
      ->type_name("FILE");
  sub->add_option("--sso", args->sso,
                  "target orbit file for the altitude back-off and verification; default: the "
                  "one the design block names, else the mission's")
      ->type_name("FILE");
  sub->add_option("--target-offset", args->target_offset,
                  "the arrival is on the target orbit at t_f + this [TU], or P/2; default: the "
                  "design block's")
      ->type_name("TU|P/2");
  sub->add_option("--hessian", args->hessian,
                  "exact (default: the transcription's own second derivatives, D131), "
                  "differences (central differences of the Lagrangian's gradient on the known "
                  "sparsity) or limited-memory (IPOPT's L-BFGS)")
      ->type_name("MODE");
  sub->add_option(
         "--max-iterations", args->max_iterations,
         "IPOPT iterations per mesh from the continuation's last verified point; 0: no NLP "
         "(that point is the result); "
         "default 1000")
      ->type_name("N");
  sub->add_option("--max-meshes", args->max_meshes,
                  "meshes the NLP may solve, each refined from the one before, in [1, 100]; "
                  "a refinement stopped there exits 1 (its last optimum that re-propagated is the "
                  "partial file when it verifies and beats the continuation's point); default 8")
      ->type_name("N");
  sub->add_option("--pair", args->pair,
                  "spacecraft 2 of the same launch (the `pair` file of SOL): the quickest pair "
                  "with one departure epoch, min-time only; needs --pair-out")
      ->type_name("SC2");
  sub->add_option("--pair-out", args->pair_out, "output file for spacecraft 2 (with --pair)")
      ->type_name("FILE");
  sub->add_flag("--no-refine", args->no_refine, "keep the NLP's mesh (no equidistribution)");
  sub->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  sub->callback([args, exit_code] { *exit_code = RunOptimize(*args); });
}

}  // namespace sailtraj::cli
