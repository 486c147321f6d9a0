// Ceres Solver 2.1 as a peer: solves F(X) = 0 as the least-squares problem min ||F||^2 on the
// same residual and sparse Jacobian code as sailtraj (any NonlinearSystem). The columns are
// grouped into parameter blocks and the rows into residual blocks from the Jacobian's pattern,
// so Ceres sees the real sparsity; F and J are computed once per point in an
// EvaluationCallback and sliced into the blocks.
#pragma once

#include <string>

#include "peers/peer_result.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj::peers {

struct CeresPeerOptions {
  std::string linear_solver = "SPARSE_NORMAL_CHOLESKY";  // or "SPARSE_QR", "DENSE_QR"
  double constraint_tolerance = 1e-10;                   // success when max|F| <= this
  int max_iterations = 200;                              // Ceres max_num_iterations
  double max_solver_time_s = 1e6;                        // Ceres max_solver_time_in_seconds [s]
  std::string strategy = "LEVENBERG_MARQUARDT";          // or "DOGLEG" (trust_region_strategy_type)
  // true: the trust-region metric D = I (min_lm_diagonal = max_lm_diagonal = 1 and no Jacobi
  // column scaling), what an expert sets for these wide systems; false: Ceres' defaults,
  // D = sqrt(diag(J^T J)) clamped to [1e-6, 1e32] with Jacobi scaling.
  bool identity_metric = false;
};

PeerResult SolveWithCeres(const NonlinearSystem& system, const Eigen::VectorXd& x0,
                          const CeresPeerOptions& options);

}  // namespace sailtraj::peers
