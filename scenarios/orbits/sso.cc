#include "sailtraj/scenarios/orbits/sso.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/validation.h"

namespace sailtraj {
namespace {

// Single-revolution period of the member SsoNaturalTip() [TU] (REFERENCE.md).
constexpr double kSsoNaturalPeriod = 4.527442936431464;
// The natural L2 vertical Lyapunov family's single-revolution periods lie in about
// [3.518, 6.26] TU (REFERENCE.md); the z0 scan below covers tips up to this height [DU].
constexpr double kFamilyScanMaxZ0 = 1.2;

// Tip of the natural member with single-revolution period `period`, by z0 continuation of
// the free-period family from near L2 up to the first member at least that long, then a
// fixed-period correction.
bool NaturalTipForPeriod(double period, const ShootingOptions& shooting, State6d* tip,
                         std::string* message) {
  if (std::abs(period - kSsoNaturalPeriod) <= 1e-9) {
    *tip = SsoNaturalTip();
    return true;
  }
  PeriodicOrbit orbit;
  if (!VerticalLyapunovGuess(kMuEarthMoon, CollinearPoint::kL2, 0.02, shooting, &orbit, message))
    return false;
  ContinuationOptions co;
  co.initial_step = 0.01;
  co.max_step = 0.02;
  double z0 = 0.02;
  PeriodicOrbit previous;
  bool have_previous = false;
  for (;;) {
    const ContinuationResult r =
        ContinueOrbit(orbit, ContinuationParameter::kTipHeight, z0, co, shooting);
    if (!r.ok()) {
      *message = "natural family scan failed: " + r.message;
      return false;
    }
    orbit = r.members.back();
    if (orbit.problem.period >= period) break;
    previous = orbit;
    have_previous = true;
    z0 += 0.02;
    if (z0 > kFamilyScanMaxZ0) {
      std::ostringstream os;
      os << "no natural L2 vertical Lyapunov orbit has a single-revolution period of " << period
         << " TU (the family's longest period found is " << orbit.problem.period << " TU)";
      *message = os.str();
      return false;
    }
  }
  if (!have_previous) {
    std::ostringstream os;
    os << "no natural L2 vertical Lyapunov orbit has a single-revolution period of " << period
       << " TU (the shortest, near L2, is " << orbit.problem.period << " TU)";
    *message = os.str();
    return false;
  }
  // Interpolate the tip linearly in the period between the bracketing members.
  const double w =
      (period - previous.problem.period) / (orbit.problem.period - previous.problem.period);
  const State6d guess = previous.tip() + w * (orbit.tip() - previous.tip());
  SymmetricOrbitProblem fixed = orbit.problem;
  fixed.free_period = false;
  fixed.period = period;
  PeriodicOrbit member;
  if (!OrbitGuessFromTip(fixed, guess, shooting, &member, message)) return false;
  const CorrectionSummary c = CorrectSymmetricOrbit(shooting, &member);
  if (!c.converged()) {
    *message = "natural member at the requested period: " + c.message;
    return false;
  }
  *tip = member.tip();
  return true;
}

}  // namespace

State6d SsoNaturalTip() {
  State6d tip;
  tip << 0.9784508971820044, 0.0, 0.2658305477407798, 0.0, 0.1427754126775297, 0.0;
  return tip;
}

bool SsoOptions::Validate(std::string* message) const {
  std::ostringstream os;
  os.precision(15);
  if (!(std::isfinite(a0) && a0 >= 0.0)) {
    os << "a0 = " << a0 << " must be finite and >= 0";
  } else if (!(std::isfinite(pitch) && std::abs(pitch) <= std::numbers::pi / 2)) {
    os << "pitch = " << pitch << " rad must lie in [-pi/2, pi/2]";
  } else if (synodic_periods < 1) {
    os << "synodic_periods = " << synodic_periods << " must be >= 1";
  } else if (revolutions < 0) {
    os << "revolutions = " << revolutions << " must be >= 1 (or 0 = automatic)";
  } else if (!(std::isfinite(theta_s0) &&
               std::abs(std::remainder(theta_s0, std::numbers::pi)) <= 1e-12)) {
    os << "theta_s0 = " << theta_s0 << " rad must be 0 or pi (the symmetric formulation)";
  } else if (samples < 199) {
    os << "samples = " << samples << " must be >= 199 (the orbit format needs 200 states)";
  } else {
    std::string e;
    if (shooting.Validate(&e)) e = continuation.Validate();
    if (!e.empty()) os << e;
  }
  return ValidIfEmpty(os.str(), message);
}

OrbitTable MakeOrbitTable(const PeriodicOrbit& orbit, const OrbitAnalysis& analysis,
                          const std::vector<double>& t, const std::vector<State6d>& x) {
  OrbitTable table;
  table.model = orbit.problem.model;
  table.cone = orbit.problem.cone;
  table.clock = orbit.problem.clock;
  table.period = orbit.problem.period;
  table.revolutions = orbit.problem.revolutions;
  table.t = t;
  table.x = x;
  table.monodromy_eigenvalues = analysis.eigenvalues;
  return table;
}

namespace {

SsoResult GenerateUntimed(const SsoOptions& options, const ContinuationCallback& callback) {
  SsoResult res;
  const double omega_s = kOmegaSun;
  const double period = options.synodic_periods * 2.0 * std::numbers::pi / omega_s;
  int revolutions = options.revolutions;
  if (revolutions == 0) {
    // Fewest revolutions whose single-revolution period fits below the family's longest.
    revolutions = 1;
    while (period / revolutions > 6.26) ++revolutions;
  }
  State6d tip;
  if (!NaturalTipForPeriod(period / revolutions, options.shooting, &tip, &res.message)) {
    res.status = Status::kFailed;
    return res;
  }

  SymmetricOrbitProblem problem;
  problem.model.mu = kMuEarthMoon;
  problem.model.a0 = 0.0;
  problem.model.omega_s = omega_s;
  problem.model.theta_s0 = options.theta_s0;
  problem.cone = options.pitch;
  problem.clock = 0.0;
  problem.period = period;
  problem.revolutions = revolutions;
  PeriodicOrbit start;
  if (!OrbitGuessFromTip(problem, tip, options.shooting, &start, &res.message)) {
    res.status = Status::kFailed;
    return res;
  }
  {
    PeriodicOrbit check = start;
    res.natural = CorrectSymmetricOrbit(options.shooting, &check);
    if (!res.natural.ok()) {
      res.status = Status::kNotConverged;
      res.message = "natural start orbit: " + res.natural.message;
      return res;
    }
    start = check;
  }
  res.continuation = ContinueOrbit(start, ContinuationParameter::kA0, options.a0,
                                   options.continuation, options.shooting, callback);
  if (!res.continuation.ok()) {
    res.status = Status::kNotConverged;
    res.message = res.continuation.message;
    return res;
  }
  res.orbit = res.continuation.members.back();
  std::vector<double> t;
  std::vector<State6d> x;
  res.analysis = AnalyzeOrbit(res.orbit, options.shooting, options.samples, &t, &x);
  if (!res.analysis.ok()) {
    res.status = Status::kFailed;
    res.message = "analysis: " + res.analysis.message;
    return res;
  }
  res.table = MakeOrbitTable(res.orbit, res.analysis, t, x);
  res.status = Status::kOk;
  res.message = "ok";
  return res;
}

}  // namespace

SsoResult GenerateSso(const SsoOptions& options, const ContinuationCallback& callback) {
  if (std::string err; !options.Validate(&err)) throw std::invalid_argument("SsoOptions: " + err);
  const auto start = std::chrono::steady_clock::now();
  SsoResult res = GenerateUntimed(options, callback);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

}  // namespace sailtraj
