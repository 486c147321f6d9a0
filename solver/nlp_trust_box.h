// A moving trust box around the NLP solver (D133): IPOPT minimises inside the box
// |x_i - c_i| <= radius (intersected with the problem's own bounds) about a centre c; when its
// optimum touches the box, the box moves there and the solve repeats; when no box side is
// active, the point is a KKT point of the problem without the box. A solve that fails inside a
// box is retried from the same centre with half the radius.
//
// Why: on the sail transfers (hundreds of near-flat directions where the sail is edge-on)
// IPOPT's Newton steps from a feasible start run to norms of 1-20 (the variables are of order
// 1), leave the feasible region and never come back; inside a box of radius 0.05 the same
// solve converges in 19 iterations to a verified, second-order certified optimum that touches
// no side of the box (docs/optimization.md).
#pragma once

#include <functional>
#include <string>

#include "sailtraj/solver/nlp_solver.h"

namespace sailtraj {

struct TrustBoxOptions {
  double radius = 0.05;      // the box's half-width, in every variable's own unit (> 0)
  double min_radius = 1e-3;  // a failed solve with the radius below this ends the search
  // Solves at most, successful or not (>= 1). All of them together get
  // NlpOptions::max_iterations: each solve gets what the earlier ones left, so the box never
  // multiplies the caller's iteration budget.
  int max_boxes = 20;
  // A side counts as active when the optimum is within active_fraction * radius of it.
  double active_fraction = 1e-6;
  // True when valid; else false, and *message names the field and its value.
  bool Validate(std::string* message) const;
};

struct TrustBoxSummary {
  NlpSummary last;          // the last solve's summary (iterations: that solve's only)
  int iterations = 0;       // every solve's IPOPT iterations
  int boxes = 0;            // solves run
  int active_sides = -1;    // box sides active at the last converged solve (-1: none converged)
  double final_radius = 0;  // the radius of the last solve
  // Converged and no box side active: a KKT point of the problem without the box.
  bool converged() const { return last.converged && active_sides == 0; }
};

// One line per box: its radius, IPOPT's termination and iterations, the objective and the
// number of active sides.
using TrustBoxProgress = std::function<void(const std::string& line)>;

// Solves from *x (the first centre); *x ends at the last converged solve's optimum (unchanged
// when none converged). options.radius <= 0 is not allowed: call SolveNlp for no box.
TrustBoxSummary SolveNlpInTrustBox(const NonlinearSystem& constraints,
                                   const NlpObjective& objective, const NlpBounds& bounds,
                                   const NlpOptions& nlp, const TrustBoxOptions& options,
                                   Eigen::VectorXd* x, const TrustBoxProgress& progress = {});

}  // namespace sailtraj
