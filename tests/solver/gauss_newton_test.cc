// Tests of solver/gauss_newton.h: the step is the pseudo-inverse solution on linear systems,
// convergence is quadratic, every backend reaches the same point, and failures (singular,
// non-finite, no solution, bad options) are reported in the Summary, never as a solution.
#include "sailtraj/solver/gauss_newton.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "support/test_systems.h"

namespace sailtraj {
namespace {

using testing::DensePattern;
using testing::FunctionSystem;
using testing::MakeChainSystem;
using testing::MakeLinearSystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::MatrixXd RandomSparseMatrix(int rows, int cols, double fill, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::bernoulli_distribution present(fill);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, cols);
  for (int i = 0; i < rows; ++i) {
    a(i, i) = 2.0 + u(rng);  // full row rank
    for (int j = 0; j < cols; ++j) {
      if (j != i && present(rng)) a(i, j) = u(rng);
    }
  }
  return a;
}

// A full-row-rank 12 x 20 linear system A x = b, a start x0 and the minimum-norm correction
// x0 + pinv(A) (b - A x0) that one Gauss-Newton step reaches (Eq. 54).
struct LinearCase {
  Eigen::MatrixXd a;
  Eigen::VectorXd b, x0, expected;
};
LinearCase MakeLinearCase(unsigned seed, double b_first, double b_last, double x_first,
                          double x_last) {
  LinearCase c;
  c.a = RandomSparseMatrix(12, 20, 0.3, seed);
  c.b = Eigen::VectorXd::LinSpaced(12, b_first, b_last);
  c.x0 = Eigen::VectorXd::LinSpaced(20, x_first, x_last);
  c.expected = c.x0 + c.a.completeOrthogonalDecomposition().solve(c.b - c.a * c.x0);
  return c;
}

// Three spheres |x - c_k|^2 = r_k^2 through the point (1, 2, 3): a square system whose
// Jacobian 2 (x - c_k)^T is regular at the root.
FunctionSystem MakeSpheresSystem() {
  Eigen::Matrix3d centers;
  centers << 0, 0, 0, 3, 0, 1, 0, 4, -1;
  const Eigen::Vector3d root(1, 2, 3);
  Eigen::Vector3d radius2;
  for (int k = 0; k < 3; ++k) radius2[k] = (root - centers.row(k).transpose()).squaredNorm();
  return FunctionSystem(
      DensePattern(3, 3),
      [centers, radius2](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        for (int k = 0; k < 3; ++k) {
          (*f)[k] = (x - centers.row(k).transpose()).squaredNorm() - radius2[k];
        }
        return true;
      },
      [centers](const Eigen::VectorXd& x, Eigen::MatrixXd* j) {
        for (int k = 0; k < 3; ++k) j->row(k) = 2.0 * (x - centers.row(k).transpose()).transpose();
      });
}

// Rosenbrock as a square system: F = [10 (x1 - x0^2), 1 - x0], root (1, 1).
FunctionSystem MakeRosenbrockSystem() {
  return FunctionSystem(
      DensePattern(2, 2),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = 10.0 * (x[1] - x[0] * x[0]);
        (*f)[1] = 1.0 - x[0];
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* j) { *j << -20.0 * x[0], 10.0, -1.0, 0.0; });
}

// F = atan(x): Newton overshoots for |x| > 1.39; from x = 100 no step length in [0.1, 1]
// decreases |F|, so only the paper's small step makes progress.
FunctionSystem MakeAtanSystem() {
  return FunctionSystem(
      DensePattern(1, 1),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = std::atan(x[0]);
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* j) { (*j)(0, 0) = 1.0 / (1.0 + x[0] * x[0]); });
}

// F = x^2 + 1 >= 1: no root; the least-squares minimum is x = 0 with |F| = 1.
FunctionSystem MakeNoRootSystem() {
  return FunctionSystem(
      DensePattern(1, 1),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = x[0] * x[0] + 1.0;
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* j) { (*j)(0, 0) = 2.0 * x[0]; });
}

class GaussNewtonBackendTest : public ::testing::TestWithParam<LinearSolverType> {
 protected:
  GaussNewtonOptions Options() const {
    GaussNewtonOptions options;
    options.linear_solver_type = GetParam();
    return options;
  }
};

TEST_P(GaussNewtonBackendTest, LinearUnderdeterminedStepIsPseudoInverse) {
  const LinearCase c = MakeLinearCase(1, -1.0, 2.0, 0.5, -0.5);
  const FunctionSystem system = MakeLinearSystem(c.a, c.b);
  // Both globalizations take the full minimum-norm step first (the dogleg's first radius is
  // its length): one trial, alpha = 1.
  for (Globalization g : {Globalization::kLineSearch, Globalization::kDogleg}) {
    Eigen::VectorXd x = c.x0;
    GaussNewtonOptions options = Options();
    options.globalization = g;
    options.constraint_tolerance = 1e-12;
    const GaussNewtonSummary summary = Solve(system, options, &x);
    ASSERT_TRUE(summary.converged()) << summary.FullReport();
    EXPECT_EQ(summary.num_iterations, 1);  // linear: one full step solves it
    EXPECT_EQ(summary.iterations[0].alpha, 1.0);
    EXPECT_EQ(summary.iterations[0].line_search_evaluations, 1) << ToString(g);
    // cond(A) ~ 10 here: cond^2 eps ~ 1e-14 relative to ||x|| ~ 1.
    EXPECT_LE((x - c.expected).norm(), 1e-12) << ToString(g);
  }
}

