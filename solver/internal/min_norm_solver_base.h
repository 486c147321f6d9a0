// Shared plumbing of the MinNormLinearSolver backends: input checks, the
// per-pattern analysis cache, statistics and timings, and the product DX = -J^T
// y of Eq. 54.
#pragma once

#include <string>

#include "sailtraj/solver/sparse_linear_solver.h"

namespace sailtraj {

class MinNormSolverBase : public MinNormLinearSolver {
 public:
  explicit MinNormSolverBase(const LinearSolverOptions& options) : options_(options) {}

  LinearSolverStatus Analyze(const SparseMatrixd& jacobian_pattern, std::string* message) final;
  LinearSolverStatus Factorize(const SparseMatrixd& jacobian, std::string* message) final;
  LinearSolverStatus Solve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                           std::string* message) final;
  const LinearSolverStatistics& statistics() const final { return stats_; }

 protected:
  // Backend symbolic analysis of jacobian_ 's pattern (checked: rows <= cols,
  // compressed).
  virtual LinearSolverStatus DoAnalyze(std::string* message) = 0;
  // Backend numeric factorization of jacobian_ (its values are current and
  // finite). Time spent forming J J^T is added to stats_.time_normal_matrix by
  // the backend.
  virtual LinearSolverStatus DoFactorize(std::string* message) = 0;
  // dx = -J^T (J J^T)^{-1} f with the current factorization (J and f row-scaled alike).
  virtual LinearSolverStatus DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                                     std::string* message) = 0;
  // dx = -J^T y with jacobian_'s values.
  void ApplyMinusTranspose(const Eigen::Ref<const Eigen::VectorXd>& y, Eigen::VectorXd* dx) const;

  LinearSolverOptions options_;
  LinearSolverStatistics stats_;
  // Analysed pattern; values of the last Factorize, rows scaled by row_scale_.
  SparseMatrixd jacobian_;
  Eigen::VectorXd row_scale_;  // 1 / ||row i of J||_2 (all ones without equilibration)

 private:
  Eigen::VectorXd scaled_f_;
  bool analyzed_ = false;
  bool factorized_ = false;
};

// Wall-clock seconds since an arbitrary origin (steady clock).
double WallTimeSeconds();

}  // namespace sailtraj
