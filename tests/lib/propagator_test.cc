// Tests of lib/propagator.h: DOP853 order and accuracy on problems with closed-form
// solutions, event location, forward/backward consistency, failure statuses, and the
// sail-CR3BP wrappers (Jacobi constant, periodic orbits of REFERENCE.md, STM against
// finite differences).
#include "sailtraj/lib/propagator.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "sailtraj/lib/sail_model.h"
#include "sailtraj/lib/steering_law.h"

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;

// Fixed step h: the step is capped at h and the tolerances are so loose that no step is
// rejected and the controller always asks for more.
PropagatorOptions FixedStep(double h) {
  PropagatorOptions o;
  o.rtol = 1e3;
  o.atol = 1e3;
  o.initial_step = h;
  o.max_step = h;
  return o;
}

void Exponential(double, const Eigen::VectorXd& x, Eigen::VectorXd* d) { *d = x; }

// Planar Kepler problem, mu = 1: [x, y, vx, vy].
void Kepler(double, const Eigen::VectorXd& s, Eigen::VectorXd* d) {
  const double r = std::hypot(s(0), s(1));
  const double r3 = r * r * r;
  d->resize(4);
  *d << s(2), s(3), -s(0) / r3, -s(1) / r3;
}

Eigen::VectorXd KeplerPerigee(double e) {
  // a = 1, mu = 1: perigee radius 1 - e, speed sqrt((1 + e) / (1 - e)); period 2 pi.
  Eigen::VectorXd s(4);
  s << 1.0 - e, 0.0, 0.0, std::sqrt((1.0 + e) / (1.0 - e));
  return s;
}

TEST(Dop853, EighthOrderOnExponential) {
  const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, 1.0);
  double err[2];
  const double hs[2] = {0.5, 0.25};
  for (int k = 0; k < 2; ++k) {
    const GenericResult r = IntegrateDop853(Exponential, 0.0, y0, 2.0, {}, FixedStep(hs[k]));
    ASSERT_EQ(r.status, PropagationStatus::kReachedFinalTime);
    EXPECT_EQ(r.accepted_steps, static_cast<int>(std::lround(2.0 / hs[k])));
    EXPECT_EQ(r.rejected_steps, 0);
    err[k] = std::abs(r.x_final(0) - std::exp(2.0));
  }
  // Order 8: halving h divides the global error by 2^8 = 256. The observed order is
  // within +-0.5 of 8 (higher-order terms at these step sizes).
  const double order = std::log2(err[0] / err[1]);
  EXPECT_GT(order, 7.5) << err[0] << " " << err[1];
  EXPECT_LT(order, 8.6) << err[0] << " " << err[1];
}

TEST(Dop853, EighthOrderOnKepler) {
  const Eigen::VectorXd s0 = KeplerPerigee(0.1);
  double err[3];
  const int steps[3] = {20, 40, 80};  // 160 steps already reach rounding (4e-14)
  for (int k = 0; k < 3; ++k) {
    const GenericResult r =
        IntegrateDop853(Kepler, 0.0, s0, 2.0 * kPi, {}, FixedStep(2.0 * kPi / steps[k]));
    ASSERT_EQ(r.status, PropagationStatus::kReachedFinalTime);
    // One period later the exact solution is the initial state.
    err[k] = (r.x_final - s0).norm();
  }
  // Measured: 2.3e-8, 1.1e-10, 4.9e-13 (observed orders 7.74, 7.82, tending to 8).
  const double order1 = std::log2(err[0] / err[1]);
  const double order2 = std::log2(err[1] / err[2]);
  EXPECT_NEAR(order1, 8.0, 0.5) << err[0] << " " << err[1];
  EXPECT_NEAR(order2, 8.0, 0.5) << err[1] << " " << err[2];
}

