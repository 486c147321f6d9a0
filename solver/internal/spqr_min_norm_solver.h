// Minimum-norm step by SuiteSparseQR of J^T (no normal matrix, so cond(J)
// instead of cond(J)^2): J^T E = Q R, DX = -Q [R^{-T} E^T F; 0]. Symbolic
// analysis once per pattern.
#pragma once

#include <SuiteSparseQR.hpp>
#include <vector>

#include "sailtraj/solver/internal/min_norm_solver_base.h"
#include "sailtraj/solver/internal/normal_matrix.h"

namespace sailtraj {

class SpqrMinNormSolver final : public MinNormSolverBase {
 public:
  explicit SpqrMinNormSolver(const LinearSolverOptions& options);
  ~SpqrMinNormSolver() override;
  SpqrMinNormSolver(const SpqrMinNormSolver&) = delete;
  SpqrMinNormSolver& operator=(const SpqrMinNormSolver&) = delete;
  LinearSolverType type() const override { return LinearSolverType::kSpqr; }

 private:
  LinearSolverStatus DoAnalyze(std::string* message) override;
  LinearSolverStatus DoFactorize(std::string* message) override;
  LinearSolverStatus DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                             std::string* message) override;
  cholmod_sparse TransposeView();
  // apply_q: the minimum-norm x of J x = b (length cols); else y = (J J^T)^-1 b from R alone
  // (length rows, spqr_semi_normal).
  LinearSolverStatus SolveThroughR(const Eigen::VectorXd& b, bool apply_q, Eigen::VectorXd* out,
                                   std::string* message);

  RowOrderMap row_order_;  // J's entries in row order = J^T in compressed columns
  std::vector<SuiteSparse_long> transpose_col_ptr_;
  std::vector<SuiteSparse_long> transpose_row_index_;
  std::vector<double> transpose_values_;
  cholmod_common common_;  // SPQR uses the SuiteSparse_long ("cholmod_l") interface
  SuiteSparseQR_factorization<double>* factorization_ = nullptr;
  Eigen::VectorXd rhs_;
};

}  // namespace sailtraj
