#include "sailtraj/scenarios/dgeo/hybrid_steering.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sailtraj/lib/displaced_geo.h"
#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;

// |a_SEP|^2 at yaw 0 and its first two derivatives in alpha (hyper-dual, exact).
struct Objective {
  double f, df, d2f;
};
Objective Evaluate(double alpha, double psi, double g, double a_z) {
  const Vec3<HyperDual> a = HybridSepAcceleration<HyperDual>(
      HyperDual(alpha, 1, 1, 0), HyperDual(0.0), psi, g, Vec3d(0, 0, a_z));
  const HyperDual f = a.squaredNorm();
  return {f.a, f.b, f.d};
}
double Value(double alpha, double psi, double g, double a_z) {
  return HybridSepAcceleration<double>(alpha, 0.0, psi, g, Vec3d(0, 0, a_z)).squaredNorm();
}

HybridSteering Fill(double alpha, double psi, double g, double a_z, bool warm) {
  HybridSteering s;
  s.alpha_s = alpha;
  s.a_sep_vec = HybridSepAcceleration<double>(alpha, 0.0, psi, g, Vec3d(0, 0, a_z));
  s.a_sep = s.a_sep_vec.norm();
  s.alpha_sep = s.a_sep > 0 ? std::acos(std::clamp(s.a_sep_vec.z() / s.a_sep, -1.0, 1.0)) : 0.0;
  s.cone = std::acos(std::clamp(std::sin(alpha + psi), -1.0, 1.0));
  s.warm = warm;
  return s;
}

// Newton on f'(alpha) = 0 inside [lo, hi], safeguarded by bisection of the bracket [a, b] that
// holds the minimum; returns the minimiser.
double Polish(double a, double b, double x, double psi, double g, double a_z) {
  for (int it = 0; it < 60; ++it) {
    const Objective o = Evaluate(x, psi, g, a_z);
    if (o.df > 0)
      b = x;
    else
      a = x;
    double next = o.d2f > 0 ? x - o.df / o.d2f : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (std::abs(next - x) < 1e-14 || b - a < 1e-14) return next;
    x = next;
  }
  return x;
}

}  // namespace

double HybridSepAccelerationNorm(double alpha, double delta, double psi, double sail_gravity,
                                 double a_z) {
  return HybridSepAcceleration<double>(alpha, delta, psi, sail_gravity, Vec3d(0, 0, a_z)).norm();
}

HybridSteering OptimalHybridSteering(double psi, double sail_gravity, double a_z,
                                     const double* warm_alpha) {
  // The feasible pitch: n.r_s = sin(alpha + psi) >= 0, alpha in [-psi, pi - psi]; both ends are
  // the sail edge-on (no solar acceleration, |a_SEP| = |a_z|).
  const double lo = -psi, hi = kPi - psi;
  const double f_edge = a_z * a_z;
  if (sail_gravity <= 0) return Fill(lo, psi, 0.0, a_z, false);
  if (warm_alpha && *warm_alpha > lo && *warm_alpha < hi) {
    double x = *warm_alpha;
    bool ok = false;
    for (int it = 0; it < 20; ++it) {
      const Objective o = Evaluate(x, psi, sail_gravity, a_z);
      if (!(o.d2f > 0)) break;
      const double step = o.df / o.d2f;
      x -= step;
      if (!(x > lo && x < hi)) break;
      if (std::abs(step) < 1e-13) {
        ok = true;
        break;
      }
    }
    if (ok && Evaluate(x, psi, sail_gravity, a_z).d2f > 0 &&
        Value(x, psi, sail_gravity, a_z) <= f_edge)
      return Fill(x, psi, sail_gravity, a_z, true);
  }
  // Global: a scan of the interval, then the bracket around the best sample.
  constexpr int kSamples = 64;
  const double h = (hi - lo) / kSamples;
  int best = 0;
  double f_best = f_edge;
  for (int i = 1; i < kSamples; ++i) {
    const double f = Value(lo + i * h, psi, sail_gravity, a_z);
    if (f < f_best) f_best = f, best = i;
  }
  if (best == 0) return Fill(lo, psi, sail_gravity, a_z, false);  // edge-on is optimal
  const double x =
      Polish(lo + (best - 1) * h, lo + (best + 1) * h, lo + best * h, psi, sail_gravity, a_z);
  return Fill(x, psi, sail_gravity, a_z, false);
}

}  // namespace sailtraj
