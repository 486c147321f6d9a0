// Minimum-norm Gauss-Newton for F(X) = 0, rows <= columns (paper Sec. 5.5): DX = -J^T (J
// J^T)^{-1} F (Eq. 54), globalised either by the paper's line search, X_new = X + alpha DX
// with alpha in [alpha_min, alpha_max] minimising ||F||_2 (Eq. 55), or by a dogleg trust
// region between DX and the Cauchy step -t J^T F; both steps lie in the row space of J, so
// the step keeps the minimum-norm character. Iterates until max|F| <= 1e-10.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sailtraj/solver/jacobian_check.h"
#include "sailtraj/solver/nonlinear_system.h"
#include "sailtraj/solver/sparse_linear_solver.h"

namespace sailtraj {

enum class GaussNewtonTermination {
  kNotRun,               // Solve has not run (the Summary's initial state)
  kConverged,            // max|F| <= constraint_tolerance
  kIterationLimit,       // max_iterations steps taken without converging
  kStalled,              // ||F||_2 did not reach a new best for stall_iterations steps
  kSingular,             // J J^T singular / rank deficient, or the step did not solve J DX = -F
  kNonFinite,            // F or J not finite at an iterate (or every trial point of a step)
  kLinearSolverFailure,  // backend error other than singularity (out of memory, ...)
  kInvalidOptions,       // options failed Validate, or x / system dimensions inconsistent
  kAborted,              // should_abort returned true (the caller stopped the solve)
};
std::string ToString(GaussNewtonTermination termination);
bool FromString(std::string_view text, GaussNewtonTermination* termination);

// One record per Gauss-Newton step k (values at X_k before the step, then the step taken).
struct IterationRecord {
  int iteration = 0;                // k, starting at 0
  double max_abs_residual = 0.0;    // max|F(X_k)|
  double residual_norm = 0.0;       // ||F(X_k)||_2
  double step_norm = 0.0;           // ||DX||_2 (full step, before alpha)
  double alpha = 0.0;               // step length taken, X_{k+1} = X_k + alpha DX (dogleg:
                                    // ||step|| / ||DX||)
  double trust_radius = 0.0;        // dogleg: radius after the step (0 for the line search)
  bool small_step = false;          // alpha = small_step_factor: no trial point decreased ||F||
  int line_search_evaluations = 0;  // residual evaluations of this step's line search
  double linear_relative_residual = 0.0;  // ||J DX + F||_2 / ||F||_2
  double new_residual_norm = 0.0;         // ||F(X_{k+1})||_2
  double new_max_abs_residual = 0.0;      // max|F(X_{k+1})|
  double cumulative_time = 0.0;           // wall time since Solve started [s]
  // Watchdog (GaussNewtonOptions::watchdog_steps): the full step was taken although it raised
  // ||F||_2 above the watchdog's reference value; or X went back to that reference point (no
  // step from X_k: X_{k+1} is the reference); or the watchdog gave up and X went back to the
  // initial X (X_{k+1} = X_0, the rest of the solve monotone).
  bool nonmonotone = false;
  bool watchdog_restore = false;
  bool watchdog_restart = false;
  // A chord step (GaussNewtonOptions::reuse_factorization_ratio): DX from the Jacobian and
  // factorization of an earlier step; no Jacobian was evaluated for it.
  bool chord = false;
};

// How a step is shortened when the full minimum-norm step does not decrease ||F||.
enum class Globalization {
  kLineSearch,  // paper Eq. 55: golden section on alpha in [alpha_min, alpha_max], small step
  kDogleg,      // trust region (radius on ||step||_2) on the dogleg path Cauchy step -> DX
};
std::string ToString(Globalization globalization);  // "line-search", "dogleg"
bool FromString(std::string_view text, Globalization* globalization);

struct GaussNewtonOptions {
  // Converged (kConverged) when max|F| <= constraint_tolerance (paper: O(1e-10)).
  double constraint_tolerance = 1e-10;
  // kIterationLimit after this many steps without converging.
  int max_iterations = 50;
  // Backend of the minimum-norm step (see sparse_linear_solver.h); the envelope Cholesky since
  // D91 (SPQR before).
  LinearSolverType linear_solver_type = LinearSolverType::kEnvelope;
  LinearSolverOptions linear_solver_options;
  // false: always take alpha = alpha_max (plain Gauss-Newton; either globalization).
  bool use_line_search = true;
  Globalization globalization = Globalization::kLineSearch;
  // Dogleg: the first radius (0: the first full step's length, so it is tried first), the
  // ratio actual / predicted decrease of ||F||^2 that accepts a trial (rho > accept), below
  // shrink_below the radius becomes shrink_factor x the trial's length, above grow_above
  // (and at the radius) it doubles, up to max_trust_radius. At most
  // line_search_max_evaluations trials per iteration; when none is accepted the best one
  // that decreased ||F||, if any, is taken, else the solve ends kStalled.
  double initial_trust_radius = 0.0;
  double max_trust_radius = 1e6;
  double trust_accept_ratio = 1e-4;
  double trust_shrink_below = 0.25;
  double trust_grow_above = 0.75;
  double trust_shrink_factor = 0.25;
  // Smallest and largest step length the line search tries (paper Eq. 55: 0.1 and 1).
  double alpha_min = 0.1;
  double alpha_max = 1.0;
  // alpha_max is taken without further trials when ||F(X + alpha_max DX)||_2 <=
  // full_step_acceptance * ||F(X)||_2 (keeps quadratic convergence near the solution).
  double full_step_acceptance = 0.5;
  // Otherwise golden-section search over [alpha_min, alpha_max] with at most this many
  // residual evaluations (including the full step); the best trial point is taken. When none
  // decreases ||F||_2, alpha_min and then the small step cost one evaluation each on top.
  int line_search_max_evaluations = 8;
  // If no trial point decreases ||F||_2, take alpha = small_step_factor anyway (the paper's
  // "multiplies the search direction with a small number") and count it. 0 < it < alpha_min.
  double small_step_factor = 0.02;
  // kStalled when ||F||_2 has not fallen below (1 - stall_min_relative_decrease) times its
  // best value for stall_iterations consecutive steps. 0 disables stall detection.
  int stall_iterations = 8;
  double stall_min_relative_decrease = 1e-3;
  // kStalled when ||F||_2 fell by less than a factor progress_min_reduction over the last
  // progress_window steps (a solve that creeps: it keeps making new bests, so the rule above
  // does not end it, but at that rate it would not reach the tolerance). 0 disables it.
  int progress_window = 0;
  double progress_min_reduction = 2.0;
  // Watchdog (non-monotone) acceptance, tried before the globalisation: the full step DX is
  // taken when it brings ||F||_2 below (1 - 1e-4) x its value at the watchdog's reference
  // point (the last point reached by a decrease); it is also taken when it raises ||F||_2,
  // at most watchdog_steps times in a row and to at most watchdog_max_increase x the
  // reference value. When those steps end above the reference, X goes back to it and the step
  // from there is globalised (line search or dogleg). When that globalised step cannot take
  // alpha_min of DX (the line search's small step; a dogleg step shorter than alpha_min
  // ||DX||), or when the solve stalls after the watchdog took a rising step, the excursions
  // led where the monotone method would not have gone: X goes back to the initial X and the
  // rest of the solve is monotone, once (D106). A solve that ends unconverged returns the
  // better of X and the reference. 0 disables it: every step is globalised.
  int watchdog_steps = 0;
  double watchdog_max_increase = 100.0;
  // Chord (simplified Newton) steps: after a full step that brought ||F||_2 to at most this
  // ratio times its value before (the quadratic phase), the next step reuses that step's
  // Jacobian and factorization, DX = -J_old^T (J_old J_old^T)^{-1} F(X_k), and is taken when
  // it contracts ||F||_2 by the same ratio; otherwise the step is a normal one (the trial cost
  // one residual and one solve). 0 disables them; in [0, 1) (D105).
  double reuse_factorization_ratio = 0.0;
  // kSingular when the computed step leaves ||J DX + F||_2 > max_linear_relative_residual *
  // ||F||_2 (the factorization was too ill-conditioned to give a usable step).
  double max_linear_relative_residual = 1e-2;
  // Compare the system's Jacobian with central differences at the initial X before the
  // first step; the worst error goes to Summary::jacobian_check (costs 2n residuals).
  bool check_jacobian = false;
  JacobianCheckOptions jacobian_check_options;
  // Called after every step (the library never prints). May be empty.
  std::function<void(const IterationRecord&)> progress_callback;
  // Polled before every step: true stops the solve with kAborted, X at the last iterate (a
  // host program's cancel button, Ctrl-C in Python). May be empty.
  std::function<bool()> should_abort;

