// Tests of lib/eclipse.h: the conical shadows against their closed-form geometry (the umbra
// and penumbra cones tangent to the Sun and the Earth), the overlap area against a grid count,
// monotonicity across the penumbra, the derivatives of the templated forms, and the smoothed
// form's difference from the exact one (max difference and the time in shadow on an orbit).
#include "sailtraj/lib/eclipse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kD = kAuKm;      // Sun-Earth distance of the test geometry [km]
const Vec3d kSun(kD, 0, 0);       // the Sun on +x, the Earth at the origin
const Vec3d kFarMoon(0, 0, 1e9);  // a Moon that shadows nothing

double Lit(double x_behind, double rho, double width = 0.0) {
  return LitFraction<double>(Vec3d(-x_behind, rho, 0), kSun, kFarMoon, width);
}

// The cones tangent to both spheres: the umbra's (external) ends L = D R / (R_S - R) behind
// the Earth, half-angle asin((R_S - R) / D); the penumbra's (internal) vertex is D R / (R_S + R)
// in front of the Earth, half-angle asin((R_S + R) / D). Radii at x behind the Earth
// (perpendicular to the axis).
double UmbraRadius(double x) {
  const double L = UmbraLength(kD, kEarthRadiusKm);
  return (L - x) * std::tan(std::asin((kSunRadiusKm - kEarthRadiusKm) / kD));
}
double PenumbraRadius(double x) {
  const double v = kD * kEarthRadiusKm / (kSunRadiusKm + kEarthRadiusKm);
  return (x + v) * std::tan(std::asin((kSunRadiusKm + kEarthRadiusKm) / kD));
}

TEST(Eclipse, UmbraConeLength) {
  const double L = UmbraLength(kD, kEarthRadiusKm);
  EXPECT_NEAR(L, 1.3844e6, 1e3);  // 1 AU x 6378.137 / (695700 - 6378.137)
  EXPECT_EQ(Lit(0.5 * L, 0), 0.0);
  EXPECT_EQ(Lit(L * (1 - 1e-9), 0), 0.0);
  // Beyond the tip, on the axis, the Earth is inside the Sun's disc: the antumbra's annulus.
  const double x = 1.5 * L;
  const double a = std::asin(kSunRadiusKm / (kD + x)), b = std::asin(kEarthRadiusKm / x);
  EXPECT_NEAR(Lit(x, 0), 1 - b * b / (a * a), 1e-15);
  EXPECT_GT(Lit(L * (1 + 1e-6), 0), 0.0);
  EXPECT_LT(Lit(L * (1 + 1e-6), 0), 1e-5);
}

TEST(Eclipse, UmbraAndPenumbraBoundariesAreTheTangentCones) {
  for (double x : {1e4, 42164.0, 1e5, 384400.0, 1e6}) {
    const double ru = UmbraRadius(x), rp = PenumbraRadius(x);
    EXPECT_EQ(Lit(x, ru * (1 - 1e-6)), 0.0) << x;
    EXPECT_GT(Lit(x, ru * (1 + 1e-3)), 0.0) << x;
    EXPECT_EQ(Lit(x, rp * (1 + 1e-6)), 1.0) << x;
    EXPECT_LT(Lit(x, rp * (1 - 1e-3)), 1.0) << x;
    EXPECT_EQ(Lit(x, 10 * rp), 1.0) << x;
    // In front of the Earth (on the Sun's side) the Sun is never covered.
    EXPECT_EQ(Lit(-x, 0.0), 1.0) << x;
    // Monotone across the penumbra, with no jump.
    double prev = 0.0;
    for (int i = 0; i <= 2000; ++i) {
      const double v = Lit(x, ru + (rp - ru) * i / 2000.0);
      EXPECT_GE(v, prev - 1e-15) << x << " " << i;
      EXPECT_LT(v - prev, 0.01) << x << " " << i;
      prev = v;
    }
    EXPECT_NEAR(prev, 1.0, 1e-12);
  }
}

TEST(Eclipse, OverlapAreaMatchesAGridCount) {
  // The covered part of a disc of radius a by one of radius b at centre distance c, counted on
  // a 4000 x 4000 grid over the Sun's disc (count error ~ perimeter / N ~ 1e-3).
  const struct {
    double a, b, c;
  } rows[] = {{1.0, 3.0, 3.2}, {1.0, 3.0, 2.5}, {1.0, 0.5, 0.9}, {1.0, 1.0, 1.0}, {1.0, 0.3, 0.2}};
  for (const auto& r : rows) {
    const int n = 4000;
    long inside = 0, lit = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double x = -r.a + 2 * r.a * (i + 0.5) / n, y = -r.a + 2 * r.a * (j + 0.5) / n;
        if (x * x + y * y > r.a * r.a) continue;
        ++inside;
        if ((x - r.c) * (x - r.c) + y * y > r.b * r.b) ++lit;
      }
    const double counted = static_cast<double>(lit) / inside;
    EXPECT_NEAR(LitFractionBehind<double>({r.a, r.b, r.c}), counted, 2e-3) << r.b << " " << r.c;
  }
}

TEST(Eclipse, TheMoonsShadowToo) {
  // A point on the Sun-Moon line 1e5 km behind the Moon (umbra 3.7e5 km long) is dark; the
  // Earth, far off that line, does not shadow it.
  const Vec3d moon(0, 384400.0, 0);
  const Vec3d behind = moon + Vec3d(-1e5, 0, 0);
  EXPECT_EQ(LitFraction<double>(behind, kSun, moon), 0.0);
  EXPECT_NEAR(UmbraLength(kD, kMoonRadiusKm), 3.7e5, 5e3);
  EXPECT_EQ(LitFraction<double>(moon + Vec3d(-1e5, 4000.0, 0), kSun, moon), 1.0);
}

