#include "sailtraj/solver/internal/spqr_min_norm_solver.h"

#include "sailtraj/solver/internal/backend_status.h"
#include "sailtraj/solver/internal/cholmod_dense_view.h"
#include "sailtraj/solver/internal/suitesparse_memory.h"

namespace sailtraj {

SpqrMinNormSolver::SpqrMinNormSolver(const LinearSolverOptions& options)
    : MinNormSolverBase(options) {
  internal::UseAlignedSuiteSparseMemory();
  cholmod_l_start(&common_);
  common_.print = 0;  // the library never prints
}

SpqrMinNormSolver::~SpqrMinNormSolver() {
  if (factorization_ != nullptr) SuiteSparseQR_free<double>(&factorization_, &common_);
  cholmod_l_finish(&common_);
}

cholmod_sparse SpqrMinNormSolver::TransposeView() {
  cholmod_sparse a{};
  a.nrow = row_order_.cols;  // J^T is cols x rows
  a.ncol = row_order_.rows;
  a.nzmax = transpose_values_.size();
  a.p = transpose_col_ptr_.data();
  a.i = transpose_row_index_.data();
  a.x = transpose_values_.data();
  a.stype = 0;
  a.itype = CHOLMOD_LONG;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}

LinearSolverStatus SpqrMinNormSolver::DoAnalyze(std::string* message) {
  if (factorization_ != nullptr) SuiteSparseQR_free<double>(&factorization_, &common_);
  row_order_.Build(jacobian_);
  transpose_col_ptr_.assign(row_order_.row_ptr.begin(), row_order_.row_ptr.end());
  transpose_row_index_.assign(row_order_.col_index.begin(), row_order_.col_index.end());
  transpose_values_.assign(transpose_row_index_.size(), 0.0);
  cholmod_sparse at = TransposeView();
  // allow_tol = 1: the numeric factorization detects rank with SPQR's default
  // tolerance.
  factorization_ = SuiteSparseQR_symbolic<double>(SPQR_ORDERING_DEFAULT, 1, &at, &common_);
  if (factorization_ == nullptr)
    return NullResultStatus(common_.status, "SuiteSparseQR_symbolic", message);
  return LinearSolverStatus::kSuccess;
}

LinearSolverStatus SpqrMinNormSolver::DoFactorize(std::string* message) {
  const double start = WallTimeSeconds();
  const double* jx = jacobian_.valuePtr();
  const int nnz = static_cast<int>(transpose_values_.size());
  for (int k = 0; k < nnz; ++k) transpose_values_[k] = jx[row_order_.csc_position[k]];
  stats_.time_normal_matrix += WallTimeSeconds() - start;
  cholmod_sparse at = TransposeView();
  const int ok = SuiteSparseQR_numeric<double>(SPQR_DEFAULT_TOL, &at, factorization_, &common_);
  const LinearSolverStatus status =
      TranslateCholmodStatus(common_.status, "SuiteSparseQR_numeric", message);
  if (status != LinearSolverStatus::kSuccess) return status;
  if (!ok) {
    if (message != nullptr) *message = "SuiteSparseQR_numeric failed";
    return LinearSolverStatus::kFailure;
  }
  if (factorization_->rank < row_order_.rows) {
    if (message != nullptr) {
      *message = "SuiteSparseQR_numeric: rank(J) = " + std::to_string(factorization_->rank) +
                 " < " + std::to_string(row_order_.rows) + " rows (J rank deficient)";
    }
    return LinearSolverStatus::kSingular;
  }
  return LinearSolverStatus::kSuccess;
}

LinearSolverStatus SpqrMinNormSolver::SolveThroughR(const Eigen::VectorXd& b, bool apply_q,
                                                    Eigen::VectorXd* out, std::string* message) {
  // J^T E = Q R. First R^T w = E^T b; then either x = Q [w; 0] (J x = b at minimum norm) or
  // R E^T y = w (y = (J J^T)^-1 b).
  rhs_ = b;
  cholmod_dense in = DenseColumnView(&rhs_);
  cholmod_dense* w =
      SuiteSparseQR_solve<double>(SPQR_RTX_EQUALS_ETB, factorization_, &in, &common_);
  if (w == nullptr) return NullResultStatus(common_.status, "SuiteSparseQR_solve", message);
  cholmod_dense* x =
      apply_q ? SuiteSparseQR_qmult<double>(SPQR_QX, factorization_, w, &common_)
              : SuiteSparseQR_solve<double>(SPQR_RETX_EQUALS_B, factorization_, w, &common_);
  cholmod_l_free_dense(&w, &common_);
  if (x == nullptr)
    return NullResultStatus(common_.status, apply_q ? "SuiteSparseQR_qmult" : "SuiteSparseQR_solve",
                            message);
  *out = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x),
                                           apply_q ? row_order_.cols : row_order_.rows);
  cholmod_l_free_dense(&x, &common_);
  return LinearSolverStatus::kSuccess;
}

LinearSolverStatus SpqrMinNormSolver::DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                                              std::string* message) {
  if (options_.spqr_semi_normal) {
    // dx = -J^T (J J^T)^-1 f, then once more on the residual f + J dx (the semi-normal
    // equations lose cond(J)^2 eps; one refinement step brings back QR's accuracy).
    Eigen::VectorXd y, correction;
    LinearSolverStatus status = SolveThroughR(f, false, &y, message);
    if (status != LinearSolverStatus::kSuccess) return status;
    ApplyMinusTranspose(y, dx);
    const Eigen::VectorXd r = f + jacobian_ * *dx;
    if (r.norm() <= options_.refinement_tolerance * f.norm()) return LinearSolverStatus::kSuccess;
    status = SolveThroughR(r, false, &y, message);
    if (status != LinearSolverStatus::kSuccess) return status;
    ApplyMinusTranspose(y, &correction);
    *dx += correction;
    return LinearSolverStatus::kSuccess;
  }
  return SolveThroughR(-f, true, dx, message);  // J dx = -f at minimum norm
}

}  // namespace sailtraj
