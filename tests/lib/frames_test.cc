// Tests of lib/frames.h: SYN -> ECL -> ECI (paper Eqs. 14-18) round trips, the Moon's
// ecliptic longitude phi20 + t, the obliquity rotation, and the velocity transformation
// checked against the time derivative of the transformed position.
#include "sailtraj/lib/frames.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kMu = kMuEarthMoon;

double RelErr(const CartesianKm& a, const CartesianKm& b) {
  return std::max((a.r_km - b.r_km).norm() / b.r_km.norm(),
                  (a.v_kms - b.v_kms).norm() / b.v_kms.norm());
}

TEST(Frames, RoundTripsSynEciSyn) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5), ang(-kPi, kPi), tt(-50, 50);
  for (int k = 0; k < 200; ++k) {
    State6d x;
    x << u(rng), u(rng), u(rng), u(rng), u(rng), u(rng);
    const double t = tt(rng), phi20 = ang(rng);
    const State6d back = EciToSynodic(kMu, t, phi20, SynodicToEci(kMu, t, phi20, x));
    // Orthogonal rotations and one add/subtract each: rounding ~1e-15 relative to the
    // state's size (|x| ~ 1).
    EXPECT_LT((back - x).norm(), 1e-12 * x.norm());
    const State6d back_ecl = EclipticToSynodic(kMu, t, phi20, SynodicToEcliptic(kMu, t, phi20, x));
    EXPECT_LT((back_ecl - x).norm(), 1e-12 * x.norm());
    // And ECI -> SYN -> ECI.
    const CartesianKm eci = SynodicToEci(kMu, t, phi20, x);
    EXPECT_LT(RelErr(SynodicToEci(kMu, t, phi20, EciToSynodic(kMu, t, phi20, eci)), eci), 1e-12);
  }
}

TEST(Frames, MoonAtEclipticLongitudePhi20PlusT) {
  State6d moon;
  moon << 1 - kMu, 0, 0, 0, 0, 0;
  for (double phi20 : {0.0, 135.4 * kDegToRad, -2.0}) {
    for (double t : {0.0, 0.7, 3.9, -5.0}) {
      const CartesianKm ecl = SynodicToEcliptic(kMu, t, phi20, moon);
      EXPECT_NEAR(ecl.r_km.norm(), kLengthUnitKm, 1e-9);
      EXPECT_NEAR(ecl.r_km(2), 0.0, 1e-9);
      EXPECT_NEAR(std::remainder(std::atan2(ecl.r_km(1), ecl.r_km(0)) - (phi20 + t), 2 * kPi), 0.0,
                  1e-14);
      // Circular, prograde motion at 1 DU/TU: v = DU/TU along +longitude.
      EXPECT_NEAR(ecl.v_kms.norm(), kVelocityUnitKmS, 1e-12);
      EXPECT_NEAR(ecl.r_km.cross(ecl.v_kms)(2) / (ecl.r_km.norm() * ecl.v_kms.norm()), 1.0, 1e-14);
    }
  }
  // The Earth sits at the ECL/ECI origin at rest.
  State6d earth;
  earth << -kMu, 0, 0, 0, 0, 0;
  const CartesianKm e = SynodicToEci(kMu, 1.2, 0.3, earth);
  EXPECT_LT(e.r_km.norm(), 1e-10);
  EXPECT_LT(e.v_kms.norm(), 1e-15);
}

TEST(Frames, EclipticPoleInEquatorialFrame) {
  // Ecliptic pole -> RA 270 deg, declination 90 - 23.44 deg (standard obliquity rotation).
  const Vec3d pole = EclipticToEquatorialRotation<double>() * Vec3d::UnitZ();
  EXPECT_NEAR(std::atan2(pole(1), pole(0)), -kPi / 2, 1e-15);
  EXPECT_NEAR(std::asin(pole(2)), (90.0 - kObliquityDeg) * kDegToRad, 1e-15);
  // The vernal equinox (x-axis) is common to both frames.
  EXPECT_LT((EclipticToEquatorialRotation<double>() * Vec3d::UnitX() - Vec3d::UnitX()).norm(),
            1e-16);
}

TEST(Frames, EciVelocityIsDerivativeOfEciPosition) {
  // Along the kinematic path x(t) = x0 + v t in SYN (any path will do), the ECI position's
  // time derivative must equal the transformed velocity: v_eci = R (v + w x r13) (Eq. 15
  // with r13, docs/DECISIONS.md).
  State6d x0;
  x0 << 0.3, -0.4, 0.2, 0.11, -0.07, 0.05;
  const double phi20 = 0.9, t = 1.3, h = 1e-5;
  auto pos = [&](double s) {
    State6d x = x0;
    x.head<3>() += (s - t) * x0.tail<3>();
    return SynodicToEci(kMu, s, phi20, x).r_km;
  };
  const Vec3d v_fd = (pos(t + h) - pos(t - h)) / (2 * h) / kTimeUnitS;  // [km/s]
  const Vec3d v = SynodicToEci(kMu, t, phi20, x0).v_kms;
  // Central difference: truncation h^2 |r'''| / 6 relative ~ 1e-11.
  EXPECT_LT((v_fd - v).norm(), 1e-9 * v.norm());
}

}  // namespace
}  // namespace sailtraj