TEST_P(GaussNewtonBackendTest, ChainConvergesToSamePointForEveryBackend) {
  const int m = 60;
  const Eigen::VectorXd c = Eigen::VectorXd::LinSpaced(m, 1.0, 2.0);
  const FunctionSystem system = MakeChainSystem(m, c);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(m + 2, 0.8);
  const GaussNewtonSummary summary = Solve(system, Options(), &x);
  ASSERT_TRUE(summary.converged()) << summary.FullReport();
  EXPECT_LE(summary.final_max_abs_residual, 1e-10);
  EXPECT_LE(summary.num_iterations, 12);
  // Reference: the same iteration with the dense backend. The iterates differ only by the
  // rounding of the steps (cond^2 eps ~ 1e-13); the final point is fixed by the converged
  // path, so agreement to 1e-9 shows the same solution, not a neighbouring one on the manifold.
  GaussNewtonOptions dense = Options();
  dense.linear_solver_type = LinearSolverType::kDense;
  Eigen::VectorXd x_dense = Eigen::VectorXd::Constant(m + 2, 0.8);
  ASSERT_TRUE(Solve(system, dense, &x_dense).converged());
  EXPECT_LE((x - x_dense).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(summary.linear_solver_type, GetParam());
}

INSTANTIATE_TEST_SUITE_P(AllBackends, GaussNewtonBackendTest,
                         ::testing::Values(LinearSolverType::kUmfpack, LinearSolverType::kCholmod,
                                           LinearSolverType::kSpqr, LinearSolverType::kDense,
                                           LinearSolverType::kEnvelope),
                         [](const ::testing::TestParamInfo<LinearSolverType>& info) {
                           return ToString(info.param);
                         });

TEST(GaussNewtonTest, QuadraticConvergenceOnSpheres) {
  const FunctionSystem system = MakeSpheresSystem();
  Eigen::VectorXd x(3);
  x << 1.3, 1.6, 3.4;
  GaussNewtonOptions options;
  options.constraint_tolerance = 1e-13;
  const GaussNewtonSummary summary = Solve(system, options, &x);
  ASSERT_TRUE(summary.converged()) << summary.FullReport();
  EXPECT_LE((x - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  ASSERT_GE(summary.iterations.size(), 3u);
  for (const IterationRecord& r : summary.iterations) {
    EXPECT_EQ(r.alpha, 1.0);  // near the root the full step is always taken
    // Newton: |F_{k+1}| <= C |F_k|^2 with C ~ |F''| |J^-1|^2 / 2 = O(1) here; 10 is a bound
    // with margin. Skip steps whose |F_{k+1}| is at the rounding floor (1e-13).
    if (r.new_max_abs_residual > 1e-13) {
      EXPECT_LE(r.new_max_abs_residual / (r.max_abs_residual * r.max_abs_residual), 10.0)
          << "iteration " << r.iteration;
    }
  }
}

TEST(GaussNewtonTest, RosenbrockWithAndWithoutLineSearch) {
  const FunctionSystem system = MakeRosenbrockSystem();
  for (bool line_search : {true, false}) {
    Eigen::VectorXd x(2);
    x << -1.2, 1.0;
    GaussNewtonOptions options;
    options.use_line_search = line_search;
    const GaussNewtonSummary summary = Solve(system, options, &x);
    ASSERT_TRUE(summary.converged()) << summary.FullReport();
    EXPECT_EQ(summary.line_search_used, line_search);
    EXPECT_LE((x - Eigen::Vector2d(1, 1)).norm(), 1e-10);  // |F| <= 1e-10, J^-1 = O(1)
  }
}

TEST(GaussNewtonTest, SmallStepEscapesWhenNoTrialPointDecreases) {
  const FunctionSystem system = MakeAtanSystem();
  Eigen::VectorXd x(1);
  x << 100.0;
  GaussNewtonOptions options;
  options.small_step_factor = 0.005;
  options.max_iterations = 100;
  options.stall_iterations = 0;  // the walk down from x = 100 is slow on purpose
  const GaussNewtonSummary summary = Solve(system, options, &x);
  ASSERT_FALSE(summary.iterations.empty());
  EXPECT_TRUE(summary.iterations[0].small_step);
  EXPECT_EQ(summary.iterations[0].alpha, 0.005);
  EXPECT_GE(summary.num_small_steps, 1);
  ASSERT_TRUE(summary.converged()) << summary.FullReport();
  EXPECT_LE(std::abs(x[0]), 1e-10);  // atan(x) ~ x near the root
}

// The progress rule (D100) ends a solve that keeps making new bests too slowly to converge:
// atan(x) = 0 from x = 100 creeps down by small steps (the test above converges only after
// many); with the rule it stops as stalled at the first window that fell by less than the
// factor, and a solve that converges quickly is not touched by it.
TEST(GaussNewtonTest, ProgressRuleEndsASolveThatCreeps) {
  const FunctionSystem system = MakeAtanSystem();
  GaussNewtonOptions options;
  options.small_step_factor = 0.005;
  options.max_iterations = 100;
  options.stall_iterations = 0;
  Eigen::VectorXd creeping(1);
  creeping << 100.0;
  const GaussNewtonSummary without = Solve(system, options, &creeping);
  ASSERT_TRUE(without.converged()) << without.FullReport();
  options.progress_window = 5;
  options.progress_min_reduction = 2.0;
  Eigen::VectorXd x(1);
  x << 100.0;
  const GaussNewtonSummary with = Solve(system, options, &x);
  EXPECT_EQ(with.termination, GaussNewtonTermination::kStalled) << with.FullReport();
  EXPECT_NE(with.message.find("in the last 5 iterations"), std::string::npos) << with.message;
  ASSERT_GE(with.num_iterations, 5);
  EXPECT_LT(with.num_iterations, without.num_iterations);
  // It stopped at the first iteration k whose ||F|| is above half the one 5 steps before.
  const int k = with.num_iterations;
  EXPECT_GT(2.0 * with.final_residual_norm, with.iterations[k - 5].residual_norm);
  for (int j = 5; j < k; ++j)
    EXPECT_LE(2.0 * with.iterations[j].residual_norm, with.iterations[j - 5].residual_norm) << j;
  EXPECT_GT(std::abs(x[0]), 1e-3);  // the last iterate, not a solution

  // Quadratic convergence (more than 5x a step) leaves the rule silent even over 1 step.
  const FunctionSystem spheres = MakeSpheresSystem();
  GaussNewtonOptions quick;
  quick.constraint_tolerance = 1e-13;
  Eigen::VectorXd a = Eigen::Vector3d(1.3, 1.6, 3.4), b = a;
  const GaussNewtonSummary plain = Solve(spheres, quick, &a);
  quick.progress_window = 1;
  quick.progress_min_reduction = 5.0;
  const GaussNewtonSummary ruled = Solve(spheres, quick, &b);
  ASSERT_TRUE(plain.converged()) << plain.FullReport();
  ASSERT_TRUE(ruled.converged()) << ruled.FullReport();
  EXPECT_EQ(ruled.num_iterations, plain.num_iterations);
  EXPECT_EQ(a, b);
}

// Rosenbrock from (-1.2, 1): the first Newton step solves 1 - x0 = 0 exactly but raises ||F||
// from 4.92 to 48.4 (x1 = -3.84); the second lands on the root. The watchdog takes both steps;
// with its bound below that rise (5x) it leaves that step to the globalisation.
TEST(GaussNewtonTest, WatchdogTakesAFullStepThatRaisesTheResidual) {
  const FunctionSystem system = MakeRosenbrockSystem();
  const Eigen::Vector2d start(-1.2, 1.0);
  for (Globalization g : {Globalization::kLineSearch, Globalization::kDogleg}) {
    GaussNewtonOptions options;
    options.globalization = g;
    Eigen::VectorXd plain_x = start;
    const GaussNewtonSummary plain = Solve(system, options, &plain_x);
    ASSERT_TRUE(plain.converged()) << plain.FullReport();
    EXPECT_GT(plain.num_iterations, 2) << plain.FullReport();
    EXPECT_EQ(plain.num_nonmonotone_steps, 0);

    options.watchdog_steps = 1;
    Eigen::VectorXd x = start;
    const GaussNewtonSummary s = Solve(system, options, &x);
    ASSERT_TRUE(s.converged()) << s.FullReport();
    EXPECT_EQ(s.num_iterations, 2) << s.FullReport();
    EXPECT_EQ(s.num_nonmonotone_steps, 1);
    EXPECT_EQ(s.num_watchdog_restores, 0);
    EXPECT_TRUE(s.iterations[0].nonmonotone);
    EXPECT_NEAR(s.iterations[0].new_residual_norm, 48.4, 1e-9);
    EXPECT_FALSE(s.iterations[1].nonmonotone);
    EXPECT_NEAR(x[0], 1.0, 1e-14);
    EXPECT_NEAR(x[1], 1.0, 1e-12);

    options.watchdog_max_increase = 5.0;
    Eigen::VectorXd bounded = start;
    const GaussNewtonSummary b = Solve(system, options, &bounded);
    ASSERT_TRUE(b.converged()) << b.FullReport();
    // The first step is the globalisation's, as without the watchdog.
    EXPECT_FALSE(b.iterations[0].nonmonotone);
    EXPECT_LT(b.iterations[0].alpha, 1.0);
    EXPECT_EQ(b.iterations[0].new_residual_norm, plain.iterations[0].new_residual_norm);
  }
}

// atan from x = 10: Newton diverges (x -> -138.6 -> 29,890 with |F| rising 1.471 -> 1.564 ->
// 1.571). After two such steps the watchdog returns to x = 10 and the line search takes over;
// a solve stopped during the excursion returns the reference point, not the worse iterate.
TEST(GaussNewtonTest, WatchdogReturnsToItsReferenceWhenTheExcursionFails) {
  const FunctionSystem system = MakeAtanSystem();
  GaussNewtonOptions options;
  options.watchdog_steps = 2;
  options.max_iterations = 200;
  Eigen::VectorXd x(1);
  x << 10.0;
  const GaussNewtonSummary s = Solve(system, options, &x);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_NEAR(x[0], 0.0, 1e-10);
  ASSERT_GE(s.num_iterations, 3);
  EXPECT_TRUE(s.iterations[0].nonmonotone);
  EXPECT_TRUE(s.iterations[1].nonmonotone);
  EXPECT_NEAR(s.iterations[1].new_residual_norm, std::atan(29890.0), 1e-4);
  ASSERT_TRUE(s.iterations[2].watchdog_restore) << s.FullReport();
  EXPECT_EQ(s.iterations[2].new_residual_norm, std::atan(10.0));
  EXPECT_FALSE(s.iterations[3].nonmonotone);  // globalised after the return
  EXPECT_GE(s.num_watchdog_restores, 1);

  options.max_iterations = 2;
  Eigen::VectorXd stopped(1);
  stopped << 10.0;
  const GaussNewtonSummary t = Solve(system, options, &stopped);
  EXPECT_EQ(t.termination, GaussNewtonTermination::kIterationLimit) << t.FullReport();
  EXPECT_EQ(t.num_nonmonotone_steps, 2);
  EXPECT_EQ(stopped[0], 10.0);
  EXPECT_EQ(t.final_residual_norm, std::atan(10.0));
}

// F = x^3 - 2x + 2 from x = -0.75 (root -1.76929...; a local minimum of |F| at
// x = sqrt(2/3) with F = 0.911). The monotone line search converges. With the watchdog the
// first full step is refused (x -> 9.1, |F| up 200x), the next three raise |F|, X returns to
// the reference, and the line search from there finds no decrease in [0.1, 1]: the watchdog
// gives up and the solve starts again from x = -0.75, monotone. (Worked through by hand and
// in a script replaying the rules before this test was written.)
TEST(GaussNewtonTest, WatchdogGivesUpAndRestartsMonotoneFromTheInitialPoint) {
  const FunctionSystem system(
      DensePattern(1, 1),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = x[0] * x[0] * x[0] - 2.0 * x[0] + 2.0;
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* j) { (*j)(0, 0) = 3.0 * x[0] * x[0] - 2.0; });
  const double root = -1.7692923542386314;
  GaussNewtonOptions options;
  Eigen::VectorXd monotone_x(1);
  monotone_x << -0.75;
  const GaussNewtonSummary m = Solve(system, options, &monotone_x);
  ASSERT_TRUE(m.converged()) << m.FullReport();
  EXPECT_NEAR(monotone_x[0], root, 1e-10);

  options.watchdog_steps = 3;
  Eigen::VectorXd x(1);
  x << -0.75;
  const GaussNewtonSummary s = Solve(system, options, &x);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_NEAR(x[0], root, 1e-10);
  EXPECT_EQ(s.num_watchdog_restores, 1) << s.FullReport();
  EXPECT_EQ(s.num_watchdog_restarts, 1) << s.FullReport();
  EXPECT_EQ(s.num_nonmonotone_steps, 3) << s.FullReport();
  int restart = -1;
  for (const IterationRecord& r : s.iterations)
    if (r.watchdog_restart) restart = r.iteration;
  ASSERT_GE(restart, 1) << s.FullReport();
  EXPECT_TRUE(s.iterations[restart - 1].watchdog_restore) << s.FullReport();
  EXPECT_EQ(s.iterations[restart].new_residual_norm, s.initial_residual_norm);
  // Monotone after the restart: no watchdog step (the paper's small step, alpha 0.02, is
  // taken even where it does not decrease ||F||, as in the monotone solve).
  for (size_t k = restart + 1; k < s.iterations.size(); ++k) {
    EXPECT_FALSE(s.iterations[k].nonmonotone) << s.FullReport();
    EXPECT_FALSE(s.iterations[k].watchdog_restore) << s.FullReport();
  }
  // The restarted part is the monotone solve again, step for step.
  ASSERT_EQ(s.iterations.size() - restart - 1, m.iterations.size()) << s.FullReport();
  for (size_t k = 0; k < m.iterations.size(); ++k)
    EXPECT_EQ(s.iterations[restart + 1 + k].alpha, m.iterations[k].alpha);
}

// F = x^2 - 4 from x = 3 with reuse_factorization_ratio 0.31. The Newton step contracts |F| by
// 0.139, so the next step reuses J = 6: |F| 0.694 -> 0.206 (0.297, taken); the one after would
// contract by 0.322 only, so it is refused and J is evaluated at x = 2.0509; that Newton step
// contracts by 0.0123, and five chord steps with J = 4.10 (0.0248 each) reach 1e-10.
TEST(GaussNewtonTest, ChordStepsReuseTheFactorizationWhileTheyContract) {
  const FunctionSystem system(
      DensePattern(1, 1),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = x[0] * x[0] - 4.0;
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* j) { (*j)(0, 0) = 2.0 * x[0]; });
  GaussNewtonOptions options;
  options.reuse_factorization_ratio = 0.31;
  Eigen::VectorXd x(1);
  x << 3.0;
  const GaussNewtonSummary s = Solve(system, options, &x);
  ASSERT_TRUE(s.converged()) << s.FullReport();
  EXPECT_NEAR(x[0], 2.0, 1e-10);
  EXPECT_EQ(s.num_iterations, 8) << s.FullReport();
  EXPECT_EQ(s.num_jacobian_evaluations, 2) << s.FullReport();
  EXPECT_EQ(s.num_numeric_factorizations, 2) << s.FullReport();
  EXPECT_EQ(s.num_chord_steps, 6) << s.FullReport();
  EXPECT_EQ(s.num_chord_rejections, 1) << s.FullReport();
  ASSERT_EQ(s.iterations.size(), 8u);
  EXPECT_FALSE(s.iterations[0].chord);
  EXPECT_TRUE(s.iterations[1].chord);
  EXPECT_NEAR(s.iterations[1].new_residual_norm / s.iterations[1].residual_norm, 0.29707, 1e-5);
  EXPECT_FALSE(s.iterations[2].chord);  // after the refused trial
  for (int k = 3; k < 8; ++k) {
    EXPECT_TRUE(s.iterations[k].chord) << s.FullReport();
    EXPECT_NEAR(s.iterations[k].new_residual_norm / s.iterations[k].residual_norm, 0.0248, 2e-4);
  }

  // Off (the default): Newton all the way, the same root.
  Eigen::VectorXd newton_x(1);
  newton_x << 3.0;
  const GaussNewtonSummary n = Solve(system, GaussNewtonOptions(), &newton_x);
  ASSERT_TRUE(n.converged());
  EXPECT_EQ(n.num_chord_steps, 0);
  EXPECT_EQ(n.num_jacobian_evaluations, n.num_iterations);
  EXPECT_NEAR(newton_x[0], 2.0, 1e-12);
}

TEST(GaussNewtonTest, NoSolutionStallsInsteadOfConverging) {
  // F = x^2 + 1 >= 1: GN walks towards x = 0 where |F| = 1 and stops improving.
  const FunctionSystem system = MakeNoRootSystem();
  Eigen::VectorXd x(1);
  x << 2.0;
  GaussNewtonOptions options;
  options.max_iterations = 200;
  const GaussNewtonSummary summary = Solve(system, options, &x);
  EXPECT_FALSE(summary.converged());
  EXPECT_TRUE(summary.termination == GaussNewtonTermination::kStalled ||
              summary.termination == GaussNewtonTermination::kSingular)
      << summary.FullReport();
  EXPECT_GE(summary.final_max_abs_residual, 1.0);  // the violation shows it is no solution
}

TEST(GaussNewtonTest, IterationLimitIsReported) {
  const FunctionSystem system = MakeRosenbrockSystem();
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  GaussNewtonOptions options;
  options.max_iterations = 1;
  const GaussNewtonSummary summary = Solve(system, options, &x);
  EXPECT_EQ(summary.termination, GaussNewtonTermination::kIterationLimit);
  EXPECT_FALSE(summary.converged());
  EXPECT_EQ(summary.num_iterations, 1);
  EXPECT_GT(summary.final_max_abs_residual, options.constraint_tolerance);
}

TEST(GaussNewtonTest, SingularJacobianIsReported) {
  // F = [x0 + x1 - 1, 2 x0 + 2 x1 - 3]: rank 1, inconsistent.
  Eigen::MatrixXd a(2, 2);
  a << 1, 1, 2, 2;
  const FunctionSystem system = MakeLinearSystem(a, Eigen::Vector2d(1, 3));
  for (LinearSolverType type :
       {LinearSolverType::kUmfpack, LinearSolverType::kCholmod, LinearSolverType::kSpqr,
        LinearSolverType::kDense, LinearSolverType::kEnvelope}) {
    Eigen::VectorXd x = Eigen::Vector2d(0.3, -0.2);
    GaussNewtonOptions options;
    options.linear_solver_type = type;
    const GaussNewtonSummary summary = Solve(system, options, &x);
    EXPECT_EQ(summary.termination, GaussNewtonTermination::kSingular)
        << ToString(type) << ": " << summary.FullReport();
    EXPECT_FALSE(summary.converged());
    EXPECT_EQ(x, Eigen::Vector2d(0.3, -0.2));  // no step taken
  }
}

TEST(GaussNewtonTest, NonFiniteResidualIsReported) {
  // F = sqrt(x) - 2 is NaN at the initial x = -1.
  const FunctionSystem system(
      DensePattern(1, 1),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = std::sqrt(x[0]) - 2.0;
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* j) { (*j)(0, 0) = 0.5 / std::sqrt(x[0]); });
  Eigen::VectorXd x(1);
  x << -1.0;
  GaussNewtonSummary summary = Solve(system, GaussNewtonOptions(), &x);
  EXPECT_EQ(summary.termination, GaussNewtonTermination::kNonFinite);
  EXPECT_TRUE(std::isnan(summary.final_max_abs_residual));
  EXPECT_FALSE(summary.converged());

  // A residual that reports failure (returns false) is the same status.
  const FunctionSystem failing(
      DensePattern(1, 1), [](const Eigen::VectorXd&, Eigen::VectorXd*) { return false; },
      [](const Eigen::VectorXd&, Eigen::MatrixXd* j) { (*j)(0, 0) = 1.0; });
  summary = Solve(failing, GaussNewtonOptions(), &x);
  EXPECT_EQ(summary.termination, GaussNewtonTermination::kNonFinite);

  // Finite residual, NaN Jacobian.
  const FunctionSystem nan_jacobian(
      DensePattern(1, 1),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = x[0] - 1.0;
        return true;
      },
      [](const Eigen::VectorXd&, Eigen::MatrixXd* j) { (*j)(0, 0) = kNaN; });
  x << 3.0;
  summary = Solve(nan_jacobian, GaussNewtonOptions(), &x);
  EXPECT_EQ(summary.termination, GaussNewtonTermination::kNonFinite);
  EXPECT_EQ(x[0], 3.0);
}

