#include "sailtraj/solver/internal/line_search_step.h"

#include <cmath>
#include <string>

#include "sailtraj/solver/internal/trial_evaluator.h"

namespace sailtraj::internal {

StepResult LineSearchStep::Compute(const StepInput& input) {
  TrialEvaluator search(input.system, input.x, input.dx);
  StepResult result;
  if (!options_.use_line_search) {
    search.Evaluate(options_.alpha_max);
  } else {
    const double phi_full = search.Evaluate(options_.alpha_max);
    if (!(phi_full <= options_.full_step_acceptance * input.norm) &&
        options_.alpha_min < options_.alpha_max) {
      GoldenSection(&search, input.norm);
    }
    if (!(search.best_phi() < input.norm)) {
      // No trial point in [alpha_min, alpha_max] decreases ||F||: the paper's small step.
      search.Reset();
      search.Evaluate(options_.small_step_factor);
      result.small_step = true;
    }
  }
  result.evaluations = search.evaluations();
  if (!std::isfinite(search.best_phi())) {
    result.failed = true;
    result.failure = GaussNewtonTermination::kNonFinite;
    result.message = "iteration " + std::to_string(input.iteration) +
                     ": the residual is not finite at any trial point of the line search";
    return result;
  }
  result.alpha = search.best_alpha();
  result.full_step = result.alpha == options_.alpha_max;
  result.short_step = result.small_step;
  dx_ = &input.dx;
  alpha_ = result.alpha;
  f_ = search.best_f();
  return result;
}

void LineSearchStep::GoldenSection(TrialEvaluator* search, double norm) const {
  const double kRatio = 0.5 * (std::sqrt(5.0) - 1.0);
  const int max_evaluations = options_.line_search_max_evaluations;
  double a = options_.alpha_min;
  double b = options_.alpha_max;
  double c = b - kRatio * (b - a);
  double d = a + kRatio * (b - a);
  double phi_c = kInf;
  double phi_d = kInf;
  if (search->evaluations() < max_evaluations) phi_c = search->Evaluate(c);
  if (search->evaluations() < max_evaluations) phi_d = search->Evaluate(d);
  while (search->evaluations() < max_evaluations) {
    if (phi_c <= phi_d) {
      b = d;
      d = c;
      phi_d = phi_c;
      c = b - kRatio * (b - a);
      phi_c = search->Evaluate(c);
    } else {
      a = c;
      c = d;
      phi_c = phi_d;
      d = a + kRatio * (b - a);
      phi_d = search->Evaluate(d);
    }
  }
  // Golden section never reaches the bracket's end: try alpha_min itself before giving up on
  // a decrease.
  if (!(search->best_phi() < norm)) search->Evaluate(options_.alpha_min);
}

void LineSearchStep::Take(Eigen::VectorXd* x, Eigen::VectorXd* f) const {
  *x += alpha_ * *dx_;
  *f = f_;
}

}  // namespace sailtraj::internal
