#include "sailtraj/solver/internal/gauss_newton_minimizer.h"

#include <utility>

#include "sailtraj/solver/internal/min_norm_solver_base.h"

namespace sailtraj::internal {
namespace {

GaussNewtonTermination FromLinearStatus(LinearSolverStatus status) {
  switch (status) {
    case LinearSolverStatus::kSingular:
      return GaussNewtonTermination::kSingular;
    case LinearSolverStatus::kNonFinite:
      return GaussNewtonTermination::kNonFinite;
    default:
      return GaussNewtonTermination::kLinearSolverFailure;
  }
}

// The counts and times the iterations accumulate, from 0 (the summary's other fields kept).
void ZeroCounters(GaussNewtonSummary* s) {
  using S = GaussNewtonSummary;
  for (int S::*count :
       {&S::num_iterations, &S::num_residual_evaluations, &S::num_jacobian_evaluations,
        &S::num_small_steps, &S::num_nonmonotone_steps, &S::num_watchdog_restores,
        &S::num_watchdog_restarts, &S::num_chord_steps, &S::num_chord_rejections})
    s->*count = 0;
  for (double S::*time : {&S::time_jacobian, &S::time_line_search, &S::time_jacobian_check})
    s->*time = 0.0;
}

}  // namespace

GaussNewtonMinimizer::GaussNewtonMinimizer(const GaussNewtonOptions& options,
                                           const NonlinearSystem& system,
                                           MinNormLinearSolver* linear_solver, Eigen::VectorXd* x,
                                           GaussNewtonSummary summary, double start)
    : options_(options),
      system_(system),
      linear_solver_(*linear_solver),
      globalized_step_(CreateGlobalizedStep(options)) {
  state_.x = x;
  state_.summary = std::move(summary);
  state_.start_time = start;
}

GaussNewtonSummary GaussNewtonMinimizer::Minimize() {
  if (IterationZero()) {
    for (state_.iteration = 0; !state_.done; ++state_.iteration) Iterate();
  }
  return std::move(state_.summary);
}

// The counters, F(X_0), the watchdog's initial point and the optional Jacobian check.
bool GaussNewtonMinimizer::IterationZero() {
  IterationState& st = state_;
  GaussNewtonSummary& s = st.summary;
  st.linear_before = linear_solver_.statistics();
  ZeroCounters(&s);

  const int m = system_.NumConstraints();
  const int n = system_.NumVariables();
  st.f.resize(m);
  ++s.num_residual_evaluations;
  const bool initial_ok = system_.EvaluateResidual(*st.x, &st.f) && st.f.allFinite();
  s.initial_max_abs_residual = s.final_max_abs_residual = MaxAbsOrNaN(st.f);
  s.initial_residual_norm = s.final_residual_norm = NormOrNaN(st.f);
  WatchdogState& wd = st.watchdog;
  wd.enabled = options_.watchdog_steps > 0 && options_.use_line_search;
  if (wd.enabled) {
    wd.x_start = *st.x;
    wd.f_start = st.f;
  }
  if (!initial_ok) {
    Terminate(GaussNewtonTermination::kNonFinite, "the residual is not finite at the initial X");
    return false;
  }
  if (options_.check_jacobian) {
    const double t = WallTimeSeconds();
    CheckJacobian(system_, *st.x, options_.jacobian_check_options, &s.jacobian_check);
    s.jacobian_checked = true;
    s.num_residual_evaluations += 2 * n;
    ++s.num_jacobian_evaluations;
    s.time_jacobian_check = WallTimeSeconds() - t;
  }
  st.jacobian = system_.JacobianPattern();
  st.f_jacobian.resize(m);
  st.dx.resize(n);
  st.norm = st.f.norm();
  st.best_norm = st.norm;
  return true;
}

// One iteration k: terminate, or one step (a chord step, the watchdog's, or a globalised one)
// recorded.
void GaussNewtonMinimizer::Iterate() {
  const double max_abs = MaxAbs(state_.f);
  if (CheckTermination(max_abs)) return;
  if (state_.chord_ready && ChordStep(max_abs)) return;
  if (!ComputeStep()) return;
  IterationRecord record = NewRecord(max_abs, state_.dx.norm(), state_.linear_residual);
  StepStatus status = WatchdogStep(&record);
  if (status == StepStatus::kNotTaken) status = GlobalizedStepFromX(&record);
  if (status == StepStatus::kTerminated) return;
  if (status == StepStatus::kRestart) RestartFromInitial(&record);
  FinishStep(&record, status == StepStatus::kRestart);
}

// Converged, aborted, stalled (where the watchdog may restart instead) or out of iterations.
bool GaussNewtonMinimizer::CheckTermination(double max_abs) {
  if (max_abs <= options_.constraint_tolerance) {
    Terminate(GaussNewtonTermination::kConverged,
              "max|F| " + Format("%.3e", max_abs) + " <= constraint_tolerance " +
                  Format("%.3e", options_.constraint_tolerance));
    return true;
  }
  if (options_.should_abort && options_.should_abort()) {
    Terminate(GaussNewtonTermination::kAborted, "stopped by the caller (should_abort)");
    return true;
  }
  const Stall stall = StallRule();
  if (stall != Stall::kNone && MayRestart()) {
    // The watchdog's excursions ended in a stall: it gives up (no step from X_k).
    IterationRecord record = NewRecord(max_abs, 0.0, 0.0);
    RestartFromInitial(&record);
    FinishStep(&record, true);
    return true;
  }
  if (stall != Stall::kNone) {
    Terminate(GaussNewtonTermination::kStalled, StallMessage(stall));
    return true;
  }
  if (state_.iteration >= options_.max_iterations) {
    Terminate(GaussNewtonTermination::kIterationLimit,
              "max_iterations " + std::to_string(options_.max_iterations) +
                  " reached with max|F| " + Format("%.3e", max_abs));
    return true;
  }
  return false;
}

// The one stall predicate: no new best for stall_iterations steps, else (progress_window)
// less than a factor progress_min_reduction over the window since the last restart.
GaussNewtonMinimizer::Stall GaussNewtonMinimizer::StallRule() const {
  const IterationState& st = state_;
  if (options_.stall_iterations > 0 && st.since_best >= options_.stall_iterations) {
    return Stall::kNoNewBest;
  }
  const int k = st.iteration, window = options_.progress_window;
  if (window > 0 && k - window >= st.monotone_from &&
      !(st.norm * options_.progress_min_reduction <=
        st.summary.iterations[k - window].residual_norm)) {
    return Stall::kNoProgress;
  }
  return Stall::kNone;
}

std::string GaussNewtonMinimizer::StallMessage(Stall stall) const {
  const IterationState& st = state_;
  if (stall == Stall::kNoNewBest) {
    return "||F||_2 has not fallen below (1 - " +
           Format("%g", options_.stall_min_relative_decrease) + ") x its best " +
           Format("%.3e", st.best_norm) + " for " + std::to_string(options_.stall_iterations) +
           " iterations";
  }
  const int window = options_.progress_window;
  return "||F||_2 fell by less than a factor " + Format("%g", options_.progress_min_reduction) +
         " in the last " + std::to_string(window) + " iterations (" +
         Format("%.3e", st.summary.iterations[st.iteration - window].residual_norm) + " -> " +
         Format("%.3e", st.norm) + ")";
}

// J(X_k), its factorization and the minimum-norm step of Eq. 54, checked to solve J DX = -F.
bool GaussNewtonMinimizer::ComputeStep() {
  IterationState& st = state_;
  GaussNewtonSummary& s = st.summary;
  const std::string k = std::to_string(st.iteration);
  double t = WallTimeSeconds();
  ++s.num_jacobian_evaluations;
  const bool jacobian_ok =
      system_.EvaluateJacobian(*st.x, &st.f_jacobian, &st.jacobian) &&
      Eigen::Map<const Eigen::VectorXd>(st.jacobian.valuePtr(), st.jacobian.nonZeros()).allFinite();
  s.time_jacobian += WallTimeSeconds() - t;
  if (!jacobian_ok) {
    Terminate(GaussNewtonTermination::kNonFinite, "the Jacobian is not finite at iteration " + k);
    return false;
  }
  LinearSolverStatus status = linear_solver_.Factorize(st.jacobian, &st.linear_message);
  if (status == LinearSolverStatus::kSuccess) {
    status = linear_solver_.Solve(st.f, &st.dx, &st.linear_message);
  }
  if (status != LinearSolverStatus::kSuccess) {
    Terminate(FromLinearStatus(status),
              "iteration " + k + ": " + ToString(status) + ": " + st.linear_message);
    return false;
  }
  t = WallTimeSeconds();
  st.jdx = st.jacobian * st.dx;  // J DX, also the dogleg's
  st.linear_residual = (st.jdx + st.f).norm() / st.norm;
  st.time_step_check += WallTimeSeconds() - t;
  if (!(st.linear_residual <= options_.max_linear_relative_residual)) {
    Terminate(GaussNewtonTermination::kSingular,
              "iteration " + k + ": the step leaves ||J DX + F|| / ||F|| = " +
                  Format("%.3e", st.linear_residual) + " > max_linear_relative_residual " +
                  Format("%.3e", options_.max_linear_relative_residual) +
                  " (J J^T too ill-conditioned)");
    return false;
  }
  return true;
}

// The globalised step from X_k (line search or dogleg); a restart where the watchdog's
// return to its reference led nowhere (or the dogleg found no decrease but the watchdog can
// still give up).
GaussNewtonMinimizer::StepStatus GaussNewtonMinimizer::GlobalizedStepFromX(
    IterationRecord* record) {
  IterationState& st = state_;
  GaussNewtonSummary& s = st.summary;
  WatchdogState& wd = st.watchdog;
  const double t = WallTimeSeconds();
  const StepResult r = globalized_step_->Compute(
      {system_, st.jacobian, *st.x, st.f, st.dx, st.jdx, st.norm, record->step_norm, st.iteration});
  s.time_line_search += WallTimeSeconds() - t;
  s.num_residual_evaluations += r.evaluations;
  if (r.small_step) ++s.num_small_steps;
  if (r.failed && !(r.restart_may_rescue && MayRestart())) {
    Terminate(r.failure, r.message);
    return StepStatus::kTerminated;
  }
  record->alpha = r.alpha;
  record->trust_radius = r.trust_radius;
  record->small_step = r.small_step;
  record->line_search_evaluations = r.evaluations;
  if (r.full_step) wd.globalizing = false;
  if (r.failed || (wd.globalizing && !wd.abandoned && r.short_step)) {
    if (r.small_step) --s.num_small_steps;  // not taken
    return StepStatus::kRestart;
  }
  globalized_step_->Take(st.x, &st.f);
  return StepStatus::kTaken;
}

// A step's record: the values at X_k, then the step (FinishStep adds its outcome).
IterationRecord GaussNewtonMinimizer::NewRecord(double max_abs, double step_norm,
                                                double linear_residual) const {
  IterationRecord record;
  record.iteration = state_.iteration;
  record.max_abs_residual = max_abs;
  record.residual_norm = state_.norm;
  record.step_norm = step_norm;
  record.linear_relative_residual = linear_residual;
  return record;
}

// X_{k+1} reached (or the restart's X_0): its norm, whether the next step may be a chord
// step, the stall counters (not after a restart, which reset them) and the record.
void GaussNewtonMinimizer::FinishStep(IterationRecord* record, bool restarted) {
  IterationState& st = state_;
  GaussNewtonSummary& s = st.summary;
  st.norm = st.f.norm();
  const double ratio = options_.reuse_factorization_ratio;
  st.chord_ready = ratio > 0.0 && !restarted && st.watchdog.rising_steps == 0 &&
                   record->alpha >= 1.0 - 1e-12 && st.norm <= ratio * record->residual_norm;
  if (!restarted) UpdateBest();
  record->new_residual_norm = st.norm;
  record->new_max_abs_residual = MaxAbs(st.f);
  record->cumulative_time = WallTimeSeconds() - st.start_time;
  s.iterations.push_back(*record);
  s.num_iterations = st.iteration + 1;
  if (options_.progress_callback) options_.progress_callback(*record);
}

void GaussNewtonMinimizer::UpdateBest() {
  IterationState& st = state_;
  if (st.norm < (1.0 - options_.stall_min_relative_decrease) * st.best_norm) {
    st.best_norm = st.norm;
    st.since_best = 0;
  } else {
    ++st.since_best;
  }
}

// The end of the solve: X is the better of X_k and the watchdog's reference when unconverged.
void GaussNewtonMinimizer::Terminate(GaussNewtonTermination termination,
                                     const std::string& message) {
  IterationState& st = state_;
  GaussNewtonSummary& s = st.summary;
  if (termination != GaussNewtonTermination::kConverged) KeepBetterOfReference();
  FillLinearStatistics();
  s.final_max_abs_residual = MaxAbsOrNaN(st.f);
  s.final_residual_norm = NormOrNaN(st.f);
  s.termination = termination;
  s.message = message;
  s.time_total = WallTimeSeconds() - st.start_time;
  st.done = true;
}

void GaussNewtonMinimizer::FillLinearStatistics() {
  GaussNewtonSummary& s = state_.summary;
  const LinearSolverStatistics& before = state_.linear_before;
  const LinearSolverStatistics& after = linear_solver_.statistics();
  s.num_symbolic_analyses = after.num_analyses - before.num_analyses;
  s.num_numeric_factorizations = after.num_factorizations - before.num_factorizations;
  s.num_linear_fallbacks = after.num_fallbacks - before.num_fallbacks;
  s.time_normal_matrix = after.time_normal_matrix - before.time_normal_matrix;
  s.time_symbolic = after.time_symbolic - before.time_symbolic;
  s.time_numeric = after.time_numeric - before.time_numeric;
  s.time_solve = after.time_solve - before.time_solve + state_.time_step_check;
}

}  // namespace sailtraj::internal