TEST(GaussNewtonTest, SummaryStartsNotRun) {
  const GaussNewtonSummary summary;
  EXPECT_EQ(summary.termination, GaussNewtonTermination::kNotRun);
  EXPECT_FALSE(summary.converged());
  EXPECT_EQ(summary.num_iterations, -1);
  EXPECT_EQ(summary.num_residual_evaluations, -1);
  EXPECT_EQ(summary.num_jacobian_evaluations, -1);
  EXPECT_LT(summary.time_total, 0.0);
  EXPECT_NE(summary.BriefReport().find("not_run"), std::string::npos);
}

TEST(GaussNewtonTest, ValidateNamesFieldAndValue) {
  struct Case {
    const char* field;
    std::function<void(GaussNewtonOptions*)> set;
    const char* value;
  };
  const std::vector<Case> cases = {
      {"constraint_tolerance", [](GaussNewtonOptions* o) { o->constraint_tolerance = -1e-3; },
       "-0.001"},
      {"max_iterations", [](GaussNewtonOptions* o) { o->max_iterations = -2; }, "-2"},
      {"alpha_min", [](GaussNewtonOptions* o) { o->alpha_min = 0.0; }, "0"},
      {"alpha_min", [](GaussNewtonOptions* o) { o->alpha_min = 1.5; }, "1.5"},
      {"alpha_max", [](GaussNewtonOptions* o) { o->alpha_max = 2.0; }, "2"},
      {"small_step_factor", [](GaussNewtonOptions* o) { o->small_step_factor = 0.2; }, "0.2"},
      {"line_search_max_evaluations",
       [](GaussNewtonOptions* o) { o->line_search_max_evaluations = 0; }, "0"},
      {"stall_iterations", [](GaussNewtonOptions* o) { o->stall_iterations = -1; }, "-1"},
      {"progress_window", [](GaussNewtonOptions* o) { o->progress_window = -3; }, "-3"},
      {"progress_min_reduction", [](GaussNewtonOptions* o) { o->progress_min_reduction = 1.0; },
       "1"},
      {"watchdog_steps", [](GaussNewtonOptions* o) { o->watchdog_steps = -1; }, "-1"},
      {"watchdog_max_increase", [](GaussNewtonOptions* o) { o->watchdog_max_increase = 0.5; },
       "0.5"},
      {"reuse_factorization_ratio",
       [](GaussNewtonOptions* o) { o->reuse_factorization_ratio = 1.0; }, "1"},
      {"refinement_tolerance",
       [](GaussNewtonOptions* o) { o->linear_solver_options.refinement_tolerance = -0.1; }, "-0.1"},
      {"max_linear_relative_residual",
       [](GaussNewtonOptions* o) { o->max_linear_relative_residual = 0.0; }, "0"},
      {"min_reciprocal_condition",
       [](GaussNewtonOptions* o) { o->linear_solver_options.min_reciprocal_condition = 2.0; }, "2"},
  };
  std::string message;
  EXPECT_TRUE(GaussNewtonOptions().Validate(&message)) << message;
  const FunctionSystem system = MakeRosenbrockSystem();
  for (const Case& c : cases) {
    GaussNewtonOptions options;
    c.set(&options);
    ASSERT_FALSE(options.Validate(&message)) << c.field;
    EXPECT_NE(message.find(c.field), std::string::npos) << message;
    EXPECT_NE(message.find(c.value), std::string::npos) << message;
    Eigen::VectorXd x = Eigen::Vector2d(-1.2, 1.0);
    const GaussNewtonSummary summary = Solve(system, options, &x);
    EXPECT_EQ(summary.termination, GaussNewtonTermination::kInvalidOptions);
    EXPECT_EQ(x, Eigen::Vector2d(-1.2, 1.0));
  }
}

