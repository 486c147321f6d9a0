// The globalised Gauss-Newton step as a strategy: from X_k along the minimum-norm step DX, a
// point that decreases ||F||_2 (GaussNewtonOptions::globalization). Compute searches and
// reports; Take moves X and F to the point found. The minimizer decides between the two (a
// watchdog restart takes no step, D106).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "sailtraj/solver/gauss_newton.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj::internal {

// X_k, F(X_k), J(X_k) and the step. All referenced, they outlive Compute and Take.
struct StepInput {
  const NonlinearSystem& system;
  const SparseMatrixd& jacobian;
  const Eigen::VectorXd& x;
  const Eigen::VectorXd& f;
  const Eigen::VectorXd& dx;   // the minimum-norm step of Eq. 54
  const Eigen::VectorXd& jdx;  // J DX
  double norm;                 // ||F(X_k)||_2
  double step_norm;            // ||DX||_2 (the record's)
  int iteration;               // k, for the messages
};

struct StepResult {
  int evaluations = 0;        // residual evaluations
  double alpha = 0.0;         // the record's alpha
  double trust_radius = 0.0;  // the record's (0: the line search)
  bool small_step = false;    // the line search's small step
  bool full_step = false;     // all of DX: ends the watchdog's globalisation after a return
  bool short_step = false;    // less than alpha_min of DX (the watchdog's restart criterion)
  // No point to take: the solve ends with failure and message, unless restart_may_rescue and
  // the watchdog can still restart from the initial X.
  bool failed = false;
  bool restart_may_rescue = false;
  GaussNewtonTermination failure = GaussNewtonTermination::kNotRun;
  std::string message;
};

class GlobalizedStep {
 public:
  virtual ~GlobalizedStep() = default;
  virtual StepResult Compute(const StepInput& input) = 0;
  // X += the step found by the last Compute, F = F there (not after a failed Compute).
  virtual void Take(Eigen::VectorXd* x, Eigen::VectorXd* f) const = 0;
  // The watchdog's restart from the initial X: the strategy's state as at the start.
  virtual void Restart() {}
};

// The dogleg when options.globalization is kDogleg and use_line_search, else the line search
// (which takes alpha_max without a search when use_line_search is false).
std::unique_ptr<GlobalizedStep> CreateGlobalizedStep(const GaussNewtonOptions& options);

}  // namespace sailtraj::internal
