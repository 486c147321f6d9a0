// Tests of lib/sun_moon_chebyshev.h: the piecewise Chebyshev Sun and Moon reproduce ERFA between
// the nodes, their derivatives are ERFA's velocity to its documented inconsistency, the Moon's
// acceleration is Newton's (Earth plus the Sun's tide), and every scalar gives the same values.
#include "sailtraj/lib/sun_moon_chebyshev.h"

#include <gtest/gtest.h>

#include <complex>
#include <random>
#include <stdexcept>

#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

const TtJulianDate kEpoch = ParseIsoEpoch("2027-03-01T00:00:00");

TEST(SunMoonChebyshev, ReproducesErfaBetweenTheNodes) {
  const SunMoonChebyshev table(kEpoch, 10 * kSecondsPerDay);
  std::mt19937 rng(36);
  std::uniform_real_distribution<double> when(0.0, 10 * kSecondsPerDay);
  double moon_r = 0, moon_v = 0, sun_r = 0, sun_v = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = when(rng);
    const SunMoonState e = SunMoonEphemeris(AddDays(kEpoch, t / kSecondsPerDay));
    const BodyKinematics<double> m = table.Moon(t), s = table.Sun(t);
    moon_r = std::max(moon_r, (m.r - e.moon_r_km).norm());
    moon_v = std::max(moon_v, (m.v - e.moon_v_kms).norm());
    sun_r = std::max(sun_r, (s.r - e.sun_r_km).norm());
    sun_v = std::max(sun_v, (s.v - e.sun_v_kms).norm());
  }
  std::printf("max |fit - ERFA|: Moon %.3g km, %.3g km/s; Sun %.3g km, %.3g km/s\n", moon_r, moon_v,
              sun_r, sun_v);
  // Positions: the automatic single piece (degree 35 over 10 days) reaches ERFA's own evaluation
  // noise, the rounding of its time argument (~1e-16 of 0.27 century, 1e-7 s) times the Moon's
  // 1 km/s and the Sun's 30 km/s.
  EXPECT_LT(moon_r, 1e-6);
  EXPECT_LT(sun_r, 1e-4);
  // Velocities: the polynomial's derivative against ERFA's analytic velocities, which eraMoon98
  // computes without a < 3 mm/s term (docs/ephemeris.md) and eraEpv00 to < 5 mm/s of DE405.
  EXPECT_LT(moon_v, 5e-6);
  EXPECT_LT(sun_v, 5e-6);
}

TEST(SunMoonChebyshev, TheMoonsAccelerationIsNewtons) {
  // The fitted acceleration against the Earth's and the Moon's attraction plus the Sun's tide at
  // the fitted positions: a check of the second derivative by physics the fit does not know.
  // ERFA's truncated series limits the agreement: its worst 31.7 km at twice the monthly rate
  // (evection, variation) is 31.7 km (2 w)^2 = 9e-10 km/s^2, 3.3e-4 of |a|; 1e-3 is the bound.
  const SunMoonChebyshev table(kEpoch, 30 * kSecondsPerDay);
  double worst = 0;
  for (int k = 0; k <= 60; ++k) {
    const double t = k * 0.5 * kSecondsPerDay;
    const BodyKinematics<double> m = table.Moon(t);
    const Vec3d s = table.Sun(t).r;
    const double gm = kMuEarthStandardKm3S2 + kMuMoonKm3S2;
    const Vec3d d = s - m.r;
    const Vec3d a = -gm / std::pow(m.r.norm(), 3) * m.r +
                    kMuSunKm3S2 * (d / std::pow(d.norm(), 3) - s / std::pow(s.norm(), 3));
    worst = std::max(worst, (m.a - a).norm() / a.norm());
  }
  std::printf("max |a_fit - a_Newton| / |a| over 30 days: %.3g\n", worst);
  EXPECT_LT(worst, 1e-3);
}

TEST(SunMoonChebyshev, DerivativesAreTheCurvesOwnAndPiecesJoin) {
  const SunMoonChebyshev table(kEpoch, 5 * kSecondsPerDay, kSecondsPerDay, 14);
  const double t = 1.37 * kSecondsPerDay, h = 1e-3;
  using C = std::complex<double>;
  const BodyKinematics<C> c = table.Moon(C(t, h));
  const BodyKinematics<double> m = table.Moon(t);
  // Complex step of r is v, of v is a, of a is j (to rounding).
  EXPECT_LT((c.r.imag() / h - m.v).norm(), 1e-12 * m.v.norm());
  EXPECT_LT((c.v.imag() / h - m.a).norm(), 1e-12 * m.a.norm());
  EXPECT_LT((c.a.imag() / h - m.j).norm(), 1e-12 * m.j.norm());
  // HyperDual: the same value and derivative.
  const BodyKinematics<HyperDual> hd = table.Moon(HyperDual(t, 1, 1, 0));
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(hd.r(i).a, m.r(i), 1e-15 * m.r.norm());
    EXPECT_NEAR(hd.r(i).b, m.v(i), 1e-12 * m.v.norm());
    EXPECT_NEAR(hd.r(i).d, m.a(i), 1e-12 * m.a.norm());
  }
  // At a piece boundary the curve and its derivatives jump by the fit's noise only (D171: the
  // reason the default is one piece).
  const double tb = 2 * kSecondsPerDay;
  const BodyKinematics<double> lo = table.Moon(tb - 1e-7), hi = table.Moon(tb + 1e-7);
  std::printf("jumps at a boundary: %.3g km, %.3g km/s, %.3g km/s^2\n", (lo.r - hi.r).norm(),
              (lo.v - hi.v).norm(), (lo.a - hi.a).norm());
  EXPECT_LT((lo.r - hi.r).norm(), 1e-6);
  EXPECT_LT((lo.v - hi.v).norm(), 1e-9 * m.v.norm());
  EXPECT_LT((lo.a - hi.a).norm(), 1e-6 * m.a.norm());
}

TEST(SunMoonChebyshev, BadInputNamesTheField) {
  EXPECT_THROW(SunMoonChebyshev(kEpoch, -1.0), std::invalid_argument);
  EXPECT_THROW(SunMoonChebyshev(kEpoch, 1e5, -1.0), std::invalid_argument);
  EXPECT_THROW(SunMoonChebyshev(kEpoch, 1e5, 0.0, 300), std::invalid_argument);
  try {
    SunMoonChebyshev(ParseIsoEpoch("2099-12-30T00:00:00"), 10 * kSecondsPerDay, kSecondsPerDay, 14,
                     "arrival_epoch");
    FAIL() << "no exception past the ephemeris range";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("arrival_epoch"), std::string::npos) << e.what();
  }
  const SunMoonChebyshev table(kEpoch, kSecondsPerDay);
  EXPECT_THROW(table.Moon(-1.0), std::out_of_range);
  EXPECT_THROW(table.Sun(2 * kSecondsPerDay), std::out_of_range);
}

}  // namespace
}  // namespace sailtraj