TEST(GaussNewtonTest, InconsistentDimensionsAreInvalid) {
  const FunctionSystem system = MakeRosenbrockSystem();
  Eigen::VectorXd x(3);
  x.setZero();
  const GaussNewtonSummary summary = Solve(system, GaussNewtonOptions(), &x);
  EXPECT_EQ(summary.termination, GaussNewtonTermination::kInvalidOptions);
  EXPECT_NE(summary.message.find("x has 3"), std::string::npos) << summary.message;
}

TEST(GaussNewtonTest, TerminationRoundTrips) {
  for (GaussNewtonTermination t :
       {GaussNewtonTermination::kNotRun, GaussNewtonTermination::kConverged,
        GaussNewtonTermination::kIterationLimit, GaussNewtonTermination::kStalled,
        GaussNewtonTermination::kSingular, GaussNewtonTermination::kNonFinite,
        GaussNewtonTermination::kLinearSolverFailure, GaussNewtonTermination::kInvalidOptions,
        GaussNewtonTermination::kAborted}) {
    GaussNewtonTermination parsed = GaussNewtonTermination::kNotRun;
    ASSERT_TRUE(FromString(ToString(t), &parsed)) << ToString(t);
    EXPECT_EQ(parsed, t);
  }
  GaussNewtonTermination parsed = GaussNewtonTermination::kNotRun;
  EXPECT_FALSE(FromString("finished", &parsed));
}

