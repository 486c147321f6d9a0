// sailtraj family: continuation of the L2 vertical Lyapunov family. Without --a0-max the
// natural (a0 = 0) family labelled by the tip height z0 (free period); with --a0-max the
// paper's sail-displaced family (Sec. 3.1, Fig. 4): the SSO's natural start continued in a0
// at a fixed period with the pitched Sun-tracking law. One CSV row per member.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/orbits/orbit_continuation.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj::cli {
namespace {

struct FamilyArgs {
  std::string kind = "vertical-lyapunov";
  std::string point = "L2";
  std::string a0_max;
  std::string steps;
  std::string z0_min = "0.02";
  std::string z0_max = "0.7";
  std::string alpha_deg = "-35.26";
  std::string theta_s0 = "pi";
  std::string max_step;
  std::string min_step;
  std::string out;
};

int RunFamily(const FamilyArgs& args) {
  if (args.kind != "vertical-lyapunov")
    throw InputError("--kind: '" + args.kind + "' is not supported (only vertical-lyapunov)");
  CollinearPoint point;
  if (args.point == "L1" || args.point == "l1") {
    point = CollinearPoint::kL1;
  } else if (args.point == "L2" || args.point == "l2") {
    point = CollinearPoint::kL2;
  } else {
    throw InputError("--point: '" + args.point + "' must be L1 or L2");
  }
  const bool sail = !args.a0_max.empty();
  const int steps = args.steps.empty() ? (sail ? 10 : 20) : ParseCount("--steps", args.steps, 1);
  ShootingOptions shooting;
  ContinuationOptions co;
  double first = 0.0, last = 0.0;
  PeriodicOrbit start;
  ContinuationParameter parameter;
  std::string message;
  if (sail) {
    if (point != CollinearPoint::kL2)
      throw InputError("--a0-max: the sail family is available at L2 only (--point " + args.point +
                       ")");
    last = ParseNumber("--a0-max", args.a0_max);
    if (!(last > 0.0)) throw InputError("--a0-max: '" + args.a0_max + "' must be > 0");
    const double alpha = ParseNumberIn("--alpha-deg", args.alpha_deg, -90.0, 90.0);
    SymmetricOrbitProblem p;
    p.model.theta_s0 = ParseSymmetricSunPhase("--theta-s0", args.theta_s0);
    p.cone = alpha * kDegToRad;
    p.period = 2.0 * kSynodicPeriodTu;
    p.revolutions = 3;
    parameter = ContinuationParameter::kA0;
    first = 0.0;
    co.initial_step = co.max_step = 0.01;
    co.min_step = 1e-4;
    if (!OrbitGuessFromTip(p, SsoNaturalTip(), shooting, &start, &message)) {
      std::cerr << "sailtraj family: failed: " << message << "\n";
      return kExitFailure;
    }
  } else {
    first = ParseNumber("--z0-min", args.z0_min);
    last = ParseNumber("--z0-max", args.z0_max);
    if (!(first > 0.0)) throw InputError("--z0-min: '" + args.z0_min + "' must be > 0");
    if (!(last > first))
      throw InputError("--z0-max: '" + args.z0_max + "' must exceed --z0-min " + args.z0_min);
    parameter = ContinuationParameter::kTipHeight;
    co.initial_step = 0.01;
    co.max_step = 0.02;
    // The linear guess is good only for small tips (at z0 = 0.05 it already converges onto
    // another family): start at z0 <= 0.02 and continue from there to --z0-min.
    if (!VerticalLyapunovGuess(kMuEarthMoon, point, std::min(first, 0.02), shooting, &start,
                               &message)) {
      std::cerr << "sailtraj family: failed: " << message << "\n";
      return kExitFailure;
    }
  }
  if (!args.max_step.empty()) {
    co.max_step = ParseNumber("--max-step", args.max_step);
    if (!(co.max_step > 0.0)) throw InputError("--max-step: '" + args.max_step + "' must be > 0");
    co.initial_step = std::min(co.initial_step, co.max_step);
  }
  if (!args.min_step.empty()) {
    co.min_step = ParseNumber("--min-step", args.min_step);
    if (!(co.min_step > 0.0)) throw InputError("--min-step: '" + args.min_step + "' must be > 0");
    co.initial_step = std::max(co.initial_step, co.min_step);
    co.max_step = std::max(co.max_step, co.initial_step);
  }
  {
    const std::string e = co.Validate();
    if (!e.empty()) throw InputError("--max-step/--min-step: " + e);
  }
  AtomicOutputFile out("--out", args.out);

  const auto t_start = std::chrono::steady_clock::now();
  const std::string name = ToString(parameter);
  std::cout << "sailtraj family: " << (sail ? "sail-displaced" : "natural") << " " << args.point
            << " vertical Lyapunov family, " << name << " from " << first << " to " << last
            << " in " << steps << " intervals\n";
  std::ostream& csv = out.stream();
  csv << "param_" << name
      << ",a0,cone,theta_s0,period,x0,y0,z0,vx0,vy0,vz0,nu1,nu2,nu3,iterations\n";
  PeriodicOrbit current = start;
  int total_iterations = 0, accepted = 0, rejected = 0;
  for (int i = 0; i <= steps; ++i) {
    const double target = first + (last - first) * i / steps;
    const ContinuationResult r = ContinueOrbit(current, parameter, target, co, shooting);
    total_iterations += r.total_iterations;
    accepted += r.accepted_steps;
    rejected += r.rejected_steps;
    if (!r.ok()) {
      std::cerr << "sailtraj family: failed at member " << i << " (" << name << " = " << target
                << "): " << r.message << "\n";
      return kExitFailure;
    }
    current = r.members.back();
    const OrbitAnalysis an = AnalyzeOrbit(current, shooting, 1, nullptr, nullptr);
    if (!an.ok) {
      std::cerr << "sailtraj family: failed: member " << i << ": " << an.message << "\n";
      return kExitFailure;
    }
    const State6d& x = current.tip();
    csv << target << "," << current.problem.model.a0 << "," << current.problem.cone << ","
        << current.problem.model.theta_s0 << "," << current.problem.period;
    for (int j = 0; j < 6; ++j) csv << "," << x(j);
    for (double nu : an.stability_indices) csv << "," << nu;
    csv << "," << r.iterations.back() << "\n";
    std::cout << "  " << name << " = " << std::setw(8) << target << "  period "
              << std::setprecision(10) << current.problem.period << std::setprecision(6)
              << "  tip x " << x(0) << " z " << x(2) << " vy " << x(4) << "  nu1 "
              << an.stability_indices[0] << "  (" << r.accepted_steps << " steps, "
              << r.total_iterations << " iterations)\n";
  }
  out.Commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::cout << "wrote " << args.out << " (" << steps + 1 << " members; " << accepted
            << " accepted / " << rejected << " rejected continuation steps, " << total_iterations
            << " Gauss-Newton iterations) in " << seconds << " s\n";
  return kExitOk;
}

}  // namespace

void RegisterFamilyCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<FamilyArgs>();
  auto* sub = app.add_subcommand(
      "family",
      "Continue the vertical Lyapunov family: natural (a0 = 0) members labelled by the tip "
      "height z0, or with --a0-max the sail-displaced family of the SSO (period two synodic "
      "periods, pitched Sun-tracking law) as a function of a0. Writes one CSV row per member: "
      "parameter, a0, cone [rad], theta_s0 [rad], period [TU], tip state [DU, DU/TU], stability "
      "indices, iterations.");
  sub->add_option("--kind", args->kind, "orbit family (vertical-lyapunov)");
  sub->add_option("--point", args->point, "libration point: L2 (default) or L1");
  sub->add_option("--a0-max", args->a0_max,
                  "continue the SSO family in a0 from 0 to this [DU/TU^2]");
  sub->add_option("--steps", args->steps,
                  "intervals between written members (default 20 natural, 10 sail)");
  sub->add_option("--z0-min", args->z0_min, "natural family: first tip height [DU] (0.02)");
  sub->add_option("--z0-max", args->z0_max, "natural family: last tip height [DU] (0.7)");
  sub->add_option("--alpha-deg", args->alpha_deg, "sail family: pitch angle [deg] (-35.26)");
  sub->add_option("--theta-s0", args->theta_s0,
                  "sail family: Sun angle at the tip [rad], pi (default) or 0");
  sub->add_option("--max-step", args->max_step, "largest continuation step");
  sub->add_option("--min-step", args->min_step,
                  "smallest continuation step before giving up (exit 1)");
  sub->add_option("--out", args->out, "output CSV file")->required();
  sub->callback([args, exit_code] { *exit_code = RunFamily(*args); });
}

}  // namespace sailtraj::cli
