// Solver-coupled tests of the transcription: order of accuracy against a tight DOP853
// propagation (something this code did not write), quadratic convergence of Gauss-Newton,
// the vertical Lyapunov period of REFERENCE.md, and a two-phase (sail off, sail on) arc.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/trajectory_guess.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {
namespace {

// REFERENCE.md: L2 vertical Lyapunov orbit with vz0 = 0.10.
const State6d kLyapunovX0 =
    (State6d() << 1.153069440014226, 0, 0, 0, -0.005976575784901, 0.10).finished();
constexpr double kLyapunovPeriod = 3.532526939851;

std::vector<double> Linspace(double a, double b, int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = a + (b - a) * i / (n - 1);
  t.back() = b;
  return t;
}

SailTrajectory Propagate(const SailModel& m, const SteeringLaw& law, double t0, const State6d& x0,
                         double tf, double rtol) {
  PropagatorOptions o;
  o.rtol = o.atol = rtol;
  return PropagateSail(m, law, t0, x0, tf, {}, o);
}

struct IvpResult {
  bool converged = false;
  State6d x_final;
  GaussNewtonSummary summary;
};

// Ballistic IVP x(0) = x0 over [0, tf] with `segments` equal segments, guessed from a
// propagation at rtol 1e-6.
IvpResult SolveBallisticIvp(const State6d& x0, double tf, int segments, double tolerance,
                            double guess_noise = 0.0) {
  TranscriptionSpec spec;
  PhaseSpec ph;
  ph.t = Linspace(0.0, tf, segments + 1);
  ph.control = ControlMode::kNone;
  ph.path = PathConstraintOptions::None();
  spec.phases = {ph};
  spec.point_constraints.push_back({{0, 0}, std::make_shared<FixedStateConstraint>(x0)});
  Transcription tr(spec);
  SailOffSteering off;
  const SailTrajectory guess = Propagate(spec.model, off, 0.0, x0, tf, 1e-6);
  Eigen::VectorXd X = tr.InitialGuess(DenseStateFunction(guess));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-guess_noise, guess_noise);
  for (int i = 0; i < X.size(); ++i) X[i] += U(rng);
  GaussNewtonOptions opt;
  opt.constraint_tolerance = tolerance;
  opt.max_iterations = 30;
  IvpResult r;
  r.summary = Solve(tr, opt, &X);
  r.converged = r.summary.converged();
  r.x_final = tr.state(X, 0, segments);
  return r;
}

// Final-state errors of the collocated ballistic IVP against DOP853 at rtol, for each mesh.
std::vector<double> FinalStateErrors(const State6d& x0, double tf, const std::vector<int>& ns,
                                     double rtol, std::string* table) {
  SailOffSteering off;
  SailModel m;
  const State6d ref = Propagate(m, off, 0.0, x0, tf, rtol).x.back();
  std::vector<double> err;
  for (int n : ns) {
    // Solver tolerance far below the discretisation error: only the latter is measured.
    IvpResult r = SolveBallisticIvp(x0, tf, n, 1e-13);
    EXPECT_TRUE(r.converged) << n << " segments: " << r.summary.BriefReport();
    err.push_back((r.x_final - ref).cwiseAbs().maxCoeff());
    char line[96];
    std::snprintf(line, sizeof line, "%d:%.3e ", n, err.back());
    *table += line;
  }
  return err;
}

TEST(CollocationSolve, TwelfthOrderOnLyapunovPeriod) {
  // One period of the vz0 = 0.10 Lyapunov orbit (far from both primaries: the asymptotic
  // regime starts at a few segments). Rounding, amplified ~1e3 by the orbit's instability,
  // floors the error near 1e-12 from 12 segments on, so two independent halvings are
  // measured: 3 -> 6 and 4 -> 8 (measured 11.96 and 12.8).
  std::string table;
  const std::vector<int> ns = {3, 6, 4, 8};
  const std::vector<double> e = FinalStateErrors(kLyapunovX0, kLyapunovPeriod, ns, 1e-14, &table);
  RecordProperty("final_state_error_by_segments", table);
  for (int k : {0, 2}) {
    const double order = std::log2(e[k] / e[k + 1]);
    RecordProperty("order_" + std::to_string(ns[k]) + "_" + std::to_string(ns[k + 1]),
                   std::to_string(order));
    EXPECT_GE(order, 11.0) << table;  // Lobatto IIIA, 7 stages: 12 (rounding not reached)
  }
}

