// Central-difference references for exact Hessians (tests of mesh/ode_hessian.cc and
// mesh/transcription_hessian.cc).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj::testing {

// Central differences of an exact gradient g(X), column by column: the reference for the
// hyper-dual Hessians. h = 1e-5 keeps truncation (h^2 times the third derivative) and rounding
// (eps |g| / h) near 1e-10 on O(1) entries.
template <typename Gradient>
Eigen::MatrixXd HessianByCentralDifferences(const Eigen::VectorXd& X, const Gradient& gradient) {
  const int n = static_cast<int>(X.size());
  Eigen::MatrixXd H(n, n);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-5 * std::max(1.0, std::abs(X[j]));
    Eigen::VectorXd Xp = X, Xm = X;
    Xp[j] += h;
    Xm[j] -= h;
    H.col(j) = (gradient(Xp) - gradient(Xm)) / (2 * h);
  }
  return H;
}

// The full symmetric matrix from a lower-triangular sparse one.
inline Eigen::MatrixXd Symmetric(const SparseMatrixd& lower) {
  const Eigen::MatrixXd L(lower);
  Eigen::MatrixXd S = L + L.transpose();
  S.diagonal() = L.diagonal();
  return S;
}

}  // namespace sailtraj::testing
