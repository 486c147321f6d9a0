// Tests of lib/pole_sitter_kinematics.h (Ceriotti & McInnes 2011, Eq. 13): velocity and
// acceleration against complex-step and central differences of the position, the polar axis
// fixed in inertial space, the solstice geometry, and the path constraints of Eq. 22.
#include "sailtraj/lib/pole_sitter_kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "sailtraj/lib/constants.h"

namespace sailtraj {
namespace {

using Cd = std::complex<double>;
constexpr double kCs = 1e-30;
constexpr double kMu = kMuSunEarth;
constexpr double kPi = std::numbers::pi;
const double kObliquity = kPoleSitterObliquityDeg * kDegToRad;

// A distance law that is neither constant nor periodic, written here with its derivatives:
// d = 0.015 + 0.002 sin(2t) + 0.001 t.
template <typename T>
DistanceSample<T> TestDistance(const T& t) {
  using std::cos;
  using std::sin;
  return {0.015 + 0.002 * sin(T(2) * t) + 0.001 * t, 0.004 * cos(T(2) * t) + 0.001,
          -0.008 * sin(T(2) * t)};
}
template <typename T>
PathPoint<T> At(const T& t) {
  return PoleSitterKinematics<T>(kMu, kObliquity, t, TestDistance<T>(t));
}

TEST(PoleSitterKinematics, VelocityAndAccelerationAreTheTimeDerivatives) {
  for (double t : {0.0, 0.7, 2.0, kPi, 4.4, 6.0}) {
    const PathPoint<double> p = At<double>(t);
    // Complex step in t: exact to rounding.
    const PathPoint<Cd> pc = At<Cd>(Cd(t, kCs));
    const Vec3d dr = pc.r.imag() / kCs, dv = pc.v.imag() / kCs;
    EXPECT_LT((dr - p.v).norm(), 1e-16) << "t = " << t;
    EXPECT_LT((dv - p.a).norm(), 1e-16) << "t = " << t;
    // Central differences, h = 1e-4: truncation h^2 |r'''| / 6 ~ 1e-8 x 0.03 ~ 3e-11.
    const double h = 1e-4;
    const Vec3d fd_r = (At<double>(t + h).r - At<double>(t - h).r) / (2 * h);
    const Vec3d fd_v = (At<double>(t + h).v - At<double>(t - h).v) / (2 * h);
    EXPECT_LT((fd_r - p.v).norm(), 1e-9);
    EXPECT_LT((fd_v - p.a).norm(), 1e-9);
  }
}

TEST(PoleSitterKinematics, PolarAxisIsFixedInInertialSpace) {
  // (A) rotates at omega = 1 about z: inertial = Rz(t) synodic. The axis is then always
  // [sin(delta_eq), 0, cos(delta_eq)], tilted towards the Sun-Earth line of t = 0.
  for (double t : {0.0, 1.0, 2.5, 5.0}) {
    const Vec3d p = PolarAxis<double>(kObliquity, t);
    const Vec3d inertial(std::cos(t) * p(0) - std::sin(t) * p(1),
                         std::sin(t) * p(0) + std::cos(t) * p(1), p(2));
    EXPECT_LT((inertial - Vec3d(std::sin(kObliquity), 0, std::cos(kObliquity))).norm(), 1e-15);
  }
}

TEST(PoleSitterKinematics, SolsticesAndTheConeOfTheAxis) {
  const double d = 0.017;
  const DistanceSample<double> flat{d, 0.0, 0.0};
  // Winter solstice (t = 0): above the North pole, tilted away from the Sun (+x).
  const PathPoint<double> w = PoleSitterKinematics<double>(kMu, kObliquity, 0.0, flat);
  EXPECT_LT((w.r - Vec3d(1 - kMu + d * std::sin(kObliquity), 0, d * std::cos(kObliquity))).norm(),
            1e-16);
  // Summer solstice (t = pi): tilted towards the Sun.
  const PathPoint<double> s = PoleSitterKinematics<double>(kMu, kObliquity, kPi, flat);
  EXPECT_LT(s.r(0), 1 - kMu);
  for (double t = 0; t < 2 * kPi; t += 0.3) {
    const PathPoint<double> p = PoleSitterKinematics<double>(kMu, kObliquity, t, flat);
    const Vec3d r2 = p.r - Vec3d(1 - kMu, 0, 0);
    // r2 = r - [1 - mu, 0, 0] carries the rounding of x ~ 1: 1.1e-16.
    EXPECT_NEAR(r2.norm(), d, 2e-16);
    EXPECT_NEAR(std::acos(r2(2) / d), kObliquity, 1e-13);  // on the cone of half-angle delta_eq
    // Eq. 22: atan2(-r2y, r2x) - t = 0 (mod 2 pi), sqrt(r2x^2 + r2y^2) - r2z tan(delta_eq) = 0.
    EXPECT_NEAR(std::remainder(std::atan2(-r2(1), r2(0)) - t, 2 * kPi), 0.0, 1e-13);
    EXPECT_NEAR(std::hypot(r2(0), r2(1)) - r2(2) * std::tan(kObliquity), 0.0, 2e-16);
    // A flat pole-sitter circles the z axis through the Earth at omega = -1: |v| = d sin(delta).
    EXPECT_NEAR(p.v.norm(), d * std::sin(kObliquity), 1e-17);
    EXPECT_NEAR(p.a.norm(), d * std::sin(kObliquity), 1e-17);
  }
}

}  // namespace
}  // namespace sailtraj
