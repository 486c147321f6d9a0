// Outcome of solving a NonlinearSystem F(X) = 0 with a peer solver (Ceres, IPOPT), in the
// same terms as sailtraj's own Gauss-Newton summary, for side-by-side benchmarks.
#pragma once

#include <Eigen/Core>
#include <string>

namespace sailtraj::peers {

struct PeerResult {
  bool success = false;        // max|F| <= the requested tolerance at the returned point
  int iterations = -1;         // the peer's own iteration count
  double wall_s = -1;          // total solve time [s]
  double max_constraint = -1;  // max|F| at the returned point (evaluated by sailtraj)
  std::string message;         // the peer's termination text
  Eigen::VectorXd x;           // the returned point
};

}  // namespace sailtraj::peers