TEST(CollocationSolve, OrderOnEccentricEarthArc) {
  // ~4 revolutions of an inclined eccentric orbit about the Earth: three halvings before the
  // 1e-13 floor of the rtol 1e-14 reference. Measured orders 11.2, 11.1 (8 -> 16 -> 32);
  // near the primary the error expansion is still pre-asymptotic at these step sizes (the
  // h^13 term is not yet negligible), hence the slightly lower bound than on the
  // Lyapunov arc.
  State6d x0;
  x0 << 0.3 - kMuEarthMoon, 0, 0, 0, 1.4, 0.5;
  std::string table;
  const std::vector<int> ns = {8, 16, 32};
  const std::vector<double> e = FinalStateErrors(x0, 4.0, ns, 1e-14, &table);
  RecordProperty("final_state_error_by_segments", table);
  for (size_t k = 0; k + 1 < e.size(); ++k) {
    const double order = std::log2(e[k] / e[k + 1]);
    EXPECT_GE(order, 10.8) << table;
  }
}

TEST(CollocationSolve, QuadraticConvergence) {
  // Every variable of the guess perturbed by up to 1e-4 so that several steps are taken.
  IvpResult r = SolveBallisticIvp(kLyapunovX0, kLyapunovPeriod, 40, 1e-13, 1e-4);
  ASSERT_TRUE(r.converged) << r.summary.FullReport();
  std::string table;
  const auto& it = r.summary.iterations;
  for (const IterationRecord& rec : it) {
    char line[64];
    std::snprintf(line, sizeof line, "%.2e ", rec.max_abs_residual);
    table += line;
  }
  RecordProperty("max_abs_residual_per_iteration", table);
  // Newton on a smooth square system: F(X_k+1) = O(||DX_k||^2) (Taylor: the linear part is
  // solved exactly), and the steps shrink quadratically. Because the orbit is unstable a
  // residual F needs a step ~1e3 F, so the clean test is against the step: measured
  // |F_k+1| / ||DX_k||^2 = 0.02, 0.09 (second derivatives of the defects are O(1)), and
  // ||DX_k+1|| / ||DX_k||^2 = 30, 0.5. Linear convergence would make both ratios blow up
  // like 1 / ||DX_k||. Steps ending at the rounding floor (1e-13) are excluded.
  int checked = 0;
  for (size_t k = 0; k < it.size(); ++k) {
    if (it[k].new_max_abs_residual < 1e-13) continue;
    EXPECT_EQ(it[k].alpha, 1.0);  // full Newton steps
    EXPECT_LE(it[k].new_max_abs_residual / (it[k].step_norm * it[k].step_norm), 1.0) << table;
    if (k + 1 < it.size()) {
      EXPECT_LE(it[k + 1].step_norm / (it[k].step_norm * it[k].step_norm), 300.0) << table;
    }
    ++checked;
  }
  EXPECT_GE(checked, 2) << table;
  EXPECT_LE(r.summary.num_iterations, 4) << table;
}

