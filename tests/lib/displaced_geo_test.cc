// Tests of lib/displaced_geo.h: Table 3.1 of the thesis (the minimum-acceleration displaced
// GEOs), Eq. 3.1's root against a brute-force minimisation of Eq. 2.11, the Type I excess of at
// most 6.3e-4 %, and the seasonal Sun direction of Eq. 3.14.
#include "sailtraj/lib/displaced_geo.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace sailtraj {
namespace {

const double kOmega = GeoAngularVelocity();
double Acc(double rho, double h) {
  return DisplacedOrbitAcceleration(rho, h, kOmega, kMuEarthStandardKm3S2);
}

TEST(DisplacedGeo, GeoRadiusIsOneSiderealDay) {
  // Sec. 3.1.1: r_GEO = 42164.1696 km from the period 23 h 56 min 4.091 s.
  const double period_s = 2 * M_PI / kOmega;
  EXPECT_NEAR(period_s, 23 * 3600 + 56 * 60 + 4.091, 2e-3);
}

TEST(DisplacedGeo, Table31) {
  // h, rho [km], pitch [deg], a [mm/s^2] as printed (3, 4 and 4 decimals).
  struct Row {
    double h, rho, pitch, a;
  };
  for (const Row& row : {Row{35, 42164.165, 0.0476, 0.1861}, Row{75, 42164.147, 0.1019, 0.3988},
                         Row{150, 42164.080, 0.2038, 0.7976}}) {
    const double rho = OptimalDisplacedGeoRadiusKm(row.h);
    // The printed rho is truncated rather than rounded for 150 km (42164.0807): 1 m.
    EXPECT_NEAR(rho, row.rho, 1e-3) << row.h;
    const double pitch =
        std::abs(DisplacedOrbitPitch(rho, row.h, kOmega, kMuEarthStandardKm3S2)) * kRadToDeg;
    EXPECT_NEAR(pitch, row.pitch, 0.5e-4) << row.h;
    EXPECT_NEAR(Acc(rho, row.h) * 1e6, row.a, 0.5e-4) << row.h;
    // Below the equator the orbit is the mirror image.
    EXPECT_DOUBLE_EQ(OptimalDisplacedGeoRadiusKm(-row.h), rho);
  }
}

TEST(DisplacedGeo, Equation31RootMinimisesEquation211) {
  // Brute force: Eq. 2.11 on a 0.1 m grid of rho around r_GEO, independent of Eq. 3.1.
  for (double h : {10.0, 35.0, 150.0, 1000.0}) {
    const double rho = OptimalDisplacedGeoRadiusKm(h);
    double best_rho = 0, best = INFINITY;
    for (int i = -100000; i <= 100000; ++i) {
      const double x = kThesisGeoRadiusKm - 2.0 + i * 1e-4 * (h / 35.0);
      const double a = Acc(x, h);
      if (a < best) best = a, best_rho = x;
    }
    EXPECT_NEAR(rho, best_rho, 2e-4 * (h / 35.0)) << h;
    EXPECT_LE(Acc(rho, h), best * (1 + 1e-14)) << h;
  }
}

TEST(DisplacedGeo, TypeIExcessIsAtMostTheThesisBound) {
  // Sec. 3.1.1: the Type I orbit (r = r_GEO) needs at most 6.3e-4 % more than the minimum
  // (h = 150 km), and its acceleration is mu h / r_GEO^3 (Eq. 3.2 = Eq. 2.11 at omega_*).
  for (double h : {35.0, 75.0, 150.0}) {
    const double a_min = Acc(OptimalDisplacedGeoRadiusKm(h), h);
    const double a1 = TypeIDisplacedGeoAccelerationKmS2(h);
    const double rho1 = std::sqrt(kThesisGeoRadiusKm * kThesisGeoRadiusKm - h * h);
    EXPECT_NEAR(a1, h * kOmega * kOmega, 1e-20);
    EXPECT_NEAR(Acc(rho1, h), a1, 1e-18);
    EXPECT_GT(a1, a_min);
    EXPECT_LE(100 * (a1 - a_min) / a_min, h == 150.0 ? 6.35e-4 : 6.3e-4) << h;
  }
  EXPECT_NEAR(
      100 * (TypeIDisplacedGeoAccelerationKmS2(150) - Acc(OptimalDisplacedGeoRadiusKm(150), 150)) /
          Acc(OptimalDisplacedGeoRadiusKm(150), 150),
      6.3e-4, 0.05e-4);
}

TEST(DisplacedGeo, SeasonalSunDirection) {
  const double obl = kThesisObliquityDeg * kDegToRad;
  EXPECT_NEAR(SeasonalSunElevation(0.0, obl), obl, 1e-15);       // winter solstice
  EXPECT_NEAR(SeasonalSunElevation(M_PI, obl), -obl, 1e-15);     // summer solstice
  EXPECT_NEAR(SeasonalSunElevation(M_PI / 2, obl), 0.0, 1e-15);  // spring equinox
  // psi is minus the Sun's declination: sin(dec) = -sin(obl) cos(chi), the ecliptic longitude
  // of the Sun being chi + 270 deg.
  for (double chi : {0.3, 1.7, 4.0}) {
    const double lon = chi + 1.5 * M_PI;
    EXPECT_NEAR(SeasonalSunElevation(chi, obl), -std::asin(std::sin(obl) * std::sin(lon)), 1e-15);
  }
  const Vec3d r = SunSailDirection(0.4);
  EXPECT_NEAR(r.norm(), 1.0, 1e-15);
  EXPECT_EQ(r.y(), 0.0);
}

TEST(DisplacedGeo, SphericalRatesAreCartesianTwoBody) {
  // Eq. 4.4 against Newton in Cartesian axes: the time derivative of the Cartesian state along
  // the spherical rates (central differences of SphericalToCartesian) is [v, -mu r / r^3 + a].
  const double mu = 1.0;
  const double x[6] = {1.02, 0.7, 0.3, 0.01, 0.97, -0.05};
  const double a[3] = {1e-3, -2e-3, 3e-3};
  double f[6];
  SphericalTwoBodyRates(x, a, mu, f);
  const double h = 1e-6;
  double xp[6], xm[6];
  for (int k = 0; k < 6; ++k) xp[k] = x[k] + h * f[k], xm[k] = x[k] - h * f[k];
  const Eigen::Matrix<double, 6, 1> d =
      (SphericalToCartesian(xp) - SphericalToCartesian(xm)) / (2 * h);
  const Eigen::Matrix<double, 6, 1> c = SphericalToCartesian(x);
  const Vec3d r = c.head<3>();
  // a in Cartesian axes: the local (r, theta, phi) basis.
  const double th = x[1], ph = x[2];
  const Vec3d er(std::cos(ph) * std::cos(th), std::cos(ph) * std::sin(th), std::sin(ph));
  const Vec3d et(-std::sin(th), std::cos(th), 0.0);
  const Vec3d ep(-std::sin(ph) * std::cos(th), -std::sin(ph) * std::sin(th), std::cos(ph));
  const Vec3d acc = -mu * r / std::pow(r.norm(), 3) + a[0] * er + a[1] * et + a[2] * ep;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(d[k], c[3 + k], 1e-9) << k;
    EXPECT_NEAR(d[3 + k], acc[k], 1e-9) << k;
  }
}

