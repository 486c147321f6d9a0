// Tests of lib/sail_model.h: the Sun-sail frame (Eqs. 6-8, 13), the ideal-sail
// acceleration (Eqs. 9-10), and complex-step derivatives of SailDynamics against central
// differences (w.r.t. the state, the sail normal and time).
#include "sailtraj/lib/sail_model.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <numbers>

namespace sailtraj {
namespace {

using Cd = std::complex<double>;
constexpr double kCs = 1e-30;  // complex step: no subtraction, exact to rounding

SailModel SailOn() {
  SailModel m;
  m.a0 = 0.1;
  m.theta_s0 = 0.4;
  return m;
}

State6d TestState() {
  State6d x;
  x << 0.93, 0.07, 0.21, -0.05, 0.13, 0.02;
  return x;
}

Vec3d TestNormal() { return ConeClockToSsf(0.6, -1.1); }

TEST(SunSailFrame, AxesFollowDefinitions) {
  const SailModel m = SailOn();
  for (double t : {0.0, 1.3, -4.2, 10.0}) {
    const Mat3d R = SunSailFrame<double>(m, t);
    // Orthonormal and right-handed.
    EXPECT_LT((R.transpose() * R - Mat3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    // r43_hat = -r4_hat (Eq. 13), theta = z x r43 / |.|, phi = r43 x theta = +z.
    const Vec3d r4 = SunDirection<double>(m, t);
    EXPECT_NEAR(r4.norm(), 1.0, 1e-15);
    EXPECT_NEAR(std::atan2(-r4(1), r4(0)),
                std::remainder(m.omega_s * t + m.theta_s0, 2 * std::numbers::pi), 1e-14);
    EXPECT_LT((R.col(0) + r4).norm(), 1e-15);
    EXPECT_LT((R.col(1) - Vec3d::UnitZ().cross(R.col(0)).normalized()).norm(), 1e-15);
    EXPECT_LT((R.col(2) - Vec3d::UnitZ()).norm(), 1e-15);
  }
}

TEST(SailAcceleration, IdealSailLaw) {
  const SailModel m = SailOn();
  const double t = 0.8;
  for (double cone : {0.0, 0.3, 0.9, -0.5}) {
    const Vec3d n = ConeClockToSsf(cone, 0.7);
    const Vec3d a = SailAcceleration<double>(m, t, n);
    // |a| = a0 cos^2(cone), along the normal (Eq. 10).
    EXPECT_NEAR(a.norm(), m.a0 * std::cos(cone) * std::cos(cone), 1e-16);
    EXPECT_LT((a - a.norm() * (SunSailFrame<double>(m, t) * n)).norm(), 1e-16);
  }
}

TEST(SailAcceleration, EdgeOnSailGivesNoForce) {
  // Cone 90 deg: n_x = cos(pi/2) = 6e-17 in floating point, so |a| = a0 n_x^2 ~ 4e-34:
  // zero to far below any integration tolerance. The exact edge-on normal gives exactly 0.
  const SailModel m = SailOn();
  const State6d x = TestState();
  const State6d ballistic = SailDynamics<double>(m, 0.5, x, Vec3d::UnitX(), false);
  for (double clock : {0.0, 1.0, -2.5}) {
    const Vec3d n = ConeClockToSsf(std::numbers::pi / 2, clock);
    EXPECT_LT(SailAcceleration<double>(m, 0.5, n).norm(), 1e-32);
    EXPECT_LT((SailDynamics<double>(m, 0.5, x, n) - ballistic).norm(), 1e-32);
  }
  EXPECT_EQ(SailAcceleration<double>(m, 0.5, Vec3d::UnitY()).norm(), 0.0);
  // Sail off or a0 = 0: the normal is ignored.
  EXPECT_EQ((SailDynamics<double>(m, 0.5, x, TestNormal(), false) - ballistic).norm(), 0.0);
  SailModel m0 = m;
  m0.a0 = 0.0;
  EXPECT_EQ((SailDynamics<double>(m0, 0.5, x, TestNormal()) - ballistic).norm(), 0.0);
}

TEST(ConeClock, RoundTrip) {
  for (double cone : {0.1, 0.7, 1.5}) {
    for (double clock : {-3.0, -1.0, 0.0, 0.5, 2.9}) {
      const ConeClock cc = SsfToConeClock(ConeClockToSsf(cone, clock));
      EXPECT_NEAR(cc.cone, cone, 1e-14);
      EXPECT_NEAR(cc.clock, clock, 1e-14);
    }
  }
  EXPECT_EQ(SsfToConeClock(Vec3d::UnitX()).clock, 0.0);
}

// Central difference step 1e-5: truncation h^2 |f'''| / 6 ~ 1e-11 for |f'''| ~ 10 (no
// primary within 0.1 DU), rounding eps |f| / h ~ 1e-11; relative agreement 1e-7 is
// therefore a safe bound while a wrong derivative would miss it by orders of magnitude.
constexpr double kFd = 1e-5;
constexpr double kRel = 1e-7;

TEST(SailDynamicsDerivatives, StateJacobianByComplexStepMatchesCentralDifferences) {
  const SailModel m = SailOn();
  const State6d x = TestState();
  const Vec3d n = TestNormal();
  const double t = 1.7;
  for (int j = 0; j < 6; ++j) {
    State<Cd> xc = x.cast<Cd>();
    xc(j) += Cd(0, kCs);
    const State<Cd> fc = SailDynamics<Cd>(m, Cd(t), xc, n.cast<Cd>());
    State6d xp = x, xm = x;
    xp(j) += kFd;
    xm(j) -= kFd;
    const State6d fd =
        (SailDynamics<double>(m, t, xp, n) - SailDynamics<double>(m, t, xm, n)) / (2 * kFd);
    const State6d cs = fc.imag() / kCs;
    EXPECT_LT((cs - fd).norm(), kRel * std::max(1.0, fd.norm())) << "column " << j;
    // The real part is the plain evaluation.
    EXPECT_LT((fc.real() - SailDynamics<double>(m, t, x, n)).norm(), 1e-15);
  }
}

TEST(SailDynamicsDerivatives, NormalAndTimeDerivatives) {
  const SailModel m = SailOn();
  const State6d x = TestState();
  const Vec3d n = TestNormal();
  const double t = 1.7;
  for (int j = 0; j < 3; ++j) {
    Vec3<Cd> nc = n.cast<Cd>();
    nc(j) += Cd(0, kCs);
    const State6d cs = SailDynamics<Cd>(m, Cd(t), x.cast<Cd>(), nc).imag() / kCs;
    Vec3d np = n, nm = n;
    np(j) += kFd;
    nm(j) -= kFd;
    const State6d fd =
        (SailDynamics<double>(m, t, x, np) - SailDynamics<double>(m, t, x, nm)) / (2 * kFd);
    EXPECT_LT((cs - fd).norm(), kRel * std::max(m.a0, fd.norm())) << "n component " << j;
    EXPECT_EQ(cs.head<3>().norm(), 0.0);  // the normal only enters the acceleration
  }
  const State6d cs = SailDynamics<Cd>(m, Cd(t, kCs), x.cast<Cd>(), n.cast<Cd>()).imag() / kCs;
  const State6d fd =
      (SailDynamics<double>(m, t + kFd, x, n) - SailDynamics<double>(m, t - kFd, x, n)) / (2 * kFd);
  EXPECT_LT((cs - fd).norm(), kRel * std::max(m.a0, fd.norm()));
  // |d a / dt| = a0 cos^2(cone) Omega_S: the SSF rotates with the Sun.
  EXPECT_NEAR(cs.norm(), m.a0 * std::pow(std::cos(0.6), 2) * m.omega_s * std::hypot(n(0), n(1)),
              1e-14);
}

// The closed-form d f / d x against complex-step columns of SailDynamics (exact to
// rounding, so 1e-13 relative), near the Earth (GEO radius), near the Moon (6,000 km) and
// at the test state; the sail term does not depend on x, so a sail-on model must agree too.
// The position block is the Hessian of -U: symmetric.
TEST(SailDynamicsDerivatives, ClosedFormStateJacobianMatchesComplexStep) {
  const SailModel m = SailOn();
  const Vec3d n = TestNormal();
  State6d near_earth, near_moon;
  near_earth << -m.mu + KmToDu(kGeoRadiusKm), 0.01, 0.02, 0.1, 2.6, 0.3;
  near_moon << 1.0 - m.mu + KmToDu(6000.0), -0.01, 0.005, 0.2, -0.4, 0.1;
  for (const State6d& x : {TestState(), near_earth, near_moon}) {
    const Eigen::Matrix<double, 6, 6> A = BallisticStateJacobian<double>(m, x);
    for (int j = 0; j < 6; ++j) {
      State<Cd> xc = x.cast<Cd>();
      xc(j) += Cd(0, kCs);
      const State6d cs = SailDynamics<Cd>(m, Cd(0.3), xc, n.cast<Cd>()).imag() / kCs;
      EXPECT_LT((A.col(j) - cs).norm(), 1e-13 * std::max(1.0, cs.norm())) << "column " << j;
    }
    const Eigen::Matrix3d G = A.block<3, 3>(3, 0);
    EXPECT_LT((G - G.transpose()).norm(), 1e-13 * G.norm());
  }
}

TEST(JacobiConstant, GradientMatchesDynamics) {
  // dC/dt along a ballistic trajectory is 0: grad C . f = 0. The gradient by complex step
  // (needs a complex-safe JacobiConstant) against central differences.
  SailModel m;
  const State6d x = TestState();
  const State6d f = SailDynamics<double>(m, 0.0, x, Vec3d::UnitX(), false);
  State6d grad_cs, grad_fd;
  for (int j = 0; j < 6; ++j) {
    State<Cd> xc = x.cast<Cd>();
    xc(j) += Cd(0, kCs);
    grad_cs(j) = JacobiConstant<Cd>(m.mu, xc).imag() / kCs;
    State6d xp = x, xm = x;
    xp(j) += kFd;
    xm(j) -= kFd;
    grad_fd(j) = (JacobiConstant<double>(m.mu, xp) - JacobiConstant<double>(m.mu, xm)) / (2 * kFd);
  }
  EXPECT_LT((grad_cs - grad_fd).norm(), kRel * grad_fd.norm());
  // Conservation: grad C . f = 0 to rounding of terms of size ~10.
  EXPECT_NEAR(grad_cs.dot(f), 0.0, 1e-13);
}

TEST(Distances, EarthAndMoon) {
  const double mu = kMuEarthMoon;
  EXPECT_NEAR(EarthDistance<double>(mu, Vec3d(-mu, 0, 0)), 0.0, 1e-17);
  EXPECT_NEAR(MoonDistance<double>(mu, Vec3d(1 - mu, 0, 0)), 0.0, 1e-16);
  EXPECT_NEAR(EarthDistance<double>(mu, Vec3d(1 - mu, 0, 0)), 1.0, 1e-16);
  EXPECT_NEAR(MoonDistance<double>(mu, Vec3d(1 - mu, 0.3, 0.4)), 0.5, 1e-16);
}

}  // namespace
}  // namespace sailtraj
