// phi(alpha) = ||F(x + alpha dx)||_2 along one Gauss-Newton step, keeping the best trial point:
// the full-step trials of the chord and watchdog steps and the line search of Eq. 55 use it.
#pragma once

#include <Eigen/Core>

#include "sailtraj/solver/internal/gauss_newton_common.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj::internal {

class TrialEvaluator {
 public:
  // x and dx are referenced, not copied: they must outlive the evaluator.
  TrialEvaluator(const NonlinearSystem& system, const Eigen::VectorXd& x,
                 const Eigen::VectorXd& dx);

  // phi(alpha), inf where F is not finite; the trial becomes the best when phi is smaller than
  // the best so far (or it is the first since Reset).
  double Evaluate(double alpha);
  int evaluations() const { return evaluations_; }
  double best_alpha() const { return best_alpha_; }
  double best_phi() const { return best_phi_; }
  const Eigen::VectorXd& best_f() const { return best_f_; }
  // Forgets the best trial (not the evaluation count).
  void Reset() {
    best_alpha_ = -1.0;
    best_phi_ = kInf;
  }

 private:
  const NonlinearSystem& system_;
  const Eigen::VectorXd& x_;
  const Eigen::VectorXd& dx_;
  Eigen::VectorXd trial_;
  Eigen::VectorXd f_trial_;
  Eigen::VectorXd best_f_;
  double best_alpha_ = -1.0;
  double best_phi_ = kInf;
  int evaluations_ = 0;
};

}  // namespace sailtraj::internal
