// The paper's line search (Eq. 55) as a GlobalizedStep: alpha_max when it decreases ||F||_2
// enough, else golden section on [alpha_min, alpha_max], then alpha_min, then the small step.
#pragma once

#include <Eigen/Core>

#include "sailtraj/solver/gauss_newton.h"
#include "sailtraj/solver/internal/globalized_step.h"

namespace sailtraj::internal {

class TrialEvaluator;

class LineSearchStep final : public GlobalizedStep {
 public:
  explicit LineSearchStep(const GaussNewtonOptions& options) : options_(options) {}
  StepResult Compute(const StepInput& input) override;
  void Take(Eigen::VectorXd* x, Eigen::VectorXd* f) const override;

 private:
  // Golden section for the smallest ||F||_2 within line_search_max_evaluations, then alpha_min
  // when no trial decreased ||F||_2 (norm).
  void GoldenSection(TrialEvaluator* search, double norm) const;

  const GaussNewtonOptions& options_;
  const Eigen::VectorXd* dx_ = nullptr;  // of the last Compute
  double alpha_ = 0.0;
  Eigen::VectorXd f_;
};

}  // namespace sailtraj::internal
