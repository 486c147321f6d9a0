// GaussNewtonSummary's reports.
#include <cstdio>
#include <sstream>

#include "sailtraj/solver/gauss_newton.h"
#include "sailtraj/solver/internal/gauss_newton_common.h"

namespace sailtraj {

using internal::Format;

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

}  // namespace sailtraj
