// The NLP solver (solver/nlp_solver.h) on Hock & Schittkowski problem 71, whose optimum is
// published (f* = 17.0140173, x* = (1, 4.7429994, 3.8211503, 1.3794082)): bounds, one
// inequality and one equality constraint, a non-convex objective. Both Hessian modes must
// find it; the exact mode's finite differences are compared with the closed-form Hessian.
#include "sailtraj/solver/nlp_solver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/hs71.h"
#include "support/test_systems.h"

namespace sailtraj {
namespace {

using testing::FunctionSystem;
using testing::Hs71Bounds;
using testing::Hs71Constraints;
using testing::Hs71Objective;

TEST(NlpSolver, FindsTheHs71OptimumWithEitherHessian) {
  const FunctionSystem g = Hs71Constraints();
  const Hs71Objective f;
  for (NlpHessian h : {NlpHessian::kLimitedMemory, NlpHessian::kExact}) {
    NlpOptions o;
    o.hessian = h;
    Eigen::VectorXd x(4);
    x << 1, 5, 5, 1;
    const NlpSummary s = SolveNlp(g, f, Hs71Bounds(), o, &x);
    ASSERT_TRUE(s.converged) << ToString(h) << ": " << s.ToString();
    // The published optimum to its 7-8 printed digits.
    EXPECT_NEAR(s.objective, 17.0140173, 1e-6) << ToString(h);
    EXPECT_NEAR(x[0], 1.0, 1e-6);
    EXPECT_NEAR(x[1], 4.7429994, 1e-6);
    EXPECT_NEAR(x[2], 3.8211503, 1e-6);
    EXPECT_NEAR(x[3], 1.3794082, 1e-6);
    EXPECT_LE(s.constraint_violation, o.constraint_tolerance);
    EXPECT_LE(s.dual_infeasibility, o.dual_tolerance);
    EXPECT_GT(s.iterations, 0);
    EXPECT_GT(s.jacobian_evaluations, 0);
    if (h == NlpHessian::kExact) {
      EXPECT_GT(s.hessian_evaluations, 0);
      // The test problem has no second derivatives of its own: differences, one column per
      // colour of the dense 4 x 4 Hessian.
      EXPECT_EQ(s.hessian_method, "differences");
      EXPECT_EQ(s.hessian_colours, 4);
      // HS71's optimum is a strict local minimum: no inertia correction at the last step.
      EXPECT_TRUE(s.second_order_certified) << s.ToString();
    } else {
      EXPECT_EQ(s.hessian_evaluations, 0);
      EXPECT_EQ(s.hessian_method, "limited-memory");
      EXPECT_FALSE(s.second_order_certified);  // L-BFGS says nothing about the curvature
    }
  }
}

// The exact mode converges quadratically near the optimum: fewer iterations than L-BFGS.
TEST(NlpSolver, ExactHessianTakesFewerIterations) {
  const FunctionSystem g = Hs71Constraints();
  const Hs71Objective f;
  int its[2];
  for (int k = 0; k < 2; ++k) {
    NlpOptions o;
    o.hessian = k ? NlpHessian::kExact : NlpHessian::kLimitedMemory;
    Eigen::VectorXd x(4);
    x << 1, 5, 5, 1;
    its[k] = SolveNlp(g, f, Hs71Bounds(), o, &x).iterations;
  }
  EXPECT_LT(its[1], its[0]);
}

// The multipliers out and in (D160). Out: IPOPT's own HS71 example prints lambda =
// (-0.5522937, 0.1614686) and z_L[0] = 1.087871 (the other bounds inactive) at the optimum.
// In: re-solved from its own optimum and multipliers, IPOPT starts at a KKT point (the warm
// start moves x and z by 1e-9, complementarity ~1e-9 against the tolerance 1e-8), so a few
// Newton steps at most finish it; from the same point without multipliers IPOPT has to
// estimate them and recentre on the barrier, which takes more iterations.
TEST(NlpSolver, ReturnsAndWarmStartsFromTheMultipliers) {
  const FunctionSystem g = Hs71Constraints();
  const Hs71Objective f;
  NlpOptions o;
  o.hessian = NlpHessian::kExact;
  Eigen::VectorXd x(4);
  x << 1, 5, 5, 1;
  NlpMultipliers mult;
  const NlpSummary first = SolveNlp(g, f, Hs71Bounds(), o, &x, &mult);
  ASSERT_TRUE(first.converged) << first.ToString();
  ASSERT_EQ(mult.constraints.size(), 2);
  ASSERT_EQ(mult.lower.size(), 4);
  ASSERT_EQ(mult.upper.size(), 4);
  EXPECT_NEAR(mult.constraints[0], -0.5522937, 1e-6);
  EXPECT_NEAR(mult.constraints[1], 0.1614686, 1e-6);
  EXPECT_NEAR(mult.lower[0], 1.087871, 1e-6);
  for (int i = 1; i < 4; ++i) EXPECT_LT(mult.lower[i], 1e-6) << i;
  for (int i = 0; i < 4; ++i) EXPECT_LT(mult.upper[i], 1e-6) << i;

  const Eigen::VectorXd optimum = x;
  NlpOptions warm = o;
  warm.initial_barrier = 1e-9;
  Eigen::VectorXd xw = optimum;
  NlpMultipliers mw = mult;
  const NlpSummary ws = SolveNlp(g, f, Hs71Bounds(), warm, &xw, &mw);
  ASSERT_TRUE(ws.converged) << ws.ToString();
  EXPECT_LE(ws.iterations, 5) << ws.ToString();
  EXPECT_NEAR(ws.objective, 17.0140173, 1e-6);
  EXPECT_LE((xw - optimum).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_NEAR(mw.constraints[0], mult.constraints[0], 1e-6);

  Eigen::VectorXd xc = optimum;
  NlpMultipliers none;  // empty: the cold start, multipliers out only
  const NlpSummary cs = SolveNlp(g, f, Hs71Bounds(), warm, &xc, &none);
  ASSERT_TRUE(cs.converged) << cs.ToString();
  EXPECT_GT(cs.iterations, ws.iterations) << cs.ToString();
  std::printf("HS71 from its optimum: %d iterations with its multipliers, %d without\n",
              ws.iterations, cs.iterations);
  EXPECT_EQ(none.constraints.size(), 2);

  // Without multipliers the overloads are one solve: the same iterates, bit for bit.
  Eigen::VectorXd a(4), b(4);
  a << 1, 5, 5, 1;
  b = a;
  NlpMultipliers out;
  const NlpSummary sa = SolveNlp(g, f, Hs71Bounds(), o, &a);
  const NlpSummary sb = SolveNlp(g, f, Hs71Bounds(), o, &b, &out);
  EXPECT_EQ(sa.iterations, sb.iterations);
  EXPECT_EQ(a, b);

  // Multipliers of the wrong size are invalid input, naming the member.
  NlpMultipliers bad = mult;
  bad.lower.resize(3);
  Eigen::VectorXd xb = optimum;
  const NlpSummary sbad = SolveNlp(g, f, Hs71Bounds(), o, &xb, &bad);
  EXPECT_FALSE(sbad.converged);
  EXPECT_NE(sbad.termination.find("NlpMultipliers: lower has 3 entries, not 4"), std::string::npos)
      << sbad.termination;
  EXPECT_EQ(xb, optimum);
}

TEST(NlpSolver, ReportsWhatStoppedIt) {
  const FunctionSystem g = Hs71Constraints();
  const Hs71Objective f;
  Eigen::VectorXd x(4);
  x << 1, 5, 5, 1;
  NlpOptions o;
  o.max_iterations = 2;
  NlpSummary s = SolveNlp(g, f, Hs71Bounds(), o, &x);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.termination, "iteration limit");
  // The callback stops it.
  x << 1, 5, 5, 1;
  o.max_iterations = 100;
  int calls = 0;
  o.progress = [&](const NlpIterate&) { return ++calls < 3; };
  s = SolveNlp(g, f, Hs71Bounds(), o, &x);
  EXPECT_FALSE(s.converged);
  EXPECT_EQ(s.termination, "aborted");
  EXPECT_EQ(calls, 3);
}

TEST(NlpSolver, RejectsBadInputNamingTheField) {
  const FunctionSystem g = Hs71Constraints();
  const Hs71Objective f;
  Eigen::VectorXd x(4);
  x << 1, 5, 5, 1;
  const Eigen::VectorXd x0 = x;
  NlpOptions o;
  o.tolerance = -1;
  NlpSummary s = SolveNlp(g, f, Hs71Bounds(), o, &x);
  EXPECT_FALSE(s.converged);
  EXPECT_NE(s.termination.find("tolerance -1"), std::string::npos) << s.termination;
  EXPECT_EQ(x, x0);
  NlpBounds b = Hs71Bounds();
  b.x_lower = Eigen::VectorXd::Zero(3);
  s = SolveNlp(g, f, b, NlpOptions(), &x);
  EXPECT_NE(s.termination.find("x_lower has 3 entries, not 4"), std::string::npos) << s.termination;
  Eigen::VectorXd short_x(3);
  s = SolveNlp(g, f, Hs71Bounds(), NlpOptions(), &short_x);
  EXPECT_NE(s.termination.find("3 entries, not 4"), std::string::npos) << s.termination;
}

TEST(NlpSolver, HessianModeStringsRoundTrip) {
  for (NlpHessian h : {NlpHessian::kLimitedMemory, NlpHessian::kExact, NlpHessian::kDifferences}) {
    NlpHessian back;
    ASSERT_TRUE(FromString(ToString(h), &back));
    EXPECT_EQ(back, h);
  }
  NlpHessian h;
  EXPECT_FALSE(FromString("bfgs", &h));
}

}  // namespace
}  // namespace sailtraj
