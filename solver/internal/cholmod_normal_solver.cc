#include "sailtraj/solver/internal/cholmod_normal_solver.h"

#include "sailtraj/solver/internal/backend_status.h"
#include "sailtraj/solver/internal/cholmod_dense_view.h"
#include "sailtraj/solver/internal/suitesparse_memory.h"

namespace sailtraj {

CholmodNormalSolver::CholmodNormalSolver(const LinearSolverOptions& options)
    : MinNormSolverBase(options) {
  internal::UseAlignedSuiteSparseMemory();
  cholmod_start(&common_);
  common_.print = 0;  // the library never prints
  common_.supernodal = CHOLMOD_SUPERNODAL;
  common_.final_ll = 1;  // keep LL^T (cholmod_rcond then squares the diagonal ratio)
}

CholmodNormalSolver::~CholmodNormalSolver() {
  cholmod_free_dense(&solution_, &common_);
  cholmod_free_dense(&work_y_, &common_);
  cholmod_free_dense(&work_e_, &common_);
  cholmod_free_factor(&factor_, &common_);
  cholmod_finish(&common_);
}

cholmod_sparse CholmodNormalSolver::NormalMatrixView() {
  cholmod_sparse a{};
  a.nrow = normal_.size();
  a.ncol = normal_.size();
  a.nzmax = normal_.nonzeros();
  a.p = normal_.col_ptr();
  a.i = normal_.row_index();
  a.x = normal_.values();
  a.stype = -1;  // lower triangle stored
  a.itype = CHOLMOD_INT;
  a.xtype = CHOLMOD_REAL;
  a.dtype = CHOLMOD_DOUBLE;
  a.sorted = 1;
  a.packed = 1;
  return a;
}

LinearSolverStatus CholmodNormalSolver::DoAnalyze(std::string* message) {
  cholmod_free_factor(&factor_, &common_);
  normal_.Analyze(jacobian_, NormalMatrixBuilder::Storage::kLower);
  cholmod_sparse a = NormalMatrixView();
  factor_ = cholmod_analyze(&a, &common_);
  if (factor_ == nullptr) {
    const LinearSolverStatus status =
        TranslateCholmodStatus(common_.status, "cholmod_analyze", message);
    return status == LinearSolverStatus::kSuccess ? LinearSolverStatus::kFailure : status;
  }
  return LinearSolverStatus::kSuccess;
}

LinearSolverStatus CholmodNormalSolver::DoFactorize(std::string* message) {
  const double start = WallTimeSeconds();
  normal_.Compute(jacobian_);
  stats_.time_normal_matrix += WallTimeSeconds() - start;
  cholmod_sparse a = NormalMatrixView();
  cholmod_factorize(&a, factor_, &common_);
  const LinearSolverStatus status =
      TranslateCholmodStatus(common_.status, "cholmod_factorize", message);
  if (status != LinearSolverStatus::kSuccess) return status;
  if (factor_->minor < factor_->n) {  // defensive: CHOLMOD sets this with NOT_POSDEF
    if (message != nullptr) *message = "cholmod_factorize: J J^T not positive definite";
    return LinearSolverStatus::kSingular;
  }
  // cholmod_rcond = (min diag(L) / max diag(L))^2 for LL^T: an estimate for J
  // J^T.
  return CheckReciprocalCondition(cholmod_rcond(factor_, &common_),
                                  options_.min_reciprocal_condition, "cholmod_factorize", message);
}

LinearSolverStatus CholmodNormalSolver::DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                                                std::string* message) {
  rhs_ = f;
  cholmod_dense b = DenseColumnView(&rhs_);
  const int ok = cholmod_solve2(CHOLMOD_A, factor_, &b, nullptr, &solution_, nullptr, &work_y_,
                                &work_e_, &common_);
  if (!ok || solution_ == nullptr) {
    const LinearSolverStatus status =
        TranslateCholmodStatus(common_.status, "cholmod_solve2", message);
    return status == LinearSolverStatus::kSuccess ? LinearSolverStatus::kFailure : status;
  }
  const Eigen::Map<const Eigen::VectorXd> y(static_cast<const double*>(solution_->x), f.size());
  ApplyMinusTranspose(y, dx);
  return LinearSolverStatus::kSuccess;
}

}  // namespace sailtraj