TEST(GaussNewtonTest, SolverReusesSymbolicAnalysisAcrossSolves) {
  const int m = 40;
  const FunctionSystem system = MakeChainSystem(m, Eigen::VectorXd::LinSpaced(m, 1.0, 1.5));
  GaussNewtonSolver solver;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(m + 2, 0.8);
  const GaussNewtonSummary first = solver.Solve(system, &x);
  ASSERT_TRUE(first.converged()) << first.FullReport();
  EXPECT_EQ(first.num_symbolic_analyses, 1);
  EXPECT_EQ(first.num_numeric_factorizations, first.num_iterations);
  x = Eigen::VectorXd::Constant(m + 2, 0.9);
  const GaussNewtonSummary second = solver.Solve(system, &x);
  ASSERT_TRUE(second.converged()) << second.FullReport();
  EXPECT_EQ(second.num_symbolic_analyses, 0);  // same pattern: analysis reused
  EXPECT_GT(second.num_numeric_factorizations, 0);
}

TEST(GaussNewtonTest, RecordsCallbackAndJacobianCheck) {
  const FunctionSystem system = MakeSpheresSystem();
  std::vector<IterationRecord> seen;
  GaussNewtonOptions options;
  options.check_jacobian = true;
  options.progress_callback = [&seen](const IterationRecord& r) { seen.push_back(r); };
  Eigen::VectorXd x = Eigen::Vector3d(0.5, 2.5, 2.0);
  const GaussNewtonSummary summary = Solve(system, options, &x);
  ASSERT_TRUE(summary.converged()) << summary.FullReport();
  ASSERT_EQ(seen.size(), summary.iterations.size());
  EXPECT_EQ(static_cast<int>(seen.size()), summary.num_iterations);
  for (size_t k = 0; k + 1 < seen.size(); ++k) {
    EXPECT_EQ(seen[k].iteration, static_cast<int>(k));
    EXPECT_EQ(seen[k].new_residual_norm, seen[k + 1].residual_norm);  // chained records
  }
  EXPECT_DOUBLE_EQ(summary.initial_residual_norm, seen.front().residual_norm);
  EXPECT_DOUBLE_EQ(summary.final_residual_norm, seen.back().new_residual_norm);
  ASSERT_TRUE(summary.jacobian_checked);
  ASSERT_TRUE(summary.jacobian_check.evaluated);
  // Quadratic residual: central differences are exact up to rounding eps |F| / h ~ 1e-10.
  EXPECT_LE(summary.jacobian_check.worst_scaled_error, 1e-8);
  EXPECT_GE(summary.time_total, 0.0);
  EXPECT_GE(summary.time_numeric, 0.0);
  EXPECT_NE(summary.FullReport().find("iter"), std::string::npos);
}

}  // namespace
}  // namespace sailtraj

