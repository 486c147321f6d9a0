#include "sailtraj/solver/nlp_solver.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "sailtraj/solver/internal/ipopt_tnlp.h"

namespace sailtraj {

void LinearObjective::AddTerm(int index, double coefficient) {
  terms_.emplace_back(index, coefficient);
}

bool LinearObjective::Evaluate(const Eigen::VectorXd& x, double* value,
                               Eigen::VectorXd* gradient) const {
  double v = 0;
  if (gradient) gradient->setZero(x.size());
  for (const auto& [index, c] : terms_) {
    if (index < 0 || index >= x.size()) return false;
    v += c * x[index];
    if (gradient) (*gradient)[index] += c;
  }
  *value = v;
  return std::isfinite(v);
}

std::vector<std::vector<int>> LinearObjective::HessianGroups(int) const { return {}; }

std::vector<std::vector<int>> NlpObjective::HessianGroups(int num_variables) const {
  std::vector<int> all(num_variables);
  for (int i = 0; i < num_variables; ++i) all[i] = i;
  return {all};
}

std::string ToString(NlpHessian hessian) {
  switch (hessian) {
    case NlpHessian::kExact:
      return "exact";
    case NlpHessian::kDifferences:
      return "differences";
    case NlpHessian::kLimitedMemory:
      break;
  }
  return "limited-memory";
}

bool FromString(std::string_view text, NlpHessian* hessian) {
  if (text == "limited-memory") {
    *hessian = NlpHessian::kLimitedMemory;
    return true;
  }
  if (text == "exact") {
    *hessian = NlpHessian::kExact;
    return true;
  }
  if (text == "differences") {
    *hessian = NlpHessian::kDifferences;
    return true;
  }
  return false;
}

std::string NlpOptions::Validate() const {
  auto bad = [](const char* field, double v, const char* rule) {
    std::ostringstream s;
    s << "NlpOptions: " << field << " " << v << " " << rule;
    return s.str();
  };
  if (max_iterations < 0) return bad("max_iterations", max_iterations, "must be >= 0");
  if (!(tolerance > 0)) return bad("tolerance", tolerance, "must be > 0");
  if (!(constraint_tolerance > 0))
    return bad("constraint_tolerance", constraint_tolerance, "must be > 0");
  if (!(dual_tolerance > 0)) return bad("dual_tolerance", dual_tolerance, "must be > 0");
  if (acceptable_iterations < 0)
    return bad("acceptable_iterations", acceptable_iterations, "must be >= 0");
  if (limited_memory_history < 1)
    return bad("limited_memory_history", limited_memory_history, "must be >= 1");
  if (!(max_wall_s >= 0)) return bad("max_wall_s", max_wall_s, "must be >= 0");
  if (!(objective_scale > 0) || !std::isfinite(objective_scale))
    return bad("objective_scale", objective_scale, "must be finite and > 0");
  if (!(max_infeasibility_factor > 0) || !std::isfinite(max_infeasibility_factor))
    return bad("max_infeasibility_factor", max_infeasibility_factor, "must be finite and > 0");
  if (!(initial_barrier > 0) || !std::isfinite(initial_barrier))
    return bad("initial_barrier", initial_barrier, "must be finite and > 0");
  if (!(warm_start_push > 0 && warm_start_push < 0.5))
    return bad("warm_start_push", warm_start_push, "must be in (0, 0.5)");
  if (!(warm_start_multiplier_push > 0) || !std::isfinite(warm_start_multiplier_push))
    return bad("warm_start_multiplier_push", warm_start_multiplier_push, "must be finite and > 0");
  if (print_level < 0 || print_level > 12) return bad("print_level", print_level, "is not 0..12");
  return "";
}

std::string NlpSummary::ToString() const {
  std::ostringstream s;
  s.precision(6);
  s << "NLP (IPOPT): " << (converged ? "converged" : "NOT converged") << " (" << termination
    << ") after " << iterations << " iterations\n"
    << "  objective " << objective << ", constraint violation " << constraint_violation
    << ", dual infeasibility " << dual_infeasibility << ", KKT error " << kkt_error << "\n"
    << "  second-order certified: " << (second_order_certified ? "yes" : "no")
    << " (last step's Hessian regularisation " << last_regularization << ", "
    << regularized_iterations << " of " << iterations << " iterations regularised)\n"
    << "  evaluations: objective " << objective_evaluations << ", constraints "
    << constraint_evaluations << ", Jacobian " << jacobian_evaluations << ", Hessian "
    << hessian_evaluations << " (" << hessian_method << ")"
    << (hessian_colours ? " (" + std::to_string(hessian_colours) + " gradient differences each)"
                        : std::string())
    << "\n"
    << "  time [s]: total " << total_s << " = objective " << objective_s << " + constraints "
    << constraints_s << " + Hessian " << hessian_s << " + IPOPT " << solver_s;
  return s.str();
}

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string StatusText(Ipopt::SolverReturn status) {
  switch (status) {
    case Ipopt::SUCCESS:
      return "optimal point found";
    case Ipopt::MAXITER_EXCEEDED:
      return "iteration limit";
    case Ipopt::CPUTIME_EXCEEDED:
      return "time limit";
    case Ipopt::STOP_AT_TINY_STEP:
      return "tiny step";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT:
      return "acceptable point only";
    case Ipopt::LOCAL_INFEASIBILITY:
      return "locally infeasible";
    case Ipopt::USER_REQUESTED_STOP:
      return "aborted";
    case Ipopt::DIVERGING_ITERATES:
      return "diverging iterates";
    case Ipopt::RESTORATION_FAILURE:
      return "restoration failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION:
      return "error in step computation";
    case Ipopt::INVALID_NUMBER_DETECTED:
      return "non-finite values";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM:
      return "too few degrees of freedom";
    case Ipopt::INTERNAL_ERROR:
      return "IPOPT internal error";
    default:
      return "IPOPT status " + std::to_string(static_cast<int>(status));
  }
}

// max violation of lo <= v <= hi (empty bounds: the default lo = hi = def or unbounded).
double Violation(const Eigen::VectorXd& v, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                 bool default_equality) {
  double worst = 0;
  for (int i = 0; i < v.size(); ++i) {
    const double l = lo.size() ? lo[i] : (default_equality ? 0.0 : -INFINITY);
    const double u = hi.size() ? hi[i] : (default_equality ? 0.0 : INFINITY);
    worst = std::max({worst, l - v[i], v[i] - u});
  }
  return worst;
}

}  // namespace

