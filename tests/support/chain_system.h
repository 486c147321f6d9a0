// A small test system shared by the peer tests: a sparse, underdetermined nonlinear chain on the
// NonlinearSystem interface, with an exact Jacobian.
#pragma once

#include <Eigen/SparseCore>
#include <cmath>
#include <vector>

#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj::peers::test_systems {

// F_i = x_{i+1} - x_i^2 / 2 - sin(x_i) / 4 - 0.1, i = 0..n-2: a chain, n-1 equations in n
// unknowns (underdetermined, like the transcription), full row rank everywhere.
class ChainSystem : public NonlinearSystem {
 public:
  explicit ChainSystem(int n) : n_(n), pattern_(n - 1, n) {
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i + 1 < n; ++i) {
      t.emplace_back(i, i, 1.0);
      t.emplace_back(i, i + 1, 1.0);
    }
    pattern_.setFromTriplets(t.begin(), t.end());
    pattern_.makeCompressed();
  }
  int NumVariables() const override { return n_; }
  int NumConstraints() const override { return n_ - 1; }
  const SparseMatrixd& JacobianPattern() const override { return pattern_; }
  bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* f) const override {
    f->resize(n_ - 1);
    for (int i = 0; i + 1 < n_; ++i)
      (*f)(i) = x(i + 1) - 0.5 * x(i) * x(i) - 0.25 * std::sin(x(i)) - 0.1;
    return true;
  }
  bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* f,
                        SparseMatrixd* jac) const override {
    EvaluateResidual(x, f);
    for (int c = 0; c < n_; ++c)
      for (SparseMatrixd::InnerIterator it(*jac, c); it; ++it)
        it.valueRef() = it.row() == c ? -(x(c) + 0.25 * std::cos(x(c))) : 1.0;
    return true;
  }

 private:
  int n_;
  SparseMatrixd pattern_;
};

}  // namespace sailtraj::peers::test_systems