TEST(Dop853, LocalErrorIsNinthOrderOnKepler) {
  // One step of length h from perigee (e = 0.3) against 64 steps of h / 64: the local
  // error of an order-8 method is O(h^9), so halving h divides it by ~2^9 = 512. This
  // catches a mistyped coefficient of a nonlinear order condition, which y' = y cannot.
  const Eigen::VectorXd s0 = KeplerPerigee(0.3);
  double prev = 0;
  for (double h : {0.2, 0.1, 0.05}) {
    const double err = (IntegrateDop853(Kepler, 0, s0, h, {}, FixedStep(h)).x_final -
                        IntegrateDop853(Kepler, 0, s0, h, {}, FixedStep(h / 64)).x_final)
                           .norm();
    // Measured log2 ratios: 8.62 (0.4 -> 0.2), 8.88, 8.93.
    if (prev > 0) {
      EXPECT_NEAR(std::log2(prev / err), 9.0, 0.4) << h << " " << err;
    }
    prev = err;
  }
}

TEST(Dop853, DenseOutputIsSeventhOrder) {
  // The continuous extension has local error O(h^8) inside a step (order 7). Compare the
  // dense value at the middle of the first step with exp(t): halving h divides it by ~2^8.
  const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, 1.0);
  double err[2];
  const double hs[2] = {0.4, 0.2};
  for (int k = 0; k < 2; ++k) {
    const GenericResult r = IntegrateDop853(Exponential, 0.0, y0, 1.2, {}, FixedStep(hs[k]));
    const double tm = 0.37 * hs[k];
    err[k] = std::abs(r.dense.front().Evaluate(tm)(0) - std::exp(tm));
  }
  EXPECT_GT(std::log2(err[0] / err[1]), 7.3) << err[0] << " " << err[1];
}

TEST(Dop853, AdaptiveAccuracyForwardAndBackward) {
  PropagatorOptions o;  // rtol = atol = 1e-12
  const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, 1.0);
  const GenericResult f = IntegrateDop853(Exponential, 0.0, y0, 5.0, {}, o);
  ASSERT_EQ(f.status, PropagationStatus::kReachedFinalTime);
  EXPECT_EQ(f.t.back(), 5.0);  // the last point is exactly at tf
  // Global relative error of a tolerance-proportional method: a few times rtol per unit
  // of time; 1e-10 leaves a margin of ~20 over 5 time units.
  EXPECT_NEAR(f.x_final(0) / std::exp(5.0), 1.0, 1e-10);
  const GenericResult b = IntegrateDop853(Exponential, 5.0, f.x_final, 0.0, {}, o);
  ASSERT_EQ(b.status, PropagationStatus::kReachedFinalTime);
  EXPECT_EQ(b.t.back(), 0.0);
  for (size_t i = 1; i < b.t.size(); ++i) EXPECT_LT(b.t[i], b.t[i - 1]);
  EXPECT_NEAR(b.x_final(0), 1.0, 1e-10);
  // Dense output of the backward steps interpolates exp(t) too.
  for (const DenseStep& d : b.dense) {
    const double tm = 0.5 * (d.t_begin + d.t_end);
    EXPECT_NEAR(d.Evaluate(tm)(0) / std::exp(tm), 1.0, 1e-10);
  }
  EXPECT_EQ(b.dense.size() + 1, b.t.size());
}

TEST(Dop853, KeplerAdaptiveEccentric) {
  PropagatorOptions o;
  o.rtol = o.atol = 1e-13;
  const Eigen::VectorXd s0 = KeplerPerigee(0.9);
  const GenericResult r = IntegrateDop853(Kepler, 0.0, s0, 2.0 * kPi, {}, o);
  ASSERT_EQ(r.status, PropagationStatus::kReachedFinalTime);
  // e = 0.9: perigee speed 4.36; the closure error after one period is ~ 1e-11 with
  // rtol 1e-13 (errors accumulate at perigee); 1e-9 bounds it.
  EXPECT_LT((r.x_final - s0).norm(), 1e-9);
}

