// The dogleg trust region (D61) as a GlobalizedStep: trials on the path from the Cauchy step
// of 0.5 ||F + J p||^2, -t J^T F, to the minimum-norm step DX, within the trust radius, until
// one has a ratio of actual to predicted decrease of ||F||^2 above trust_accept_ratio (at most
// line_search_max_evaluations trials). The radius is updated after each trial and carried to
// the next iteration.
#pragma once

#include <Eigen/Core>

#include "sailtraj/solver/gauss_newton.h"
#include "sailtraj/solver/internal/gauss_newton_common.h"
#include "sailtraj/solver/internal/globalized_step.h"

namespace sailtraj::internal {

class DoglegStep final : public GlobalizedStep {
 public:
  explicit DoglegStep(const GaussNewtonOptions& options)
      : options_(options), radius_(options.initial_trust_radius) {}
  // The accepted trial, or else the trial of smallest ||F|| when it decreased ||F||; failed
  // (kStalled, or kNonFinite when no trial was finite) when none did.
  StepResult Compute(const StepInput& input) override;
  void Take(Eigen::VectorXd* x, Eigen::VectorXd* f) const override;
  void Restart() override { radius_ = options_.initial_trust_radius; }

 private:
  // The trials of one iteration; norm2 = inf when none was finite.
  struct Trials {
    Eigen::VectorXd step, f;
    double norm2 = kInf;
    int evaluations = 0;
  };
  Trials Search(const StepInput& input);

  const GaussNewtonOptions& options_;
  double radius_;  // 0 before the first step: the first full step's length
  Trials best_;
};

}  // namespace sailtraj::internal
