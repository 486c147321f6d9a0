// Tests of scenarios/polesitter/pole_sitter_optimizer.h: the direct method of Ceriotti & McInnes
// (2011), Sec. II.B-C, on the GL7 transcription with IPOPT, from the inverse-method guess, and
// its independent check by DOP853. The tables of the paper (the continuation, the meshes) are
// measured by bench/pole_sitter_tables.py, not here.
#include "sailtraj/scenarios/polesitter/pole_sitter_optimizer.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

namespace sailtraj {
namespace {

PoleSitterResult Solve(PoleSitterOptions o) {
  const PoleSitterResult r = OptimizePoleSitter(o);
  std::printf("beta0 %.2f d_max %.3f %s: %s\n", o.beta0, o.d_max,
              o.guess == PoleSitterGuessShape::kFlat ? "flat" : "tilted", r.ToString().c_str());
  if (!r.summary.converged) std::printf("%s\n", r.summary.ToString().c_str());
  return r;
}

TEST(PoleSitterOptimizer, RejectsInvalidOptions) {
  PoleSitterOptions o;
  o.segments = 1;
  EXPECT_THROW(OptimizePoleSitter(o), std::invalid_argument);
  o = PoleSitterOptions();
  o.d_max = 0.001;  // below d_min
  EXPECT_THROW(OptimizePoleSitter(o), std::invalid_argument);
}

// Table 2's nearly flat row: beta0 = 0.05, d_max = 0.012 AU, paper m_f = 878.01 kg. The flat
// orbit at 0.012 AU is feasible and the inverse method gives it 878.005 kg (D76); the optimum
// may only be as good or better.
// The hyper-dual Hessian of the transcription's Lagrangian (D122) against central differences of
// its complex-step Jacobian, J(X)^T lambda, at a point near the Table 2 orbits with random
// multipliers. Differences with h = 1e-6 relative err by ~1e-7 of the largest entry here (the
// dynamics' second derivatives near the Earth reach 1e4), far below a wrong term's O(1).
TEST(PoleSitterOptimizer, ExactHessianMatchesDifferencesOfTheJacobian) {
  PoleSitterOptions o;
  o.segments = 4;
  const std::shared_ptr<const OdeCollocation> oc = PoleSitterTranscription(o);
  ASSERT_NE(oc->LagrangianHessianPattern(), nullptr);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double mu = PoleSitterModel(o).mu;
  Eigen::VectorXd X(oc->NumVariables()), lambda(oc->NumConstraints());
  for (int i = 0; i < X.size(); ++i) X[i] = 0.01 * U(rng);
  for (int i = 0; i < oc->NumNodes(); ++i) {
    X[oc->StateIndex(i)] += 1.0 - mu;   // near the Earth
    X[oc->StateIndex(i) + 2] += 0.015;  // above its pole
    X[oc->StateIndex(i) + 6] = 0.9;     // mass
    for (int k = 0; k < 7; ++k) X[oc->ControlIndex(i) + k] += 0.5;
  }
  for (int s = 0; s < oc->NumSegments(); ++s)
    for (int k = 0; k < 2; ++k) {
      X[oc->InternalStateIndex(s, k)] += 1.0 - mu;
      X[oc->InternalStateIndex(s, k) + 2] += 0.015;
      X[oc->InternalStateIndex(s, k) + 6] = 0.9;
    }
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = U(rng);
  SparseMatrixd H = *oc->LagrangianHessianPattern();
  ASSERT_TRUE(oc->EvaluateLagrangianHessian(X, lambda, &H));
  const Eigen::MatrixXd L(H);
  Eigen::MatrixXd exact = L + L.transpose();
  exact.diagonal() = L.diagonal();
  SparseMatrixd J = oc->JacobianPattern();
  auto gradient = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd F;
    EXPECT_TRUE(oc->EvaluateJacobian(x, &F, &J));
    return Eigen::VectorXd(J.transpose() * lambda);
  };
  Eigen::MatrixXd reference(X.size(), X.size());
  for (int j = 0; j < X.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(X[j]));
    Eigen::VectorXd Xp = X, Xm = X;
    Xp[j] += h;
    Xm[j] -= h;
    reference.col(j) = (gradient(Xp) - gradient(Xm)) / (2 * h);
  }
  const double scale = reference.cwiseAbs().maxCoeff();
  std::printf("pole-sitter Hessian: max |H| %.3e, max |exact - differences| %.3e\n", scale,
              (exact - reference).cwiseAbs().maxCoeff());
  EXPECT_LT((exact - reference).cwiseAbs().maxCoeff(), 1e-6 * scale);
}