TEST(Dop853, EventMatchesClosedFormAndBisection) {
  // Harmonic oscillator x = cos t: the event x = 0 fires at pi/2.
  Rhs osc = [](double, const Eigen::VectorXd& s, Eigen::VectorXd* d) {
    d->resize(2);
    *d << s(1), -s(0);
  };
  Eigen::VectorXd s0(2);
  s0 << 1.0, 0.0;
  std::vector<EventFunction> ev = {
      {"never", [](double, const Eigen::VectorXd& s) { return s(0) - 5.0; }},
      {"x=0", [](double, const Eigen::VectorXd& s) { return s(0); }}};
  for (double dir : {1.0, -1.0}) {
    PropagatorOptions o;
    const GenericResult r = IntegrateDop853(osc, 0.0, s0, dir * 10.0, ev, o);
    ASSERT_EQ(r.status, PropagationStatus::kEvent);
    EXPECT_EQ(r.event_index, 1);
    // event_tolerance = 1e-12 plus the integration error (~1e-13 after 1 TU).
    EXPECT_NEAR(r.t_final, dir * kPi / 2, 2e-12);
    EXPECT_EQ(r.t.back(), r.t_final);
    EXPECT_NEAR(r.x_final(0), 0.0, 2e-12);
    // Bisection of the same event function on the last step's dense output.
    const DenseStep& d = r.dense.back();
    double a = d.t_begin, b = d.t_begin + d.h;
    const double ga = d.Evaluate(a)(0);
    for (int it = 0; it < 200; ++it) {
      const double m = 0.5 * (a + b);
      if ((d.Evaluate(m)(0) > 0) == (ga > 0))
        a = m;
      else
        b = m;
    }
    EXPECT_NEAR(r.t_final, 0.5 * (a + b), 1e-12);
  }
}

TEST(Dop853, WithoutRecordingKeepsStartAndEnd) {
  Rhs osc = [](double, const Eigen::VectorXd& s, Eigen::VectorXd* d) {
    d->resize(2);
    *d << s(1), -s(0);
  };
  Eigen::VectorXd s0(2);
  s0 << 1.0, 0.0;
  PropagatorOptions o;
  o.record_steps = false;
  const GenericResult r = IntegrateDop853(osc, 0.0, s0, 3.0, {}, o);
  ASSERT_EQ(r.t.size(), 2u);
  EXPECT_EQ(r.t.back(), 3.0);
  EXPECT_TRUE(r.dense.empty());
  EXPECT_NEAR(r.x.back()(0), std::cos(3.0), 1e-11);
  std::vector<EventFunction> ev = {{"x=0", [](double, const Eigen::VectorXd& s) { return s(0); }}};
  const GenericResult e = IntegrateDop853(osc, 0.0, s0, 3.0, ev, o);
  ASSERT_EQ(e.status, PropagationStatus::kEvent);
  ASSERT_EQ(e.t.size(), 2u);
  EXPECT_NEAR(e.t.back(), kPi / 2, 2e-12);
  EXPECT_EQ(e.t.back(), e.t_final);
}

TEST(Dop853, EventOnFirstStepNotTriggeredByStartOnSurface) {
  Rhs osc = [](double, const Eigen::VectorXd& s, Eigen::VectorXd* d) {
    d->resize(2);
    *d << s(1), -s(0);
  };
  Eigen::VectorXd s0(2);
  s0 << 0.0, 1.0;  // x = sin t: starts on the event surface
  std::vector<EventFunction> ev = {{"x=0", [](double, const Eigen::VectorXd& s) { return s(0); }}};
  const GenericResult r = IntegrateDop853(osc, 0.0, s0, 4.0, ev, PropagatorOptions{});
  ASSERT_EQ(r.status, PropagationStatus::kEvent);
  EXPECT_NEAR(r.t_final, kPi, 2e-12);
}

TEST(Dop853, FailureStatuses) {
  const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, 1.0);
  PropagatorOptions o;
  o.max_steps = 3;
  EXPECT_EQ(IntegrateDop853(Exponential, 0.0, y0, 50.0, {}, o).status,
            PropagationStatus::kMaxSteps);

  Rhs nan_after = [](double t, const Eigen::VectorXd& x, Eigen::VectorXd* d) {
    *d = x;
    if (t > 0.5) (*d)(0) = std::numeric_limits<double>::quiet_NaN();
  };
  const GenericResult n = IntegrateDop853(nan_after, 0.0, y0, 2.0, {}, PropagatorOptions{});
  EXPECT_EQ(n.status, PropagationStatus::kNonFinite);
  EXPECT_LE(n.t_final, 0.5);
  EXPECT_TRUE(n.x_final.allFinite());

  Eigen::VectorXd bad = y0;
  bad(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(IntegrateDop853(Exponential, 0.0, bad, 1.0, {}, PropagatorOptions{}).status,
            PropagationStatus::kNonFinite);

  // y' = y^2, y(0) = 1 blows up at t = 1.
  Rhs blowup = [](double, const Eigen::VectorXd& x, Eigen::VectorXd* d) { *d = x.cwiseAbs2(); };
  const GenericResult s = IntegrateDop853(blowup, 0.0, y0, 2.0, {}, PropagatorOptions{});
  EXPECT_TRUE(s.status == PropagationStatus::kStepTooSmall ||
              s.status == PropagationStatus::kNonFinite)
      << ToString(s.status);
  // The numerical pole sits within the integration error (~1e-13) of t = 1.
  EXPECT_LT(s.t_final, 1.0 + 1e-9);
  EXPECT_GT(s.t_final, 1.0 - 1e-6);
}

