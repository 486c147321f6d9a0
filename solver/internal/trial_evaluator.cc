#include "sailtraj/solver/internal/trial_evaluator.h"

namespace sailtraj::internal {

TrialEvaluator::TrialEvaluator(const NonlinearSystem& system, const Eigen::VectorXd& x,
                               const Eigen::VectorXd& dx)
    : system_(system), x_(x), dx_(dx), trial_(x.size()), f_trial_(system.NumConstraints()) {}

double TrialEvaluator::Evaluate(double alpha) {
  ++evaluations_;
  trial_ = x_ + alpha * dx_;
  const bool ok = system_.EvaluateResidual(trial_, &f_trial_) && f_trial_.allFinite();
  const double phi = ok ? f_trial_.norm() : kInf;
  if (phi < best_phi_ || best_alpha_ < 0.0) {
    best_phi_ = phi;
    best_alpha_ = alpha;
    best_f_ = f_trial_;
  }
  return phi;
}

}  // namespace sailtraj::internal
