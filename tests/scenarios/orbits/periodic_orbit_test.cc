// Tests of the symmetric multiple-shooting corrector and the continuation
// (scenarios/periodic_orbit.h, scenarios/orbit_continuation.h) against REFERENCE.md's
// independently measured natural L2 vertical Lyapunov members, finite differences and the
// continuation's failure reporting.
#include "sailtraj/scenarios/orbits/periodic_orbit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sailtraj/lib/libration_points.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/scenarios/orbits/orbit_continuation.h"
#include "sailtraj/scenarios/orbits/sso.h"
#include "sailtraj/solver/jacobian_check.h"
#include "support/validation_message.h"

namespace sailtraj {
namespace {

using testing::ValidationMessage;

PropagatorOptions Tight() {
  PropagatorOptions p;
  p.rtol = 1e-13;
  p.atol = 1e-13;
  return p;
}

State6d Propagate(const SailModel& m, const SteeringLaw& s, double t0, const State6d& x0,
                  double tf) {
  const SailTrajectory r = PropagateSail(m, s, t0, x0, tf, {}, Tight());
  EXPECT_EQ(r.status, PropagationStatus::kReachedFinalTime);
  return r.x.back();
}

// REFERENCE.md, "Classical L2 vertical Lyapunov family": x-axis states [x0,0,0,0,vy0,vz0].
struct TabulatedMember {
  double vz0, x0, vy0, period;
};
constexpr TabulatedMember kMembers[] = {
    {0.10, 1.153069440014226, -0.005976575784901, 3.532526939851},
    {0.30, 1.132718797987354, -0.063655747270531, 3.724990786036},
    {0.42, 1.114001299423182, -0.161486504764657, 4.272028416012},
};

class NaturalMemberTest : public ::testing::TestWithParam<TabulatedMember> {};

TEST_P(NaturalMemberTest, FreePeriodCorrectorReproducesTabulatedMember) {
  const TabulatedMember m = GetParam();
  SailModel natural;
  natural.a0 = 0.0;
  const SailOffSteering off;
  State6d axis;
  axis << m.x0, 0, 0, 0, m.vy0, m.vz0;
  // By the two symmetries of the natural problem the lobe tip is a quarter period after the
  // x-axis crossing: y = vx = vz = 0 there.
  const State6d tip = Propagate(natural, off, 0.0, axis, m.period / 4);
  // The tabulated digits close to <= 4e-12 after a period; a quarter period shows ~1e-12.
  ASSERT_LT(std::abs(tip(1)), 1e-10);
  ASSERT_LT(std::abs(tip(3)), 1e-10);
  ASSERT_LT(std::abs(tip(5)), 1e-10);

  // A perturbed guess: x0 and vy0 off by 2e-3, the period off by 1 %.
  SymmetricOrbitProblem p;
  p.model = natural;
  p.free_period = true;
  p.period = m.period * 1.01;
  p.revolutions = 1;
  State6d guess_tip = tip;
  guess_tip(0) += 2e-3;
  guess_tip(4) -= 2e-3;
  ShootingOptions so;
  PeriodicOrbit orbit;
  std::string msg;
  ASSERT_TRUE(OrbitGuessFromTip(p, guess_tip, so, &orbit, &msg)) << msg;
  const CorrectionSummary s = CorrectSymmetricOrbit(so, &orbit);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_LE(s.iterations, 8);
  // The tabulated period has 12 decimals (the measurement's precision, ~1e-12); the
  // corrector's residual 1e-11 moves the period by < 1e-10 on these mildly unstable orbits.
  EXPECT_NEAR(orbit.problem.period, m.period, 1e-9);
  EXPECT_NEAR(orbit.tip()(2), tip(2), 1e-15);  // z0 is held fixed exactly
  EXPECT_NEAR(orbit.tip()(0), tip(0), 1e-9);
  EXPECT_NEAR(orbit.tip()(4), tip(4), 1e-9);
  // Back a quarter period from the corrected tip: the tabulated x-axis state. Errors grow
  // by far less than 10 over a quarter period, so 1e-9 bounds the 1e-10 tip agreement.
  const State6d back = Propagate(natural, off, 0.0, orbit.tip(), -orbit.problem.period / 4);
  EXPECT_LT((back - axis).lpNorm<Eigen::Infinity>(), 1e-9) << back.transpose();
}

INSTANTIATE_TEST_SUITE_P(Reference, NaturalMemberTest, ::testing::ValuesIn(kMembers));

TEST(PeriodicOrbit, FixedPeriodSsoNaturalStartIsAlreadyConverged) {
  // REFERENCE.md: the tip closes after one revolution to 4e-13, so three revolutions at the
  // fixed period 2 P_syn converge at once and leave the tip where it is.
  SymmetricOrbitProblem p;
  p.period = 2.0 * kSynodicPeriodTu;
  p.revolutions = 3;
  p.cone = kSsoPitchDeg * kDegToRad;
  ShootingOptions so;
  PeriodicOrbit orbit;
  std::string msg;
  ASSERT_TRUE(OrbitGuessFromTip(p, SsoNaturalTip(), so, &orbit, &msg)) << msg;
  const CorrectionSummary s = CorrectSymmetricOrbit(so, &orbit);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_LE(s.iterations, 2);
  // Initial mismatch: the 4e-13 closure amplified by <1e4 within half the orbit.
  EXPECT_LT(s.initial_residual, 1e-8);
  EXPECT_LT((orbit.tip() - SsoNaturalTip()).lpNorm<Eigen::Infinity>(), 1e-10);
}

// Jacobian of the shooting equations against central differences (fixed period with a sail,
// and free period at a0 = 0).
TEST(PeriodicOrbit, ShootingJacobianMatchesFiniteDifferences) {
  for (bool free_period : {false, true}) {
    SymmetricOrbitProblem p;
    p.revolutions = free_period ? 1 : 3;
    p.free_period = free_period;
    p.period = free_period ? 4.527442936431464 : 2.0 * kSynodicPeriodTu;
    p.model.a0 = free_period ? 0.0 : 0.05;
    p.cone = kSsoPitchDeg * kDegToRad;
    ShootingOptions so;
    PeriodicOrbit orbit;
    std::string msg;
    ASSERT_TRUE(OrbitGuessFromTip(p, SsoNaturalTip(), so, &orbit, &msg)) << msg;
    // Move off the solution so that all terms matter.
    for (auto& n : orbit.nodes) n(4) += 1e-3;
    const SymmetricShootingSystem system(orbit, so);
    JacobianCheckOptions jo;
    JacobianCheckResult jr;
    ASSERT_TRUE(CheckJacobian(system, system.Pack(orbit), jo, &jr)) << jr.message;
    // Central differences with h ~ 6e-6: truncation h^2 |x'''| ~ 1e-10 times the arc growth,
    // rounding eps / h ~ 1e-11 times |F| ~ 1: a scaled error below 1e-6 means a correct
    // Jacobian (a wrong entry would show an O(1) error).
    EXPECT_LT(jr.worst_scaled_error, 1e-6) << "free_period " << free_period << ": " << jr.message;
    EXPECT_FALSE(jr.worst_outside_pattern);
  }
}

TEST(PeriodicOrbit, ValidateNamesFieldAndValue) {
  SymmetricOrbitProblem p;
  p.period = 2.0 * kSynodicPeriodTu;
  p.model.a0 = 0.1;
  p.model.theta_s0 = 0.3;
  EXPECT_NE(ValidationMessage(p).find("theta_s0 = 0.3"), std::string::npos) << ValidationMessage(p);
  p.model.theta_s0 = std::numbers::pi;
  EXPECT_EQ(ValidationMessage(p), "");
  p.period = 1.5 * kSynodicPeriodTu;
  EXPECT_NE(ValidationMessage(p).find("period ="), std::string::npos) << ValidationMessage(p);
  p.period = 2.0 * kSynodicPeriodTu;
  p.cone = -0.6;
  p.clock = 0.5;  // n_y,SSF = sin(cone) sin(clock) != 0 breaks the symmetry
  EXPECT_NE(ValidationMessage(p).find("n_y,SSF"), std::string::npos) << ValidationMessage(p);
  p.clock = 0.0;
  p.free_period = true;
  EXPECT_NE(ValidationMessage(p).find("free_period"), std::string::npos) << ValidationMessage(p);
  ShootingOptions so;
  so.arcs_per_revolution = 0;
  EXPECT_NE(ValidationMessage(so).find("arcs_per_revolution = 0"), std::string::npos);
}

TEST(Continuation, NaturalFamilyPeriodRisesWithTipHeight) {
  // REFERENCE.md: labelled by z0, the single-revolution period rises steadily from 3.518
  // near L2; the SSO's natural member (z0 = 0.26583, T = 4.52744) lies on it.
  ShootingOptions so;
  PeriodicOrbit start;
  std::string msg;
  ASSERT_TRUE(VerticalLyapunovGuess(kMuEarthMoon, CollinearPoint::kL2, 0.02, so, &start, &msg));
  ContinuationOptions co;
  co.initial_step = 0.01;
  co.max_step = 0.02;
  const double z_sso = SsoNaturalTip()(2);
  const ContinuationResult r =
      ContinueOrbit(start, ContinuationParameter::kTipHeight, z_sso, co, so);
  ASSERT_TRUE(r.ok()) << r.message;
  // Near L2 the period tends to the linear vertical period 2 pi / omega_z = 3.5177.
  EXPECT_NEAR(r.members.front().problem.period, 3.518, 2e-3);
  for (size_t i = 1; i < r.members.size(); ++i)
    EXPECT_GT(r.members[i].problem.period, r.members[i - 1].problem.period) << i;
  // The end member is the tabulated SSO start: same period and tip (REFERENCE digits, 1e-9).
  const PeriodicOrbit& end = r.members.back();
  EXPECT_NEAR(end.problem.period, 4.527442936431464, 1e-9);
  EXPECT_NEAR(end.tip()(0), SsoNaturalTip()(0), 1e-9);
  EXPECT_NEAR(end.tip()(4), SsoNaturalTip()(4), 1e-9);
}

TEST(Continuation, ImpossibleStepIsReported) {
  // Asked to move the sail orbit by steps that must change the nodes by ~2e-2 per 0.01 of a0
  // while allowing only 1e-4: every step is rejected and the step falls below min_step.
  SymmetricOrbitProblem p;
  p.period = 2.0 * kSynodicPeriodTu;
  p.revolutions = 3;
  p.cone = kSsoPitchDeg * kDegToRad;
  ShootingOptions so;
  PeriodicOrbit start;
  std::string msg;
  ASSERT_TRUE(OrbitGuessFromTip(p, SsoNaturalTip(), so, &start, &msg)) << msg;
  ContinuationOptions co;
  co.initial_step = 0.01;
  co.max_step = 0.01;
  co.min_step = 1e-3;
  co.max_node_change = 1e-4;
  const ContinuationResult r = ContinueOrbit(start, ContinuationParameter::kA0, 0.1, co, so);
  EXPECT_EQ(r.status, ContinuationStatus::kStepTooSmall);
  EXPECT_NE(r.message.find("cannot continue a0 from 0"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("max_node_change"), std::string::npos) << r.message;
  EXPECT_EQ(r.accepted_steps, 0);
  EXPECT_GE(r.rejected_steps, 3);   // 0.01, 0.005, 0.0025 (then 0.00125 ... < 1e-3 stops)
  ASSERT_EQ(r.members.size(), 1u);  // only the corrected start
}

TEST(Continuation, InvalidRequestsAreRejected) {
  ContinuationOptions co;
  co.shrink = 1.5;
  EXPECT_NE(co.Validate().find("shrink = 1.5"), std::string::npos);
  ContinuationParameter p;
  for (auto c : {ContinuationParameter::kA0, ContinuationParameter::kOmegaSun,
                 ContinuationParameter::kCone, ContinuationParameter::kTipHeight}) {
    ASSERT_TRUE(FromString(ToString(c), &p));
    EXPECT_EQ(p, c);
  }
  EXPECT_FALSE(FromString("bogus", &p));
}

TEST(Continuation, PitchAndSunRateContinuationStayPeriodic) {
  // A short homotopy in the pitch angle and in omega_s at a0 = 0.02 (the period follows
  // omega_s as 2 synodic periods): each member must satisfy the shooting equations.
  SymmetricOrbitProblem p;
  p.period = 2.0 * kSynodicPeriodTu;
  p.revolutions = 3;
  p.cone = kSsoPitchDeg * kDegToRad;
  ShootingOptions so;
  PeriodicOrbit start;
  std::string msg;
  ASSERT_TRUE(OrbitGuessFromTip(p, SsoNaturalTip(), so, &start, &msg)) << msg;
  ContinuationOptions co;
  const ContinuationResult a = ContinueOrbit(start, ContinuationParameter::kA0, 0.02, co, so);
  ASSERT_TRUE(a.ok()) << a.message;
  co.initial_step = co.max_step = 0.05;
  const ContinuationResult c =
      ContinueOrbit(a.members.back(), ContinuationParameter::kCone, -0.5, co, so);
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_DOUBLE_EQ(c.members.back().problem.cone, -0.5);
  co.initial_step = co.max_step = 0.005;
  const ContinuationResult w =
      ContinueOrbit(c.members.back(), ContinuationParameter::kOmegaSun, 0.94, co, so);
  ASSERT_TRUE(w.ok()) << w.message;
  const PeriodicOrbit& end = w.members.back();
  EXPECT_NEAR(end.problem.period, 2.0 * 2.0 * std::numbers::pi / 0.94, 1e-12);
  // Independent check with the propagator: half a period from the tip lands on the symmetry
  // plane (y = vx = vz = 0); the residual 1e-11 times the half-period growth ~1e4 < 1e-6.
  const ConeClockSteering steer(end.problem.cone, end.problem.clock);
  const SailTrajectory half =
      PropagateSail(end.problem.model, steer, 0.0, end.tip(), end.problem.period / 2, {}, Tight());
  ASSERT_EQ(half.status, PropagationStatus::kReachedFinalTime);
  const State6d xh = half.x.back();
  EXPECT_LT(std::max({std::abs(xh(1)), std::abs(xh(3)), std::abs(xh(5))}), 1e-6) << xh.transpose();
}

}  // namespace
}  // namespace sailtraj
