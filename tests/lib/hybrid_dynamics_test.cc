// Tests of lib/hybrid_dynamics.h (Ceriotti & McInnes 2011, Eqs. 1, 8, 10, 12) and of the
// Sun-Earth units in lib/constants.h: the units against their defining formulas, frame (B),
// -grad U against the gradient of lib/sail_model.h's EffectivePotential, the ballistic part
// against lib/sail_model.h's SailDynamics, the Jacobian by complex step against central
// differences, the Jacobi integral on ballistic and edge-on-sail arcs and its photogravitational
// form for a Sun-facing sail, and the SEP mass flow.
#include "sailtraj/lib/hybrid_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>

#include "sailtraj/lib/propagator.h"
#include "support/validation_message.h"

namespace sailtraj {
namespace {

using testing::ValidationMessage;

using Cd = std::complex<double>;
constexpr double kCs = 1e-30;  // complex step: no subtraction, exact to rounding
constexpr double kMu = kMuSunEarth;

// A pole-sitter-like state: 0.015 AU above the Earth, tilted by the obliquity, moving.
HybridState7d TestState() {
  HybridState7d x;
  x << 1.0 - kMu + 0.015 * std::sin(0.41) * std::cos(0.7), -0.015 * std::sin(0.41) * std::sin(0.7),
      0.015 * std::cos(0.41), -0.004, -0.0045, 0.0007, 0.93;
  return x;
}
HybridControl6d TestControl() {
  HybridControl6d u;
  u.head<3>() = ConeClockToSsf(0.6, 1.1);
  u.tail<3>() << 0.012, -0.004, 0.021;  // [m0 LU/TU^2]: ~0.15 N for m0 = 1000 kg
  return u;
}

TEST(SunEarthUnits, TheUnitsFollowFromTheirDefinitions) {
  const double omega = std::sqrt((kMuSunKm3S2 + kMuEarthMoonBarycentreKm3S2) / std::pow(kAuKm, 3));
  EXPECT_NEAR(kSunEarthOmegaRadS, omega, 1e-15 * omega);
  // One year = 2 pi TU; Kepler's third law at 1 AU gives 365.2569 d, 0.0006 d more than the
  // sidereal year (365.25636 d): the Earth-Moon barycentre's mean distance is 1.000001 AU.
  EXPECT_NEAR(kSunEarthYearDays, 365.25636, 0.001);
  // The paper's mu is the GM ratio to its five digits.
  EXPECT_NEAR(kMuEarthMoonBarycentreKm3S2 / (kMuSunKm3S2 + kMuEarthMoonBarycentreKm3S2), kMu,
              0.5e-4 * kMu);
  // 1 LU/TU = 29.785 km/s, 1 LU/TU^2 = 5.930 mm/s^2, v_e = 3200 s x 9.81 m/s^2 = 1.0540 LU/TU.
  EXPECT_NEAR(kSunEarthVelocityUnitMS, 29784.69, 0.01);
  EXPECT_NEAR(kSunEarthAccelerationUnitMS2, 5.93008e-3, 1e-8);
  EXPECT_NEAR(ExhaustVelocityLuTu(3200.0), 3200.0 * 9.81 / kSunEarthVelocityUnitMS, 1e-15);
  EXPECT_NEAR(ExhaustVelocityLuTu(3200.0), 1.05396, 1e-5);
  EXPECT_NEAR(ThrustUnitNewtons(1000.0), 5.93008, 1e-5);
}

TEST(SunLineFrame, AxesFollowEquation8) {
  for (const Vec3d& r : {Vec3d(1.0, 0.0, 0.0), TestState().head<3>().eval(),
                         Vec3d(0.99, -0.02, 0.013), Vec3d(-0.5, 0.8, 0.1)}) {
    const Mat3d R = SunLineFrame<double>(kMu, r);
    EXPECT_LT((R.transpose() * R - Mat3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    const Vec3d r1 = r + Vec3d(kMu, 0, 0);
    EXPECT_LT((R.col(0) - r1.normalized()).norm(), 1e-15);
    EXPECT_LT((R.col(1) - Vec3d::UnitZ().cross(r1).normalized()).norm(), 1e-15);
    EXPECT_LT((R.col(2) - R.col(0).cross(R.col(1))).norm(), 1e-15);
    EXPECT_GT(R(2, 2), 0.0);  // phi1 points to +z (north)
  }
}

TEST(PotentialAcceleration, IsMinusTheGradientOfTheEffectivePotential) {
  // lib/sail_model.h's U (written for the Earth-Moon problem, primaries at -mu and 1 - mu, as
  // here) differentiated by complex step.
  for (const Vec3d& r : {TestState().head<3>().eval(), Vec3d(0.98, 0.01, -0.02)}) {
    const Vec3d a = PotentialAcceleration<double>(kMu, r);
    for (int j = 0; j < 3; ++j) {
      Vec3<Cd> rc = r.cast<Cd>();
      rc(j) += Cd(0, kCs);
      const double dU = EffectivePotential<Cd>(kMu, rc).imag() / kCs;
      EXPECT_NEAR(a(j), -dU, 1e-14 * std::max(1.0, std::abs(dU))) << "component " << j;
    }
  }
}

TEST(HybridDynamics, BallisticPartIsTheCr3bpOfSailModel) {
  // With no SEP thrust and a pure-SEP model the right-hand side is the classical CR3BP, which
  // lib/sail_model.h implements separately (a0 = 0).
  HybridModel model;
  model.beta0 = 0.0;
  SailModel cr3bp;
  cr3bp.mu = kMu;
  cr3bp.a0 = 0.0;
  const HybridState7d x = TestState();
  HybridControl6d u = TestControl();
  u.tail<3>().setZero();
  const HybridState7d f = HybridDynamics<double>(model, x, u);
  const State6d g = SailDynamics<double>(cr3bp, 0.0, x.head<6>().eval(), Vec3d::UnitX(), false);
  EXPECT_LT((f.head<6>() - g).norm(), 1e-15 * g.norm());
  EXPECT_EQ(f(6), 0.0);
}

TEST(HybridDynamics, ThrustAndSailEnterAsEquation12Says) {
  HybridModel model;
  const HybridState7d x = TestState();
  const HybridControl6d u = TestControl();
  HybridControl6d off = u;
  off.tail<3>().setZero();
  off.head<3>() << 0.0, 0.6, 0.8;  // edge-on: no sail force
  const HybridState7d f = HybridDynamics<double>(model, x, u);
  const HybridState7d f0 = HybridDynamics<double>(model, x, off);
  const Mat3d R = SunLineFrame<double>(kMu, x.head<3>().eval());
  const Vec3d a_sep = R * u.tail<3>() / x(6);  // Eq. 10, T^(B) rotated by Eq. 8
  const Vec3d a_s =
      HybridSailAcceleration<double>(model, x.head<3>().eval(), x(6), u.head<3>().eval());
  EXPECT_LT((f.segment<3>(3) - f0.segment<3>(3) - a_sep - a_s).norm(), 1e-15);
  EXPECT_EQ((f.head<3>() - x.segment<3>(3)).norm(), 0.0);
  // m' = -|T| / v_e with v_e = Isp g0 (Eq. 12).
  EXPECT_NEAR(f(6), -u.tail<3>().norm() / ExhaustVelocityLuTu(3200.0), 1e-17);
  EXPECT_EQ(f0(6), 0.0);
  // The sail term is Eq. 2's in (A): k [(g - h) cos^2 n + h cos r1_hat] with the m0/m factor.
  const Vec3d r1 = x.head<3>() + Vec3d(kMu, 0, 0);
  const Vec3d n = R * u.head<3>();
  const double cosa = n.dot(r1.normalized());
  const double k = 0.5 * model.beta0 / x(6) * (1 - kMu) / r1.squaredNorm();
  const Vec3d expected = k * (1.75 * cosa * cosa * n + 0.125 * cosa * r1.normalized());
  EXPECT_LT((a_s - expected).norm(), 1e-17);
}

// Central differences with steps 1e-7 (position: the Earth is 0.015 LU away, so the truncation
// h^2 |f'''| / 6 ~ 1e-14 x 1e5 ~ 1e-9 against entries ~1) and 1e-6 elsewhere, rounding
// eps |f| / h ~ 1e-9; 1e-6 relative agreement separates a right derivative from a wrong one.
TEST(HybridDynamics, ComplexStepJacobianMatchesCentralDifferences) {
  HybridModel model;
  const HybridState7d x = TestState();
  const HybridControl6d u = TestControl();
  Eigen::Matrix<double, 7, 13> cs, fd;
  for (int j = 0; j < 13; ++j) {
    HybridState<Cd> xc = x.cast<Cd>();
    HybridControl<Cd> uc = u.cast<Cd>();
    (j < 7 ? xc(j) : uc(j - 7)) += Cd(0, kCs);
    cs.col(j) = HybridDynamics<Cd>(model, xc, uc).imag() / kCs;
    const double h = j < 3 ? 1e-7 : 1e-6;
    HybridState7d xp = x, xm = x;
    HybridControl6d up = u, um = u;
    (j < 7 ? xp(j) : up(j - 7)) += h;
    (j < 7 ? xm(j) : um(j - 7)) -= h;
    fd.col(j) =
        (HybridDynamics<double>(model, xp, up) - HybridDynamics<double>(model, xm, um)) / (2 * h);
    EXPECT_LT((cs.col(j) - fd.col(j)).norm(), 1e-6 * std::max(1.0, fd.col(j).norm()))
        << "column " << j << "\ncs " << cs.col(j).transpose() << "\nfd " << fd.col(j).transpose();
  }
  // The real part is the plain evaluation, and known entries: dr'/dv = I, Coriolis, dm'/dT.
  EXPECT_NEAR(cs(0, 3), 1.0, 1e-15);
  EXPECT_NEAR(cs(3, 4), 2.0, 1e-15);
  EXPECT_NEAR(cs(4, 3), -2.0, 1e-15);
  EXPECT_NEAR(cs(6, 10), -u(3) / u.tail<3>().norm() / model.exhaust_velocity, 1e-15);
  EXPECT_EQ((cs.block<1, 7>(6, 0).norm()), 0.0);  // the mass flow depends on T only
}

// Integrates x' = f(x, u) for a fixed control and returns the states at the accepted steps.
GenericResult Integrate(const HybridModel& model, const HybridControl6d& u, const HybridState7d& x0,
                        double tf) {
  PropagatorOptions opt;
  opt.rtol = opt.atol = 1e-13;
  const Rhs f = [&](double, const Eigen::VectorXd& x, Eigen::VectorXd* dx) {
    *dx = HybridDynamics<double>(model, HybridState7d(x), u);
  };
  return IntegrateDop853(f, 0.0, x0, tf, {}, opt);
}

// Near L2 (0.01 AU beyond the Earth), moving: over one year (2 pi TU) the arc winds about the
// Earth and the libration point, passing it at 0.001 AU (150,000 km, 24 Earth radii). C ~ 3;
// DOP853 at 1e-13 keeps it to ~1e-13; 1e-10 is the bound.
HybridState7d NearL2() {
  HybridState7d x;
  x << 1.0 - kMu + 0.0101, 0.0, 0.004, 0.0, -0.0085, 0.0, 1.0;
  return x;
}

TEST(HybridDynamics, JacobiIntegralIsConservedWithThrustAndSailOff) {
  HybridModel pure_sep;
  pure_sep.beta0 = 0.0;
  HybridModel hybrid;  // beta0 = 0.05 with the sail edge-on
  HybridControl6d off = HybridControl6d::Zero();
  off.head<3>() << 0.0, 0.6, 0.8;
  for (const HybridModel& model : {pure_sep, hybrid}) {
    const GenericResult res = Integrate(model, off, NearL2(), 2 * std::numbers::pi);
    ASSERT_EQ(res.status, PropagationStatus::kReachedFinalTime);
    const double c0 = JacobiConstant<double>(kMu, NearL2().head<6>().eval());
    double drift = 0.0, closest = 1.0;
    for (const Eigen::VectorXd& x : res.x) {
      drift = std::max(drift, std::abs(JacobiConstant<double>(kMu, x.head<6>().eval()) - c0));
      closest = std::min(closest, (x.head<3>() - Vec3d(1 - kMu, 0, 0)).norm());
      EXPECT_EQ(x(6), 1.0);  // no thrust, no mass flow
    }
    EXPECT_LT(drift, 1e-10);
    EXPECT_GT(closest, 5e-4);  // the arc stays clear of the Earth (the test's premise)
    std::printf(
        "beta0 = %.2f, sail edge-on, no thrust, one year: |C - C0| <= %.2e (C0 = %.12f), "
        "closest to the Earth %.5f AU, %d steps\n",
        model.beta0, drift, c0, closest, res.accepted_steps);
  }
}

TEST(HybridDynamics, SunFacingSailConservesThePhotogravitationalJacobiIntegral) {
  // n = r1_hat (alpha = 0) and constant mass: a_s = k g r1_hat = K r1 / r1^3 with
  // K = 1/2 beta0 g (1 - mu), the gradient of -K / r1: the Sun's gravity reduced by K, so
  // C' = C - 2 K / r1 is conserved, while C itself drifts by orders of magnitude more.
  HybridModel model;
  model.beta0 = 0.05;
  HybridControl6d u = HybridControl6d::Zero();
  u(0) = 1.0;
  const double big_k = 0.5 * model.beta0 * 1.875 * (1 - kMu);
  auto c_prime = [&](const Eigen::VectorXd& x) {
    const double r1 = (x.head<3>() + Vec3d(kMu, 0, 0)).norm();
    return JacobiConstant<double>(kMu, x.head<6>().eval()) - 2 * big_k / r1;
  };
  const GenericResult res = Integrate(model, u, NearL2(), 1.0);
  ASSERT_EQ(res.status, PropagationStatus::kReachedFinalTime);
  double drift = 0.0, c_drift = 0.0;
  for (const Eigen::VectorXd& x : res.x) {
    drift = std::max(drift, std::abs(c_prime(x) - c_prime(NearL2())));
    c_drift = std::max(c_drift, std::abs(JacobiConstant<double>(kMu, x.head<6>().eval()) -
                                         JacobiConstant<double>(kMu, NearL2().head<6>().eval())));
  }
  EXPECT_LT(drift, 1e-10);
  EXPECT_GT(c_drift, 1e-4);
  std::printf("Sun-facing sail, 1 TU: |C' - C'0| <= %.2e while |C - C0| reaches %.2e\n", drift,
              c_drift);
}

TEST(HybridModel, ValidateNamesTheField) {
  HybridModel m;
  EXPECT_EQ(ValidationMessage(m), "");
  m.beta0 = -0.1;
  EXPECT_NE(ValidationMessage(m).find("beta0 = -0.1"), std::string::npos) << ValidationMessage(m);
  m = HybridModel{};
  m.optics.sail_reflectivity = 2.0;
  EXPECT_NE(ValidationMessage(m).find("sail_reflectivity"), std::string::npos)
      << ValidationMessage(m);
}

}  // namespace
}  // namespace sailtraj
