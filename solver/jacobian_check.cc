#include "sailtraj/solver/jacobian_check.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

namespace sailtraj {

bool JacobianCheckOptions::Validate(std::string* message) const {
  std::ostringstream text;
  if (!(relative_step > 0.0 && relative_step < 1.0)) {
    text << "JacobianCheckOptions::relative_step must be in (0, 1), got " << relative_step;
  } else if (!(error_scale_floor > 0.0 && std::isfinite(error_scale_floor))) {
    text << "JacobianCheckOptions::error_scale_floor must be positive and "
            "finite, got "
         << error_scale_floor;
  } else {
    return true;
  }
  if (message != nullptr) *message = text.str();
  return false;
}

bool CheckJacobian(const NonlinearSystem& system, const Eigen::VectorXd& x,
                   const JacobianCheckOptions& options, JacobianCheckResult* result) {
  *result = JacobianCheckResult();
  if (!options.Validate(&result->message)) return false;
  const int m = system.NumConstraints();
  const int n = system.NumVariables();
  if (x.size() != n) {
    result->message = "x has " + std::to_string(x.size()) + " entries, the system " +
                      std::to_string(n) + " variables";
    return false;
  }
  SparseMatrixd jacobian = system.JacobianPattern();
  Eigen::VectorXd f0(m);
  if (!system.EvaluateJacobian(x, &f0, &jacobian) || !f0.allFinite() ||
      !Eigen::Map<const Eigen::VectorXd>(jacobian.valuePtr(), jacobian.nonZeros()).allFinite()) {
    result->message = "the residual or Jacobian is not finite at x";
    return false;
  }
  Eigen::VectorXd x_trial = x;
  Eigen::VectorXd f_plus(m);
  Eigen::VectorXd f_minus(m);
  Eigen::VectorXd analytic_column(m);
  result->worst_scaled_error = 0.0;
  result->worst_absolute_error = 0.0;
  for (int j = 0; j < n; ++j) {
    const double h = options.relative_step * std::max(1.0, std::abs(x[j]));
    // The actual steps (x +/- h rounded), so the divided difference uses what
    // was evaluated.
    x_trial[j] = x[j] + h;
    const double h_plus = x_trial[j] - x[j];
    const bool ok_plus = system.EvaluateResidual(x_trial, &f_plus) && f_plus.allFinite();
    x_trial[j] = x[j] - h;
    const double h_minus = x[j] - x_trial[j];
    const bool ok_minus = system.EvaluateResidual(x_trial, &f_minus) && f_minus.allFinite();
    x_trial[j] = x[j];
    if (!ok_plus || !ok_minus) {
      result->message = "the residual is not finite at x +/- h e_" + std::to_string(j);
      return false;
    }
    analytic_column.setZero();
    std::vector<bool> in_pattern(m, false);
    for (SparseMatrixd::InnerIterator it(jacobian, j); it; ++it) {
      analytic_column[it.row()] = it.value();
      in_pattern[it.row()] = true;
    }
    for (int i = 0; i < m; ++i) {
      const double fd = (f_plus[i] - f_minus[i]) / (h_plus + h_minus);
      const double a = analytic_column[i];
      const double absolute = std::abs(a - fd);
      const double scaled =
          absolute / std::max({options.error_scale_floor, std::abs(a), std::abs(fd)});
      if (scaled > result->worst_scaled_error ||
          (result->worst_row < 0 && scaled >= result->worst_scaled_error)) {
        result->worst_scaled_error = scaled;
        result->worst_absolute_error = absolute;
        result->worst_row = i;
        result->worst_col = j;
        result->analytic = a;
        result->finite_difference = fd;
        result->worst_outside_pattern = !in_pattern[i];
      }
    }
  }
  result->evaluated = true;
  std::ostringstream text;
  text << "worst scaled Jacobian error " << result->worst_scaled_error << " at ("
       << result->worst_row << ", " << result->worst_col << "): analytic " << result->analytic
       << ", central difference " << result->finite_difference
       << (result->worst_outside_pattern ? " (outside the pattern)" : "");
  result->message = text.str();
  return true;
}

}  // namespace sailtraj
