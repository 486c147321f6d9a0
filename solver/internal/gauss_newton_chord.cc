// The chord (simplified Newton) step of GaussNewtonOptions::reuse_factorization_ratio (D105).
#include "sailtraj/solver/internal/gauss_newton_minimizer.h"
#include "sailtraj/solver/internal/min_norm_solver_base.h"
#include "sailtraj/solver/internal/trial_evaluator.h"

namespace sailtraj::internal {

// The last full step contracted ||F||_2 by reuse_factorization_ratio or more, so J of that
// step, still factorized, gives the step from here too (no Jacobian, no factorization). Taken
// when it contracts ||F||_2 by that ratio again; otherwise the Jacobian is evaluated at X_k as
// usual and the trial is lost (one residual, one solve).
bool GaussNewtonMinimizer::ChordStep(double max_abs) {
  IterationState& st = state_;
  GaussNewtonSummary& s = st.summary;
  st.chord_ready = false;
  if (linear_solver_.Solve(st.f, &st.dx, &st.linear_message) == LinearSolverStatus::kSuccess) {
    double t = WallTimeSeconds();
    // ||J_old DX + F|| / ||F||: how well the old factorization solved its own system.
    const double linear_residual = (st.jacobian * st.dx + st.f).norm() / st.norm;
    st.time_step_check += WallTimeSeconds() - t;
    t = WallTimeSeconds();
    TrialEvaluator full(system_, *st.x, st.dx);
    const double trial_norm = full.Evaluate(1.0);
    ++s.num_residual_evaluations;
    s.time_line_search += WallTimeSeconds() - t;
    if (linear_residual <= options_.max_linear_relative_residual &&
        trial_norm <= options_.reuse_factorization_ratio * st.norm) {
      IterationRecord record = NewRecord(max_abs, st.dx.norm(), linear_residual);
      record.alpha = 1.0;
      record.line_search_evaluations = 1;
      record.chord = true;
      ++s.num_chord_steps;
      *st.x += st.dx;
      st.f = full.best_f();
      FinishStep(&record, false);  // contracted by the ratio: the next may be a chord step too
      return true;
    }
  }
  ++s.num_chord_rejections;
  return false;
}

}  // namespace sailtraj::internal
