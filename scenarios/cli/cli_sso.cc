// sailtraj sso: generates the paper's target orbit (Sec. 3.1) or another sail-displaced L2
// vertical Lyapunov orbit with the pitched Sun-tracking law, and writes sailtraj.orbit.v1.
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>

#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj::cli {
namespace {

struct SsoArgs {
  std::string a0 = "0.1";
  std::string alpha_deg = "-35.26";
  std::string periods = "2";
  std::string revolutions = "0";
  std::string theta_s0 = kDefaultSunPhase;
  std::string samples = "400";
  std::string arcs = "8";
  std::string out;
};

int RunSso(const SsoArgs& args) {
  SsoOptions opt;
  // The field table's ranges and messages (scenarios/formats/field_reader.h): the mission's
  // target_orbit.sso fields, as sailtraj.sso and a mission file check them.
  opt.a0 = FlagField(Field("a0"), args.a0).get<double>();
  const double alpha = FlagField(Field("target_orbit.sso.pitch_deg"), args.alpha_deg).get<double>();
  opt.pitch = alpha * kDegToRad;
  opt.synodic_periods =
      FlagField(Field("target_orbit.sso.synodic_periods"), args.periods).get<int>();
  opt.revolutions = FlagField(Field("sso.revolutions"), args.revolutions).get<int>();
  opt.theta_s0 = ParseSymmetricSunPhase("--theta-s0", args.theta_s0);
  opt.samples = FlagField(Field("target_orbit.sso.samples"), args.samples).get<int>();
  opt.shooting.arcs_per_revolution = FlagField(Field("sso.arcs_per_rev"), args.arcs).get<int>();
  AtomicOutputFile out("--out", args.out);  // fails now on an unwritable path

  const auto t_start = std::chrono::steady_clock::now();
  std::cout << "sailtraj sso: a0 = " << opt.a0 << ", pitch = " << alpha
            << " deg, period = " << opt.synodic_periods
            << " synodic periods, theta_s0 = " << opt.theta_s0 << " rad\n";
  std::cout << "continuation in a0 at fixed period (symmetric multiple shooting, "
            << opt.shooting.arcs_per_revolution << " arcs per revolution):\n";
  const SsoResult r = GenerateSso(opt, [](const ContinuationAttempt& a) {
    std::cout << "  a0 = " << std::setw(8) << a.parameter << "  step " << std::setw(8) << a.step
              << "  iterations " << a.iterations << "  max|F| " << a.residual << "  node change "
              << a.node_change << (a.accepted ? "" : "  REJECTED: ") << a.note << "\n";
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (r.natural.iterations >= 0)
    std::cout << "natural start (a0 = 0, " << r.orbit.problem.revolutions
              << " revolutions): " << r.natural.iterations << " iterations, max|F| "
              << r.natural.final_residual << "\n";
  if (!r.ok()) {
    std::cerr << "sailtraj sso: failed: " << r.message << "\n";
    return kExitFailure;
  }
  const OrbitAnalysis& an = r.analysis;
  std::cout << "continuation: " << r.continuation.BriefReport() << "\n";
  std::cout << "orbit: period " << std::setprecision(12) << r.orbit.problem.period << " TU ("
            << std::setprecision(6) << TuToDays(r.orbit.problem.period) << " days), "
            << r.orbit.problem.revolutions << " revolutions, tip [" << std::setprecision(16)
            << r.orbit.tip()(0) << ", 0, " << r.orbit.tip()(2) << ", 0, " << r.orbit.tip()(4)
            << ", 0]\n"
            << std::setprecision(6);
  std::cout << "periodicity error (one full-period propagation from the tip): "
            << an.periodicity_error << "; arc continuity over the period: " << an.continuity_error
            << "\n";
  std::cout << "minimum Moon distance: " << an.min_moon_distance * kLengthUnitKm << " km ("
            << an.min_moon_distance * kLengthUnitKm - kMoonRadiusKm << " km altitude)\n";
  std::cout << "monodromy eigenvalues:";
  for (const auto& e : an.eigenvalues) {
    std::cout << " " << e.real();
    if (e.imag() != 0.0) std::cout << (e.imag() > 0 ? "+" : "") << e.imag() << "i";
  }
  std::cout << "\n";
  out.stream() << OrbitToJson(r.table);
  out.Commit();
  std::cout << "wrote " << args.out << " (" << r.table.t.size() << " states) in " << seconds
            << " s\n";
  return kExitOk;
}

}  // namespace

void RegisterSsoCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<SsoArgs>();
  auto* sub = app.add_subcommand(
      "sso",
      "Generate the paper's target orbit (SSO): a solar-sail displaced L2 vertical Lyapunov "
      "orbit, continued in a0 from the natural orbit at fixed period (a whole number of "
      "synodic periods), t = 0 at the northern tip. Writes sailtraj.orbit.v1 JSON.");
  sub->add_option("--a0", args->a0, "characteristic acceleration [DU/TU^2] (default 0.1)")
      ->type_name("DU/TU^2");
  sub->add_option("--alpha-deg", args->alpha_deg,
                  "pitch of the Sun-tracking law n_SSF = [cos a, 0, sin a] [deg] "
                  "(default -35.26)")
      ->type_name("DEG");
  sub->add_option("--periods", args->periods,
                  "period in synodic periods 2 pi / Omega_S (integer, default 2)")
      ->type_name("N");
  sub->add_option("--revolutions", args->revolutions,
                  "revolutions per period (0 = fewest that exist; 3 for 2 periods)")
      ->type_name("N");
  sub->add_option("--theta-s0", args->theta_s0,
                  "Sun angle at the northern tip (t = 0) [rad]: pi (default; the phase whose "
                  "LOSL map matches the paper's Fig. 11) or 0, as a number or the text 'pi'")
      ->type_name("RAD|pi");
  sub->add_option("--samples", args->samples, "table intervals over one period (default 400)")
      ->type_name("N");
  sub->add_option("--arcs-per-rev", args->arcs, "shooting arcs per revolution (default 8)")
      ->type_name("N");
  sub->add_option("--out", args->out, "output orbit file (JSON)")->required()->type_name("FILE");
  sub->callback([args, exit_code] { *exit_code = RunSso(*args); });
}

}  // namespace sailtraj::cli
