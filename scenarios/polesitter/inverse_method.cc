#include "sailtraj/scenarios/polesitter/inverse_method.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/text_file.h"

namespace sailtraj {
namespace {

// Brent's minimiser without derivatives (Brent 1973, ch. 5; the Forsythe-Malcolm-Moler
// "fmin"): a minimiser of f on [a, b] to within tol + sqrt(eps) |x|, golden sections where the
// parabolic steps do not shrink the bracket.
template <typename F>
double BrentMinimize(const F& f, double a, double b, double tol, double* f_min) {
  const double golden = 0.5 * (3.0 - std::sqrt(5.0));
  const double eps = std::sqrt(std::numeric_limits<double>::epsilon());
  double x = a + golden * (b - a), w = x, v = x;
  double fx = f(x), fw = fx, fv = fx;
  double d = 0.0, e = 0.0;
  for (int iter = 0; iter < 200; ++iter) {
    const double xm = 0.5 * (a + b);
    const double tol1 = eps * std::abs(x) + tol / 3.0, tol2 = 2.0 * tol1;
    if (std::abs(x - xm) <= tol2 - 0.5 * (b - a)) break;
    double p = 0.0, q = 0.0, r = 0.0;
    if (std::abs(e) > tol1) {  // fit a parabola through x, w, v
      r = (x - w) * (fx - fv);
      q = (x - v) * (fx - fw);
      p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      r = e;
      e = d;
    }
    if (std::abs(p) >= std::abs(0.5 * q * r) || p <= q * (a - x) || p >= q * (b - x)) {
      e = (x < xm) ? b - x : a - x;  // golden section into the larger part
      d = golden * e;
    } else {
      d = p / q;  // parabolic step, kept tol1 away from the ends
      const double u = x + d;
      if (u - a < tol2 || b - u < tol2) d = (x < xm) ? tol1 : -tol1;
    }
    const double u = std::abs(d) >= tol1 ? x + d : (d > 0.0 ? x + tol1 : x - tol1);
    const double fu = f(u);
    if (fu <= fx) {
      (u < x ? b : a) = x;
      v = w, fv = fw, w = x, fw = fx, x = u, fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w, fv = fw, w = u, fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u, fv = fu;
      }
    }
  }
  *f_min = fx;
  return x;
}

// Cone and clock of a vector in (B) (Eq. 16); (0, 0) for the zero vector.
ConeClock ConeClockOf(const Vec3d& u_b) {
  if (u_b.norm() == 0.0) return {0.0, 0.0};
  return SsfToConeClock(u_b);
}

}  // namespace

PathFunction PoleSitterPath(const DistanceLaw& d, double mu, double obliquity) {
  if (!d) throw std::invalid_argument("PoleSitterPath: the distance law is empty");
  return
      [d, mu, obliquity](double t) { return PoleSitterKinematics<double>(mu, obliquity, t, d(t)); };
}

std::string ConeSearchOptions::Validate() const {
  if (grid_points < 3)
    return "ConeSearchOptions.grid_points = " + std::to_string(grid_points) + " must be >= 3";
  if (!(std::isfinite(tolerance) && tolerance > 0.0))
    return "ConeSearchOptions.tolerance = " + RoundTripText(tolerance) +
           " must be positive and finite";
  return "";
}

