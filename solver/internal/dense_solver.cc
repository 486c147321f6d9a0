#include "sailtraj/solver/internal/dense_solver.h"

#include "sailtraj/solver/internal/backend_status.h"

namespace sailtraj {

LinearSolverStatus DenseSolver::DoAnalyze(std::string* message) {
  return LinearSolverStatus::kSuccess;
}

LinearSolverStatus DenseSolver::DoFactorize(std::string* message) {
  const double start = WallTimeSeconds();
  jacobian_dense_ = Eigen::MatrixXd(jacobian_);
  const Eigen::MatrixXd normal = jacobian_dense_ * jacobian_dense_.transpose();
  stats_.time_normal_matrix += WallTimeSeconds() - start;
  llt_.compute(normal);
  const LinearSolverStatus status = TranslateEigenStatus(llt_.info(), "Eigen::LLT", message);
  if (status != LinearSolverStatus::kSuccess) return status;
  return CheckReciprocalCondition(llt_.rcond(), options_.min_reciprocal_condition, "Eigen::LLT",
                                  message);
}

LinearSolverStatus DenseSolver::DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                                        std::string* message) {
  *dx = -(jacobian_dense_.transpose() * llt_.solve(f));
  return LinearSolverStatus::kSuccess;
}

}  // namespace sailtraj
