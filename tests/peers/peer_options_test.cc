// Options of the peer adapters used by the solver comparison harness: IPOPT's zero exact
// Hessian (exact at any feasibility solution), its CPU-time cap and Ceres's time cap (a capped
// run is a failure, never a throw), and the rejection of an unknown Hessian mode.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bench/peers/ceres_peer.h"
#include "bench/peers/ipopt_peer.h"

namespace sailtraj::peers {
namespace {

// F_i = x_{i+1} - x_i^2 / 2 - sin(x_i) / 4 - 0.1: n - 1 equations in n unknowns, full row rank.
class Chain : public NonlinearSystem {
 public:
  explicit Chain(int n) : n_(n), pattern_(n - 1, n) {
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i + 1 < n; ++i) t.emplace_back(i, i, 1.0), t.emplace_back(i, i + 1, 1.0);
    pattern_.setFromTriplets(t.begin(), t.end());
    pattern_.makeCompressed();
  }
  int NumVariables() const override { return n_; }
  int NumConstraints() const override { return n_ - 1; }
  const SparseMatrixd& JacobianPattern() const override { return pattern_; }
  bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* f) const override {
    f->resize(n_ - 1);
    for (int i = 0; i + 1 < n_; ++i)
      (*f)(i) = x(i + 1) - 0.5 * x(i) * x(i) - 0.25 * std::sin(x(i)) - 0.1;
    return true;
  }
  bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* f,
                        SparseMatrixd* jac) const override {
    EvaluateResidual(x, f);
    for (int c = 0; c < n_; ++c)
      for (SparseMatrixd::InnerIterator it(*jac, c); it; ++it)
        it.valueRef() = it.row() == c ? -(x(c) + 0.25 * std::cos(x(c))) : 1.0;
    return true;
  }

 private:
  int n_;
  SparseMatrixd pattern_;
};

TEST(PeerOptions, IpoptWithTheZeroExactHessianSolvesTheChain) {
  Chain sys(40);
  IpoptPeerOptions o;
  o.hessian = "zero";
  const PeerResult r = SolveWithIpopt(sys, Eigen::VectorXd::Constant(40, 0.3), o);
  // Judged by sailtraj's own max|F| at the returned point, the harness's tolerance.
  EXPECT_TRUE(r.success) << r.message << " max|F| = " << r.max_constraint;
  EXPECT_LE(r.max_constraint, 1e-10);
  EXPECT_GT(r.iterations, 0);
}

TEST(PeerOptions, IpoptRejectsAnUnknownHessianMode) {
  Chain sys(5);
  IpoptPeerOptions o;
  o.hessian = "exact-ish";
  const PeerResult r = SolveWithIpopt(sys, Eigen::VectorXd::Zero(5), o);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("exact-ish"), std::string::npos) << r.message;
}

TEST(PeerOptions, CappedRunsAreFailuresWithTheirTime) {
  Chain sys(400);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(400, 0.3);
  IpoptPeerOptions io;
  io.max_cpu_time_s = 1e-9;  // below the cost of any iteration: IPOPT stops at its first check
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
