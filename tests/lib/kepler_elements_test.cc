// Tests of lib/kepler_elements.h: Cartesian <-> Keplerian round trips in every quadrant
// (random orientations, prograde and retrograde, elliptic and hyperbolic), the documented
// conventions of the degenerate orbits, and closed-form values.
#include "sailtraj/lib/kepler_elements.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMuE = kMuEarthCr3bpKm3S2;

double RelErr(const CartesianKm& a, const CartesianKm& b) {
  return std::max((a.r_km - b.r_km).norm() / b.r_km.norm(),
                  (a.v_kms - b.v_kms).norm() / b.v_kms.norm());
}

double AngleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2 * kPi)); }

TEST(KeplerElements, RoundTripsRandomOrbits) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int hyperbolic = 0, retrograde = 0;
  for (int k = 0; k < 400; ++k) {
    KeplerElements el;
    const bool hyp = k % 4 == 3;
    el.e = hyp ? 1.05 + 2.0 * u01(rng) : 0.001 + 0.95 * u01(rng);
    el.a_km = hyp ? -(7000 + 50000 * u01(rng)) : 7000 + 400000 * u01(rng);
    el.i = 0.01 + (kPi - 0.02) * u01(rng);  // both prograde and retrograde
    el.raan = 2 * kPi * u01(rng);
    el.argp = 2 * kPi * u01(rng);
    if (hyp) {
      const double ta_max = std::acos(-1.0 / el.e);
      el.ta = std::fmod((2 * u01(rng) - 1) * 0.95 * ta_max + 2 * kPi, 2 * kPi);
      ++hyperbolic;
    } else {
      el.ta = 2 * kPi * u01(rng);
    }
    if (el.i > kPi / 2) ++retrograde;
    const CartesianKm s = ElementsToCartesian(el, kMuE);
    const KeplerElements back = CartesianToElements(s, kMuE);
    // cart -> kep -> cart: rounding of a handful of trig and cross products, ~1e-15;
    // 1e-12 relative leaves room for conditioning near e -> 0 (e >= 0.001 here).
    EXPECT_LT(RelErr(ElementsToCartesian(back, kMuE), s), 1e-12) << k;
    // kep -> cart -> kep: the same elements (angles modulo 2 pi).
    EXPECT_NEAR(back.a_km / el.a_km, 1.0, 1e-12) << k;
    EXPECT_NEAR(back.e, el.e, 1e-12) << k;
    EXPECT_NEAR(back.i, el.i, 1e-12) << k;
    EXPECT_LT(AngleDiff(back.raan, el.raan), 1e-11) << k;
    // argp and ta lose digits as e -> 0 (the perigee direction is e_vec / e).
    EXPECT_LT(AngleDiff(back.argp, el.argp), 1e-11 / el.e) << k;
    EXPECT_LT(AngleDiff(back.ta, el.ta), 1e-11 / el.e) << k;
    for (double a : {back.raan, back.argp, back.ta}) {
      EXPECT_GE(a, 0.0);
      EXPECT_LT(a, 2 * kPi);
    }
  }
  EXPECT_GT(hyperbolic, 50);
  EXPECT_GT(retrograde, 100);
}

TEST(KeplerElements, ClosedFormValues) {
  // Perigee of an ellipse with a = 20000 km, e = 0.5, i = 30 deg, raan = 40 deg,
  // argp = 50 deg: r = a (1 - e), v = sqrt(mu (1 + e) / (a (1 - e))).
  KeplerElements el{20000, 0.5, 30 * kDegToRad, 40 * kDegToRad, 50 * kDegToRad, 0.0};
  const CartesianKm s = ElementsToCartesian(el, kMuE);
  EXPECT_NEAR(s.r_km.norm(), 10000.0, 1e-9);
  EXPECT_NEAR(s.v_kms.norm(), std::sqrt(kMuE * 1.5 / 10000.0), 1e-12);
  EXPECT_NEAR(s.r_km.dot(s.v_kms), 0.0, 1e-8);
  EXPECT_NEAR(el.PerigeeRadiusKm(), 10000.0, 1e-9);
  EXPECT_NEAR(el.ApogeeRadiusKm(), 30000.0, 1e-9);
  // The angular momentum points at (raan - 90 deg, 90 deg - i) in RA/dec.
  const Vec3d h = s.r_km.cross(s.v_kms).normalized();
  EXPECT_NEAR(std::acos(h(2)), 30 * kDegToRad, 1e-14);
  EXPECT_NEAR(std::atan2(h(0), -h(1)), 40 * kDegToRad, 1e-14);
  KeplerElements hyp{-10000, 1.5, 0.2, 0.1, 0.3, 0.4};
  EXPECT_TRUE(std::isinf(hyp.ApogeeRadiusKm()));
}

