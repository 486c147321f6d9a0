// IPOPT 3.11 (Debian coinor-libipopt, MUMPS) as a peer: solves F(X) = 0 as a feasibility
// problem (zero objective, the constraints as equalities) on the same residual and sparse
// Jacobian code as sailtraj. The Hessian of the Lagrangian is not available from a
// NonlinearSystem, so IPOPT runs with its limited-memory quasi-Newton approximation.
#pragma once

#include "bench/peers/peer_result.h"
#include "solver/nonlinear_system.h"

namespace sailtraj::peers {

struct IpoptPeerOptions {
  double constraint_tolerance = 1e-10;  // IPOPT constr_viol_tol; success when max|F| <= this
  int max_iterations = 500;             // IPOPT max_iter
  int print_level = 0;                  // IPOPT print_level (0 = silent)
};

PeerResult SolveWithIpopt(const NonlinearSystem& system, const Eigen::VectorXd& x0,
                          const IpoptPeerOptions& options);

}  // namespace sailtraj::peers
