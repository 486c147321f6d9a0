// GaussNewtonSolver: the checks of the options and the problem, the linear solver kept between
// solves; the iterations are internal::GaussNewtonMinimizer's (solver/internal/).
#include "sailtraj/solver/gauss_newton.h"

#include <sstream>
#include <utility>

#include "sailtraj/solver/internal/gauss_newton_minimizer.h"
#include "sailtraj/solver/internal/min_norm_solver_base.h"

namespace sailtraj {
namespace {

// A solve that ends before its first residual evaluation.
GaussNewtonSummary Finished(GaussNewtonSummary summary, GaussNewtonTermination termination,
                            const std::string& message, double start) {
  summary.termination = termination;
  summary.message = message;
  summary.time_total = WallTimeSeconds() - start;
  return summary;
}

}  // namespace

GaussNewtonSolver::GaussNewtonSolver(const GaussNewtonOptions& options) : options_(options) {}
GaussNewtonSolver::~GaussNewtonSolver() = default;

GaussNewtonSummary GaussNewtonSolver::Solve(const NonlinearSystem& system, Eigen::VectorXd* x) {
  const double start = WallTimeSeconds();
  GaussNewtonSummary s;
  s.linear_solver_type = options_.linear_solver_type;
  s.line_search_used = options_.use_line_search;
  s.globalization = options_.globalization;
  const auto invalid = GaussNewtonTermination::kInvalidOptions;
  std::string message;
  if (!options_.Validate(&message)) return Finished(std::move(s), invalid, message, start);
  if (x == nullptr) return Finished(std::move(s), invalid, "x is null", start);
  const int m = system.NumConstraints();
  const int n = system.NumVariables();
  const SparseMatrixd& pattern = system.JacobianPattern();
  s.num_constraints = m;
  s.num_variables = n;
  s.jacobian_nonzeros = static_cast<int>(pattern.nonZeros());
  if (x->size() != n || pattern.rows() != m || pattern.cols() != n || m <= 0 || m > n ||
      !pattern.isCompressed()) {
    std::ostringstream text;
    text << "inconsistent problem: x has " << x->size() << " entries, system " << m << " x " << n
         << ", pattern " << pattern.rows() << " x " << pattern.cols()
         << (pattern.isCompressed() ? "" : " (not compressed)")
         << "; the minimum-norm step needs 0 < constraints <= variables";
    return Finished(std::move(s), invalid, text.str(), start);
  }
  if (linear_solver_ == nullptr || linear_solver_->type() != options_.linear_solver_type) {
    linear_solver_ =
        CreateMinNormLinearSolver(options_.linear_solver_type, options_.linear_solver_options);
  }
  internal::GaussNewtonMinimizer minimizer(options_, system, linear_solver_.get(), x, std::move(s),
                                           start);
  return minimizer.Minimize();
}

GaussNewtonSummary Solve(const NonlinearSystem& system, const GaussNewtonOptions& options,
                         Eigen::VectorXd* x) {
  GaussNewtonSolver solver(options);
  return solver.Solve(system, x);
}

}  // namespace sailtraj
