// Optimisation on the same residuals as the Gauss-Newton solver (D71, docs/optimization.md):
// minimise a smooth objective phi(X) subject to f_lower <= F(X) <= f_upper and x_lower <= X <=
// x_upper, with F a NonlinearSystem (the transcription's defects, path and point constraints) and
// its exact sparse Jacobian. The solver is IPOPT's primal-dual interior point method with a
// limited-memory (L-BFGS) Hessian of the Lagrangian or an exact one: the problem's own second
// derivatives where the constraints and the objective provide them (hyper-dual numbers on the
// templated physics, D122), else finite differences of the Lagrangian's gradient on the known
// sparsity (D71).
// A solve that does not meet the tolerances says so (converged = false); the caller must not
// use *x as a solution then.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

// A smooth scalar function of the decision vector with its exact gradient.
class NlpObjective {
 public:
  virtual ~NlpObjective() = default;
  // phi(X) into *value and, when gradient is not null, d phi / d X into *gradient (dense,
  // resized by the callee). False when phi cannot be evaluated (non-finite).
  virtual bool Evaluate(const Eigen::VectorXd& x, double* value,
                        Eigen::VectorXd* gradient) const = 0;
  // The exact-Hessian mode's sparsity: groups of variables; the objective's Hessian is zero
  // outside the union of group x group blocks. Default: one group of all variables (dense).
  virtual std::vector<std::vector<int>> HessianGroups(int num_variables) const;
  // Exact second derivatives (optional): true when AddHessian is implemented.
  virtual bool HasHessian() const { return false; }
  // Adds factor * d^2 phi / dX^2 to the lower triangle, entry by entry (row >= col), each inside
  // a HessianGroups() block. False when phi's derivatives cannot be evaluated.
  virtual bool AddHessian(const Eigen::VectorXd& x, double factor, const HessianSink& add) const {
    (void)x, (void)factor, (void)add;
    return false;
  }
};

// phi(X) = scale * sum_k c_k X_{index_k}: a linear objective (e.g. a free time variable).
class LinearObjective final : public NlpObjective {
 public:
  // index and coefficient of each term.
  void AddTerm(int index, double coefficient);
  bool Evaluate(const Eigen::VectorXd& x, double* value, Eigen::VectorXd* gradient) const override;
  std::vector<std::vector<int>> HessianGroups(int num_variables) const override;  // none
  bool HasHessian() const override { return true; }                               // zero
  bool AddHessian(const Eigen::VectorXd&, double, const HessianSink&) const override {
    return true;
  }

 private:
  std::vector<std::pair<int, double>> terms_;
};

// Bounds of the problem. Empty vectors mean: variables unbounded, constraints F(X) = 0.
// Infinite entries (+-std::numeric_limits<double>::infinity()) are allowed.
struct NlpBounds {
  Eigen::VectorXd x_lower, x_upper;  // NumVariables() each, or empty
  Eigen::VectorXd f_lower, f_upper;  // NumConstraints() each, or empty
};

enum class NlpHessian {
  kLimitedMemory,  // IPOPT's L-BFGS approximation of the Lagrangian's Hessian
  // Exact second derivatives: the problem's own (NonlinearSystem::LagrangianHessianPattern and
  // NlpObjective::HasHessian both provided), else kDifferences. NlpSummary::hessian_method
  // says which ran.
  kExact,
  kDifferences,  // central differences of the Lagrangian's gradient, coloured columns (D71)
};
std::string ToString(NlpHessian hessian);  // "limited-memory", "exact", "differences"
bool FromString(std::string_view text, NlpHessian* hessian);

// One interior-point iteration, as the progress callback receives it.
struct NlpIterate {
  int iteration = 0;
  double objective = 0;             // phi(X_k)
  double constraint_violation = 0;  // IPOPT's inf_pr at X_k
  double dual_infeasibility = 0;    // IPOPT's inf_du at X_k
  double barrier = 0;               // log10 of IPOPT's barrier parameter mu
};

// The multipliers of a solve, in IPOPT's convention: the Lagrangian is
// phi(X) + constraints . F(X) - lower . (X - x_lower) + upper . (X - x_upper) with lower, upper
// >= 0 (entries of infinite bounds are 0). SolveNlp returns them at its last iterate; given to
// it (every vector of the right size) they warm-start IPOPT's dual point (D160).
struct NlpMultipliers {
  Eigen::VectorXd constraints;   // NumConstraints() entries (IPOPT's lambda)
  Eigen::VectorXd lower, upper;  // NumVariables() entries each (IPOPT's z_L, z_U)
  bool empty() const { return constraints.size() == 0; }
};

