#include "peers/ceres_peer.h"

#include <ceres/ceres.h>

#include <chrono>
#include <map>
#include <memory>
#include <vector>

namespace sailtraj::peers {
namespace {

// F and J of the whole system, refreshed once per evaluation point.
class SystemCache : public ceres::EvaluationCallback {
 public:
  SystemCache(const NonlinearSystem& system, double* x)
      : system_(system), x_(x, system.NumVariables()), jac_(system.JacobianPattern()) {
    residual_.resize(system.NumConstraints());
  }
  void PrepareForEvaluation(bool evaluate_jacobians, bool new_point) override {
    if (!new_point && (!evaluate_jacobians || have_jacobian_)) return;
    const Eigen::VectorXd x = x_;
    if (evaluate_jacobians) {
      ok_ = system_.EvaluateJacobian(x, &residual_, &jac_);
      have_jacobian_ = true;
    } else {
      ok_ = system_.EvaluateResidual(x, &residual_);
      have_jacobian_ = false;
    }
  }
  bool ok() const { return ok_; }
  const Eigen::VectorXd& residual() const { return residual_; }
  const double* jacobian_values() const { return jac_.valuePtr(); }

 private:
  const NonlinearSystem& system_;
  Eigen::Map<Eigen::VectorXd> x_;
  SparseMatrixd jac_;
  Eigen::VectorXd residual_;
  bool ok_ = false, have_jacobian_ = false;
};

// One residual block: rows [row0, row0 + nrows) depending on a set of parameter blocks.
class SliceCost : public ceres::CostFunction {
 public:
  SliceCost(const SystemCache* cache, int row0, int nrows, std::vector<int> block_sizes,
            std::vector<std::vector<int>> value_index)
      : cache_(cache), row0_(row0), value_index_(std::move(value_index)) {
    set_num_residuals(nrows);
    *mutable_parameter_block_sizes() = std::move(block_sizes);
  }
  bool Evaluate(double const* const*, double* residuals, double** jacobians) const override {
    if (!cache_->ok()) return false;
    const int m = num_residuals();
    for (int r = 0; r < m; ++r) residuals[r] = cache_->residual()(row0_ + r);
    if (jacobians) {
      const double* vals = cache_->jacobian_values();
      for (size_t b = 0; b < value_index_.size(); ++b) {
        if (!jacobians[b]) continue;
        const std::vector<int>& idx = value_index_[b];
        for (size_t k = 0; k < idx.size(); ++k) jacobians[b][k] = idx[k] < 0 ? 0.0 : vals[idx[k]];
      }
    }
    return true;
  }

