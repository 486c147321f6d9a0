// sailtraj pole-sitter: the hybrid sail/SEP pole-sitter of maximum final mass over one year
// (Ceriotti & McInnes 2011; scenarios/polesitter/pole_sitter_design.h), written as a
// sailtraj.polesitter.v1 file. Exit 0 converged (file written), 1 not converged (no file),
// 2 bad input.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_design.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_solution_io.h"

namespace sailtraj::cli {
namespace {

struct PoleSitterArgs {
  std::string beta0, dmax = "none", dmin = "0.002", isp = "3200", m0 = "1000", segments = "20",
                     refine, out, d_step = "0.002", warm_barrier = "1e-4", theta_max = "1e4",
                     warm_theta_max = "1e-2", direct_theta_max = "1e-2", failed_out,
                     max_iterations = "500", step_time = "600", warm_max_iterations = "100",
                     refine_max_iterations = "300", hessian = "exact", refine_start = "duals",
                     refine_barrier = "1e-8", d_start = "0.012", recertify = "on";
  bool quiet = false, verbose = false;
};

int RunPoleSitter(const PoleSitterArgs& a) {
  PoleSitterDesignOptions o;
  PoleSitterOptions& p = o.problem;
  // The field table's ranges and messages (scenarios/formats/field_reader.h), as Python's.
  p.beta0 = FlagField(Field("beta0"), a.beta0).get<double>();
  p.d_min = FlagField(Field("d_min"), a.dmin).get<double>();
  p.d_max = a.dmax == "none" ? 0.0 : FlagField(Field("d_max"), a.dmax).get<double>();
  if (p.d_max > 0 && p.d_max <= p.d_min)
    throw InputError("d_max: value " + a.dmax + " must be > d_min " + a.dmin + " AU (--dmax)");
  p.isp_s = FlagField(Field("isp_s"), a.isp).get<double>();
  p.m0_kg = FlagField(Field("m0_kg"), a.m0).get<double>();
  p.segments = FlagField(Field("segments"), a.segments).get<int>();
  if (!a.refine.empty()) {
    std::stringstream ss(a.refine);
    std::string item;
    int previous = p.segments;
    while (std::getline(ss, item, ',')) {
      const int n = FlagField(Field("pole_sitter.refine"), item).get<int>();
      if (n <= previous)
        throw InputError("pole_sitter.refine: value " + item + " must be > the previous mesh's " +
                         std::to_string(previous) + " segments");
      o.refine_segments.push_back(n);
      previous = n;
    }
  }
  o.d_start = FlagField(Field("pole_sitter.d_start"), a.d_start).get<double>();
  if (!(o.d_start > p.d_min))
    throw InputError("pole_sitter.d_start: value " + a.d_start + " must be > d_min " + a.dmin +
                     " AU (--d-start)");
  if (p.d_max > 0 && p.d_max < o.d_start) o.d_start = p.d_max;
  p.max_iterations = FlagField(Field("pole_sitter.max_iterations"), a.max_iterations).get<int>();
  o.warm_max_iterations =
      FlagField(Field("pole_sitter.warm_max_iterations"), a.warm_max_iterations).get<int>();
  o.refine_max_iterations =
      FlagField(Field("pole_sitter.refine_max_iterations"), a.refine_max_iterations).get<int>();
  FromString(FlagField(Field("hessian"), a.hessian).get<std::string>(), &p.hessian);
  o.recertify_direct =
      FlagField(Field("pole_sitter.recertify"), a.recertify).get<std::string>() == "on";
  o.refine_multipliers =
      FlagField(Field("pole_sitter.refine_start"), a.refine_start).get<std::string>() == "duals";
  o.refine_barrier = FlagField(Field("pole_sitter.refine_barrier"), a.refine_barrier).get<double>();
  p.max_wall_s = FlagField(Field("pole_sitter.step_time_limit"), a.step_time).get<double>();
  o.d_step = FlagField(Field("pole_sitter.d_step"), a.d_step).get<double>();
  o.warm_barrier = FlagField(Field("pole_sitter.warm_barrier"), a.warm_barrier).get<double>();
  p.max_infeasibility_factor =
      FlagField(Field("pole_sitter.max_infeasibility"), a.theta_max).get<double>();
  o.warm_max_infeasibility_factor =
      FlagField(Field("pole_sitter.warm_max_infeasibility"), a.warm_theta_max).get<double>();
  o.direct_max_infeasibility_factor =
      FlagField(Field("pole_sitter.direct_max_infeasibility"), a.direct_theta_max).get<double>();
  if (const std::string e = o.Validate(); !e.empty()) throw InputError("pole-sitter: " + e);
  AtomicOutputFile out("--out", a.out);  // a bad folder fails before the solve
  std::unique_ptr<AtomicOutputFile> failed;
  if (!a.failed_out.empty())
    failed = std::make_unique<AtomicOutputFile>("--failed-out", a.failed_out);

  if (!a.quiet)
    std::cerr << "pole-sitter: beta0 " << p.beta0 << ", d_max "
              << (p.d_max > 0 ? a.dmax + " AU" : std::string("none")) << ", Isp " << p.isp_s
              << " s, m0 " << p.m0_kg << " kg; continuation in d_max from " << o.d_start
              << " AU by " << o.d_step << " AU at " << p.segments << " segments"
              << (o.refine_segments.empty() ? "" : ", then refined to " + a.refine)
              << " (each step 0.2-2 s at 20 segments, 1-15 s at 120)\n";
  const auto on_step = [&](const PoleSitterDesignStep& s) {
    if (!a.quiet) std::cerr << "  " << s.ToString() << "\n";
  };
  const auto on_iteration = [&](const NlpIterate& it) {
    if (a.verbose) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "    it %3d  m_f %.3f kg  inf_pr %.1e  inf_du %.1e  lg(mu) %.1f\n",
                    it.iteration, -it.objective * p.m0_kg, it.constraint_violation,
                    it.dual_infeasibility, it.barrier);
      std::cerr << line;
    }
    return !InterruptRequested();  // Ctrl-C: the solve stops at this iteration
  };
  InstallInterruptHandler();
  const PoleSitterDesign design = DesignPoleSitter(o, on_step, on_iteration);
  if (design.status == Status::kAborted) {
    // The last converged step's optimum (an optimum of that step's d_max and mesh) goes to
    // OUT.partial.json, marked partial; OUT itself is not written.
    std::cerr << "pole-sitter: interrupted: " << design.message << "\n";
    if (design.partial) {
      PoleSitterSolution last;
      last.problem = p;
      last.result = design.result;
      last.problem.segments = design.result.collocation->NumSegments();
      for (const PoleSitterDesignStep& s : design.steps)
        if (s.converged) last.problem.d_max = s.d_max;
      last.steps = design.steps;
      nlohmann::json doc = nlohmann::json::parse(PoleSitterToText(last));
      doc["partial"] = true;
      const std::string path = PartialPath(a.out);
      AtomicOutputFile partial("--out", path);
      partial.stream() << doc.dump(1) << "\n";
      partial.Commit();
      std::cerr << "the last converged step's optimum (d_max " << last.problem.d_max << " AU, "
                << last.problem.segments << " segments) written to " << path << " (partial); "
                << a.out << " not written\n";
    } else {
      std::cerr << "no step had converged: nothing written\n";
    }
    return kExitInterrupted;
  }
  const PoleSitterResult& r = design.result;
  PoleSitterSolution sol;
  sol.problem = p;
  sol.problem.segments = r.collocation->NumSegments();
  sol.problem.beta0 = r.model.beta0;  // the failed step's, when it did not converge
  sol.result = r;
  sol.steps = design.steps;
  if (!design.ok()) {
    std::cerr << "pole-sitter: did not converge: " << design.message << "\n"
              << r.summary.ToString() << "\nno solution written to " << a.out << "\n";
    if (failed) {
      failed->stream() << PoleSitterToText(sol);
      failed->Commit();
      std::cerr << "the last iterate (not a solution: summary.converged false) is in "
                << a.failed_out << "\n";
    }
    return kExitFailure;
  }
  out.stream() << PoleSitterToText(sol);
  out.Commit();
  char line[512];
  std::snprintf(line, sizeof line,
                "final mass %.3f kg (propellant fraction %.4f), d %.6f..%.6f AU, peak thrust "
                "%.1f mN; %zu solves, %d iterations, %.1f s",
                r.final_mass_kg, r.propellant_fraction, r.min_d, r.max_d, r.peak_thrust_mN,
                design.steps.size(), design.total_iterations, design.wall_s);
  std::cout << line << "\nwrote " << a.out << " (sailtraj.polesitter.v1; check it with sailtraj "
            << "verify " << a.out << ")\n";
  return kExitOk;
}

}  // namespace

void RegisterPoleSitterCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PoleSitterArgs>();
  auto* sub = app.add_subcommand(
      "pole-sitter",
      "The hybrid solar-sail / solar-electric pole-sitter of Ceriotti & McInnes (2011): the "
      "one-year periodic orbit on the Earth's polar axis (Sun-Earth CR3BP, start at the winter "
      "solstice) of maximum final mass, on the 12th-order Gauss-Lobatto transcription with "
      "IPOPT, from the inverse method's flat orbit by continuation in d_max (docs/pole-sitter.md). "
      "Units: AU, s, kg, mN. Exit 0 converged (OUT written), 1 not converged (nothing written), "
      "2 bad input.");
  sub->add_option("--beta0", args->beta0, "sail lightness number at m0, in [0, 1] (0 = pure SEP)")
      ->required()
      ->type_name("B");
  sub->add_option("--dmax", args->dmax,
                  "upper bound of the distance from the Earth [AU], or none (default)")
      ->type_name("AU");
  sub->add_option("--dmin", args->dmin, "lower bound of the distance [AU] (default 0.002)")
      ->type_name("AU");
  sub->add_option("--isp", args->isp, "SEP specific impulse [s], g0 = 9.81 m/s^2 (default 3200)")
      ->type_name("S");
  sub->add_option("--m0-kg", args->m0, "initial mass [kg] (default 1000)")->type_name("KG");
  sub->add_option("--segments", args->segments,
                  "GL7 segments over the year for the continuation (default 20)")
      ->type_name("N");
  sub->add_option("--refine", args->refine,
                  "finer meshes after the continuation, e.g. 60,120 (each starts from the "
                  "previous optimum; 120 segments take 5-15 s)")
      ->type_name("N,N");
  sub->add_option("--out", args->out, "solution file to write (sailtraj.polesitter.v1)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--d-step", args->d_step,
                  "the continuation's increment of d_max [AU] (default 0.002)")
      ->type_name("AU");
  sub->add_option("--d-start", args->d_start,
                  "the continuation's first bound, solved from the flat inverse-method orbit "
                  "[AU] (default 0.012; at or above --dmax: no continuation, the flat start "
                  "solved at --dmax directly)")
      ->type_name("AU");
  sub->add_option("--recertify", args->recertify,
                  "on (default) or off: a direct start's optimum whose last step was "
                  "regularised is solved once more from itself at the same bound (at most 30 "
                  "iterations; the first optimum stands if that fails, D161)")
      ->type_name("ON|OFF");
  sub->add_option("--warm-barrier", args->warm_barrier,
                  "IPOPT's initial barrier parameter for the warm-started steps (default 1e-4)")
      ->type_name("MU");
  sub->add_option("--max-infeasibility", args->theta_max,
                  "IPOPT's theta_max_fact: trial points more infeasible than this times "
                  "max(1, the start's) are rejected; the warm-started steps (default 1e4)")
      ->type_name("F");
  sub->add_option("--direct-max-infeasibility", args->direct_theta_max,
                  "the same for a first solve at --dmax (--d-start at or above it: the flat "
                  "orbit solved directly; default 1e-2: with 1e4 the 0.018 AU row diverges, "
                  "D161)")
      ->type_name("F");
  sub->add_option("--warm-max-infeasibility", args->warm_theta_max,
                  "the same for the retry of a failed continuation step (default 1e-2)")
      ->type_name("F");
  sub->add_option("--max-iterations", args->max_iterations,
                  "IPOPT iterations per solve before it counts as not converged (default 500)")
      ->type_name("N");
  sub->add_option("--warm-max-iterations", args->warm_max_iterations,
                  "the same for the continuation's warm-started steps (default 100)")
      ->type_name("N");
  sub->add_option("--refine-max-iterations", args->refine_max_iterations,
                  "the same for the solves on the --refine meshes (default 300)")
      ->type_name("N");
  sub->add_option("--refine-start", args->refine_start,
                  "how each --refine mesh starts from the previous optimum: duals (its primal "
                  "point and its multipliers moved to the new mesh, IPOPT's warm start; the "
                  "default) or primal (the point only)")
      ->type_name("HOW");
  sub->add_option("--refine-barrier", args->refine_barrier,
                  "IPOPT's initial barrier parameter on the --refine meshes (default 1e-8: the "
                  "previous optimum and its multipliers are already close, D160)")
      ->type_name("MU");
  sub->add_option("--hessian", args->hessian,
                  "IPOPT's Hessian of the Lagrangian: exact (hyper-dual second derivatives, the "
                  "default), differences (central differences of the exact gradient) or "
                  "limited-memory (L-BFGS)")
      ->type_name("H");
  sub->add_option("--step-time-limit", args->step_time,
                  "wall time per solve before it counts as not converged [s] (default 600)")
      ->type_name("S");
  sub->add_option("--failed-out", args->failed_out,
                  "when the process does not converge, write the failed solve's last iterate "
                  "here for diagnosis (marked converged: false; verify fails it)")
      ->type_name("FILE");
  sub->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  sub->add_flag("--verbose", args->verbose,
                "also a line per IPOPT iteration (final mass, primal and dual infeasibility, "
                "barrier)");
  sub->callback([args, exit_code] { *exit_code = RunPoleSitter(*args); });
}

}  // namespace sailtraj::cli
