// The peer adapters (Ceres, IPOPT) solve a small sparse underdetermined nonlinear system to the
// same tolerance as sailtraj's Gauss-Newton, on the same NonlinearSystem interface.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "peers/ceres_peer.h"
#include "peers/ipopt_peer.h"
#include "support/chain_system.h"

namespace sailtraj::peers {
namespace {

using test_systems::ChainSystem;

TEST(PeerSolvers, CeresSolvesTheChain) {
  ChainSystem sys(40);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(40, 0.3);
  for (const char* ls : {"SPARSE_NORMAL_CHOLESKY", "DENSE_QR"}) {
    CeresPeerOptions opt;
    opt.linear_solver = ls;
    const PeerResult r = SolveWithCeres(sys, x0, opt);
    // Success is judged by sailtraj's own evaluation of max|F| at the returned point.
    EXPECT_TRUE(r.success) << ls << ": " << r.message << " max|F| = " << r.max_constraint;
    EXPECT_LE(r.max_constraint, 1e-10) << ls;
    EXPECT_GT(r.iterations, 0) << ls;
  }
}

TEST(PeerSolvers, IpoptSolvesTheChain) {
  ChainSystem sys(40);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(40, 0.3);
  const PeerResult r = SolveWithIpopt(sys, x0, IpoptPeerOptions{});
  EXPECT_TRUE(r.success) << r.message << " max|F| = " << r.max_constraint;
  EXPECT_LE(r.max_constraint, 1e-10);
}

TEST(PeerSolvers, CeresRejectsAnUnknownLinearSolver) {
  ChainSystem sys(5);
  CeresPeerOptions opt;
  opt.linear_solver = "NOT_A_SOLVER";
  const PeerResult r = SolveWithCeres(sys, Eigen::VectorXd::Zero(5), opt);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("NOT_A_SOLVER"), std::string::npos);
}

}  // namespace
}  // namespace sailtraj::peers
