#include "sailtraj/scenarios/orbits/orbit_family.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/validation.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj {

bool FamilyOptions::Validate(std::string* message) const {
  std::ostringstream os;
  const bool sail = a0_max > 0.0;
  if (!std::isfinite(a0_max) || a0_max < 0.0 || a0_max > 10.0)
    os << "a0_max: invalid value " << a0_max << " (0 for the natural family, else (0, 10])";
  else if (point != CollinearPoint::kL1 && point != CollinearPoint::kL2)
    os << "point: only L1 and L2 have vertical Lyapunov families here";
  else if (sail && point != CollinearPoint::kL2)
    os << "point: the sail family is available at L2 only";
  else if (!sail && !(z0_min > 0.0 && std::isfinite(z0_min)))
    os << "z0_min: invalid value " << z0_min << " (must be > 0)";
  else if (!sail && !(z0_max > z0_min && std::isfinite(z0_max)))
    os << "z0_max: invalid value " << z0_max << " (must exceed z0_min " << z0_min << ")";
  else if (!(alpha_deg >= -90.0 && alpha_deg <= 90.0))
    os << "alpha_deg: invalid value " << alpha_deg << " (must lie in [-90, 90])";
  else if (!(std::isfinite(theta_s0) &&
             std::abs(std::remainder(theta_s0, std::numbers::pi)) <= 1e-6))
    os << "theta_s0: invalid value " << theta_s0 << " (must be 0 or pi)";
  else if (steps < 0 || steps > 100000)
    os << "steps: invalid value " << steps;
  else if (!(max_step >= 0.0 && std::isfinite(max_step)))
    os << "max_step: invalid value " << max_step;
  else if (!(min_step >= 0.0 && std::isfinite(min_step)))
    os << "min_step: invalid value " << min_step;
  return ValidIfEmpty(os.str(), message);
}

namespace {

FamilyResult ContinueUntimed(const FamilyOptions& o,
                             const std::function<void(const FamilyMember&)>& on_member) {
  const bool sail = o.a0_max > 0.0;
  const int steps = o.steps > 0 ? o.steps : (sail ? 10 : 20);
  ShootingOptions shooting;
  ContinuationOptions co;
  PeriodicOrbit start;
  FamilyResult result;
  double first = 0.0, last = 0.0;
  std::string message;
  if (sail) {
    SymmetricOrbitProblem p;
    p.model.theta_s0 =
        std::abs(std::remainder(o.theta_s0, 2.0 * std::numbers::pi)) < 1.0 ? 0.0 : std::numbers::pi;
    p.cone = o.alpha_deg * kDegToRad;
    p.period = 2.0 * kSynodicPeriodTu;
    p.revolutions = 3;
    result.parameter = ContinuationParameter::kA0;
    last = o.a0_max;
    co.initial_step = co.max_step = 0.01;
    co.min_step = 1e-4;
    if (!OrbitGuessFromTip(p, SsoNaturalTip(), shooting, &start, &message)) {
      result.status = Status::kFailed;
      result.message = message;
      return result;
    }
  } else {
    result.parameter = ContinuationParameter::kTipHeight;
    first = o.z0_min;
    last = o.z0_max;
    co.initial_step = 0.01;
    co.max_step = 0.02;
    // The linear guess is good only for small tips (at z0 = 0.05 it already converges onto
    // another family): start at z0 <= 0.02 and continue from there to z0_min.
    if (!VerticalLyapunovGuess(kMuEarthMoon, o.point, std::min(first, 0.02), shooting, &start,
                               &message)) {
      result.status = Status::kFailed;
      result.message = message;
      return result;
    }
  }
  if (o.max_step > 0) {
    co.max_step = o.max_step;
    co.initial_step = std::min(co.initial_step, co.max_step);
  }
  if (o.min_step > 0) {
    co.min_step = o.min_step;
    co.initial_step = std::max(co.initial_step, co.min_step);
    co.max_step = std::max(co.max_step, co.initial_step);
  }
  if (const std::string e = co.Validate(); !e.empty())
    throw std::invalid_argument("max_step/min_step: " + e);

  PeriodicOrbit current = start;
  for (int i = 0; i <= steps; ++i) {
    const double target = first + (last - first) * i / steps;
    const ContinuationResult r = ContinueOrbit(current, result.parameter, target, co, shooting);
    result.total_iterations += r.total_iterations;
    result.accepted_steps += r.accepted_steps;
    result.rejected_steps += r.rejected_steps;
    std::ostringstream where;
    where << "member " << i << " (" << ToString(result.parameter) << " = " << target << "): ";
    if (!r.ok()) {
      result.status = Status::kNotConverged;
      result.message = where.str() + r.message;
      return result;
    }
    current = r.members.back();
    FamilyMember m;
    m.parameter = target;
    m.orbit = current;
    m.analysis = AnalyzeOrbit(current, shooting, 1, nullptr, nullptr);
    if (!m.analysis.ok()) {
      result.status = Status::kFailed;
      result.message = where.str() + m.analysis.message;
      return result;
    }
    m.iterations = r.iterations.back();
    result.members.push_back(m);
    if (on_member) on_member(result.members.back());
  }
  result.status = Status::kOk;
  result.message = "ok";
  return result;
}

}  // namespace

FamilyResult ContinueFamily(const FamilyOptions& o,
                            const std::function<void(const FamilyMember&)>& on_member) {
  if (std::string e; !o.Validate(&e)) throw std::invalid_argument(e);
  const auto start = std::chrono::steady_clock::now();
  FamilyResult result = ContinueUntimed(o, on_member);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

OrbitTable FamilyMemberTable(const FamilyMember& member, int samples) {
  if (samples < kMinOrbitSamples)
    throw std::invalid_argument("samples: value " + std::to_string(samples) + " must be at least " +
                                std::to_string(kMinOrbitSamples));
  std::vector<double> t;
  std::vector<State6d> x;
  const OrbitAnalysis a = AnalyzeOrbit(member.orbit, ShootingOptions(), samples, &t, &x);
  if (!a.ok()) throw std::runtime_error("tabulating the member failed: " + a.message);
  return MakeOrbitTable(member.orbit, a, t, x);
}

}  // namespace sailtraj