TEST(KeplerElements, DegenerateConventions) {
  const double r = 42164.0, vc = std::sqrt(kMuE / r);
  // Circular equatorial prograde: raan = argp = 0, ta = true longitude.
  for (double lon : {0.3, 2.0, 4.0, 6.0}) {
    const CartesianKm s{Vec3d(r * std::cos(lon), r * std::sin(lon), 0),
                        Vec3d(-vc * std::sin(lon), vc * std::cos(lon), 0)};
    const KeplerElements k = CartesianToElements(s, kMuE);
    EXPECT_LT(k.e, 1e-12);
    EXPECT_EQ(k.i, 0.0);
    EXPECT_EQ(k.raan, 0.0);
    EXPECT_EQ(k.argp, 0.0);
    EXPECT_LT(AngleDiff(k.ta, lon), 1e-12);
    EXPECT_LT(RelErr(ElementsToCartesian(k, kMuE), s), 1e-12);
  }
  // Circular inclined: argp = 0, ta = argument of latitude (from the ascending node).
  {
    KeplerElements el{r, 0.0, 0.7, 1.2, 0.0, 2.5};
    const CartesianKm s = ElementsToCartesian(el, kMuE);
    const KeplerElements k = CartesianToElements(s, kMuE);
    EXPECT_NEAR(k.i, 0.7, 1e-14);
    EXPECT_NEAR(k.raan, 1.2, 1e-14);
    EXPECT_EQ(k.argp, 0.0);
    EXPECT_NEAR(k.ta, 2.5, 1e-12);
    EXPECT_LT(RelErr(ElementsToCartesian(k, kMuE), s), 1e-12);
  }
  // Elliptic equatorial, prograde and retrograde: raan = 0, argp = longitude of perigee
  // measured about the angular momentum.
  for (double incl : {0.0, kPi}) {
    KeplerElements el{30000, 0.4, incl, 0.0, 1.1, 0.6};
    const CartesianKm s = ElementsToCartesian(el, kMuE);
    const KeplerElements k = CartesianToElements(s, kMuE);
    EXPECT_NEAR(k.i, incl, 1e-14);
    EXPECT_EQ(k.raan, 0.0);
    EXPECT_NEAR(k.argp, 1.1, 1e-12);
    EXPECT_NEAR(k.ta, 0.6, 1e-12);
    EXPECT_LT(RelErr(ElementsToCartesian(k, kMuE), s), 1e-12);
  }
  // Circular retrograde equatorial.
  {
    KeplerElements el{r, 0.0, kPi, 0.0, 0.0, 4.0};
    const CartesianKm s = ElementsToCartesian(el, kMuE);
    const KeplerElements k = CartesianToElements(s, kMuE);
    EXPECT_EQ(k.raan, 0.0);
    EXPECT_EQ(k.argp, 0.0);
    EXPECT_NEAR(k.ta, 4.0, 1e-12);
    EXPECT_LT(RelErr(ElementsToCartesian(k, kMuE), s), 1e-12);
  }
}

TEST(KeplerElements, ScalarGenericHelperMatches) {
  KeplerElements el{25000, 0.6, 0.4, 2.0, 3.0 * kDegToRad + 2.5, 1.0};
  const CartesianKm s = ElementsToCartesian(el, kMuE);
  double incl, ca, sa, rp;
  InclinationArgpPerigee<double>(s.r_km, s.v_kms, kMuE, &incl, &ca, &sa, &rp);
  EXPECT_NEAR(incl, el.i, 1e-14);
  EXPECT_NEAR(std::atan2(sa, ca), std::remainder(el.argp, 2 * kPi), 1e-12);
  EXPECT_NEAR(rp, el.PerigeeRadiusKm(), 1e-8);
  // Complex step through the helper: d(perigee)/d(r_x) against central differences.
  using Cd = std::complex<double>;
  Vec3<Cd> rc = s.r_km.cast<Cd>();
  rc(0) += Cd(0, 1e-30);
  Cd ic, cc, sc, rpc;
  InclinationArgpPerigee<Cd>(rc, s.v_kms.cast<Cd>(), kMuE, &ic, &cc, &sc, &rpc);
  const double h = 1e-3;  // [km] on r ~ 1e4 km
  double rp1, rp2, d;
  Vec3d r1 = s.r_km, r2 = s.r_km;
  r1(0) += h;
  r2(0) -= h;
  InclinationArgpPerigee<double>(r1, s.v_kms, kMuE, &d, &d, &d, &rp1);
  InclinationArgpPerigee<double>(r2, s.v_kms, kMuE, &d, &d, &d, &rp2);
  const double fd = (rp1 - rp2) / (2 * h);
  // Truncation h^2 / r^2 ~ 1e-14 relative, rounding eps rp / h ~ 1e-9 absolute.
  EXPECT_NEAR(rpc.imag() / 1e-30, fd, 1e-7 * std::max(1.0, std::abs(fd)));
}

}  // namespace
}  // namespace sailtraj
