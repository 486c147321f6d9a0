// Minimum-norm step by UMFPACK LU of J J^T (the paper's choice, Sec. 5.5 and
// Ref. [28]): umfpack_di_symbolic once per pattern of J, umfpack_di_numeric
// every Factorize.
#pragma once

#include <umfpack.h>

#include <vector>

#include "sailtraj/solver/internal/min_norm_solver_base.h"
#include "sailtraj/solver/internal/normal_matrix.h"

namespace sailtraj {

class UmfpackNormalSolver final : public MinNormSolverBase {
 public:
  explicit UmfpackNormalSolver(const LinearSolverOptions& options);
  ~UmfpackNormalSolver() override;
  UmfpackNormalSolver(const UmfpackNormalSolver&) = delete;
  UmfpackNormalSolver& operator=(const UmfpackNormalSolver&) = delete;
  LinearSolverType type() const override { return LinearSolverType::kUmfpack; }

 private:
  LinearSolverStatus DoAnalyze(std::string* message) override;
  LinearSolverStatus DoFactorize(std::string* message) override;
  LinearSolverStatus DoSolve(const Eigen::VectorXd& f, Eigen::VectorXd* dx,
                             std::string* message) override;
  void FreeAll();

  NormalMatrixBuilder normal_;  // full storage of J J^T
  void* symbolic_ = nullptr;
  void* numeric_ = nullptr;
  double control_[UMFPACK_CONTROL];
  double info_[UMFPACK_INFO];
  Eigen::VectorXd y_;  // (J J^T)^{-1} f
};

}  // namespace sailtraj