MinimumThrustAttitude FindMinimumThrustAttitude(const HybridModel& model, const Vec3d& r, double m,
                                                const Vec3d& required,
                                                const ConeSearchOptions& options) {
  if (const std::string msg = options.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (!(std::isfinite(m) && m > 0.0))
    throw std::invalid_argument("FindMinimumThrustAttitude: mass = " + RoundTripText(m) +
                                " must be positive and finite");
  const Mat3d R = SunLineFrame<double>(model.mu, r);
  const Vec3d a_b = R.transpose() * required;  // Eq. 15
  const ConeClock cc = ConeClockOf(a_b);       // Eq. 16
  MinimumThrustAttitude out;
  out.required_cone = cc.cone;
  out.required_clock = cc.clock;
  out.clock = cc.clock;  // Eq. 18
  if (model.beta0 == 0.0) {
    out.cone = 0.5 * std::numbers::pi;  // no sail: edge-on, no force
    out.normal_b = ConeClockToSsf(out.cone, out.clock);
    out.sep_acceleration = required;
    return out;
  }
  const SailForceCoefficients c = ForceCoefficients(model.optics);
  const Vec3d r1 = FromSun<double>(model.mu, r);
  const double k = SailAccelerationScale<double>(model.beta0, model.m0, model.mu, m, r1.norm());
  // a_s in (B) for the cone alpha at the clock delta_a: k |Eq. 5| m_hat(theta(alpha), delta_a)
  // (Eqs. 5, 6, 9).
  auto sail_b = [&](double alpha) -> Vec3d {
    return (k * SailForceMagnitudeFactor<double>(c, alpha)) *
           SailForceDirection<double>(c, alpha, out.clock);
  };
  // |a_T|^2 (smooth even where a_T = 0, unlike |a_T|).
  auto objective = [&](double alpha) { return (a_b - sail_b(alpha)).squaredNorm(); };

  const int n = options.grid_points;
  const double step = 0.5 * std::numbers::pi / (n - 1);
  std::vector<double> f(n);
  for (int i = 0; i < n; ++i) f[i] = objective(i * step);
  double best_alpha = 0.0, best_f = f[0];
  for (int i = 0; i < n; ++i) {
    const bool left_ok = i == 0 || f[i] <= f[i - 1];
    const bool right_ok = i == n - 1 || f[i] <= f[i + 1];
    if (!(left_ok && right_ok)) continue;
    // A sampled local minimum (an end included): the grid value itself, then Brent's minimum in
    // the two neighbouring intervals.
    if (f[i] < best_f) best_alpha = i * step, best_f = f[i];
    const double lo = std::max(0, i - 1) * step, hi = std::min(n - 1, i + 1) * step;
    double f_brent = 0.0;
    const double alpha = BrentMinimize(objective, lo, hi, options.tolerance, &f_brent);
    if (f_brent < best_f) best_alpha = alpha, best_f = f_brent;
  }
  out.cone = best_alpha;
  out.force_angle = SailForceAngle<double>(c, best_alpha);
  out.normal_b = ConeClockToSsf(out.cone, out.clock);
  out.sail_acceleration = R * sail_b(best_alpha);
  out.sep_acceleration = required - out.sail_acceleration;
  return out;
}

std::string InverseMethodOptions::Validate() const {
  if (!(std::isfinite(t0) && std::isfinite(tf) && tf > t0))
    return "InverseMethodOptions.tf = " + RoundTripText(tf) +
           " must be finite and after t0 = " + RoundTripText(t0);
  if (num_steps < 1)
    return "InverseMethodOptions.num_steps = " + std::to_string(num_steps) + " must be >= 1";
  if (!(std::isfinite(initial_mass) && initial_mass > 0.0))
    return "InverseMethodOptions.initial_mass = " + RoundTripText(initial_mass) +
           " must be positive and finite";
  if (!(std::isfinite(dry_mass) && dry_mass >= 0.0 && dry_mass < initial_mass))
    return "InverseMethodOptions.dry_mass = " + RoundTripText(dry_mass) +
           " must be in [0, initial_mass = " + RoundTripText(initial_mass) + ")";
  return cone_search.Validate();
}

std::string ToString(InverseMethodStatus status) {
  switch (status) {
    case InverseMethodStatus::kNotRun:
      return "not run";
    case InverseMethodStatus::kCompleted:
      return "completed";
    case InverseMethodStatus::kMassDepleted:
      return "mass depleted";
  }
  return "unknown";
}

InverseMethodResult RunInverseMethod(const HybridModel& model, const PathFunction& path,
                                     const InverseMethodOptions& options) {
  if (std::string msg; !model.Validate(&msg)) throw std::invalid_argument(msg);
  if (const std::string msg = options.Validate(); !msg.empty()) throw std::invalid_argument(msg);
  if (!path) throw std::invalid_argument("RunInverseMethod: the path is empty");
  InverseMethodResult result;
  const int n = options.num_steps;
  const double dt = (options.tf - options.t0) / n;
  result.samples.reserve(n + 1);
  double m = options.initial_mass, max_thrust = 0.0;
  for (int i = 0; i <= n; ++i) {
    InverseMethodSample s;
    s.t = i == n ? options.tf : options.t0 + i * dt;
    s.mass = m;
    const PathPoint<double> p = path(s.t);
    s.r = p.r;
    s.v = p.v;
    s.required_acceleration = RequiredAcceleration<double>(model.mu, p.r, p.v, p.a);  // Eq. 1
    s.sail = FindMinimumThrustAttitude(model, p.r, m, s.required_acceleration,
                                       options.cone_search);  // Eqs. 15-19
    s.thrust = m * s.sail.sep_acceleration.norm();
    const ConeClock tc =
        ConeClockOf(SunLineFrame<double>(model.mu, p.r).transpose() * s.sail.sep_acceleration);
    s.thrust_cone = tc.cone;
    s.thrust_clock = tc.clock;
    max_thrust = std::max(max_thrust, s.thrust);
    result.samples.push_back(s);
    if (i == n) break;
    const double next = m - s.thrust * dt / model.exhaust_velocity;  // Eq. 20
    if (!(next > options.dry_mass)) {
      result.status = InverseMethodStatus::kMassDepleted;
      result.message = "the propellant runs out after t = " + RoundTripText(s.t) +
                       " TU (m = " + RoundTripText(m) + ", dry mass " +
                       RoundTripText(options.dry_mass) + ")";
      result.max_thrust = max_thrust;
      return result;
    }
    m = next;
  }
  result.status = InverseMethodStatus::kCompleted;
  result.final_mass = m;
  result.propellant_fraction = 1.0 - m / options.initial_mass;
  result.max_thrust = max_thrust;
  return result;
}

FlatDistanceOptimum FindBestFlatDistance(const HybridModel& model,
                                         const InverseMethodOptions& options, double d_lo,
                                         double d_hi, double tolerance, double obliquity) {
  if (!(std::isfinite(d_lo) && std::isfinite(d_hi) && d_lo > 0.0 && d_hi > d_lo))
    throw std::invalid_argument("FindBestFlatDistance: bracket [" + RoundTripText(d_lo) + ", " +
                                RoundTripText(d_hi) + "] must be positive and increasing");
  if (!(std::isfinite(tolerance) && tolerance > 0.0))
    throw std::invalid_argument("FindBestFlatDistance: tolerance = " + RoundTripText(tolerance) +
                                " must be positive and finite");
  FlatDistanceOptimum out;
  auto loss = [&](double d) {  // minus the final mass; a depleted run is the worst
    ++out.runs;
    const InverseMethodResult r =
        RunInverseMethod(model, PoleSitterPath(FlatShape{d}.Law(), model.mu, obliquity), options);
    return r.status == InverseMethodStatus::kCompleted ? -r.final_mass
                                                       : std::numeric_limits<double>::infinity();
  };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = d_lo, b = d_hi;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = loss(x1), f2 = loss(x2);
  while (b - a > tolerance) {
    if (f1 <= f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - g * (b - a), f1 = loss(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + g * (b - a), f2 = loss(x2);
    }
  }
  out.distance = f1 <= f2 ? x1 : x2;
  out.final_mass = -std::min(f1, f2);
  return out;
}

}  // namespace sailtraj