TEST(PropagatorOptions, ValidateNamesFieldAndValue) {
  PropagatorOptions o;
  EXPECT_EQ(o.Validate(), "");
  o.rtol = -1e-3;
  EXPECT_NE(o.Validate().find("rtol"), std::string::npos);
  EXPECT_NE(o.Validate().find("-0.001"), std::string::npos);
  o = PropagatorOptions{};
  o.atol = 0;
  EXPECT_NE(o.Validate().find("atol"), std::string::npos);
  o = PropagatorOptions{};
  o.max_steps = 0;
  EXPECT_NE(o.Validate().find("max_steps"), std::string::npos);
  o = PropagatorOptions{};
  o.event_tolerance = std::nan("");
  EXPECT_NE(o.Validate().find("event_tolerance"), std::string::npos);
  o = PropagatorOptions{};
  o.rtol = 0;
  const Eigen::VectorXd y0 = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_THROW(IntegrateDop853(Exponential, 0.0, y0, 1.0, {}, o), std::invalid_argument);
  for (const auto s : {PropagationStatus::kReachedFinalTime, PropagationStatus::kEvent,
                       PropagationStatus::kMaxSteps, PropagationStatus::kStepTooSmall,
                       PropagationStatus::kNonFinite})
    EXPECT_NE(ToString(s), "unknown");
}

// --- Sail CR3BP -------------------------------------------------------------------------

struct Lyapunov {
  double vz0, x0, vy0, period;
};
// REFERENCE.md, classical L2 vertical Lyapunov family (mu = 0.01215, a0 = 0).
constexpr Lyapunov kLyapunov[3] = {
    {0.10, 1.153069440014226, -0.005976575784901, 3.532526939851},
    {0.30, 1.132718797987354, -0.063655747270531, 3.724990786036},
    {0.42, 1.114001299423182, -0.161486504764657, 4.272028416012},
};

State6d LyapunovState(const Lyapunov& l) {
  State6d x;
  x << l.x0, 0, 0, 0, l.vy0, l.vz0;
  return x;
}

TEST(PropagateSail, VerticalLyapunovOrbitsClose) {
  SailModel m;  // a0 = 0
  PropagatorOptions o;
  o.rtol = o.atol = 1e-13;
  for (const Lyapunov& l : kLyapunov) {
    const State6d x0 = LyapunovState(l);
    const SailTrajectory tr = PropagateSail(m, SailOffSteering(), 0.0, x0, l.period, {}, o);
    ASSERT_EQ(tr.status, PropagationStatus::kReachedFinalTime);
    EXPECT_EQ(tr.t.back(), l.period);
    // REFERENCE.md measures closures of 4e-13 .. 4e-12 with these digits; the orbits are
    // unstable (x1e3 per period), so 1e-9 is the bound the brief asks for.
    EXPECT_LT((tr.x.back() - x0).norm(), 1e-9) << "vz0 = " << l.vz0;
    for (const Vec3d& n : tr.n_syn) EXPECT_EQ(n.norm(), 0.0);  // sail off: zeros
  }
}

