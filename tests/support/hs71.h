// Hock & Schittkowski problem 71 for the NLP tests: bounds 1 <= x <= 5, one inequality and one
// equality constraint, a non-convex objective, and a published optimum
// (f* = 17.0140173 at x* = (1, 4.7429994, 3.8211503, 1.3794082)).
#pragma once

#include <Eigen/Dense>
#include <limits>

#include "sailtraj/solver/nlp_solver.h"
#include "support/test_systems.h"

namespace sailtraj::testing {

// g1 = x1 x2 x3 x4 >= 25, g2 = x1^2 + x2^2 + x3^2 + x4^2 = 40.
inline FunctionSystem Hs71Constraints() {
  return FunctionSystem(
      DensePattern(2, 4),
      [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
        g->resize(2);
        (*g)[0] = x[0] * x[1] * x[2] * x[3];
        (*g)[1] = x.squaredNorm();
        return true;
      },
      [](const Eigen::VectorXd& x, Eigen::MatrixXd* J) {
        J->resize(2, 4);
        J->row(0) << x[1] * x[2] * x[3], x[0] * x[2] * x[3], x[0] * x[1] * x[3], x[0] * x[1] * x[2];
        J->row(1) = 2.0 * x.transpose();
      });
}

// f = x1 x4 (x1 + x2 + x3) + x3.
class Hs71Objective final : public NlpObjective {
 public:
  bool Evaluate(const Eigen::VectorXd& x, double* value, Eigen::VectorXd* gradient) const override {
    *value = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    if (gradient) {
      gradient->resize(4);
      *gradient << x[3] * (2 * x[0] + x[1] + x[2]), x[0] * x[3], x[0] * x[3] + 1,
          x[0] * (x[0] + x[1] + x[2]);
    }
    return true;
  }
};

inline NlpBounds Hs71Bounds() {
  NlpBounds b;
  b.x_lower = Eigen::VectorXd::Constant(4, 1.0);
  b.x_upper = Eigen::VectorXd::Constant(4, 5.0);
  b.f_lower = Eigen::Vector2d(25.0, 40.0);
  b.f_upper = Eigen::Vector2d(std::numeric_limits<double>::infinity(), 40.0);
  return b;
}

}  // namespace sailtraj::testing
