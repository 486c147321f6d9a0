#include "sailtraj/lib/sun_phase_epoch.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace sailtraj {
namespace {

// angle - target wrapped into (-pi, pi].
double Wrapped(double angle) { return std::remainder(angle, 2.0 * std::numbers::pi); }

}  // namespace

double TrueSunAngleAt(const TtJulianDate& epoch, double mu, const std::string& field) {
  const SunMoonState s = SunMoonEphemeris(epoch, field);
  const Vec3d ex = s.moon_r_km.normalized();
  const Vec3d ez = s.moon_r_km.cross(s.moon_v_kms).normalized();
  const Vec3d ey = ez.cross(ex);
  const Vec3d d = s.sun_r_km - mu * s.moon_r_km;
  return std::atan2(-d.dot(ey), d.dot(ex));
}

TtJulianDate FirstEpochOfSunAngle(double angle, const TtJulianDate& after, double mu,
                                  const std::string& field) {
  if (!std::isfinite(angle))
    throw std::invalid_argument("angle: value " + std::to_string(angle) + " must be finite");
  // The angle grows by 2 pi per synodic month (0.2128 rad/day) and never turns back, so the
  // wrapped difference crosses zero upwards once a month; step half a day and bisect.
  auto g = [&](double days) {
    return Wrapped(TrueSunAngleAt(AddDays(after, days), mu, field) - angle);
  };
  const double step = 0.5;
  double lo = 0.0, g_lo = g(lo);
  if (g_lo == 0.0) return after;
  for (int k = 1; k <= 80; ++k) {
    const double hi = k * step, g_hi = g(hi);
    // An upward zero crossing (the wrap from +pi to -pi is a downward jump).
    if (g_lo < 0.0 && g_hi >= 0.0 && g_hi - g_lo < std::numbers::pi) {
      double a = lo, b = hi;
      while ((b - a) * kSecondsPerDay > 1e-3) {
        const double c = 0.5 * (a + b);
        (g(c) < 0.0 ? a : b) = c;
      }
      return AddDays(after, 0.5 * (a + b));
    }
    lo = hi;
    g_lo = g_hi;
  }
  throw std::invalid_argument(field + ": no date with the Sun angle " + std::to_string(angle) +
                              " rad within 40 days of TT JD " +
                              std::to_string(after.jd1 + after.jd2));
}

}  // namespace sailtraj