TEST(PropagateSail, JacobiConstantConservedOnBallisticArc) {
  SailModel m;
  const State6d x0 = LyapunovState(kLyapunov[1]);
  const double c0 = JacobiConstant<double>(m.mu, x0);
  const SailTrajectory tr =
      PropagateSail(m, SailOffSteering(), 0.0, x0, 10.0, {}, PropagatorOptions{});
  ASSERT_EQ(tr.status, PropagationStatus::kReachedFinalTime);
  double worst = 0;
  for (const State6d& x : tr.x)
    worst = std::max(worst, std::abs(JacobiConstant<double>(m.mu, x) - c0));
  // rtol 1e-12 on states of size ~1: C ~ 3 drifts by ~1e-12 over 10 TU.
  EXPECT_LT(worst, 1e-11);
}

TEST(PropagateSail, ForwardThenBackwardReturnsToStart) {
  SailModel m;
  m.a0 = 0.1;
  const ConeClockSteering steer(35.0 * kDegToRad, 20.0 * kDegToRad);
  const State6d x0 = LyapunovState(kLyapunov[1]);
  PropagatorOptions o;
  o.rtol = o.atol = 1e-13;
  const SailTrajectory f = PropagateSail(m, steer, 0.3, x0, 5.3, {}, o);
  ASSERT_EQ(f.status, PropagationStatus::kReachedFinalTime);
  const SailTrajectory b = PropagateSail(m, steer, 5.3, f.x.back(), 0.3, {}, o);
  ASSERT_EQ(b.status, PropagationStatus::kReachedFinalTime);
  EXPECT_EQ(b.t.back(), 0.3);
  // Errors are amplified along the unstable arc (REFERENCE.md: ~1e3 per period). Measured
  // round trips: 2.6e-11 at rtol 1e-12, 2.3e-12 at 1e-13, so 1e-10 has a margin of 40.
  EXPECT_LT((b.x.back() - x0).norm(), 1e-10);
  // Ballistic, 5 TU from the same state: more amplification (1.4e-9 at rtol 1e-12,
  // 1.3e-10 at 1e-13, 1.4e-11 at 1e-14, measured): rtol 1e-14 for the same bound.
  {
    PropagatorOptions t14;
    t14.rtol = t14.atol = 1e-14;
    const SailModel m0;
    const SailTrajectory f0 = PropagateSail(m0, SailOffSteering(), 0.0, x0, 5.0, {}, t14);
    const SailTrajectory b0 = PropagateSail(m0, SailOffSteering(), 5.0, f0.x.back(), 0.0, {}, t14);
    EXPECT_LT((b0.x.back() - x0).norm(), 1e-10);
  }
  // The recorded normal is the steering law's, rotated into SYN: unit length, and its
  // SSF x-component equals cos(cone).
  for (size_t i = 0; i < f.t.size(); i += 7) {
    EXPECT_NEAR(f.n_syn[i].norm(), 1.0, 1e-15);
    const Vec3d n_ssf = SunSailFrame<double>(m, f.t[i]).transpose() * f.n_syn[i];
    EXPECT_NEAR(n_ssf(0), std::cos(35.0 * kDegToRad), 1e-15);
  }
}

double BisectDense(const DenseStep& d, const std::function<double(const Eigen::VectorXd&)>& g) {
  double a = d.t_begin, b = d.t_begin + d.h;
  const bool sa = g(d.Evaluate(a)) > 0;
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    if ((g(d.Evaluate(m)) > 0) == sa)
      a = m;
    else
      b = m;
  }
  return 0.5 * (a + b);
}