// With the exact Hessian (D122) the Table 2 rows no longer need the continuation in d_max: each
// converges from the flat inverse-method guess when IPOPT's filter keeps the trial points near
// the feasible region (theta_max_fact 1e-2; with 1e4 the 0.018 AU row diverges to 722 kg). The
// masses are the paper's (904.45, 900.39, 892.81 kg) and the continuation's to 1 g.
TEST(PoleSitterOptimizer, Table2RowsConvergeFromTheFlatGuessWithoutContinuation) {
  const std::vector<std::pair<double, double>> rows = {
      {0.014, 892.815}, {0.016, 900.386}, {0.018, 904.452}};
  for (const auto& [d_max, mass_kg] : rows) {
    PoleSitterOptions o;
    o.beta0 = 0.05;
    o.d_max = d_max;
    o.max_infeasibility_factor = 1e-2;
    const PoleSitterResult r = Solve(o);
    ASSERT_TRUE(r.summary.converged) << "d_max " << d_max << ": " << r.summary.ToString();
    EXPECT_EQ(r.summary.hessian_method, "analytic");
    EXPECT_LE(r.summary.kkt_error, 1e-8);
    EXPECT_NEAR(r.final_mass_kg, mass_kg, 1e-3) << "d_max " << d_max;
    EXPECT_LE(r.max_d, d_max + 1e-9);
  }
}

TEST(PoleSitterOptimizer, NearlyFlatTable2RowConvergesAndVerifies) {
  PoleSitterOptions o;
  o.beta0 = 0.05;
  o.d_max = 0.012;
  o.segments = 20;
  const PoleSitterResult r = Solve(o);
  ASSERT_TRUE(r.summary.converged) << r.summary.ToString();
  // No inertia correction at the last step: a strict local maximum of m(tf) (D124). (From
  // the flat guess at 0.014-0.018 AU the same optima are reached by a regularised last step,
  // which certifies nothing.)
  EXPECT_TRUE(r.summary.second_order_certified) << r.summary.ToString();
  EXPECT_LE(r.summary.constraint_violation, 1e-9);
  EXPECT_LE(r.max_d, 0.012 + 1e-9);
  EXPECT_GT(r.min_d, 0.0);

  const PoleSitterVerification v = VerifyPoleSitter(r);
  std::printf("%s\n", v.ToString().c_str());
  ASSERT_TRUE(v.propagated);
  // Restarted at every node, DOP853 at 1e-12 reproduces the order-12 segments (measured 5e-16
  // AU, 9e-16 m0), and over the whole year from x(0) to 2e-10 AU.
  EXPECT_LT(v.max_segment_position, 1e-9);
  EXPECT_LT(v.max_segment_mass, 1e-9);
  EXPECT_LT(v.open_loop_position, 1e-7);
  EXPECT_LT(v.max_unit_error, 1e-9);
  EXPECT_GE(v.min_cone_deg, 0.0);
  EXPECT_LE(v.max_cone_deg, 90.0);
  // The axis and d_max hold at the nodes only: between them the propagated path leaves the axis
  // by up to 4.2e-6 AU (630 km, 0.035 % of d) at 20 segments (D83).
  EXPECT_LT(v.max_axis_error, 1e-5);
  EXPECT_LE(v.max_d, 0.012 + 1e-5);

  // The mass. With the thrust as magnitude s and direction (D85) the transcription burns
  // exactly -|T| / v_e between the nodes too, so its m(tf) is the re-propagated one up to the
  // segments' mismatch (1e-15 m0 each). The physical mass beats the inverse method's guess
  // (whose Euler mass is 0.003 kg low, D78) and matches Table 2's 878.01 kg (printed to
  // 0.01 kg).
  const double physical_kg = v.norm_mass_final * o.m0_kg;
  EXPECT_NEAR(r.final_mass_kg, physical_kg, 1e-4);
  EXPECT_GE(physical_kg, r.guess_final_mass_kg - 0.003);
  EXPECT_NEAR(physical_kg, 878.01, 0.01);
  // Table 2's peak thrust, 133 mN (printed to 1 mN).
  EXPECT_NEAR(r.peak_thrust_mN, 133.0, 1.5);
}

}  // namespace
}  // namespace sailtraj
