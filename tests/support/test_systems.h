// Small NonlinearSystem implementations for the solver tests: residual and dense Jacobian
// given as functions, Jacobian values copied into a declared sparse pattern.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <cmath>
#include <functional>
#include <utility>

#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj::testing {

// Pattern of the non-zeros of mask (entries != 0).
inline SparseMatrixd PatternFromMask(const Eigen::MatrixXd& mask) {
  SparseMatrixd pattern = mask.sparseView(0.0, 0.0);
  for (int p = 0; p < pattern.nonZeros(); ++p) pattern.valuePtr()[p] = 0.0;
  pattern.makeCompressed();
  return pattern;
}

inline SparseMatrixd DensePattern(int rows, int cols) {
  return PatternFromMask(Eigen::MatrixXd::Ones(rows, cols));
}

class FunctionSystem : public NonlinearSystem {
 public:
  using Residual = std::function<bool(const Eigen::VectorXd&, Eigen::VectorXd*)>;
  using Jacobian = std::function<void(const Eigen::VectorXd&, Eigen::MatrixXd*)>;

  FunctionSystem(SparseMatrixd pattern, Residual residual, Jacobian jacobian)
      : pattern_(std::move(pattern)),
        residual_(std::move(residual)),
        jacobian_(std::move(jacobian)) {}

  int NumVariables() const override { return static_cast<int>(pattern_.cols()); }
  int NumConstraints() const override { return static_cast<int>(pattern_.rows()); }
  const SparseMatrixd& JacobianPattern() const override { return pattern_; }
  bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* residual) const override {
    ++residual_calls;
    residual->resize(NumConstraints());
    return residual_(x, residual);
  }
  bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                        SparseMatrixd* jacobian) const override {
    if (!EvaluateResidual(x, residual)) return false;
    Eigen::MatrixXd dense(NumConstraints(), NumVariables());
    jacobian_(x, &dense);
    for (int c = 0; c < jacobian->outerSize(); ++c) {
      for (SparseMatrixd::InnerIterator it(*jacobian, c); it; ++it) {
        it.valueRef() = dense(it.row(), it.col());
      }
    }
    return true;
  }

  mutable int residual_calls = 0;

 private:
  SparseMatrixd pattern_;
  Residual residual_;
  Jacobian jacobian_;
};

// Linear F(x) = A x - b with A's sparsity as the pattern.
inline FunctionSystem MakeLinearSystem(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  return FunctionSystem(
      PatternFromMask(a),
      [a, b](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        *f = a * x - b;
        return true;
      },
      [a](const Eigen::VectorXd&, Eigen::MatrixXd* j) { *j = a; });
}

// A sparse banded nonlinear chain, m constraints in m + 2 variables:
// F_i = x_i^2 + sin(x_{i+1}) + x_i x_{i+2} - c_i. Underdetermined by two.
inline FunctionSystem MakeChainSystem(int m, const Eigen::VectorXd& c) {
  Eigen::MatrixXd mask = Eigen::MatrixXd::Zero(m, m + 2);
  for (int i = 0; i < m; ++i) mask.block(i, i, 1, 3).setOnes();
  return FunctionSystem(
      PatternFromMask(mask),
      [m, c](const Eigen::VectorXd& x, Eigen::VectorXd* f) {
        for (int i = 0; i < m; ++i) {
          (*f)[i] = x[i] * x[i] + std::sin(x[i + 1]) + x[i] * x[i + 2] - c[i];
        }
        return true;
      },
      [m](const Eigen::VectorXd& x, Eigen::MatrixXd* j) {
        j->setZero();
        for (int i = 0; i < m; ++i) {
          (*j)(i, i) = 2.0 * x[i] + x[i + 2];
          (*j)(i, i + 1) = std::cos(x[i + 1]);
          (*j)(i, i + 2) = x[i];
        }
      });
}

}  // namespace sailtraj::testing