 private:
  const SystemCache* cache_;
  int row0_;
  std::vector<std::vector<int>> value_index_;  // per block: row-major (r, c) -> J value index
};

}  // namespace

PeerResult SolveWithCeres(const NonlinearSystem& system, const Eigen::VectorXd& x0,
                          const CeresPeerOptions& options) {
  const SparseMatrixd& P = system.JacobianPattern();
  const int n = system.NumVariables(), m = system.NumConstraints();
  PeerResult result;
  Eigen::VectorXd x = x0;

  // Parameter blocks: runs of consecutive columns with identical row sets (at most 32 wide).
  auto column_rows = [&](int c) {
    return std::vector<int>(P.innerIndexPtr() + P.outerIndexPtr()[c],
                            P.innerIndexPtr() + P.outerIndexPtr()[c + 1]);
  };
  std::vector<int> block_start, block_of_col(n);
  for (int c = 0; c < n; ++c) {
    const bool same = c > 0 && c - block_start.back() < 32 && column_rows(c) == column_rows(c - 1);
    if (!same) block_start.push_back(c);
    block_of_col[c] = static_cast<int>(block_start.size()) - 1;
  }
  block_start.push_back(n);
  const int nblocks = static_cast<int>(block_start.size()) - 1;

  // For each row, the blocks it touches, and where each (row, col) sits in the value array.
  std::vector<std::vector<int>> row_blocks(m);
  std::map<std::pair<int, int>, int> value_at;
  for (int c = 0; c < n; ++c)
    for (int k = P.outerIndexPtr()[c]; k < P.outerIndexPtr()[c + 1]; ++k) {
      const int r = P.innerIndexPtr()[k];
      value_at[{r, c}] = k;
      auto& rb = row_blocks[r];
      if (rb.empty() || rb.back() != block_of_col[c]) rb.push_back(block_of_col[c]);
    }
  for (auto& rb : row_blocks) {
    std::sort(rb.begin(), rb.end());
    rb.erase(std::unique(rb.begin(), rb.end()), rb.end());
  }

  ceres::Problem::Options popts;
  auto cache = std::make_unique<SystemCache>(system, x.data());
  popts.evaluation_callback = cache.get();
  ceres::Problem problem(popts);
  for (int b = 0; b < nblocks; ++b)
    problem.AddParameterBlock(x.data() + block_start[b], block_start[b + 1] - block_start[b]);
  // Residual blocks: runs of consecutive rows with the same block set (at most 64 rows).
  for (int r0 = 0; r0 < m;) {
    int r1 = r0 + 1;
    while (r1 < m && r1 - r0 < 64 && row_blocks[r1] == row_blocks[r0]) ++r1;
    const std::vector<int>& blocks = row_blocks[r0];
    std::vector<int> sizes;
    std::vector<double*> params;
    std::vector<std::vector<int>> index;
    for (int b : blocks) {
      const int c0 = block_start[b], w = block_start[b + 1] - c0;
      sizes.push_back(w);
      params.push_back(x.data() + c0);
      std::vector<int> idx((r1 - r0) * w, -1);
      for (int r = r0; r < r1; ++r)
        for (int c = c0; c < c0 + w; ++c) {
          auto it = value_at.find({r, c});
          if (it != value_at.end()) idx[(r - r0) * w + (c - c0)] = it->second;
        }
      index.push_back(std::move(idx));
    }
    if (!blocks.empty())
      problem.AddResidualBlock(new SliceCost(cache.get(), r0, r1 - r0, sizes, index), nullptr,
                               params);
    r0 = r1;
  }

  ceres::Solver::Options sopts;
  sopts.minimizer_type = ceres::TRUST_REGION;
  if (!ceres::StringToTrustRegionStrategyType(options.strategy,
                                              &sopts.trust_region_strategy_type)) {
    result.message = "unknown Ceres trust-region strategy '" + options.strategy + "'";
    return result;
  }
  if (options.identity_metric) {
    sopts.min_lm_diagonal = 1.0;
    sopts.max_lm_diagonal = 1.0;
    sopts.jacobi_scaling = false;
  }
  if (!ceres::StringToLinearSolverType(options.linear_solver, &sopts.linear_solver_type)) {
    result.message = "unknown Ceres linear solver '" + options.linear_solver + "'";
    return result;
  }
  sopts.max_num_iterations = options.max_iterations;
  sopts.max_solver_time_in_seconds = options.max_solver_time_s;
  // Stop on the residual, not on the cost change: F = 0 is the target.
  sopts.function_tolerance = 1e-30;
  sopts.gradient_tolerance = 1e-30;
  sopts.parameter_tolerance = 1e-30;
  sopts.minimizer_progress_to_stdout = false;
  sopts.logging_type = ceres::SILENT;
  sopts.num_threads = 1;
  sopts.update_state_every_iteration = true;
  // Ceres 2.1 has no residual-norm stop; a callback ends the solve when max|F| is small at
  // the accepted point. The cache may hold a rejected trial point, so the test is on the
  // iterate itself (x is current: update_state_every_iteration), and only for a successful
  // step whose cost allows it (max|F| <= tol needs ||F||^2 <= m tol^2).
  struct ResidualStop : ceres::IterationCallback {
    const NonlinearSystem* system;
    const Eigen::VectorXd* x;
    double tol;
    int m;
    Eigen::VectorXd f;
    ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
      if (!(it.iteration == 0 || it.step_is_successful)) return ceres::SOLVER_CONTINUE;
      if (!(2.0 * it.cost <= m * tol * tol)) return ceres::SOLVER_CONTINUE;
      f.resize(m);
      return system->EvaluateResidual(*x, &f) && f.lpNorm<Eigen::Infinity>() <= tol
                 ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                 : ceres::SOLVER_CONTINUE;
    }
  } stop;
  stop.system = &system;
  stop.x = &x;
  stop.m = m;
  stop.tol = options.constraint_tolerance;
  sopts.callbacks.push_back(&stop);

  ceres::Solver::Summary summary;
  const auto t0 = std::chrono::steady_clock::now();
  ceres::Solve(sopts, &problem, &summary);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.message = summary.BriefReport();
  Eigen::VectorXd F(m);
  result.x = x;
  result.max_constraint = system.EvaluateResidual(x, &F) ? F.lpNorm<Eigen::Infinity>() : -1;
  result.success =
      result.max_constraint >= 0 && result.max_constraint <= options.constraint_tolerance;
  return result;
}

}  // namespace sailtraj::peers