NlpSummary SolveNlp(const NonlinearSystem& constraints, const NlpObjective& objective,
                    const NlpBounds& bounds, const NlpOptions& options, Eigen::VectorXd* x) {
  return SolveNlp(constraints, objective, bounds, options, x, nullptr);
}

NlpSummary SolveNlp(const NonlinearSystem& constraints, const NlpObjective& objective,
                    const NlpBounds& bounds, const NlpOptions& options, Eigen::VectorXd* x,
                    NlpMultipliers* multipliers) {
  NlpSummary summary;
  const auto start = Clock::now();
  const int n = constraints.NumVariables(), m = constraints.NumConstraints();
  std::string why = options.Validate();
  auto size_error = [&](const char* field, Eigen::Index got, int want) {
    return std::string("NlpBounds: ") + field + " has " + std::to_string(got) + " entries, not " +
           std::to_string(want);
  };
  if (why.empty() && x->size() != n)
    why = "SolveNlp: the start has " + std::to_string(x->size()) + " entries, not " +
          std::to_string(n);
  if (why.empty() && bounds.x_lower.size() && bounds.x_lower.size() != n)
    why = size_error("x_lower", bounds.x_lower.size(), n);
  if (why.empty() && bounds.x_upper.size() && bounds.x_upper.size() != n)
    why = size_error("x_upper", bounds.x_upper.size(), n);
  if (why.empty() && bounds.f_lower.size() && bounds.f_lower.size() != m)
    why = size_error("f_lower", bounds.f_lower.size(), m);
  if (why.empty() && bounds.f_upper.size() && bounds.f_upper.size() != m)
    why = size_error("f_upper", bounds.f_upper.size(), m);
  const bool warm = multipliers && !multipliers->empty();
  if (why.empty() && warm) {
    auto dual_error = [](const char* field, Eigen::Index got, int want) {
      return std::string("NlpMultipliers: ") + field + " has " + std::to_string(got) +
             " entries, not " + std::to_string(want);
    };
    if (multipliers->constraints.size() != m)
      why = dual_error("constraints", multipliers->constraints.size(), m);
    else if (multipliers->lower.size() != n)
      why = dual_error("lower", multipliers->lower.size(), n);
    else if (multipliers->upper.size() != n)
      why = dual_error("upper", multipliers->upper.size(), n);
    else if (!multipliers->constraints.allFinite() || !multipliers->lower.allFinite() ||
             !multipliers->upper.allFinite())
      why = "NlpMultipliers: non-finite entries";
  }
  if (!why.empty()) {
    summary.termination = "invalid input: " + why;
    return summary;
  }

  TnlpSettings settings;
  const bool analytic = options.hessian == NlpHessian::kExact &&
                        constraints.LagrangianHessianPattern() && objective.HasHessian();
  settings.hessian = options.hessian == NlpHessian::kLimitedMemory ? TnlpHessian::kNone
                     : analytic                                    ? TnlpHessian::kAnalytic
                                                                   : TnlpHessian::kByDifferences;
  summary.hessian_method = options.hessian == NlpHessian::kLimitedMemory ? "limited-memory"
                           : analytic                                    ? "analytic"
                                                                         : "differences";
  settings.max_wall_s = options.max_wall_s;
  settings.progress = options.progress;
  if (warm) settings.initial_multipliers = multipliers;
  Ipopt::SmartPtr<NlpTnlp> nlp =
      new NlpTnlp(constraints, objective, bounds, std::move(settings), *x, &summary);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto opt = app->Options();
  opt->SetIntegerValue("print_level", options.print_level);
  opt->SetStringValue("sb", "yes");
  opt->SetStringValue("hessian_approximation",
                      options.hessian == NlpHessian::kLimitedMemory ? "limited-memory" : "exact");
  opt->SetIntegerValue("limited_memory_max_history", options.limited_memory_history);
  opt->SetIntegerValue("acceptable_iter", options.acceptable_iterations);
  opt->SetNumericValue("tol", options.tolerance);
  opt->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  opt->SetNumericValue("dual_inf_tol", options.dual_tolerance);
  opt->SetIntegerValue("max_iter", options.max_iterations);
  opt->SetStringValue("mu_strategy", options.adaptive_barrier ? "adaptive" : "monotone");
  opt->SetNumericValue("mu_init", options.initial_barrier);
  opt->SetNumericValue("theta_max_fact", options.max_infeasibility_factor);
  opt->SetNumericValue("obj_scaling_factor", options.objective_scale);
  // The start is feasible (a converged Gauss-Newton point): keep it close to the constraints.
  opt->SetNumericValue("bound_push", 1e-8);
  // IPOPT relaxes every bound by 1e-8 by default; the bounds here are the mission's limits.
  opt->SetNumericValue("bound_relax_factor", 0.0);
  opt->SetNumericValue("bound_frac", 1e-8);
  if (warm) {  // the dual point too (D160); without multipliers IPOPT's defaults as before
    opt->SetStringValue("warm_start_init_point", "yes");
    opt->SetNumericValue("warm_start_bound_push", options.warm_start_push);
    opt->SetNumericValue("warm_start_bound_frac", options.warm_start_push);
    opt->SetNumericValue("warm_start_slack_bound_push", options.warm_start_push);
    opt->SetNumericValue("warm_start_slack_bound_frac", options.warm_start_push);
    opt->SetNumericValue("warm_start_mult_bound_push", options.warm_start_multiplier_push);
  }
  if (InitializeReproducibly(GetRawPtr(app)) != Ipopt::Solve_Succeeded) {
    summary.termination = "IPOPT failed to initialise";
    return summary;
  }
  app->OptimizeTNLP(nlp);
  summary.total_s = Seconds(start);
  summary.solver_s = std::max(
      0.0, summary.total_s - summary.objective_s - summary.constraints_s - summary.hessian_s);
  Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  summary.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : 0;
  summary.hessian_colours = nlp->num_colours();
  summary.termination =
      nlp->wall_limit_hit() ? std::string("time limit") : StatusText(nlp->status());
  if (nlp->x_final().size() != n) return summary;
  *x = nlp->x_final();
  if (multipliers) *multipliers = nlp->multipliers_final();
  Eigen::VectorXd F(m);
  double phi = NAN;
  const bool evaluated =
      constraints.EvaluateResidual(*x, &F) && objective.Evaluate(*x, &phi, nullptr);
  summary.objective = phi;
  summary.constraint_violation =
      evaluated ? std::max(Violation(F, bounds.f_lower, bounds.f_upper, true),
                           Violation(*x, bounds.x_lower, bounds.x_upper, false))
                : INFINITY;
  summary.converged = evaluated && nlp->status() == Ipopt::SUCCESS && !nlp->wall_limit_hit() &&
                      summary.constraint_violation <= options.constraint_tolerance &&
                      summary.dual_infeasibility <= options.dual_tolerance;
  if (nlp->status() == Ipopt::SUCCESS && !summary.converged)
    summary.termination = "IPOPT's optimum misses the unscaled tolerances";
  // IPOPT reports, with each iterate, the regularisation of the step that reached it: the
  // last one is the final step's, factorised at the penultimate iterate, which converged
  // iterates differ from by far less than the tolerances (docs/DECISIONS.md D124).
  summary.second_order_certified = summary.converged &&
                                   options.hessian != NlpHessian::kLimitedMemory &&
                                   summary.last_regularization == 0.0;
  // From a warm-started optimum IPOPT may stop at its start: no step, no factorisation, so no
  // inertia was seen (D161). (Without multipliers unchanged, as the sail optimiser records it.)
  if (warm && summary.iterations == 0) summary.second_order_certified = false;
  return summary;
}

}  // namespace sailtraj