// The hybrid transfer's sail term (Eq. 4.5) in the local (r, theta, phi) basis against the
// ideal sail written in frame E's Cartesian axes: beta mu_sun / AU^2 (n.r_s)^2 n with r_s =
// [cos psi, 0, sin psi] (Fig. 3.8). Both are the same vector in two bases, to rounding.
TEST(DisplacedGeo, SphericalSailTermIsTheCartesianIdealSail) {
  const double g = 0.05 * kSunGravityAt1AuKmS2;
  for (double theta : {0.0, 0.7, 2.9, 4.4})
    for (double phi : {-0.01, 0.0, 0.2})
      for (double psi : {23.5 * kDegToRad, 0.0, -0.3}) {
        const Vec3d er(std::cos(phi) * std::cos(theta), std::cos(phi) * std::sin(theta),
                       std::sin(phi));
        const Vec3d et(-std::sin(theta), std::cos(theta), 0.0);
        const Vec3d ep(-std::sin(phi) * std::cos(theta), -std::sin(phi) * std::sin(theta),
                       std::cos(phi));
        const Vec3d rs_e = SunSailDirection(psi);
        double rs[3];
        SunSailDirectionSpherical<double>(theta, phi, psi, rs);
        EXPECT_NEAR(rs[0], rs_e.dot(er), 1e-15);
        EXPECT_NEAR(rs[1], rs_e.dot(et), 1e-15);
        EXPECT_NEAR(rs[2], rs_e.dot(ep), 1e-15);
        // A normal 40 deg off the Sun line, in E, and its local components.
        const Vec3d n_e = (rs_e * std::cos(0.7) + rs_e.unitOrthogonal() * std::sin(0.7));
        const double n[3] = {n_e.dot(er), n_e.dot(et), n_e.dot(ep)};
        double a[3] = {0.0, 0.0, 0.0};
        AddIdealSailAcceleration<double>(n, rs, g, a);
        const Vec3d expected = g * std::pow(n_e.dot(rs_e), 2) * n_e;
        // g is 3e-7 km/s^2: 1e-20 is 3e-14 of it, a few roundings of the basis change.
        EXPECT_NEAR(a[0], expected.dot(er), 1e-20);
        EXPECT_NEAR(a[1], expected.dot(et), 1e-20);
        EXPECT_NEAR(a[2], expected.dot(ep), 1e-20);
        // |a_s| = g cos^2(cone) at the 40 deg cone.
        EXPECT_NEAR(std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]),
                    g * std::pow(std::cos(0.7), 2), 1e-20);
      }
}

TEST(DisplacedGeo, OutOfRangeHeightIsRefused) {
  EXPECT_THROW(OptimalDisplacedGeoRadiusKm(kThesisGeoRadiusKm), std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
