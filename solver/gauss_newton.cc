#include "sailtraj/solver/gauss_newton.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "sailtraj/solver/internal/min_norm_solver_base.h"

namespace sailtraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double MaxAbs(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

// NaN-propagating versions: a non-finite residual must not look small.
double MaxAbsOrNaN(const Eigen::VectorXd& v) { return v.allFinite() ? MaxAbs(v) : kNaN; }
double NormOrNaN(const Eigen::VectorXd& v) { return v.allFinite() ? v.norm() : kNaN; }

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

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

template <typename T>
bool OutOfRange(const char* field, T value, bool bad, std::string* message) {
  if (!bad) return false;
  if (message != nullptr) {
    std::ostringstream text;
    text << "GaussNewtonOptions::" << field << " out of range: " << value;
    *message = text.str();
  }
  return true;
}

// Line search of Eq. 55 on phi(alpha) = ||F(x + alpha dx)||_2. Keeps the best
// trial point.
class LineSearch {
 public:
  LineSearch(const NonlinearSystem& system, const Eigen::VectorXd& x, const Eigen::VectorXd& dx)
      : system_(system), x_(x), dx_(dx), trial_(x.size()), f_trial_(system.NumConstraints()) {}

  double Evaluate(double alpha) {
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
  int evaluations() const { return evaluations_; }
  double best_alpha() const { return best_alpha_; }
  double best_phi() const { return best_phi_; }
  const Eigen::VectorXd& best_f() const { return best_f_; }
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

// One dogleg iteration: trials on the path from the Cauchy step of 0.5 ||F + J p||^2,
// -t J^T F, to the minimum-norm step dx, within *radius, until one has a ratio of actual to
// predicted decrease of ||F||^2 above trust_accept_ratio (at most
// line_search_max_evaluations trials); *radius is updated after each. Returns the accepted
// trial, or else the trial of smallest ||F|| (norm2 = inf when none was finite).
struct DoglegResult {
  Eigen::VectorXd step, f;
  double norm2 = kInf;
  int evaluations = 0;
};
DoglegResult DoglegStep(const NonlinearSystem& system, const SparseMatrixd& jacobian,
                        const Eigen::VectorXd& x, const Eigen::VectorXd& f,
                        const Eigen::VectorXd& dx, const Eigen::VectorXd& jdx,
                        const GaussNewtonOptions& o, double* radius) {
  const int n = static_cast<int>(x.size()), m = static_cast<int>(f.size());
  const Eigen::VectorXd g = jacobian.transpose() * f;  // gradient of 0.5 ||F||^2
  const Eigen::VectorXd jg = jacobian * g;
  const double gg = g.squaredNorm(), jgjg = jg.squaredNorm();
  const double cauchy = jgjg > 0 ? gg / jgjg : 0.0;  // Cauchy step -cauchy g
  const double sd_norm = cauchy * std::sqrt(gg), gn_norm = dx.norm();
  const double f2 = f.squaredNorm();
  if (*radius <= 0.0) *radius = gn_norm;
  DoglegResult best;
  Eigen::VectorXd p(n), jp(m), f_trial(m);
  while (best.evaluations < o.line_search_max_evaluations) {
    if (gn_norm <= *radius) {
      p = dx;
      jp = jdx;
    } else if (!(cauchy > 0)) {
      p = (*radius / gn_norm) * dx;
      jp = (*radius / gn_norm) * jdx;
    } else if (sd_norm >= *radius) {
      const double scale = *radius / sd_norm * cauchy;
      p = -scale * g;
      jp = -scale * jg;
    } else {
      // p = sd + tau (dx - sd) with ||p|| = radius, tau in (0, 1).
      const Eigen::VectorXd sd = -cauchy * g;
      const Eigen::VectorXd d = dx - sd;
      const double a = d.squaredNorm(), b = 2.0 * sd.dot(d),
                   c = sd.squaredNorm() - *radius * *radius;
      const double tau = (-b + std::sqrt(std::max(0.0, b * b - 4.0 * a * c))) / (2.0 * a);
      p = sd + tau * d;
      jp = -cauchy * jg + tau * (jdx + cauchy * jg);
    }
    const double p_norm = p.norm();
    const double predicted = f2 - (f + jp).squaredNorm();
    ++best.evaluations;
    const bool ok = system.EvaluateResidual(x + p, &f_trial) && f_trial.allFinite();
    const double new2 = ok ? f_trial.squaredNorm() : kInf;
    const double rho = predicted > 0 && std::isfinite(new2) ? (f2 - new2) / predicted : -kInf;
    if (new2 < best.norm2) {
      best.norm2 = new2;
      best.step = p;
      best.f = f_trial;
    }
    if (rho < o.trust_shrink_below) {
      *radius = o.trust_shrink_factor * p_norm;
    } else if (rho > o.trust_grow_above && p_norm >= 0.99 * *radius) {
      *radius = std::min(2.0 * *radius, o.max_trust_radius);
    }
    if (rho > o.trust_accept_ratio) {
      best.norm2 = new2;
      best.step = p;
      best.f = f_trial;
      break;
    }
  }
  return best;
}
}  // namespace

std::string ToString(GaussNewtonTermination termination) {
  switch (termination) {
    case GaussNewtonTermination::kNotRun:
      return "not_run";
    case GaussNewtonTermination::kConverged:
      return "converged";
    case GaussNewtonTermination::kIterationLimit:
      return "iteration_limit";
    case GaussNewtonTermination::kStalled:
      return "stalled";
    case GaussNewtonTermination::kSingular:
      return "singular";
    case GaussNewtonTermination::kNonFinite:
      return "non_finite";
    case GaussNewtonTermination::kLinearSolverFailure:
      return "linear_solver_failure";
    case GaussNewtonTermination::kInvalidOptions:
      return "invalid_options";
    case GaussNewtonTermination::kAborted:
      return "aborted";
  }
  return "unknown";
}

bool FromString(std::string_view text, GaussNewtonTermination* termination) {
  std::string lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (GaussNewtonTermination candidate :
       {GaussNewtonTermination::kNotRun, GaussNewtonTermination::kConverged,
        GaussNewtonTermination::kIterationLimit, GaussNewtonTermination::kStalled,
        GaussNewtonTermination::kSingular, GaussNewtonTermination::kNonFinite,
        GaussNewtonTermination::kLinearSolverFailure, GaussNewtonTermination::kInvalidOptions,
        GaussNewtonTermination::kAborted}) {
    if (lower == ToString(candidate)) {
      *termination = candidate;
      return true;
    }
  }
  return false;
}

std::string ToString(Globalization globalization) {
  return globalization == Globalization::kDogleg ? "dogleg" : "line-search";
}

bool FromString(std::string_view text, Globalization* globalization) {
  if (text == "dogleg") {
    *globalization = Globalization::kDogleg;
  } else if (text == "line-search") {
    *globalization = Globalization::kLineSearch;
  } else {
    return false;
  }
  return true;
}

bool GaussNewtonOptions::Validate(std::string* message) const {
  const double kMaxAlpha = 1.0;
  if (OutOfRange("constraint_tolerance", constraint_tolerance,
                 !(constraint_tolerance > 0.0 && std::isfinite(constraint_tolerance)), message) ||
      OutOfRange("max_iterations", max_iterations, max_iterations < 0, message) ||
      OutOfRange("alpha_max", alpha_max, !(alpha_max > 0.0 && alpha_max <= kMaxAlpha), message) ||
      OutOfRange("alpha_min", alpha_min, !(alpha_min > 0.0 && alpha_min <= alpha_max), message) ||
      OutOfRange("full_step_acceptance", full_step_acceptance,
                 !(full_step_acceptance >= 0.0 && full_step_acceptance <= 1.0), message) ||
      OutOfRange("line_search_max_evaluations", line_search_max_evaluations,
                 line_search_max_evaluations < 1, message) ||
      OutOfRange("small_step_factor", small_step_factor,
                 !(small_step_factor > 0.0 && small_step_factor < alpha_min), message) ||
      OutOfRange("stall_iterations", stall_iterations, stall_iterations < 0, message) ||
      OutOfRange("stall_min_relative_decrease", stall_min_relative_decrease,
                 !(stall_min_relative_decrease >= 0.0 && stall_min_relative_decrease < 1.0),
                 message) ||
      OutOfRange("progress_window", progress_window, progress_window < 0, message) ||
      OutOfRange("watchdog_steps", watchdog_steps, watchdog_steps < 0, message) ||
      OutOfRange("watchdog_max_increase", watchdog_max_increase,
                 !(watchdog_max_increase >= 1.0 && std::isfinite(watchdog_max_increase)),
                 message) ||
      OutOfRange("reuse_factorization_ratio", reuse_factorization_ratio,
                 !(reuse_factorization_ratio >= 0.0 && reuse_factorization_ratio < 1.0), message) ||
      OutOfRange("progress_min_reduction", progress_min_reduction,
                 !(progress_min_reduction > 1.0 && std::isfinite(progress_min_reduction)),
                 message) ||
      OutOfRange("max_linear_relative_residual", max_linear_relative_residual,
                 !(max_linear_relative_residual > 0.0), message) ||
      OutOfRange("initial_trust_radius", initial_trust_radius,
                 !(initial_trust_radius >= 0.0 && std::isfinite(initial_trust_radius)), message) ||
      OutOfRange("max_trust_radius", max_trust_radius,
                 !(max_trust_radius > 0.0 && max_trust_radius >= initial_trust_radius), message) ||
      OutOfRange("trust_accept_ratio", trust_accept_ratio,
                 !(trust_accept_ratio >= 0.0 && trust_accept_ratio < trust_shrink_below),
                 message) ||
      OutOfRange("trust_shrink_below", trust_shrink_below,
                 !(trust_shrink_below > 0.0 && trust_shrink_below < trust_grow_above), message) ||
      OutOfRange("trust_grow_above", trust_grow_above, !(trust_grow_above < 1.0), message) ||
      OutOfRange("trust_shrink_factor", trust_shrink_factor,
                 !(trust_shrink_factor > 0.0 && trust_shrink_factor < 1.0), message)) {
    return false;
  }
  std::string inner;
  if (!linear_solver_options.Validate(&inner) ||
      (check_jacobian && !jacobian_check_options.Validate(&inner))) {
    if (message != nullptr) *message = "GaussNewtonOptions: " + inner;
    return false;
  }
  return true;
}

std::string GaussNewtonSummary::BriefReport() const {
  std::ostringstream text;
  text << "Gauss-Newton (" << ToString(linear_solver_type)
       << (!line_search_used                         ? ", full steps"
           : globalization == Globalization::kDogleg ? ", dogleg"
                                                     : ", line search")
       << "): " << ToString(termination);
  if (num_iterations >= 0) {
    text << " after " << num_iterations << " iterations, max|F| "
         << Format("%.3e", initial_max_abs_residual) << " -> "
         << Format("%.3e", final_max_abs_residual) << ", " << Format("%.3f", time_total) << " s";
  }
  if (termination != GaussNewtonTermination::kConverged) text << " (" << message << ")";
  return text.str();
}

std::string GaussNewtonSummary::FullReport() const {
  std::ostringstream text;
  text << BriefReport() << "\n";
  text << "  problem: " << num_constraints << " constraints x " << num_variables << " variables, "
       << jacobian_nonzeros << " Jacobian non-zeros\n";
  text << "  message: " << message << "\n";
  text << "  evaluations: " << num_residual_evaluations << " residual, " << num_jacobian_evaluations
       << " Jacobian; small steps " << num_small_steps << " (*); watchdog: non-monotone steps "
       << num_nonmonotone_steps << " (w), returns " << num_watchdog_restores
       << " (r), restarts from the initial X " << num_watchdog_restarts << " (s); chord steps "
       << num_chord_steps << " (c), " << num_chord_rejections << " refused; symbolic analyses "
       << num_symbolic_analyses << ", numeric factorizations " << num_numeric_factorizations << " ("
       << num_linear_fallbacks << " by SPQR instead)\n";
  if (jacobian_checked) text << "  Jacobian check: " << jacobian_check.message << "\n";
  text << "  iter      max|F|        ||F||        ||DX||    alpha  ls  "
          "lin.res\n";
  for (const IterationRecord& r : iterations) {
    char line[160];
    std::snprintf(line, sizeof(line), "  %4d  %.4e  %.4e  %.4e  %6.4f%s %3d  %.1e\n", r.iteration,
                  r.max_abs_residual, r.residual_norm, r.step_norm, r.alpha,
                  r.small_step         ? "*"
                  : r.nonmonotone      ? "w"
                  : r.watchdog_restore ? "r"
                  : r.watchdog_restart ? "s"
                  : r.chord            ? "c"
                                       : " ",
                  r.line_search_evaluations, r.linear_relative_residual);
    text << line;
  }
  text << "  final max|F| " << Format("%.4e", final_max_abs_residual) << ", ||F|| "
       << Format("%.4e", final_residual_norm) << "\n";
  text << "  time [s]: jacobian " << Format("%.4f", time_jacobian) << ", J J^T "
       << Format("%.4f", time_normal_matrix) << ", symbolic " << Format("%.4f", time_symbolic)
       << ", numeric " << Format("%.4f", time_numeric) << ", solve " << Format("%.4f", time_solve)
       << ", line search " << Format("%.4f", time_line_search) << ", jacobian check "
       << Format("%.4f", time_jacobian_check) << ", total " << Format("%.4f", time_total) << "\n";
  return text.str();
}

GaussNewtonSolver::GaussNewtonSolver(const GaussNewtonOptions& options) : options_(options) {}
GaussNewtonSolver::~GaussNewtonSolver() = default;

GaussNewtonSummary GaussNewtonSolver::Solve(const NonlinearSystem& system, Eigen::VectorXd* x) {
  const double start = WallTimeSeconds();
  GaussNewtonSummary s;
  s.linear_solver_type = options_.linear_solver_type;
  s.line_search_used = options_.use_line_search;
  s.globalization = options_.globalization;
  auto finish = [&](GaussNewtonTermination termination, const std::string& message) {
    s.termination = termination;
    s.message = message;
    s.time_total = WallTimeSeconds() - start;
    return s;
  };
  std::string message;
  if (!options_.Validate(&message)) return finish(GaussNewtonTermination::kInvalidOptions, message);
  if (x == nullptr) return finish(GaussNewtonTermination::kInvalidOptions, "x is null");
  const int m = system.NumConstraints();
  const int n = system.NumVariables();
  const SparseMatrixd& pattern = system.JacobianPattern();
  s.num_constraints = m;
  s.num_variables = n;
  s.jacobian_nonzeros = static_cast<int>(pattern.nonZeros());
  if (x->size() != n || pattern.rows() != m || pattern.cols() != n || m <= 0 || m > n ||
      !pattern.isCompressed()) {
    std::ostringstream text;
    text << "inconsistent problem: x has " << x->size() << " entries, system " << m << " x " << n
         << ", pattern " << pattern.rows() << " x " << pattern.cols()
         << (pattern.isCompressed() ? "" : " (not compressed)")
         << "; the minimum-norm step needs 0 < constraints <= variables";
    return finish(GaussNewtonTermination::kInvalidOptions, text.str());
  }
  if (linear_solver_ == nullptr || linear_solver_->type() != options_.linear_solver_type) {
    linear_solver_ =
        CreateMinNormLinearSolver(options_.linear_solver_type, options_.linear_solver_options);
  }
  const LinearSolverStatistics before = linear_solver_->statistics();
  s.num_iterations = 0;
  s.num_residual_evaluations = 0;
  s.num_jacobian_evaluations = 0;
  s.num_small_steps = 0;
  s.num_nonmonotone_steps = 0;
  s.num_watchdog_restores = 0;
  s.num_watchdog_restarts = 0;
  s.num_chord_steps = 0;
  s.num_chord_rejections = 0;
  s.time_jacobian = 0.0;
  s.time_line_search = 0.0;
  s.time_jacobian_check = 0.0;
  double time_step_check = 0.0;
  auto fill_linear_stats = [&]() {
    const LinearSolverStatistics& after = linear_solver_->statistics();
    s.num_symbolic_analyses = after.num_analyses - before.num_analyses;
    s.num_numeric_factorizations = after.num_factorizations - before.num_factorizations;
    s.num_linear_fallbacks = after.num_fallbacks - before.num_fallbacks;
    s.time_normal_matrix = after.time_normal_matrix - before.time_normal_matrix;
    s.time_symbolic = after.time_symbolic - before.time_symbolic;
    s.time_numeric = after.time_numeric - before.time_numeric;
    s.time_solve = after.time_solve - before.time_solve + time_step_check;
  };

  Eigen::VectorXd f(m);
  ++s.num_residual_evaluations;
  const bool initial_ok = system.EvaluateResidual(*x, &f) && f.allFinite();
  s.initial_max_abs_residual = s.final_max_abs_residual = MaxAbsOrNaN(f);
  s.initial_residual_norm = s.final_residual_norm = NormOrNaN(f);
  // Watchdog: the reference point, and the full steps taken since it that raised ||F||_2.
  Eigen::VectorXd x_ref, f_ref;
  double norm_ref = kInf;
  int watchdog_taken = 0;
  // After a return to the reference point the steps are globalised until one of them takes
  // the full step DX (the region where Gauss-Newton's own step decreases ||F||_2).
  bool watchdog_skip = false;
  // When the globalised step from the reference cannot take even alpha_min of DX, the
  // excursions led into a region the monotone method would not have entered: the solve starts
  // again from the initial X, monotone (the watchdog off) for the rest of it.
  const bool watchdog_on = options_.watchdog_steps > 0 && options_.use_line_search;
  bool watchdog_abandoned = false;
  Eigen::VectorXd x_start, f_start;
  if (watchdog_on) {
    x_start = *x;
    f_start = f;
  }
  auto done = [&](GaussNewtonTermination termination, const std::string& text) {
    // An unconverged solve returns the better of X and the watchdog's reference point.
    if (termination != GaussNewtonTermination::kConverged && watchdog_taken > 0 &&
        !(NormOrNaN(f) <= norm_ref)) {
      *x = x_ref;
      f = f_ref;
    }
    fill_linear_stats();
    s.final_max_abs_residual = MaxAbsOrNaN(f);
    s.final_residual_norm = NormOrNaN(f);
    return finish(termination, text);
  };
  if (!initial_ok) {
    return done(GaussNewtonTermination::kNonFinite, "the residual is not finite at the initial X");
  }
  if (options_.check_jacobian) {
    const double t = WallTimeSeconds();
    CheckJacobian(system, *x, options_.jacobian_check_options, &s.jacobian_check);
    s.jacobian_checked = true;
    s.num_residual_evaluations += 2 * n;
    ++s.num_jacobian_evaluations;
    s.time_jacobian_check = WallTimeSeconds() - t;
  }

  double radius = options_.initial_trust_radius;  // dogleg only
  SparseMatrixd jacobian = pattern;
  Eigen::VectorXd f_jacobian(m);
  Eigen::VectorXd dx(n);
  double norm = f.norm();
  double best_norm = norm;
  int since_best = 0;
  int monotone_from = 0;     // the progress rule looks back no further (a watchdog restart)
  bool chord_ready = false;  // the next step may reuse the factorization (a chord step)
  // The watchdog gives up: X back to the initial X, monotone from here on, the stall rules
  // counting from here.
  auto restart_from_start = [&](IterationRecord* record) {
    *x = x_start;
    f = f_start;
    watchdog_abandoned = true;
    watchdog_skip = false;
    watchdog_taken = 0;
    ++s.num_watchdog_restarts;
    record->alpha = 0.0;
    record->small_step = false;
    record->watchdog_restart = true;
    radius = options_.initial_trust_radius;  // the dogleg's, as at the start
    chord_ready = false;                     // the factorization is of another point
    best_norm = f.norm();
    since_best = 0;
    monotone_from = record->iteration + 1;
  };
  // Only after full steps that raised ||F||_2: a monotone solve has nothing to give up.
  auto may_restart = [&]() {
    return watchdog_on && !watchdog_abandoned && s.num_nonmonotone_steps > 0;
  };
  // A step's record: the values at X_k, then the step (finish_record adds its outcome).
  auto new_record = [&](int k, double max_abs, double step_norm, double linear_residual) {
    IterationRecord record;
    record.iteration = k;
    record.max_abs_residual = max_abs;
    record.residual_norm = norm;
    record.step_norm = step_norm;
    record.linear_relative_residual = linear_residual;
    return record;
  };
  auto finish_record = [&](IterationRecord* record, int k) {
    record->new_residual_norm = norm;
    record->new_max_abs_residual = MaxAbs(f);
    record->cumulative_time = WallTimeSeconds() - start;
    s.iterations.push_back(*record);
    s.num_iterations = k + 1;
    if (options_.progress_callback) options_.progress_callback(*record);
  };
  for (int k = 0;; ++k) {
    const double max_abs = MaxAbs(f);
    if (max_abs <= options_.constraint_tolerance) {
      return done(GaussNewtonTermination::kConverged,
                  "max|F| " + Format("%.3e", max_abs) + " <= constraint_tolerance " +
                      Format("%.3e", options_.constraint_tolerance));
    }
    if (options_.should_abort && options_.should_abort())
      return done(GaussNewtonTermination::kAborted, "stopped by the caller (should_abort)");
    const int window = options_.progress_window;
    const bool stalled =
        (options_.stall_iterations > 0 && since_best >= options_.stall_iterations) ||
        (window > 0 && k - window >= monotone_from &&
         !(norm * options_.progress_min_reduction <= s.iterations[k - window].residual_norm));
    if (stalled && may_restart()) {
      // The watchdog's excursions ended in a stall: it gives up (no step from X_k).
      IterationRecord record = new_record(k, max_abs, 0.0, 0.0);
      restart_from_start(&record);
      norm = f.norm();
      finish_record(&record, k);
      continue;
    }
    if (options_.stall_iterations > 0 && since_best >= options_.stall_iterations) {
      return done(GaussNewtonTermination::kStalled,
                  "||F||_2 has not fallen below (1 - " +
                      Format("%g", options_.stall_min_relative_decrease) + ") x its best " +
                      Format("%.3e", best_norm) + " for " +
                      std::to_string(options_.stall_iterations) + " iterations");
    }
    if (window > 0 && k - window >= monotone_from &&
        !(norm * options_.progress_min_reduction <= s.iterations[k - window].residual_norm)) {
      return done(GaussNewtonTermination::kStalled,
                  "||F||_2 fell by less than a factor " +
                      Format("%g", options_.progress_min_reduction) + " in the last " +
                      std::to_string(window) + " iterations (" +
                      Format("%.3e", s.iterations[k - window].residual_norm) + " -> " +
                      Format("%.3e", norm) + ")");
    }
    if (k >= options_.max_iterations) {
      return done(GaussNewtonTermination::kIterationLimit,
                  "max_iterations " + std::to_string(options_.max_iterations) +
                      " reached with max|F| " + Format("%.3e", max_abs));
    }
    // A chord step: the last full step contracted ||F||_2 by reuse_factorization_ratio or
    // more, so J of that step, still factorized, gives the step from here too (no Jacobian, no
    // factorization). Taken when it contracts ||F||_2 by that ratio again; otherwise the
    // Jacobian is evaluated at X_k as usual and the trial is lost (one residual, one solve).
    double t = WallTimeSeconds();
    if (chord_ready) {
      chord_ready = false;
      if (linear_solver_->Solve(f, &dx, &message) == LinearSolverStatus::kSuccess) {
        t = WallTimeSeconds();
        // ||J_old DX + F|| / ||F||: how well the old factorization solved its own system.
        const double linear_residual = (jacobian * dx + f).norm() / norm;
        time_step_check += WallTimeSeconds() - t;
        t = WallTimeSeconds();
        LineSearch full(system, *x, dx);
        const double trial_norm = full.Evaluate(1.0);
        ++s.num_residual_evaluations;
        s.time_line_search += WallTimeSeconds() - t;
        if (linear_residual <= options_.max_linear_relative_residual &&
            trial_norm <= options_.reuse_factorization_ratio * norm) {
          IterationRecord record = new_record(k, max_abs, dx.norm(), linear_residual);
          record.alpha = 1.0;
          record.line_search_evaluations = 1;
          record.chord = true;
          ++s.num_chord_steps;
          *x += dx;
          f = full.best_f();
          norm = f.norm();
          if (norm < (1.0 - options_.stall_min_relative_decrease) * best_norm) {
            best_norm = norm;
            since_best = 0;
          } else {
            ++since_best;
          }
          chord_ready = true;
          finish_record(&record, k);
          continue;
        }
      }
      ++s.num_chord_rejections;
      t = WallTimeSeconds();
    }
    // Jacobian and the minimum-norm step of Eq. 54.
    ++s.num_jacobian_evaluations;
    const bool jacobian_ok =
        system.EvaluateJacobian(*x, &f_jacobian, &jacobian) &&
        Eigen::Map<const Eigen::VectorXd>(jacobian.valuePtr(), jacobian.nonZeros()).allFinite();
    s.time_jacobian += WallTimeSeconds() - t;
    if (!jacobian_ok) {
      return done(GaussNewtonTermination::kNonFinite,
                  "the Jacobian is not finite at iteration " + std::to_string(k));
    }
    LinearSolverStatus status = linear_solver_->Factorize(jacobian, &message);
    if (status == LinearSolverStatus::kSuccess) status = linear_solver_->Solve(f, &dx, &message);
    if (status != LinearSolverStatus::kSuccess) {
      return done(FromLinearStatus(status),
                  "iteration " + std::to_string(k) + ": " + ToString(status) + ": " + message);
    }
    t = WallTimeSeconds();
    const Eigen::VectorXd jdx = jacobian * dx;  // J DX, also the dogleg's
    const double linear_residual = (jdx + f).norm() / norm;
    time_step_check += WallTimeSeconds() - t;
    if (!(linear_residual <= options_.max_linear_relative_residual)) {
      return done(GaussNewtonTermination::kSingular,
                  "iteration " + std::to_string(k) + ": the step leaves ||J DX + F|| / ||F|| = " +
                      Format("%.3e", linear_residual) + " > max_linear_relative_residual " +
                      Format("%.3e", options_.max_linear_relative_residual) +
                      " (J J^T too ill-conditioned)");
    }

    IterationRecord record = new_record(k, max_abs, dx.norm(), linear_residual);
    t = WallTimeSeconds();
    bool stepped = false;  // by the watchdog: its full step, or back to its reference
    bool restart = false;  // the watchdog gives up: back to the initial X
    if (watchdog_on && !watchdog_skip && !watchdog_abandoned) {
      if (watchdog_taken == 0) {
        x_ref = *x;
        f_ref = f;
        norm_ref = norm;
      }
      LineSearch full(system, *x, dx);
      const double trial_norm = full.Evaluate(1.0);
      ++s.num_residual_evaluations;
      record.alpha = 1.0;
      record.line_search_evaluations = 1;
      const bool decrease = trial_norm <= (1.0 - 1e-4) * norm_ref;
      if (decrease || (watchdog_taken < options_.watchdog_steps &&
                       trial_norm <= options_.watchdog_max_increase * norm_ref)) {
        watchdog_taken = decrease ? 0 : watchdog_taken + 1;
        if (!decrease) ++s.num_nonmonotone_steps;
        record.nonmonotone = !decrease;
        *x += dx;
        f = full.best_f();
        stepped = true;
      } else if (watchdog_taken > 0) {
        // The excursion did not pay: back to the reference point, globalised from there.
        *x = x_ref;
        f = f_ref;
        watchdog_taken = 0;
        watchdog_skip = true;
        ++s.num_watchdog_restores;
        record.alpha = 0.0;
        record.watchdog_restore = true;
        stepped = true;
      }
      s.time_line_search += WallTimeSeconds() - t;
      t = WallTimeSeconds();  // a globalised step after this trial counts its own time
    }
    if (stepped) {
      // taken by the watchdog
    } else if (options_.globalization == Globalization::kDogleg && options_.use_line_search) {
      const DoglegResult d = DoglegStep(system, jacobian, *x, f, dx, jdx, options_, &radius);
      s.time_line_search += WallTimeSeconds() - t;
      s.num_residual_evaluations += d.evaluations;
      const bool decreased = d.norm2 < norm * norm;
      if (!decreased && !may_restart()) {
        return done(std::isfinite(d.norm2) ? GaussNewtonTermination::kStalled
                                           : GaussNewtonTermination::kNonFinite,
                    "iteration " + std::to_string(k) + ": no dogleg trial of " +
                        std::to_string(d.evaluations) + " decreased ||F||_2 (trust radius " +
                        Format("%.3e", radius) + ")");
      }
      record.alpha = record.step_norm > 0 ? d.step.norm() / record.step_norm : 0.0;
      record.trust_radius = radius;
      record.line_search_evaluations = d.evaluations;
      if (record.alpha >= 1.0 - 1e-12) watchdog_skip = false;
      if (!decreased ||
          (watchdog_skip && !watchdog_abandoned && record.alpha < options_.alpha_min)) {
        restart = true;
      } else {
        *x += d.step;
        f = d.f;
      }
    } else {
      // Line search (Eq. 55).
      LineSearch search(system, *x, dx);
      bool small_step = false;
      if (!options_.use_line_search) {
        search.Evaluate(options_.alpha_max);
      } else {
        const double phi_full = search.Evaluate(options_.alpha_max);
        if (!(phi_full <= options_.full_step_acceptance * norm) &&
            options_.alpha_min < options_.alpha_max) {
          // Golden-section search on [alpha_min, alpha_max] for the smallest ||F||_2.
          const double kRatio = 0.5 * (std::sqrt(5.0) - 1.0);
          double a = options_.alpha_min;
          double b = options_.alpha_max;
          double c = b - kRatio * (b - a);
          double d = a + kRatio * (b - a);
          double phi_c = kInf;
          double phi_d = kInf;
          if (search.evaluations() < options_.line_search_max_evaluations)
            phi_c = search.Evaluate(c);
          if (search.evaluations() < options_.line_search_max_evaluations)
            phi_d = search.Evaluate(d);
          while (search.evaluations() < options_.line_search_max_evaluations) {
            if (phi_c <= phi_d) {
              b = d;
              d = c;
              phi_d = phi_c;
              c = b - kRatio * (b - a);
              phi_c = search.Evaluate(c);
            } else {
              a = c;
              c = d;
              phi_c = phi_d;
              d = a + kRatio * (b - a);
              phi_d = search.Evaluate(d);
            }
          }
          // Golden section never reaches the bracket's end: try alpha_min itself before
          // giving up on a decrease.
          if (!(search.best_phi() < norm)) search.Evaluate(options_.alpha_min);
        }
        if (!(search.best_phi() < norm)) {
          // No trial point in [alpha_min, alpha_max] decreases ||F||: the paper's small step.
          search.Reset();
          search.Evaluate(options_.small_step_factor);
          small_step = true;
          ++s.num_small_steps;
        }
      }
      s.time_line_search += WallTimeSeconds() - t;
      s.num_residual_evaluations += search.evaluations();
      if (!std::isfinite(search.best_phi())) {
        return done(GaussNewtonTermination::kNonFinite,
                    "iteration " + std::to_string(k) +
                        ": the residual is not finite at any trial point of the line search");
      }
      record.alpha = search.best_alpha();
      record.small_step = small_step;
      record.line_search_evaluations = search.evaluations();
      if (record.alpha == options_.alpha_max) watchdog_skip = false;
      if (watchdog_skip && !watchdog_abandoned && small_step) {
        restart = true;
        --s.num_small_steps;  // not taken
      } else {
        *x += record.alpha * dx;
        f = search.best_f();
      }
    }
    if (restart) restart_from_start(&record);
    norm = f.norm();
    chord_ready = options_.reuse_factorization_ratio > 0.0 && !restart && watchdog_taken == 0 &&
                  record.alpha >= 1.0 - 1e-12 &&
                  norm <= options_.reuse_factorization_ratio * record.residual_norm;
    if (!restart && norm < (1.0 - options_.stall_min_relative_decrease) * best_norm) {
      best_norm = norm;
      since_best = 0;
    } else if (!restart) {
      ++since_best;
    }
    finish_record(&record, k);
  }
}

GaussNewtonSummary Solve(const NonlinearSystem& system, const GaussNewtonOptions& options,
                         Eigen::VectorXd* x) {
  GaussNewtonSolver solver(options);
  return solver.Solve(system, x);
}

}  // namespace sailtraj