TEST(CollocationSolve, LyapunovPeriodFortySegments) {
  SailOffSteering off;
  SailModel m;
  const State6d ref = Propagate(m, off, 0.0, kLyapunovX0, kLyapunovPeriod, 1e-13).x.back();
  IvpResult r = SolveBallisticIvp(kLyapunovX0, kLyapunovPeriod, 40, 1e-10);
  ASSERT_TRUE(r.converged) << r.summary.FullReport();
  RecordProperty("iterations", r.summary.num_iterations);
  // The must-show requirement: 1e-8 in the final state after one period.
  RecordProperty("final_state_error", std::to_string((r.x_final - ref).cwiseAbs().maxCoeff()));
  EXPECT_LT((r.x_final - ref).cwiseAbs().maxCoeff(), 1e-8);
  // And the orbit closes (REFERENCE.md: the propagation closes to 4e-13).
  EXPECT_LT((r.x_final - kLyapunovX0).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(CollocationSolve, SailOffThenSailOnPhases) {
  SailModel m;
  m.a0 = kDefaultA0;
  m.theta_s0 = 0.3;
  const double t1 = 0.25, tf = 1.5;
  const double cone = 35.26 * kDegToRad, clock = 0.5;
  TranscriptionSpec spec;
  spec.model = m;
  PhaseSpec p0, p1;
  p0.name = "deploy";
  p0.t = Linspace(0.0, t1, 4);
  p0.control = ControlMode::kNone;
  p0.path = PathConstraintOptions::None();
  p1.name = "sail";
  p1.t = Linspace(t1, tf, 16);
  p1.control = ControlMode::kFixed;
  p1.fixed_control = [=](double) { return ConeClockToSsf(cone, clock); };
  p1.path = PathConstraintOptions::None();
  spec.phases = {p0, p1};
  spec.point_constraints.push_back({{0, 0}, std::make_shared<FixedStateConstraint>(kLyapunovX0)});
  Transcription tr(spec);
  // Reference: ballistic to t1, then the cone/clock law, both at rtol 1e-13.
  SailOffSteering off;
  ConeClockSteering law(cone, clock);
  const SailTrajectory a = Propagate(m, off, 0.0, kLyapunovX0, t1, 1e-13);
  const SailTrajectory b = Propagate(m, law, t1, a.x.back(), tf, 1e-13);
  // Guess: the ballistic arc throughout (wrong in phase 1 on purpose).
  const SailTrajectory g = Propagate(m, off, 0.0, kLyapunovX0, tf, 1e-6);
  Eigen::VectorXd X = tr.InitialGuess(DenseStateFunction(g));
  GaussNewtonOptions opt;
  opt.constraint_tolerance = 1e-12;
  GaussNewtonSummary s = Solve(tr, opt, &X);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  // Continuity across the boundary is a constraint: met to the solver tolerance.
  EXPECT_LT((tr.state(X, 0, 3) - tr.state(X, 1, 0)).cwiseAbs().maxCoeff(), 1e-12);
  // Both arcs match the propagations; discretisation error with h ~ 0.08 is ~1e-12 and the
  // tolerance 1e-12 on the defects propagates to ~1e-11 over 1.5 TU.
  EXPECT_LT((tr.state(X, 0, 3) - a.x.back()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((tr.state(X, 1, 15) - b.x.back()).cwiseAbs().maxCoeff(), 1e-10);
  // The sail acceleration matters here: the ballistic end state is far away.
  EXPECT_GT((g.x.back() - b.x.back()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(CollocationSolve, FreeControlWithPathConstraintsReproducesItsOwnControl) {
  // Underdetermined (minimum-norm Gauss-Newton) problem: free control with all path
  // constraints, initial state fixed and the final state moved 1e-4 DU away from where the
  // guess's fixed law ends. The solution's control history (u_i, udot_i) is then flown by
  // DOP853 through TabulatedSteering (lib/, an independent implementation of Eq. 31): the
  // propagated final state must land on the target.
  SailModel m;
  m.a0 = kDefaultA0;
  m.theta_s0 = 0.5;
  const double tf = 2.0;
  const Vec3d n0 = ConeClockToSsf(35.26 * kDegToRad, 1.2);
  ConeClockSteering law(35.26 * kDegToRad, 1.2);
  const SailTrajectory g = Propagate(m, law, 0.0, kLyapunovX0, tf, 1e-10);
  State6d target = g.x.back();
  target(0) += 1e-4;
  target(2) -= 1e-4;
  TranscriptionSpec spec;
  spec.model = m;
  PhaseSpec ph;
  ph.t = Linspace(0.0, tf, 49);
  ph.control = ControlMode::kFree;  // default path options: all 8 constraints
  spec.phases = {ph};
  spec.point_constraints.push_back({{0, 0}, std::make_shared<FixedStateConstraint>(kLyapunovX0)});
  spec.point_constraints.push_back({{0, -1}, std::make_shared<FixedStateConstraint>(target)});
  Transcription tr(spec);
  ASSERT_EQ(tr.NumSlacks(0), 4);
  // A slowly turning guess control (udot != 0 keeps |udot| differentiable).
  Eigen::VectorXd X = tr.InitialGuess(
      DenseStateFunction(g), [&](double t) { return Vec3d(n0 + Vec3d(0.0, 0.01 * t, 0.0)); });
  GaussNewtonOptions opt;
  opt.constraint_tolerance = 1e-12;
  const GaussNewtonSummary s = Solve(tr, opt, &X);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_LT(tr.NumConstraints(), tr.NumVariables());
  std::vector<double> t;
  std::vector<Vec3d> u, udot;
  for (int i = 0; i < tr.NumNodes(0); ++i) {
    t.push_back(tr.time(0, i));
    u.push_back(tr.control(X, 0, i));
    if (i + 1 == tr.NumNodes(0)) break;        // u_n has no path constraints (Eq. 50 count)
    EXPECT_NEAR(u.back().norm(), 1.0, 1e-12);  // Eq. 39 holds (tolerance 1e-12)
    EXPECT_GE(u.back()(0), -1e-12);            // Eq. 38 through its slack
    udot.push_back(tr.control_rate(X, 0, i));
  }
  TabulatedSteering table(t, u, udot);
  // Segment by segment: udot jumps at the nodes, and DOP853 steps must not straddle a kink.
  State6d flown = kLyapunovX0;
  for (size_t i = 0; i + 1 < t.size(); ++i)
    flown = Propagate(m, table, t[i], flown, t[i + 1], 1e-13).x.back();
  // Measured discretisation error of the flown control: 1.9e-6 with 12 segments, 1.3e-9
  // with 24 (ratio 2^10.5), below 1e-11 with 48; the defects are met to 1e-12.
  RecordProperty("flown_error",
                 std::to_string((flown - target).cwiseAbs().maxCoeff() * 1e12) + "e-12");
  EXPECT_LT((flown - target).cwiseAbs().maxCoeff(), 1e-10) << (flown - target).transpose() << "\n"
                                                           << s.BriefReport();
}

}  // namespace
}  // namespace sailtraj
