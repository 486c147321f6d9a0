#include "sailtraj/lib/losl_steering.h"

#include <cmath>

namespace sailtraj {

Vec3d InertialVelocitySsf(const SailModel& m, double t, const State6d& x) {
  const Vec3d v_inertial(x(3) - x(1), x(4) + x(0), x(5));
  return SunSailFrame<double>(m, t).transpose() * v_inertial;
}

Vec3d LoslNormalSsf(const Vec3d& v) {
  const double vl = std::hypot(v(1), v(2));
  const double vscale = v.norm();
  if (vscale == 0.0) return Vec3d::UnitX();
  if (vl <= 1e-15 * vscale) return v(0) >= 0 ? Vec3d::UnitX() : Vec3d::UnitY();
  const Vec3d lateral(0.0, v(1) / vl, v(2) / vl);
  const double disc = std::sqrt(9.0 * v(0) * v(0) + 8.0 * vl * vl);
  Vec3d best = Vec3d::UnitX();
  double best_obj = -1e300;
  for (double sign : {1.0, -1.0}) {
    const double k = (-3.0 * v(0) + sign * disc) / (4.0 * vl);  // tan(cone), Eq. 21
    const double c = 1.0 / std::sqrt(1.0 + k * k);              // cos(cone) >= 0, Eq. 23
    const Vec3d n = Vec3d(c, 0, 0) + (k * c) * lateral;         // Eqs. 24-25
    const double obj = LoslObjective(n, v);
    if (obj > best_obj) {
      best_obj = obj;
      best = n;
    }
  }
  return best;
}

}  // namespace sailtraj
