// Minimum-norm step by Eigen's dense LLT of J J^T: O(m^3), for small problems
// and tests.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "sailtraj/solver/internal/min_norm_solver_base.h"

namespace sailtraj {

class DenseSolver final : public MinNormSolverBase {
 public:
  explicit DenseSolver(const LinearSolverOptions& options) : MinNormSolverBase(options) {}
  LinearSolverType type() const override { return LinearSolverType::kDense; }

 private:
  LinearSolverStatus DoAnalyze(std::string* message) override;
  LinearSolverStatus DoFactorize(std::string* message) override;
  LinearSolverStatus DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                             std::string* message) override;

  Eigen::MatrixXd jacobian_dense_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace sailtraj
