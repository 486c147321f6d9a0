#include "sailtraj/solver/internal/umfpack_normal_solver.h"

#include "sailtraj/solver/internal/backend_status.h"
#include "sailtraj/solver/internal/suitesparse_memory.h"

namespace sailtraj {

UmfpackNormalSolver::UmfpackNormalSolver(const LinearSolverOptions& options)
    : MinNormSolverBase(options) {
  internal::UseAlignedSuiteSparseMemory();
  umfpack_di_defaults(control_);
  control_[UMFPACK_PRL] = 0;  // the library never prints
  if (options_.umfpack_symmetric_strategy) {
    control_[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
  }
}

UmfpackNormalSolver::~UmfpackNormalSolver() { FreeAll(); }

void UmfpackNormalSolver::FreeAll() {
  if (numeric_ != nullptr) umfpack_di_free_numeric(&numeric_);
  if (symbolic_ != nullptr) umfpack_di_free_symbolic(&symbolic_);
  numeric_ = nullptr;
  symbolic_ = nullptr;
}

LinearSolverStatus UmfpackNormalSolver::DoAnalyze(std::string* message) {
  FreeAll();
  normal_.Analyze(jacobian_, NormalMatrixBuilder::Storage::kFull);
  const int m = normal_.size();
  const int status = umfpack_di_symbolic(m, m, normal_.col_ptr(), normal_.row_index(), nullptr,
                                         &symbolic_, control_, info_);
  return TranslateUmfpackStatus(status, "umfpack_di_symbolic", message);
}

LinearSolverStatus UmfpackNormalSolver::DoFactorize(std::string* message) {
  const double start = WallTimeSeconds();
  normal_.Compute(jacobian_);
  stats_.time_normal_matrix += WallTimeSeconds() - start;
  if (numeric_ != nullptr) umfpack_di_free_numeric(&numeric_);
  numeric_ = nullptr;
  const int status = umfpack_di_numeric(normal_.col_ptr(), normal_.row_index(), normal_.values(),
                                        symbolic_, &numeric_, control_, info_);
  const LinearSolverStatus result = TranslateUmfpackStatus(status, "umfpack_di_numeric", message);
  if (result != LinearSolverStatus::kSuccess) return result;
  // Info[UMFPACK_RCOND] = min |U_ii| / max |U_ii|.
  return CheckReciprocalCondition(info_[UMFPACK_RCOND], options_.min_reciprocal_condition,
                                  "umfpack_di_numeric", message);
}

LinearSolverStatus UmfpackNormalSolver::DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                                                std::string* message) {
  y_.resize(f.size());
  const int status =
      umfpack_di_solve(UMFPACK_A, normal_.col_ptr(), normal_.row_index(), normal_.values(),
                       y_.data(), f.data(), numeric_, control_, info_);
  const LinearSolverStatus result = TranslateUmfpackStatus(status, "umfpack_di_solve", message);
  if (result != LinearSolverStatus::kSuccess) return result;
  ApplyMinusTranspose(y_, dx);
  return LinearSolverStatus::kSuccess;
}

}  // namespace sailtraj
