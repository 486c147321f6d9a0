// Tests of mesh/ode_multipliers.h: the multipliers of an optimum moved to a bisected mesh are
// close to the finer mesh's own, by the scaling rules of the header (defects unscaled, node
// rows by the node's share of the span), and IPOPT warm-started from them converges in fewer
// iterations to the same optimum (D160).
#include "sailtraj/mesh/ode_multipliers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "support/ode_test_problems.h"

namespace sailtraj {
namespace {

std::vector<double> Uniform(int segments) {
  std::vector<double> s;
  for (int i = 0; i <= segments; ++i) s.push_back(static_cast<double>(i) / segments);
  return s;
}

struct Solved {
  Eigen::VectorXd x;
  NlpMultipliers multipliers;
  NlpSummary summary;
};

// Bryson & Ho's maximum radius on `oc` from `x` (and `start` multipliers when not empty).
Solved Solve(const OdeCollocation& oc, Eigen::VectorXd x, NlpMultipliers start = {},
             double barrier = 0.1) {
  const OdeObjective f = test::MaxRadius::Objective(oc);
  NlpOptions o;
  o.hessian = NlpHessian::kExact;
  o.initial_barrier = barrier;
  Solved s;
  s.multipliers = std::move(start);
  s.summary = SolveNlp(oc, f, NlpBounds(), o, &x, &s.multipliers);
  s.x = x;
  return s;
}

// max |a - b| over rows [from, from + count) relative to max |b| there.
double RelativeGap(const Eigen::VectorXd& a, const Eigen::VectorXd& b, int from, int count) {
  return (a.segment(from, count) - b.segment(from, count)).lpNorm<Eigen::Infinity>() /
         b.segment(from, count).lpNorm<Eigen::Infinity>();
}

TEST(OdeMultipliers, MovedToABisectedMeshTheyMatchItsOwn) {
  const OdeCollocation coarse(test::MaxRadius::Spec(Uniform(20)));
  const OdeCollocation fine(test::MaxRadius::Spec(Uniform(40)));
  const Solved a = Solve(coarse, test::MaxRadius::Guess(coarse));
  ASSERT_TRUE(a.summary.converged) << a.summary.ToString();
  const Eigen::VectorXd x_fine =
      fine.InitialGuess([&](double t) { return coarse.StateAt(a.x, t); },
                        [&](double t) { return coarse.ControlAt(a.x, t); });
  const Solved b = Solve(fine, x_fine);
  ASSERT_TRUE(b.summary.converged) << b.summary.ToString();

  const NlpMultipliers moved = TransferMultipliers(coarse, a.multipliers, fine);
  ASSERT_EQ(moved.constraints.size(), fine.NumConstraints());
  ASSERT_EQ(moved.lower.size(), fine.NumVariables());
  const int defects = fine.PathRow(0, 0), path = fine.NumNodes(), bc = 6;
  const double gap_defect = RelativeGap(moved.constraints, b.multipliers.constraints, 0, defects);
  const double gap_path =
      RelativeGap(moved.constraints, b.multipliers.constraints, fine.PathRow(0, 0), path);
  const double gap_bc =
      RelativeGap(moved.constraints, b.multipliers.constraints, fine.BoundaryRow(0), bc);
  // The wrong rules for comparison: defects halved with the segment, node rows not scaled.
  Eigen::VectorXd halved = moved.constraints;
  halved.head(defects) *= 0.5;
  halved.segment(fine.PathRow(0, 0), path) *= 2.0;
  const double gap_defect_halved = RelativeGap(halved, b.multipliers.constraints, 0, defects);
  const double gap_path_unscaled =
      RelativeGap(halved, b.multipliers.constraints, fine.PathRow(0, 0), path);
  std::printf(
      "moved 20 -> 40 against the 40-segment optimum's own: defects %.2e (halved %.2e), path "
      "%.2e (unscaled %.2e), boundary %.2e\n",
      gap_defect, gap_defect_halved, gap_path, gap_path_unscaled, gap_bc);
  const double path_scale =
      b.multipliers.constraints.segment(fine.PathRow(0, 0), path).lpNorm<Eigen::Infinity>();
  const double defect_scale = b.multipliers.constraints.head(defects).lpNorm<Eigen::Infinity>();
  std::printf("max |path multiplier| %.2e, max |defect multiplier| %.2e\n", path_scale,
              defect_scale);
  // The multipliers are smooth functions of t sampled at h = 1/20 and 1/40: the linear
  // interpolation's error is O(h^2) of their variation, and both meshes' optima differ by the
  // discretisation (r(tf) to ~1e-6). A few per cent; the wrong scalings are off by ~50-100 %.
  EXPECT_LT(gap_defect, 0.05);
  EXPECT_LT(gap_bc, 0.01);
  EXPECT_GT(gap_defect_halved, 0.4);
  // |u| = 1's multipliers are nearly zero here (f uses u / |u|: scaling one node's u changes
  // only the interpolated directions between nodes), so their relative gap says nothing; the
  // node rule is checked on a bound below. Nearly zero on both sides:
  EXPECT_LT(path_scale, 1e-4 * defect_scale);
  EXPECT_LT((moved.constraints - b.multipliers.constraints)
                .segment(fine.PathRow(0, 0), path)
                .lpNorm<Eigen::Infinity>(),
            1e-3 * defect_scale);
  (void)gap_path, (void)gap_path_unscaled;

  // Warm-started from the point and the moved multipliers with a small barrier, IPOPT converges
  // to the fine mesh's optimum in fewer iterations than from the point alone.
  const Solved warm = Solve(fine, x_fine, moved, 1e-6);
  const Solved cold = Solve(fine, x_fine, {}, 1e-6);
  ASSERT_TRUE(warm.summary.converged) << warm.summary.ToString();
  ASSERT_TRUE(cold.summary.converged) << cold.summary.ToString();
  std::printf(
      "40 segments from the 20-segment optimum: %d iterations with its multipliers, %d "
      "without (%d with IPOPT's default barrier)\n",
      warm.summary.iterations, cold.summary.iterations, b.summary.iterations);
  EXPECT_LT(warm.summary.iterations, cold.summary.iterations);
  EXPECT_LT(warm.summary.iterations, b.summary.iterations);
  // One NLP, two KKT points to IPOPT's 1e-8: the same r(tf) well within 1e-8.
  EXPECT_NEAR(warm.summary.objective, b.summary.objective, 1e-8);
}

// Rest to rest over distance 1 in t = 1 at minimum energy (1/2 int u^2), x'' = u, |u| <= 5:
// unbounded, u = 6 - 12 t; the bound is active near both ends, with a smooth bound multiplier
// (the density -lambda_v - u at a node's share of the span) that vanishes at the junctions.
OdeCollocation BoundedEnergySpec(int segments) {
  OdeCollocationSpec s;
  s.num_states = 2;
  s.num_controls = 1;
  s.node_fractions = Uniform(segments);
  s.SetDynamics([](const auto&, const auto* x, const auto* u, auto* f) {
    f[0] = x[1];
    f[1] = u[0];
  });
  s.boundary_conditions.push_back(OdeBoundaryCondition::Of(
      4, [](const auto&, const auto* x0, const auto&, const auto* xf, auto* c) {
        c[0] = x0[0];
        c[1] = x0[1];
        c[2] = xf[0] - 1.0;
        c[3] = xf[1];
      }));
  return OdeCollocation(std::move(s));
}

Solved SolveBounded(const OdeCollocation& oc, Eigen::VectorXd x, NlpMultipliers start = {},
                    double barrier = 0.1) {
  const OdeObjective f = OdeObjective::Of(
      oc, nullptr, [](const auto&, const auto*, const auto* u) { return 0.5 * u[0] * u[0]; });
  NlpBounds bounds;
  bounds.x_lower = Eigen::VectorXd::Constant(oc.NumVariables(), -1e20);
  bounds.x_upper = Eigen::VectorXd::Constant(oc.NumVariables(), 1e20);
  for (int i = 0; i < oc.NumNodes(); ++i) {
    bounds.x_lower[oc.ControlIndex(i)] = -5.0;
    bounds.x_upper[oc.ControlIndex(i)] = 5.0;
  }
  NlpOptions o;
  o.hessian = NlpHessian::kExact;
  o.initial_barrier = barrier;
  o.tolerance = 1e-10;
  Solved s;
  s.multipliers = std::move(start);
  s.summary = SolveNlp(oc, f, bounds, o, &x, &s.multipliers);
  s.x = x;
  return s;
}

TEST(OdeMultipliers, BoundMultipliersScaleWithTheNodesShare) {
  const OdeCollocation coarse = BoundedEnergySpec(20), fine = BoundedEnergySpec(40);
  const Eigen::VectorXd guess0 =
      coarse.InitialGuess([](double t) { return Eigen::Vector2d(t, 0.0).eval(); },
                          [](double) { return Eigen::VectorXd::Zero(1).eval(); });
  const Solved a = SolveBounded(coarse, guess0);
  ASSERT_TRUE(a.summary.converged) << a.summary.ToString();
  const Eigen::VectorXd x_fine =
      fine.InitialGuess([&](double t) { return coarse.StateAt(a.x, t); },
                        [&](double t) { return coarse.ControlAt(a.x, t); });
  const Solved b = SolveBounded(fine, x_fine);
  ASSERT_TRUE(b.summary.converged) << b.summary.ToString();
  const NlpMultipliers moved = TransferMultipliers(coarse, a.multipliers, fine);
  // The nodes' control bound multipliers, upper (near t = 0) and lower (near t = 1).
  Eigen::VectorXd own(2 * fine.NumNodes()), ours(2 * fine.NumNodes());
  for (int j = 0; j < fine.NumNodes(); ++j) {
    const int c = fine.ControlIndex(j);
    own[2 * j] = b.multipliers.upper[c], own[2 * j + 1] = b.multipliers.lower[c];
    ours[2 * j] = moved.upper[c], ours[2 * j + 1] = moved.lower[c];
  }
  const double scale = own.lpNorm<Eigen::Infinity>();
  const double gap = (ours - own).lpNorm<Eigen::Infinity>() / scale;
  const double gap_unscaled = (2.0 * ours - own).lpNorm<Eigen::Infinity>() / scale;
  std::printf(
      "bound multipliers moved 20 -> 40: max %.3e, gap %.2e (not scaled by the node "
      "share: %.2e)\n",
      scale, gap, gap_unscaled);
  ASSERT_GT(scale, 1e-3);  // the bound is active with a multiplier of its own
  // Linear interpolation of a smooth density with a kink at the junctions (where it starts
  // from 0): an error of a fraction of one coarse segment's variation, ~1/10 of the peak.
  EXPECT_LT(gap, 0.15);
  EXPECT_GT(gap_unscaled, 0.5);
  // And from them IPOPT needs fewer iterations than from the point alone, to the same optimum.
  const Solved warm = SolveBounded(fine, x_fine, moved, 1e-8);
  const Solved cold = SolveBounded(fine, x_fine, {}, 1e-8);
  ASSERT_TRUE(warm.summary.converged) << warm.summary.ToString();
  ASSERT_TRUE(cold.summary.converged) << cold.summary.ToString();
  std::printf("40 segments: %d iterations with the moved multipliers, %d without\n",
              warm.summary.iterations, cold.summary.iterations);
  EXPECT_LT(warm.summary.iterations, cold.summary.iterations);
  EXPECT_NEAR(warm.summary.objective, cold.summary.objective, 1e-8);
}

TEST(OdeMultipliers, RejectsAnotherProblemsMesh) {
  const OdeCollocation a(test::MaxRadius::Spec(Uniform(4)));
  OdeCollocationSpec s = test::MaxRadius::Spec(Uniform(8));
  s.path_constraints.clear();
  const OdeCollocation b(std::move(s));
  NlpMultipliers m;
  m.constraints = Eigen::VectorXd::Zero(a.NumConstraints());
  m.lower = m.upper = Eigen::VectorXd::Zero(a.NumVariables());
  EXPECT_THROW(TransferMultipliers(a, m, b), std::invalid_argument);
  m.lower.resize(1);
  EXPECT_THROW(TransferMultipliers(a, m, a), std::invalid_argument);
  EXPECT_TRUE(TransferMultipliers(a, NlpMultipliers(), b).empty());
}

}  // namespace
}  // namespace sailtraj