namespace sailtraj {
namespace {

TEST(GaussNewtonTest, ShouldAbortStopsAtTheNextStepWithTheLastIterate) {
  // Rosenbrock from (-1.2, 1) needs more than one step; the caller stops it after one.
  const FunctionSystem system = MakeRosenbrockSystem();
  GaussNewtonOptions options;
  int polls = 0;
  options.should_abort = [&polls] { return ++polls > 1; };
  Eigen::VectorXd x = Eigen::Vector2d(-1.2, 1.0);
  const GaussNewtonSummary summary = Solve(system, options, &x);
  EXPECT_EQ(summary.termination, GaussNewtonTermination::kAborted) << summary.message;
  EXPECT_EQ(summary.num_iterations, 1);
  EXPECT_EQ(polls, 2);
  EXPECT_FALSE(summary.converged());
  EXPECT_NE(x, Eigen::VectorXd(Eigen::Vector2d(-1.2, 1.0)));  // the steps taken are kept
  // Never asked to stop: the same solve converges.
  options.should_abort = [] { return false; };
  x = Eigen::Vector2d(-1.2, 1.0);
  EXPECT_TRUE(Solve(system, options, &x).converged());
}

GaussNewtonOptions DoglegOptions() {
  GaussNewtonOptions options;
  options.globalization = Globalization::kDogleg;
  return options;
}

TEST(GaussNewtonDoglegTest, ShortStepsStayInTheRowSpace) {
  // A radius of 1 % of the full step forces many Cauchy and dogleg steps. Each lies in the
  // row space of A, and A x = b then fixes the point: it is the minimum-norm correction
  // x0 + pinv(A) (b - A x0), the point one full Gauss-Newton step reaches.
  const LinearCase c = MakeLinearCase(2, 1.0, -2.0, -0.5, 0.5);
  const FunctionSystem system = MakeLinearSystem(c.a, c.b);
  Eigen::VectorXd x = c.x0;
  GaussNewtonOptions options = DoglegOptions();
  options.constraint_tolerance = 1e-12;
  options.initial_trust_radius = 0.01 * (c.expected - c.x0).norm();
  options.stall_iterations = 0;
  const GaussNewtonSummary summary = Solve(system, options, &x);
  ASSERT_TRUE(summary.converged()) << summary.FullReport();
  EXPECT_GE(summary.num_iterations, 5);  // the radius doubles from 1 %: at least 5 steps
  EXPECT_LT(summary.iterations[0].alpha, 0.011);
  EXPECT_LE((x - c.expected).norm(), 1e-10);
}

TEST(GaussNewtonDoglegTest, ConvergesWhereNoLineSearchStepDecreases) {
  // atan from x = 100: the line search needs the paper's small steps (a small one: with 0.02
  // it diverges); the trust region shrinks to where atan is near-linear and grows back, in
  // fewer iterations.
  const FunctionSystem system = MakeAtanSystem();
  Eigen::VectorXd x_ls(1), x_dl(1);
  x_ls << 100.0;
  x_dl << 100.0;
  GaussNewtonOptions ls;
  ls.small_step_factor = 0.005;  // 0.02 overshoots from x = 100 (see the small-step test)
  ls.max_iterations = 200;
  ls.stall_iterations = 0;
  GaussNewtonOptions dl = DoglegOptions();
  dl.max_iterations = 200;
  const GaussNewtonSummary a = Solve(system, ls, &x_ls);
  const GaussNewtonSummary b = Solve(system, dl, &x_dl);
  ASSERT_TRUE(a.converged()) << a.FullReport();
  ASSERT_TRUE(b.converged()) << b.FullReport();
  EXPECT_LE(std::abs(x_dl[0]), 1e-10);
  EXPECT_LT(b.num_iterations, a.num_iterations);
  EXPECT_EQ(b.num_small_steps, 0);
  EXPECT_EQ(b.globalization, Globalization::kDogleg);
}

TEST(GaussNewtonDoglegTest, RosenbrockAndTheChain) {
  const FunctionSystem rosenbrock = MakeRosenbrockSystem();
  Eigen::VectorXd x(2);
  x << -1.2, 1.0;
  const GaussNewtonSummary r = Solve(rosenbrock, DoglegOptions(), &x);
  ASSERT_TRUE(r.converged()) << r.FullReport();
  EXPECT_LE((x - Eigen::Vector2d(1, 1)).norm(), 1e-10);
  const int m = 60;
  const FunctionSystem chain = MakeChainSystem(m, Eigen::VectorXd::LinSpaced(m, 1.0, 2.0));
  Eigen::VectorXd y = Eigen::VectorXd::Constant(m + 2, 0.8);
  const GaussNewtonSummary c = Solve(chain, DoglegOptions(), &y);
  ASSERT_TRUE(c.converged()) << c.FullReport();
  EXPECT_LE(c.final_max_abs_residual, 1e-10);
}

TEST(GaussNewtonDoglegTest, NoSolutionIsNotConverged) {
  const FunctionSystem system = MakeNoRootSystem();
  Eigen::VectorXd x(1);
  x << 2.0;
  GaussNewtonOptions options = DoglegOptions();
  options.max_iterations = 200;
  const GaussNewtonSummary summary = Solve(system, options, &x);
  EXPECT_FALSE(summary.converged());
  EXPECT_NE(summary.termination, GaussNewtonTermination::kIterationLimit) << summary.FullReport();
  EXPECT_GE(summary.final_max_abs_residual, 1.0);
}

TEST(GaussNewtonDoglegTest, OptionsAndNames) {
  Globalization g = Globalization::kLineSearch;
  ASSERT_TRUE(FromString("dogleg", &g));
  EXPECT_EQ(g, Globalization::kDogleg);
  EXPECT_EQ(ToString(g), "dogleg");
  ASSERT_TRUE(FromString(ToString(Globalization::kLineSearch), &g));
  EXPECT_EQ(g, Globalization::kLineSearch);
  EXPECT_FALSE(FromString("trust", &g));
  std::string message;
  GaussNewtonOptions o;
  o.trust_shrink_factor = 1.5;
  EXPECT_FALSE(o.Validate(&message));
  EXPECT_NE(message.find("trust_shrink_factor"), std::string::npos) << message;
  EXPECT_NE(message.find("1.5"), std::string::npos) << message;
  o = GaussNewtonOptions();
  o.initial_trust_radius = -1;
  EXPECT_FALSE(o.Validate(&message));
  EXPECT_NE(message.find("initial_trust_radius"), std::string::npos) << message;
}

}  // namespace
}  // namespace sailtraj
