// sailtraj collocate: solves an initial-value problem of the sail CR3BP as a 12th-order
// Gauss-Lobatto collocation problem (paper Secs. 5-6) with Gauss-Newton, optionally refining
// the mesh, and writes a sailtraj.solution.v1 file (docs/solution-format.md).
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/analysis/ivp_collocation.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"

namespace sailtraj::cli {
namespace {

struct CollocateArgs {
  std::string state, t0, tf, a0 = "0", theta_s0 = kDefaultSunPhase, steering = "off";
  std::string segments, refine = "0", tolerance = "1e-12", out;
  std::string linear_solver = ToString(GaussNewtonOptions().linear_solver_type);
  bool verbose = false;
};

int RunCollocate(const CollocateArgs& a) {
  // --- Validate everything and open the output before any work. -----------------------
  IvpCollocationOptions o;
  const std::vector<double> s = ParseNumberList("--state", a.state, 6);
  for (int i = 0; i < 6; ++i) o.x0(i) = s[i];
  // The field table's ranges and messages (scenarios/formats/field_reader.h).
  o.t0 = FlagField(Field("t0"), a.t0).get<double>();
  o.tf = FlagField(Field("tf"), a.tf).get<double>();
  if (!(o.tf > o.t0))
    throw InputError("--tf: value '" + a.tf + "' must be greater than --t0 '" + a.t0 + "'");
  o.model.a0 = FlagField(Field("a0"), a.a0).get<double>();
  o.model.theta_s0 = ParseSunPhase("--theta-s0", a.theta_s0);
  try {
    const auto law = ParseSteeringLaw(a.steering);
    if (!law->StateIndependent())
      throw InputError("--steering: value '" + a.steering +
                       "' depends on the state; collocate fixes the control: use off or "
                       "cone-clock:ALPHA_DEG,DELTA_DEG");
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--steering: ") + e.what());
  }
  o.steering = a.steering;
  o.segments = FlagField(Field("collocate.segments"), a.segments).get<int>();
  o.refine = FlagField(Field("collocate.refine"), a.refine).get<int>();
  FromString(FlagFieldAnyCase(Field("collocate.linear_solver"), a.linear_solver).get<std::string>(),
             &o.solver.linear_solver_type);
  o.solver.constraint_tolerance =
      FlagField(Field("collocate.tolerance"), a.tolerance).get<double>();
  AtomicOutputFile out("--out", a.out);

  const IvpCollocationResult r = CollocateIvp(o);
  for (size_t k = 0; k < r.solves.size(); ++k) {
    std::cout << (k == 0 ? "solve: " : "solve after refinement " + std::to_string(k) + ": ")
              << (a.verbose ? r.solves[k].FullReport() : r.solves[k].BriefReport()) << "\n";
  }
  if (!r.ok()) {
    std::cerr << "sailtraj collocate: " << r.message << "; no solution written\n";
    return kExitFailure;
  }
  out.stream() << SolutionToText(r.solution);
  out.Commit();
  const State6d xf = r.FinalState();
  std::cout.precision(16);
  std::cout << "segments: " << r.transcription->NumSegments(0)
            << ", max segment error estimate (Eq. 56): " << r.max_segment_error << "\n"
            << "final state at t = " << o.tf << " TU: " << xf(0) << "," << xf(1) << "," << xf(2)
            << "," << xf(3) << "," << xf(4) << "," << xf(5) << "\n"
            << "solution written to " << a.out << "\n";
  return kExitOk;
}

}  // namespace

void RegisterCollocateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<CollocateArgs>();
  auto* sub = app.add_subcommand(
      "collocate",
      "Solve an initial-value problem of the sail Earth-Moon CR3BP as a 12th-order "
      "Gauss-Lobatto collocation problem: the initial state is fixed by point constraints, "
      "the sail normal by the steering law, the guess comes from a coarse DOP853 "
      "propagation (rtol 1e-6), and Gauss-Newton drives the defects to max|F| <= --tolerance; "
      "--refine K then equidistributes the mesh error K times (same segment count), "
      "re-solving each time. Writes a sailtraj.solution.v1 JSON file "
      "(docs/solution-format.md), only when every solve converged. Synodic frame, "
      "dimensionless units: 1 DU = 384,400 km, 1 TU = 377,500 s = 4.369 days. Exit 0 on "
      "success, 1 if a solve did not converge (no file written), 2 on bad input.");
  sub->add_option("--state", args->state,
                  "initial synodic state x,y,z,vx,vy,vz [DU, DU/TU], six comma-separated "
                  "numbers (barycentric)")
      ->required()
      ->type_name("X,Y,Z,VX,VY,VZ");
  sub->add_option("--t0", args->t0, "initial time T0 [TU]")->required()->type_name("TU");
  sub->add_option("--tf", args->tf, "final time TF [TU], > T0")->required()->type_name("TU");
  sub->add_option("--a0", args->a0, "characteristic sail acceleration [DU/TU^2]; default 0")
      ->capture_default_str()
      ->type_name("DU/TU^2");
  sub->add_option("--theta-s0", args->theta_s0,
                  "Sun angle at t = 0 [rad], a number or 'pi'; default pi (the SSO's)")
      ->capture_default_str()
      ->type_name("RAD|pi");
  sub->add_option("--steering", args->steering,
                  "off (sail not deployed) or cone-clock:ALPHA_DEG,DELTA_DEG (fixed SSF "
                  "normal); default off")
      ->capture_default_str()
      ->type_name("off|cone-clock:A,D");
  sub->add_option("--segments", args->segments, "number of equal collocation segments")
      ->required()
      ->type_name("N");
  sub->add_option("--refine", args->refine,
                  "mesh refinements (each followed by a re-solve); default 0")
      ->capture_default_str()
      ->type_name("N");
  sub->add_option(
         "--linear-solver", args->linear_solver,
         "backend of the Gauss-Newton step: umfpack, cholmod, spqr, envelope, dense; default "
         "the solver's")
      ->capture_default_str()
      ->type_name("umfpack|cholmod|spqr|envelope|dense");
  sub->add_option("--tolerance", args->tolerance,
                  "converged when max|F| <= this (defects in state units); default 1e-12, "
                  "tighter than the paper's 1e-10 because unstable orbits amplify the defect "
                  "tolerance (~1e3 per Lyapunov period) into the final state")
      ->capture_default_str()
      ->type_name("TOL");
  sub->add_flag("--verbose", args->verbose, "print the per-iteration table of every solve");
  sub->add_option("--out", args->out, "output solution file (JSON)")->required()->type_name("FILE");
  sub->callback([args, exit_code] { *exit_code = RunCollocate(*args); });
}

}  // namespace sailtraj::cli
