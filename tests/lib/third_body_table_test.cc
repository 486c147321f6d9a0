// Tests of lib/third_body_table.h: the interpolated Sun and Moon against ERFA between the nodes
// (the Hermite bound), and a propagation in the full ephemeris model through the table: a GEO
// orbit perturbed by the Moon and the Sun stays within the perturbations' known size.
#include "sailtraj/lib/third_body_table.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "sailtraj/lib/dop853.h"

namespace sailtraj {
namespace {

TEST(ThirdBodyTable, InterpolatesErfaWithinTheHermiteBound) {
  const TtJulianDate e = ParseIsoEpoch("2027-03-15T00:00:00");
  const ThirdBodyTable table(e, 5 * kSecondsPerDay);
  EXPECT_EQ(table.span_s(), 5 * kSecondsPerDay);
  double worst_moon = 0, worst_sun = 0, worst_v = 0;
  for (double t = 0; t <= table.span_s(); t += 1234.5) {
    const SunMoonState direct = SunMoonEphemeris(AddDays(e, t / kSecondsPerDay));
    const SunMoonState s = table.StateAt(t);
    worst_moon = std::max(worst_moon, (s.moon_r_km - direct.moon_r_km).norm());
    worst_sun = std::max(worst_sun, (s.sun_r_km - direct.sun_r_km).norm());
    worst_v = std::max(worst_v, (s.moon_v_kms - direct.moon_v_kms).norm());
  }
  // Bounds h^4/384 w^4 r (8e-6 km Moon, 1e-6 km Sun; the Moon's perturbed motion doubles w^4
  // l at most), h^3/72 w^4 l for the velocity, plus eraMoon98's velocity inconsistency
  // (< 3 mm/s of its note 7, which the interpolant inherits: ~ 3e-6 km/s x h / 8 = 1.4e-3 km in
  // position, up to ~1.5 x 3e-6 km/s in velocity). Measured: 1.0e-3 km, 7e-6 km, 4.3e-6 km/s.
  std::printf("worst Moon %.3g km, Sun %.3g km, Moon velocity %.3g km/s\n", worst_moon, worst_sun,
              worst_v);
  EXPECT_LT(worst_moon, 3e-3);
  EXPECT_LT(worst_sun, 1e-4);
  EXPECT_LT(worst_v, 1e-5);
  EXPECT_THROW(table.At(-1.0), std::out_of_range);
  EXPECT_THROW(table.At(table.span_s() + 1.0), std::out_of_range);
  EXPECT_THROW(ThirdBodyTable(e, 0.0), std::invalid_argument);
  EXPECT_THROW(ThirdBodyTable(ParseIsoEpoch("2099-12-31T00:00:00"), 3 * kSecondsPerDay),
               std::invalid_argument);
}

TEST(ThirdBodyTable, GeoOrbitUnderTheMoonAndTheSun) {
  // A circular GEO-radius orbit in the Earth's equator, 10 days: the lunisolar perturbation
  // (Moon ~ mu_M r / d^3 = 7.3e-9 km/s^2 of tidal acceleration, Sun ~ 3.3e-9) moves it by
  // km-class amounts per day, and does not change its radius by more than ~1 %: with them
  // switched off it returns to the start after whole sidereal days to 1e-6 km; with them on
  // it departs by more than 1 km.
  const TtJulianDate e = ParseIsoEpoch("2027-03-15T00:00:00");
  const double days = 10;
  const ThirdBodyTable table(e, days * kSecondsPerDay);
  EphemerisModel m;
  const double r = kGeoRadiusKm, v = std::sqrt(m.mu_earth / r);
  State6d x0;
  x0 << r, 0, 0, 0, v, 0;
  const double period = 2 * std::acos(-1.0) * r / v;
  const double tf = std::floor(days * kSecondsPerDay / period) * period;
  auto run = [&](const EphemerisModel& model) {
    PropagatorOptions opt;
    opt.rtol = opt.atol = 1e-12;
    opt.record_steps = false;
    const GenericResult res = IntegrateDop853(
        [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd* dx) {
          *dx = EphemerisDynamics<double>(model, table.At(t), State6d(x), Vec3d(1, 0, 0), false);
        },
        0.0, x0, tf, {}, opt);
    EXPECT_EQ(res.status, PropagationStatus::kReachedFinalTime);
    return State6d(res.x_final);
  };
  EphemerisModel off = m;
  off.moon_gravity = off.sun_gravity = false;
  const State6d x_off = run(off), x_on = run(m);
  EXPECT_LT((x_off.head<3>() - x0.head<3>()).norm(), 1e-3);
  const double moved = (x_on.head<3>() - x0.head<3>()).norm();
  EXPECT_GT(moved, 1.0);
  EXPECT_LT(std::abs(x_on.head<3>().norm() - r), 0.01 * r);
}

}  // namespace
}  // namespace sailtraj
