// Tests of solver/jacobian_check.h: a correct Jacobian passes to central-difference accuracy,
// a deliberately wrong derivative and an entry missing from the pattern are found.
#include "sailtraj/solver/jacobian_check.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/test_systems.h"

namespace sailtraj {
namespace {

using testing::FunctionSystem;
using testing::MakeChainSystem;
using testing::PatternFromMask;

TEST(JacobianCheckTest, CorrectJacobianPasses) {
  const int m = 10;
  const FunctionSystem system = MakeChainSystem(m, Eigen::VectorXd::Ones(m));
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(m + 2, -1.0, 2.0);
  JacobianCheckResult result;
  ASSERT_TRUE(CheckJacobian(system, x, JacobianCheckOptions(), &result)) << result.message;
  EXPECT_TRUE(result.evaluated);
  // Central differences: truncation h^2 |F'''| / 6 ~ 1e-11 and rounding eps |F| / h ~ 1e-10
  // with h = 6e-6 max(1, |x|); 1e-8 leaves two orders of margin.
  EXPECT_LE(result.worst_scaled_error, 1e-8) << result.message;
  EXPECT_FALSE(result.worst_outside_pattern);
}

TEST(JacobianCheckTest, WrongDerivativeIsLocated) {
  const int m = 10;
  const FunctionSystem good = MakeChainSystem(m, Eigen::VectorXd::Ones(m));
  // Same residual, but dF_4/dx_5 (the cos term) is off by 1%.
  const FunctionSystem bad(
      good.JacobianPattern(),
      [&good](const Eigen::VectorXd& x, Eigen::VectorXd* f) { return good.EvaluateResidual(x, f); },
      [&good, m](const Eigen::VectorXd& x, Eigen::MatrixXd* j) {
        Eigen::VectorXd f(m);
        SparseMatrixd sparse = good.JacobianPattern();
        good.EvaluateJacobian(x, &f, &sparse);
        *j = Eigen::MatrixXd(sparse);
        (*j)(4, 5) *= 1.01;
      });
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(m + 2, -1.0, 2.0);
  JacobianCheckResult result;
  ASSERT_TRUE(CheckJacobian(bad, x, JacobianCheckOptions(), &result)) << result.message;
  EXPECT_EQ(result.worst_row, 4);
  EXPECT_EQ(result.worst_col, 5);
  const double true_value = std::cos(x[5]);
  // The error is 1% of cos(x_5) (scaled by max(1, |.|) = 1), far above the 1e-10 FD noise.
  EXPECT_NEAR(result.worst_absolute_error, 0.01 * std::abs(true_value), 1e-8);
  EXPECT_NEAR(result.finite_difference, true_value, 1e-9);
  EXPECT_GE(result.worst_scaled_error, 0.005);
}

TEST(JacobianCheckTest, EntryMissingFromPatternIsFound) {
  // F0 = x0 * x1 but the pattern declares only dF0/dx0.
  Eigen::MatrixXd mask(1, 2);
  mask << 1, 0;
  const FunctionSystem system(
      PatternFromMask(mask),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = x[0] * x[1];
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* j) {
        (*j)(0, 0) = x[1];
        (*j)(0, 1) = x[0];  // dropped: not in the pattern
      });
  JacobianCheckResult result;
  ASSERT_TRUE(CheckJacobian(system, Eigen::Vector2d(3.0, 0.5), JacobianCheckOptions(), &result));
  EXPECT_EQ(result.worst_col, 1);
  EXPECT_TRUE(result.worst_outside_pattern);
  EXPECT_EQ(result.analytic, 0.0);
  EXPECT_NEAR(result.finite_difference, 3.0, 1e-9);  // bilinear: central differences exact
}

TEST(JacobianCheckTest, NonFiniteResidualIsNotEvaluated) {
  const FunctionSystem system(
      testing::DensePattern(1, 1),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        (*f)[0] = std::log(x[0]);
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* j) { (*j)(0, 0) = 1.0 / x[0]; });
  JacobianCheckResult result;
  EXPECT_FALSE(
      CheckJacobian(system, Eigen::VectorXd::Constant(1, -1.0), JacobianCheckOptions(), &result));
  EXPECT_FALSE(result.evaluated);
  EXPECT_FALSE(result.message.empty());
}

TEST(JacobianCheckTest, OptionsValidate) {
  JacobianCheckOptions options;
  std::string message;
  EXPECT_TRUE(options.Validate(&message));
  options.relative_step = 0.0;
  EXPECT_FALSE(options.Validate(&message));
  EXPECT_NE(message.find("relative_step"), std::string::npos) << message;
}

}  // namespace
}  // namespace sailtraj
