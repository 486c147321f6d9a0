// Step-length control of the design's continuations (paper Sec. 7.2 and sailtraj's additions):
// a failed step is retried from the last converged solution with half the step, at most
// max_halvings times in the continuation; the step grows back (doubling) after two successes
// in a row, up to the nominal step. With TransferOptions' fast/slow iteration counts the step
// also adapts to how hard the previous step was: a quick step doubles the next (beyond the
// nominal step), a slow one halves it (not counted as a failure). With a predictor, a
// predicted step that fails is retried once unpredicted before it is halved. Shared by
// spacecraft 1's stages and spacecraft 2's departure continuation.
#pragma once

#include <cmath>

namespace sailtraj {

class ContinuationStep {
 public:
  // `nominal`: the paper's step (signed). fast/slow: 0 disables that rule.
  ContinuationStep(double nominal, int max_halvings, int fast_iterations = 0,
                   int slow_iterations = 0)
      : nominal_(nominal),
        step_(nominal),
        max_halvings_(max_halvings),
        fast_(fast_iterations),
        slow_(slow_iterations) {}

  double step() const { return step_; }
  int halvings() const { return halvings_; }

  // The next target from `done` towards `to`: `to` itself when within one step.
  double Next(double done, double to) const {
    return std::abs(to - done) <= std::abs(step_) * (1 + 1e-12) ? to : done + step_;
  }

  // With a predictor (TransferOptions::secant_predictor): whether the next step may start from
  // a prediction. False right after a predicted step failed, when the same step is retried
  // from the last solution itself (D94).
  bool MayPredict() const { return !retry_unpredicted_; }

  // A step did not converge: false when the halving budget is spent (the continuation
  // fails), else the step is halved. A step that started from a prediction is first retried
  // with the same step and without it (not counted as a halving).
  bool OnFailure(bool predicted = false) {
    retry_unpredicted_ = predicted;
    if (predicted) return true;
    if (++halvings_ > max_halvings_) return false;
    step_ *= 0.5;
    streak_ = 0;
    return true;
  }

  // A step converged in `iterations` Gauss-Newton iterations.
  void OnSuccess(int iterations) {
    retry_unpredicted_ = false;
    if (slow_ > 0 && iterations > slow_) {
      step_ *= 0.5;
      streak_ = 0;
    } else if (fast_ > 0 && iterations <= fast_) {
      step_ *= 2;
      streak_ = 0;
    } else if (++streak_ >= 2 && std::abs(step_) < std::abs(nominal_)) {
      step_ *= 2;
      streak_ = 0;
    }
  }

 private:
  double nominal_, step_;
  int max_halvings_, fast_, slow_;
  int halvings_ = 0, streak_ = 0;
  bool retry_unpredicted_ = false;
};

}  // namespace sailtraj
