// Options of the peer adapters used by the solver comparison harness: IPOPT's zero exact
// Hessian (exact at any feasibility solution), its CPU-time cap and Ceres's time cap (a capped
// run is a failure, never a throw), and the rejection of an unknown Hessian mode.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "peers/ceres_peer.h"
#include "peers/ipopt_peer.h"
#include "support/chain_system.h"

namespace sailtraj::peers {
namespace {

using test_systems::ChainSystem;

TEST(PeerOptions, IpoptWithTheZeroExactHessianSolvesTheChain) {
  ChainSystem sys(40);
  IpoptPeerOptions o;
  o.hessian = "zero";
  const PeerResult r = SolveWithIpopt(sys, Eigen::VectorXd::Constant(40, 0.3), o);
  // Judged by sailtraj's own max|F| at the returned point, the harness's tolerance.
  EXPECT_TRUE(r.success) << r.message << " max|F| = " << r.max_constraint;
  EXPECT_LE(r.max_constraint, 1e-10);
  EXPECT_GT(r.iterations, 0);
}

TEST(PeerOptions, IpoptRejectsAnUnknownHessianMode) {
  ChainSystem sys(5);
  IpoptPeerOptions o;
  o.hessian = "exact-ish";
  const PeerResult r = SolveWithIpopt(sys, Eigen::VectorXd::Zero(5), o);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("exact-ish"), std::string::npos) << r.message;
}

TEST(PeerOptions, CappedRunsAreFailuresWithTheirTime) {
  ChainSystem sys(400);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(400, 0.3);
  IpoptPeerOptions io;
  // Below the cost of any iteration. The wall cap is what stops it reliably: IPOPT 3.11's CPU
  // clock moves in ticks, and under load this 3 ms solve read 0 s of CPU and converged (1 run
  // in 11 beside another test process).
  io.max_cpu_time_s = 1e-9;
  io.max_wall_time_s = 1e-9;
  const PeerResult ri = SolveWithIpopt(sys, x0, io);
  EXPECT_FALSE(ri.success) << ri.message;
  EXPECT_GT(ri.max_constraint, 1e-10);  // x0 itself is far from feasible (max|F| = 0.081)
  EXPECT_GE(ri.wall_s, 0.0);
  CeresPeerOptions co;
  co.max_solver_time_s = 1e-9;
  const PeerResult rc = SolveWithCeres(sys, x0, co);
  EXPECT_FALSE(rc.success) << rc.message;
  EXPECT_GE(rc.wall_s, 0.0);
}

}  // namespace
}  // namespace sailtraj::peers