  // Returns false and names the field and value in *message when a field is out of range.
  bool Validate(std::string* message) const;
};

struct GaussNewtonSummary {
  GaussNewtonTermination termination = GaussNewtonTermination::kNotRun;
  std::string message = "not run";
  // What was used.
  LinearSolverType linear_solver_type = LinearSolverType::kSpqr;
  bool line_search_used = false;  // false: full steps
  Globalization globalization = Globalization::kLineSearch;
  int num_variables = -1;
  int num_constraints = -1;
  int jacobian_nonzeros = -1;
  // Counts (-1 until run).
  int num_iterations = -1;            // steps taken
  int num_residual_evaluations = -1;  // including line search and Jacobian check
  int num_jacobian_evaluations = -1;
  int num_small_steps = -1;        // steps with alpha = small_step_factor
  int num_nonmonotone_steps = -1;  // full steps the watchdog took although ||F||_2 rose
  int num_watchdog_restores = -1;  // returns to the watchdog's reference point
  int num_watchdog_restarts = -1;  // returns to the initial X, the watchdog given up (0 or 1)
  int num_chord_steps = -1;        // steps that reused an earlier factorization
  int num_chord_rejections = -1;   // chord trials refused (a normal step followed)
  int num_symbolic_analyses = -1;  // by this Solve (0 when a cached analysis was reused)
  int num_numeric_factorizations = -1;
  int num_linear_fallbacks = -1;  // kEnvelope: factorizations SPQR took over (D91)
  // Constraint violation at the initial and the returned X (-1 until run).
  double initial_max_abs_residual = -1.0;
  double initial_residual_norm = -1.0;
  double final_max_abs_residual = -1.0;
  double final_residual_norm = -1.0;
  std::vector<IterationRecord> iterations;
  // Wall-clock timings [s] (-1 until run).
  double time_jacobian = -1.0;       // EvaluateJacobian
  double time_normal_matrix = -1.0;  // forming J J^T values (or J^T for SPQR)
  double time_symbolic = -1.0;       // symbolic analysis
  double time_numeric = -1.0;        // numeric factorization
  double time_solve = -1.0;          // triangular solves, J^T product, step residual check
  double time_line_search = -1.0;    // residual evaluations of the line search
  double time_jacobian_check = -1.0;
  double time_total = -1.0;
  // Filled when options.check_jacobian.
  bool jacobian_checked = false;
  JacobianCheckResult jacobian_check;

  bool converged() const { return termination == GaussNewtonTermination::kConverged; }
  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // multi-line: sizes, per-iteration table, timings
};

// A solver that keeps its linear solver (and so the symbolic analysis) between Solve calls:
// continuation steps on an unchanged Jacobian pattern reuse the analysis.
class GaussNewtonSolver {
 public:
  explicit GaussNewtonSolver(const GaussNewtonOptions& options = GaussNewtonOptions());
  ~GaussNewtonSolver();
  GaussNewtonSolver(const GaussNewtonSolver&) = delete;
  GaussNewtonSolver& operator=(const GaussNewtonSolver&) = delete;

  const GaussNewtonOptions& options() const { return options_; }
  // Iterates from *x; on return *x holds the last accepted iterate. It is a solution only
  // when the returned summary's converged() is true.
  GaussNewtonSummary Solve(const NonlinearSystem& system, Eigen::VectorXd* x);

 private:
  GaussNewtonOptions options_;
  std::unique_ptr<MinNormLinearSolver> linear_solver_;
};

// One-shot form of GaussNewtonSolver::Solve.
GaussNewtonSummary Solve(const NonlinearSystem& system, const GaussNewtonOptions& options,
                         Eigen::VectorXd* x);

}  // namespace sailtraj
