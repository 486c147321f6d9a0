#include "sailtraj/solver/nlp_trust_box.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sailtraj {
namespace {

std::string Number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

// The box about `centre`, inside the problem's bounds (empty bounds: none).
NlpBounds BoxAbout(const NlpBounds& bounds, const Eigen::VectorXd& centre, double radius) {
  NlpBounds b = bounds;
  const double inf = std::numeric_limits<double>::infinity();
  if (b.x_lower.size() == 0) b.x_lower = Eigen::VectorXd::Constant(centre.size(), -inf);
  if (b.x_upper.size() == 0) b.x_upper = Eigen::VectorXd::Constant(centre.size(), inf);
  for (Eigen::Index i = 0; i < centre.size(); ++i) {
    b.x_lower[i] = std::max(b.x_lower[i], centre[i] - radius);
    b.x_upper[i] = std::min(b.x_upper[i], centre[i] + radius);
  }
  return b;
}

// Sides of `box` that are not the problem's own bounds and that x touches.
int ActiveSides(const NlpBounds& bounds, const NlpBounds& box, const Eigen::VectorXd& x,
                double tolerance) {
  int active = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const bool own_lower = bounds.x_lower.size() && box.x_lower[i] == bounds.x_lower[i];
    const bool own_upper = bounds.x_upper.size() && box.x_upper[i] == bounds.x_upper[i];
    if (!own_lower && x[i] - box.x_lower[i] <= tolerance) ++active;
    if (!own_upper && box.x_upper[i] - x[i] <= tolerance) ++active;
  }
  return active;
}

}  // namespace

bool TrustBoxOptions::Validate(std::string* message) const {
  std::string why;
  if (!(radius > 0) || !std::isfinite(radius))
    why = "radius: value " + Number(radius) + " must be > 0";
  else if (!(min_radius > 0) || !(min_radius <= radius))
    why = "min_radius: value " + Number(min_radius) + " must be in (0, radius]";
  else if (max_boxes < 1)
    why = "max_boxes: value " + std::to_string(max_boxes) + " must be >= 1";
  else if (!(active_fraction > 0 && active_fraction < 1))
    why = "active_fraction: value " + Number(active_fraction) + " must be in (0, 1)";
  if (message) *message = why;
  return why.empty();
}

TrustBoxSummary SolveNlpInTrustBox(const NonlinearSystem& constraints,
                                   const NlpObjective& objective, const NlpBounds& bounds,
                                   const NlpOptions& nlp, const TrustBoxOptions& options,
                                   Eigen::VectorXd* x, const TrustBoxProgress& progress) {
  TrustBoxSummary s;
  std::string invalid;
  if (!options.Validate(&invalid)) {
    s.last.termination = "invalid trust box options: " + invalid;
    return s;
  }
  double radius = options.radius;
  Eigen::VectorXd centre = *x;
  for (; s.boxes < options.max_boxes; ++s.boxes) {
    const NlpBounds box = BoxAbout(bounds, centre, radius);
    Eigen::VectorXd trial = centre;
    NlpOptions budget = nlp;
    budget.max_iterations = nlp.max_iterations - s.iterations;
    if (budget.max_iterations <= 0) break;  // the caller's budget is spent
    NlpSummary solve = SolveNlp(constraints, objective, box, budget, &trial);
    s.iterations += solve.iterations;
    s.final_radius = radius;
    const bool aborted = solve.termination == "aborted";
    int active = -1;
    if (solve.converged) active = ActiveSides(bounds, box, trial, options.active_fraction * radius);
    if (progress)
      progress("trust box " + std::to_string(s.boxes + 1) + " (radius " + Number(radius) +
               "): " + solve.termination + " after " + std::to_string(solve.iterations) +
               " iterations, objective " + Number(solve.objective) +
               (active >= 0 ? ", " + std::to_string(active) + " box sides active" : ""));
    s.last = solve;
    if (aborted) {
      ++s.boxes;
      break;
    }
    if (!solve.converged) {
      radius *= 0.5;
      if (radius < options.min_radius) {
        ++s.boxes;
        break;
      }
      continue;
    }
    centre = trial;
    *x = trial;
    s.active_sides = active;
    radius = std::min(options.radius, 2 * radius);  // regrow after a success
    if (active == 0) {
      ++s.boxes;
      break;
    }
  }
  return s;
}

}  // namespace sailtraj