struct NlpOptions {
  int max_iterations = 1000;
  // Converged when the scaled KKT error is <= tolerance and, unscaled, the constraint
  // violation <= constraint_tolerance and the dual infeasibility <= dual_tolerance.
  double tolerance = 1e-8;
  double constraint_tolerance = 1e-10;  // the Gauss-Newton solver's max|F| (paper: 1e-10)
  double dual_tolerance = 1e-6;
  NlpHessian hessian = NlpHessian::kLimitedMemory;
  // IPOPT's obj_scaling_factor: phi is multiplied by this inside the solver (the tolerances
  // then see the scaled dual infeasibility).
  double objective_scale = 1.0;
  // The barrier parameter: IPOPT's mu_init, and its adaptive (true) or monotone (false)
  // update. From a feasible start with active inequalities, a small monotone barrier keeps
  // the iterates near the start (docs/DECISIONS.md D71).
  double initial_barrier = 0.1;
  bool adaptive_barrier = true;
  // IPOPT's theta_max_fact: the filter rejects trial points whose constraint violation (1-norm)
  // exceeds this times max(1, that of the start). IPOPT's default 1e4 lets a step from a
  // feasible warm start go far out of the feasible region when the objective improves (D85).
  double max_infeasibility_factor = 1e4;
  int limited_memory_history = 20;  // L-BFGS pairs kept
  // With initial multipliers (SolveNlp's `multipliers` not empty): IPOPT's warm start
  // (warm_start_init_point): the primal point is pushed this far inside its bounds
  // (warm_start_bound_push, _bound_frac, _slack_bound_push, _slack_bound_frac) and every bound
  // multiplier to at least warm_start_multiplier_push (warm_start_mult_bound_push). IPOPT's
  // 1e-3 defaults would move an optimum's active bounds and zero multipliers by far more than
  // the tolerances. Unused without initial multipliers.
  double warm_start_push = 1e-9;
  double warm_start_multiplier_push = 1e-9;
  // IPOPT's acceptable_iter: stop ("acceptable point only", not converged) after this many
  // consecutive iterations at its looser acceptable level; 0: never, iterate to the
  // tolerances or the iteration cap.
  int acceptable_iterations = 15;
  double max_wall_s = 0;  // 0: no limit [s]
  int print_level = 0;    // IPOPT's console output, 0 (none) .. 12
  // Called after every iteration; returning false stops the solve (termination "aborted").
  std::function<bool(const NlpIterate&)> progress;
  // Empty when valid, else a message naming the field and its value.
  std::string Validate() const;
};

struct NlpSummary {
  bool converged = false;
  std::string termination = "not run";  // IPOPT's return status, in words
  int iterations = 0;
  double objective = 0;             // phi at the returned X
  double constraint_violation = 0;  // max violation of the bounds on F and X (unscaled)
  double dual_infeasibility = 0;    // unscaled, at the returned X
  double kkt_error = 0;             // IPOPT's scaled overall NLP error
  // IPOPT's Hessian regularisation delta_w at the last iteration (0: the KKT matrix had the
  // right inertia without correction), and the iterations that needed one.
  double last_regularization = 0;
  int regularized_iterations = 0;
  // A certified local minimum: converged to the tolerances and the last iteration needed no
  // inertia correction, so the Hessian of the Lagrangian is positive definite on the null
  // space of the active constraints' Jacobian (second-order sufficient conditions, with the
  // exact Hessian). Never true with the limited-memory Hessian, nor after a warm start from
  // multipliers that stopped at its start (0 iterations: no KKT matrix factorised).
  bool second_order_certified = false;
  int objective_evaluations = 0, constraint_evaluations = 0, jacobian_evaluations = 0,
      hessian_evaluations = 0;
  // How the Hessian was computed: "limited-memory", "analytic" (the problem's own second
  // derivatives) or "differences".
  std::string hessian_method;
  int hessian_colours = 0;  // differences: gradient evaluations per Hessian (column colours)
  // Time split [s]: objective and gradient, constraints and Jacobian, Hessian (exact modes),
  // and the rest (IPOPT's linear algebra and line search).
  double objective_s = 0, constraints_s = 0, hessian_s = 0, solver_s = 0, total_s = 0;
  std::string ToString() const;  // a few lines for the console
};

// Solves from *x (the starting point, NumVariables() entries) and writes the last iterate into
// *x. Invalid options or dimensions: converged = false with the reason as the termination,
// *x untouched. Never throws for numerical failure.
NlpSummary SolveNlp(const NonlinearSystem& constraints, const NlpObjective& objective,
                    const NlpBounds& bounds, const NlpOptions& options, Eigen::VectorXd* x);
// The same, with the multipliers: *multipliers not empty warm-starts IPOPT's dual point from it
// (constraints NumConstraints(), lower and upper NumVariables() entries, else invalid input;
// negative bound multipliers are taken as 0); empty, the solve is the one above. Either way the
// last iterate's multipliers are written into *multipliers (left as they were when IPOPT
// returns no point). nullptr: the overload above.
NlpSummary SolveNlp(const NonlinearSystem& constraints, const NlpObjective& objective,
                    const NlpBounds& bounds, const NlpOptions& options, Eigen::VectorXd* x,
                    NlpMultipliers* multipliers);

}  // namespace sailtraj
