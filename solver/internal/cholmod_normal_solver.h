// Minimum-norm step by CHOLMOD supernodal LLT of the symmetric positive
// definite J J^T (lower triangle): cholmod_analyze once per pattern of J,
// cholmod_factorize every Factorize.
#pragma once

#include <cholmod.h>

#include "sailtraj/solver/internal/min_norm_solver_base.h"
#include "sailtraj/solver/internal/normal_matrix.h"

namespace sailtraj {

class CholmodNormalSolver final : public MinNormSolverBase {
 public:
  explicit CholmodNormalSolver(const LinearSolverOptions& options);
  ~CholmodNormalSolver() override;
  CholmodNormalSolver(const CholmodNormalSolver&) = delete;
  CholmodNormalSolver& operator=(const CholmodNormalSolver&) = delete;
  LinearSolverType type() const override { return LinearSolverType::kCholmod; }

 private:
  LinearSolverStatus DoAnalyze(std::string* message) override;
  LinearSolverStatus DoFactorize(std::string* message) override;
  LinearSolverStatus DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                             std::string* message) override;
  cholmod_sparse NormalMatrixView();

  NormalMatrixBuilder normal_;  // lower triangle of J J^T
  cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* solution_ = nullptr;  // reused by cholmod_solve2
  cholmod_dense* work_y_ = nullptr;
  cholmod_dense* work_e_ = nullptr;
  Eigen::VectorXd rhs_;
};

}  // namespace sailtraj
