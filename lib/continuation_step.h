// The one step-length controller of sailtraj's continuations (a utility like text_file.h: pure
// step-length logic, no physics), and the secant formula their predictors share.
//
// The design's rule (paper Sec. 7.2 and sailtraj's additions; the defaults): a failed step is
// retried from the last converged solution with half the step, at most max_halvings times in
// the continuation; the step grows back (doubling) after two successes in a row, up to the
// nominal step. With fast/slow iteration counts the step also adapts to how hard the previous
// step was: a quick step doubles the next (beyond the nominal step), a slow one halves it (not
// counted as a failure). A failure may ask for one retry of the same step first (a predicted
// step retried unpredicted, D94; a pole-sitter step retried with a tighter IPOPT setting).
// Serves spacecraft 1's stages, spacecraft 2's departure continuation, the optimiser's
// continuation to the fold and the pole-sitter's continuation in d_max.
//
// The orbit families' rule (scenarios/orbits/orbit_continuation.h; Options::from_taken_step):
// the step is a magnitude; a failure shrinks the step actually taken by `shrink` and ends the
// continuation when that is below min_step; a success within fast_iterations grows the taken
// step by `grow`, and the step never exceeds max_step.
#pragma once

#include <climits>
#include <cmath>
#include <limits>

namespace sailtraj {

class ContinuationStep {
 public:
  struct Options {
    int max_halvings = INT_MAX;     // failures allowed; the next one ends the continuation
    int fast_iterations = INT_MIN;  // converged in <= this many iterations: grow (INT_MIN: off)
    int slow_iterations = 0;        // converged in more than this many: halve (0 = off)
    bool regrow = true;             // two successes in a row double a step below the nominal one
    // The orbit families' rule (the file comment); shrink, grow, min_step and max_step apply
    // only with it.
    bool from_taken_step = false;
    double shrink = 0.5, grow = 2.0;
    double min_step = 0.0;
    double max_step = std::numeric_limits<double>::infinity();
  };

  // `nominal`: the paper's step (signed). fast/slow: 0 disables that rule.
  ContinuationStep(double nominal, int max_halvings, int fast_iterations = 0,
                   int slow_iterations = 0)
      : ContinuationStep(nominal,
                         Options{max_halvings, fast_iterations > 0 ? fast_iterations : INT_MIN,
                                 slow_iterations}) {}
  ContinuationStep(double nominal, const Options& options)
      : nominal_(nominal), step_(nominal), o_(options) {}

  double step() const { return step_; }
  int halvings() const { return halvings_; }

  // The next target from `done` towards `to`: `to` itself when within one step.
  double Next(double done, double to) const {
    return std::abs(to - done) <= std::abs(step_) * (1 + 1e-12) ? to : done + step_;
  }

  // With a predictor (TransferOptions::secant_predictor): whether the next step may start from
  // a prediction. False right after a failure that asked for a retry, when the same step is
  // retried from the last solution itself (D94).
  bool MayPredict() const { return !retry_unpredicted_; }
  bool Retrying() const { return retry_unpredicted_; }

  // A step did not converge: false when the halving budget is spent (the continuation
  // fails), else the step is halved. With `retry` (a step that started from a prediction) the
  // same step is first retried without it (not counted as a halving).
  bool OnFailure(bool retry = false) {
    retry_unpredicted_ = retry;
    if (retry) return true;
    if (++halvings_ > o_.max_halvings) return false;
    step_ *= 0.5;
    streak_ = 0;
    return true;
  }
  // The orbit families' rule: the step `taken` failed; false when |taken| * shrink is below
  // min_step (the continuation fails), else that is the next step.
  bool OnFailureOfTaken(double taken) {
    const double smaller = std::abs(taken) * o_.shrink;
    if (smaller < o_.min_step) return false;
    step_ = smaller;
    return true;
  }

  // A step converged in `iterations` Gauss-Newton iterations.
  void OnSuccess(int iterations) {
    retry_unpredicted_ = false;
    if (o_.slow_iterations > 0 && iterations > o_.slow_iterations) {
      step_ *= 0.5;
      streak_ = 0;
    } else if (iterations <= o_.fast_iterations) {
      step_ *= 2;
      streak_ = 0;
    } else if (o_.regrow && ++streak_ >= 2 && std::abs(step_) < std::abs(nominal_)) {
      step_ *= 2;
      streak_ = 0;
    }
  }
  // The orbit families' rule: the step `taken` converged in `iterations`.
  void OnSuccessOfTaken(double taken, int iterations) {
    const double t = std::abs(taken);
    step_ = iterations <= o_.fast_iterations ? std::min(o_.max_step, t * o_.grow)
                                             : std::min(o_.max_step, std::max(step_, t));
  }

 private:
  double nominal_, step_;
  Options o_;
  int halvings_ = 0, streak_ = 0;
  bool retry_unpredicted_ = false;
};

// The secant through two converged points of a continuation, (done_before, x_before) and
// (done, x), evaluated at `next`: x + (next - done) / (done - done_before) (x - x_before).
// T is a double or an Eigen vector; the caller makes sure done != done_before.
template <typename T>
T SecantExtrapolate(const T& x_before, double done_before, const T& x, double done, double next) {
  return x + ((next - done) / (done - done_before)) * (x - x_before);
}

}  // namespace sailtraj