TEST(Eclipse, DerivativesAgreeComplexStepHyperDualAndDifferences) {
  // d lit / d rho in the partial penumbra for both forms: complex step (h = 1e-30) and
  // hyper-dual exactly, central differences to ~1e-7 relative (h = 1e-2 km on a 470 km wide
  // penumbra at 1e5 km, noise 1e-16 / 1e-2 and truncation f''' h^2 / 6).
  const double x = 1e5, rho = 0.5 * (UmbraRadius(x) + PenumbraRadius(x));
  for (double width : {0.0, kDefaultShadowWidth}) {
    using C = std::complex<double>;
    const Vec3<C> pc(-x, C(rho, 1e-30), 0);
    const double d_cs =
        LitFraction<C>(pc, kSun.cast<C>(), kFarMoon.cast<C>(), width).imag() / 1e-30;
    const Vec3<HyperDual> ph(-x, HyperDual(rho, 1, 1, 0), 0);
    const HyperDual hd =
        LitFraction<HyperDual>(ph, kSun.cast<HyperDual>(), kFarMoon.cast<HyperDual>(), width);
    const double h = 1e-2;
    const double d_fd = (Lit(x, rho + h, width) - Lit(x, rho - h, width)) / (2 * h);
    const double d2_fd =
        (Lit(x, rho + 1.0, width) - 2 * Lit(x, rho, width) + Lit(x, rho - 1.0, width));
    EXPECT_GT(std::abs(d_cs), 1e-4);  // the test is in the slope, ~1 / 470 km
    EXPECT_NEAR(hd.b, d_cs, 1e-12 * std::abs(d_cs)) << width;
    EXPECT_NEAR(d_fd, d_cs, 1e-6 * std::abs(d_cs)) << width;
    EXPECT_NEAR(hd.d, d2_fd, 1e-4 * std::abs(d_cs) / 470.0 + 1e-9) << width;
    EXPECT_NEAR(hd.a, Lit(x, rho, width), 1e-14);  // HyperDual's own rounding
  }
}

// The smoothed form against the exact one. Transect: across the Earth's shadow at x behind it;
// orbit: a circular orbit of radius r in the ecliptic plane (the Sun in its plane), whose time
// in shadow, integral of (1 - lit) dt over one revolution, is compared.
double MaxDifference(double x, double width) {
  double worst = 0;
  const double rp = PenumbraRadius(x);
  for (int i = 0; i <= 20000; ++i) {
    const double rho = 2 * rp * i / 20000.0;
    worst = std::max(worst, std::abs(Lit(x, rho, width) - Lit(x, rho)));
  }
  return worst;
}
double TimeInShadowS(double r_km, double width) {
  const double period = 2 * kPi * std::sqrt(r_km * r_km * r_km / kMuEarthStandardKm3S2);
  const int n = 200000;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double th = 2 * kPi * (i + 0.5) / n;
    const Vec3d p(r_km * std::cos(th), r_km * std::sin(th), 0);
    sum += 1.0 - LitFraction<double>(p, kSun, kFarMoon, width);
  }
  return sum * period / n;
}

TEST(Eclipse, SmoothedShadowAgainstTheExactOne) {
  // Measured (docs/ephemeris.md): the minimax width 0.31 differs from the exact form by at most
  // 0.040 across the shadow at GEO radius (b / a = 33: nearly the straight-edge bound 0.039) and
  // 0.064 at the Moon's distance (b / a = 3.6), and the time in
  // shadow of a GEO-radius orbit (69.4 min) by 0.5 s, whatever the width (the difference is
  // antisymmetric about c = b but for the limb's curvature).
  const double exact_geo = TimeInShadowS(kGeoRadiusKm, 0.0);
  // GEO's longest eclipse, at the equinoxes, is about 70 min (69.4 min for the geometry here).
  EXPECT_NEAR(exact_geo / 60.0, 69.5, 0.5);
  for (double width : {0.1, 0.2, kDefaultShadowWidth, kPi / 8, 0.6}) {
    const double geo = MaxDifference(kGeoRadiusKm, width);
    const double moon = MaxDifference(384400.0, width);
    const double dt = TimeInShadowS(kGeoRadiusKm, width) - exact_geo;
    std::printf(
        "width %.4f: max |smooth - exact| %.4f (GEO), %.4f (Moon distance); "
        "time in shadow at GEO %+.3f s of %.1f s\n",
        width, geo, moon, dt, exact_geo);
    if (width == kDefaultShadowWidth) {
      EXPECT_LT(geo, 0.041);   // measured 0.0402
      EXPECT_LT(moon, 0.065);  // measured 0.0643: b / a = 3.6 there, the limb's curvature shows
      EXPECT_LT(std::abs(dt), 1.0);
    } else {
      EXPECT_GT(geo, 0.041);  // the default is the best of these
    }
  }
  // The smoothed form is 0 deep in the umbra and 1 far out to within exp(-1/w) tails.
  EXPECT_LT(Lit(42164.0, 0.0, kDefaultShadowWidth), 1e-10);
  EXPECT_GT(Lit(42164.0, 3 * PenumbraRadius(42164.0), kDefaultShadowWidth), 1 - 1e-10);
}

}  // namespace
}  // namespace sailtraj
