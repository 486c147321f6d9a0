// The watchdog's steps (GaussNewtonOptions::watchdog_steps): its non-monotone full step and
// the return to its reference point (D103), its restart from the initial X (D106) and the
// choice of the returned X.
#include "sailtraj/solver/internal/gauss_newton_minimizer.h"
#include "sailtraj/solver/internal/min_norm_solver_base.h"
#include "sailtraj/solver/internal/trial_evaluator.h"

namespace sailtraj::internal {

// The full step DX when it decreases ||F||_2 below the reference's, or raises it within the
// watchdog's limits; else, after such rising steps, back to the reference (kTaken either way).
// kNotTaken: the step is globalised from X_k.
GaussNewtonMinimizer::StepStatus GaussNewtonMinimizer::WatchdogStep(IterationRecord* record) {
  IterationState& st = state_;
  GaussNewtonSummary& s = st.summary;
  WatchdogState& wd = st.watchdog;
  if (!wd.enabled || wd.globalizing || wd.abandoned) return StepStatus::kNotTaken;
  const double t = WallTimeSeconds();
  if (wd.rising_steps == 0) {
    wd.x_ref = *st.x;
    wd.f_ref = st.f;
    wd.norm_ref = st.norm;
  }
  TrialEvaluator full(system_, *st.x, st.dx);
  const double trial_norm = full.Evaluate(1.0);
  ++s.num_residual_evaluations;
  record->alpha = 1.0;
  record->line_search_evaluations = 1;
  const bool decrease = trial_norm <= (1.0 - 1e-4) * wd.norm_ref;
  StepStatus status = StepStatus::kNotTaken;
  if (decrease || (wd.rising_steps < options_.watchdog_steps &&
                   trial_norm <= options_.watchdog_max_increase * wd.norm_ref)) {
    wd.rising_steps = decrease ? 0 : wd.rising_steps + 1;
    if (!decrease) ++s.num_nonmonotone_steps;
    record->nonmonotone = !decrease;
    *st.x += st.dx;
    st.f = full.best_f();
    status = StepStatus::kTaken;
  } else if (wd.rising_steps > 0) {
    // The excursion did not pay: back to the reference point, globalised from there.
    *st.x = wd.x_ref;
    st.f = wd.f_ref;
    wd.rising_steps = 0;
    wd.globalizing = true;
    ++s.num_watchdog_restores;
    record->alpha = 0.0;
    record->watchdog_restore = true;
    status = StepStatus::kTaken;
  }
  s.time_line_search += WallTimeSeconds() - t;
  return status;
}

// Only after full steps that raised ||F||_2: a monotone solve has nothing to give up.
bool GaussNewtonMinimizer::MayRestart() const {
  const WatchdogState& wd = state_.watchdog;
  return wd.enabled && !wd.abandoned && state_.summary.num_nonmonotone_steps > 0;
}

// The watchdog gives up: X back to the initial X, monotone from here on, the stall rules
// counting from here (the record's step is none).
void GaussNewtonMinimizer::RestartFromInitial(IterationRecord* record) {
  IterationState& st = state_;
  WatchdogState& wd = st.watchdog;
  *st.x = wd.x_start;
  st.f = wd.f_start;
  wd.abandoned = true;
  wd.globalizing = false;
  wd.rising_steps = 0;
  ++st.summary.num_watchdog_restarts;
  record->alpha = 0.0;
  record->small_step = false;
  record->watchdog_restart = true;
  globalized_step_->Restart();  // the dogleg's radius, as at the start
  st.chord_ready = false;       // the factorization is of another point
  st.best_norm = st.f.norm();
  st.since_best = 0;
  st.monotone_from = record->iteration + 1;
}

// An unconverged solve returns the better of X and the watchdog's reference point.
void GaussNewtonMinimizer::KeepBetterOfReference() {
  IterationState& st = state_;
  const WatchdogState& wd = st.watchdog;
  if (wd.rising_steps > 0 && !(NormOrNaN(st.f) <= wd.norm_ref)) {
    *st.x = wd.x_ref;
    st.f = wd.f_ref;
  }
}

}  // namespace sailtraj::internal
