// IPOPT 3.11 (Debian coinor-libipopt, MUMPS) as a peer: solves F(X) = 0 as a feasibility
// problem (zero objective, the constraints as equalities) on the same residual and sparse
// Jacobian code as sailtraj. The Hessian of the Lagrangian, sum_i lambda_i d2F_i, is not
// available from a NonlinearSystem: IPOPT runs with its limited-memory quasi-Newton
// approximation, or (hessian = "zero") in exact-Hessian mode with H = 0, the Lagrangian's
// Hessian at any feasibility solution (lambda = 0 there since the objective is zero).
#pragma once

#include <string>

#include "peers/peer_result.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj::peers {

struct IpoptPeerOptions {
  double constraint_tolerance = 1e-10;  // IPOPT constr_viol_tol; success when max|F| <= this
  int max_iterations = 500;             // IPOPT max_iter
  int print_level = 0;                  // IPOPT print_level (0 = silent)
  double max_cpu_time_s = 1e6;          // IPOPT max_cpu_time [s]; hitting it is a failure
  // > 0: stop at the first iteration after this much wall time [s] (a failure). IPOPT 3.11
  // has no max_wall_time, and its CPU clock moves in scheduler ticks: on a loaded machine a
  // few-millisecond solve can read 0 s of CPU throughout and never see max_cpu_time.
  double max_wall_time_s = 0;
  std::string hessian = "limited-memory";  // "limited-memory" (L-BFGS) or "zero" (exact, H = 0)
};

PeerResult SolveWithIpopt(const NonlinearSystem& system, const Eigen::VectorXd& x0,
                          const IpoptPeerOptions& options);

}  // namespace sailtraj::peers