TEST(PropagateSail, StopEvents) {
  SailModel m;
  PropagatorOptions o;
  // Radial fall towards the Earth from 0.05 DU: stops at 250 km altitude.
  {
    State6d x0;
    x0 << -m.mu + 0.05, 0, 0, 0, 0, 0;
    const std::vector<StopEvent> ev = {{StopEventKind::kEarthDistanceAbove, 2.0},
                                       {StopEventKind::kEarthAltitudeBelow, 250.0}};
    const SailTrajectory tr = PropagateSail(m, SailOffSteering(), 0.0, x0, 5.0, ev, o);
    ASSERT_EQ(tr.status, PropagationStatus::kEvent);
    EXPECT_EQ(tr.event_index, 1);
    const double limit = KmToDu(kEarthRadiusKm + 250.0);
    auto g = [&](const Eigen::VectorXd& x) {
      return EarthDistance<double>(m.mu, x.head<3>()) - limit;
    };
    // |dg/dt| ~ 1.3 DU/TU here, so the 1e-12 TU time tolerance means |g| < ~2e-12 DU.
    EXPECT_NEAR(g(tr.x.back()), 0.0, 5e-12);
    EXPECT_NEAR(tr.t.back(), BisectDense(tr.dense.back(), g), 1e-12);
    EXPECT_NE(tr.StopDescription().find("event"), std::string::npos);
  }
  // The vz0 = 0.30 Lyapunov orbit starts 55,700 km from the Moon's centre and moves away:
  // the distance 60,000 km is crossed (upwards: events fire in either direction).
  {
    const State6d x0 = LyapunovState(kLyapunov[1]);
    const std::vector<StopEvent> ev = {
        {StopEventKind::kMoonAltitudeBelow, 60000.0 - kMoonRadiusKm}};
    const SailTrajectory tr = PropagateSail(m, SailOffSteering(), 0.0, x0, 10.0, ev, o);
    ASSERT_EQ(tr.status, PropagationStatus::kEvent);
    const double limit = KmToDu(60000.0);
    auto g = [&](const Eigen::VectorXd& x) {
      return MoonDistance<double>(m.mu, x.head<3>()) - limit;
    };
    EXPECT_NEAR(g(tr.x.back()), 0.0, 5e-12);
    EXPECT_NEAR(tr.t.back(), BisectDense(tr.dense.back(), g), 1e-12);
  }
  // Escape: a fast radial departure crosses 1.5 DU from the Earth.
  {
    State6d x0;
    x0 << 0.2, 0, 0.1, 4.0, 0, 0.5;  // escape speed at 0.2 DU is 3.1 DU/TU
    const std::vector<StopEvent> ev = {{StopEventKind::kEarthDistanceAbove, 1.5}};
    const SailTrajectory tr = PropagateSail(m, SailOffSteering(), 0.0, x0, 10.0, ev, o);
    ASSERT_EQ(tr.status, PropagationStatus::kEvent);
    EXPECT_NEAR(EarthDistance<double>(m.mu, tr.x.back().head<3>()), 1.5, 5e-12);
  }
}

TEST(PropagateSail, JacobiChangeEqualsWorkOfSail) {
  // With a sail, C = -2U - v^2 is not conserved: dC/dt = -2 v . a_sail (Eqs. 2-5). The
  // change over the arc must equal -2 times the integral of v . a_sail, evaluated here by
  // 5-point Gauss-Legendre quadrature on the dense output of every step.
  SailModel m;
  m.a0 = 0.1;
  m.theta_s0 = 0.3;
  const ConeClockSteering steer(-35.26 * kDegToRad, 0.0);
  const State6d x0 = LyapunovState(kLyapunov[2]);
  const SailTrajectory tr = PropagateSail(m, steer, 0.0, x0, 6.0, {}, PropagatorOptions{});
  ASSERT_EQ(tr.status, PropagationStatus::kReachedFinalTime);
  const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                        0.9061798459386640};
  const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                        0.4786286704993665, 0.2369268850561891};
  double work = 0;
  for (const DenseStep& d : tr.dense) {
    const double mid = 0.5 * (d.t_begin + d.t_end), half = 0.5 * (d.t_end - d.t_begin);
    for (int q = 0; q < 5; ++q) {
      const double t = mid + half * gx[q];
      const Eigen::VectorXd x = d.Evaluate(t);
      const Vec3d a = SailAcceleration<double>(m, t, steer.NormalSsf(m, t, x0));
      work += half * gw[q] * a.dot(x.tail<3>());
    }
  }
  const double dc = JacobiConstant<double>(m.mu, tr.x.back()) - JacobiConstant<double>(m.mu, x0);
  EXPECT_GT(std::abs(dc), 1e-3);  // the sail does change C
  // Dense output error ~1e-12 and quadrature error (h^10 terms, h <= 0.3) far below: the
  // two agree to 1e-10.
  EXPECT_NEAR(dc, -2.0 * work, 1e-10);
}

