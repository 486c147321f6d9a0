// The option enums' names and GaussNewtonOptions::Validate.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {
namespace {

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

}  // namespace sailtraj
