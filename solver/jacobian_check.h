// Checks a NonlinearSystem's Jacobian against central differences of its residual, column
// by column (every row, so entries missing from the declared pattern are caught too).
// Used by GaussNewtonOptions::check_jacobian and usable on its own in tests.
#pragma once

#include <Eigen/Core>
#include <string>

#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

struct JacobianCheckOptions {
  // Central-difference step for variable j: h_j = relative_step * max(1, |x_j|).
  // 6e-6 ~ eps^(1/3) balances truncation (h^2) against rounding (eps/h).
  double relative_step = 6e-6;
  // Scaled error of an entry: |analytic - fd| / max(error_scale_floor, |analytic|, |fd|).
  double error_scale_floor = 1.0;
  bool Validate(std::string* message) const;
};

struct JacobianCheckResult {
  bool evaluated = false;              // false: a residual or the Jacobian was not finite
  double worst_scaled_error = -1.0;    // max over all entries of the scaled error above
  double worst_absolute_error = -1.0;  // |analytic - fd| at that entry
  int worst_row = -1;
  int worst_col = -1;
  double analytic = 0.0;               // J(worst_row, worst_col) from EvaluateJacobian
  double finite_difference = 0.0;      // central difference at the same entry
  bool worst_outside_pattern = false;  // the worst entry is not in JacobianPattern()
  std::string message;                 // why evaluated is false, or a one-line summary
};

// Evaluates the Jacobian at x and 2 * NumVariables() residuals. Returns result.evaluated.
bool CheckJacobian(const NonlinearSystem& system, const Eigen::VectorXd& x,
                   const JacobianCheckOptions& options, JacobianCheckResult* result);

}  // namespace sailtraj