// Central finite differences of PropagateSail, one column at a time.
TEST(PropagateWithStm, MatchesFiniteDifferences) {
  SailModel m;
  m.a0 = 0.1;
  m.theta_s0 = 0.7;
  const ConeClockSteering steer(-35.26 * kDegToRad, 0.0);
  const State6d x0 = LyapunovState(kLyapunov[1]);
  const double t0 = 0.2, tf = 2.0;
  PropagatorOptions o;
  o.rtol = o.atol = 1e-13;
  const StmResult s = PropagateWithStm(m, steer, t0, x0, tf, o);
  ASSERT_EQ(s.status, PropagationStatus::kReachedFinalTime);
  const SailTrajectory ref = PropagateSail(m, steer, t0, x0, tf, {}, o);
  // The augmented system integrates the same state: agreement to the tolerance.
  EXPECT_LT((s.x_final - ref.x.back()).norm(), 1e-11);
  // h = 1e-6: the x-column is strongly nonlinear (measured truncation ~1e2 h^2 there; with
  // h = 1e-5 it is 1e-5), while integration noise is ~rtol / h = 1e-7.
  const double h = 1e-6;
  Eigen::Matrix<double, 6, 6> fd;
  for (int j = 0; j < 6; ++j) {
    State6d xp = x0, xm = x0;
    xp(j) += h;
    xm(j) -= h;
    fd.col(j) = (PropagateSail(m, steer, t0, xp, tf, {}, o).x.back() -
                 PropagateSail(m, steer, t0, xm, tf, {}, o).x.back()) /
                (2 * h);
  }
  // Central differences: truncation ~1e-10 * |Phi|, integration noise rtol / h ~ 1e-7;
  // 1e-6 relative to the largest entry bounds both.
  const double scale = s.stm.cwiseAbs().maxCoeff();
  EXPECT_GT(scale, 1.0);
  EXPECT_LT((s.stm - fd).cwiseAbs().maxCoeff(), 1e-6 * scale) << s.stm << "\n\n" << fd;

  // d x(tf) / d a0 by central differences in a0.
  SailModel mp = m, mm = m;
  mp.a0 += h;
  mm.a0 -= h;
  const State6d fda = (PropagateSail(mp, steer, t0, x0, tf, {}, o).x.back() -
                       PropagateSail(mm, steer, t0, x0, tf, {}, o).x.back()) /
                      (2 * h);
  EXPECT_LT((s.dx_da0 - fda).norm(), 1e-6 * std::max(1.0, fda.norm()))
      << s.dx_da0.transpose() << "\n"
      << fda.transpose();
  EXPECT_GT(fda.norm(), 1e-3);  // the sensitivity is not trivially zero
}

TEST(PropagateWithStm, BallisticStmIsSymplecticAndBackwardInverts) {
  SailModel m;
  const State6d x0 = LyapunovState(kLyapunov[0]);
  PropagatorOptions o;
  o.rtol = o.atol = 1e-13;
  const StmResult f = PropagateWithStm(m, SailOffSteering(), 0.0, x0, 1.5, o);
  ASSERT_EQ(f.status, PropagationStatus::kReachedFinalTime);
  EXPECT_EQ(f.dx_da0.norm(), 0.0);  // sail off: no sensitivity to a0
  // Liouville: the CR3BP flow preserves volume, det(Phi) = 1 (trace of A is 0).
  EXPECT_NEAR(f.stm.determinant(), 1.0, 1e-9);
  const StmResult b = PropagateWithStm(m, SailOffSteering(), 1.5, f.x_final, 0.0, o);
  ASSERT_EQ(b.status, PropagationStatus::kReachedFinalTime);
  EXPECT_LT((b.x_final - x0).norm(), 1e-11);
  // Phi(0, T) Phi(T, 0) = I to the integration accuracy times |Phi|^2.
  const double cond = f.stm.cwiseAbs().maxCoeff() * b.stm.cwiseAbs().maxCoeff();
  EXPECT_LT((b.stm * f.stm - Eigen::Matrix<double, 6, 6>::Identity()).cwiseAbs().maxCoeff(),
            1e-10 * cond);
}

TEST(PropagateWithStm, RejectsStateDependentSteering) {
  SailModel m;
  m.a0 = 0.1;
  EXPECT_THROW(PropagateWithStm(m, LoslSteering(), 0.0, LyapunovState(kLyapunov[0]), 1.0,
                                PropagatorOptions{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
