// The peer adapters (Ceres, IPOPT) solve a small sparse underdetermined nonlinear system to the
// same tolerance as sailtraj's Gauss-Newton, on the same NonlinearSystem interface.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bench/peers/ceres_peer.h"
#include "bench/peers/ipopt_peer.h"

namespace sailtraj::peers {
namespace {

// F_i = x_{i+1} - x_i^2 / 2 - sin(x_i) / 4 - 0.1, i = 0..n-2: a chain, n-1 equations in n
// unknowns (underdetermined, like the transcription), full row rank everywhere.
class ChainSystem : public NonlinearSystem {
 public:
  explicit ChainSystem(int n) : n_(n), pattern_(n - 1, n) {
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i + 1 < n; ++i) {
      t.emplace_back(i, i, 1.0);
      t.emplace_back(i, i + 1, 1.0);
    }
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
