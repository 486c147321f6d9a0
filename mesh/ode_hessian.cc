// Exact second derivatives of OdeCollocation's constraints and of OdeObjective (D122): a defect
// block by the chain rule through its 7 points (mesh/internal/lobatto_hessian.h), the point
// inputs p = (x, u, t) with u linear and t affine in the block's columns; the other blocks and
// the objective's terms by hyper-dual pairs over their columns.
#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "sailtraj/mesh/gauss_lobatto7.h"
#include "sailtraj/mesh/internal/lobatto_hessian.h"
#include "sailtraj/mesh/ode_collocation.h"

namespace sailtraj {
using internal::ForEachPair;

void OdeCollocation::BuildHessianPattern() {
  if (!spec_.dynamics_hd) return;
  for (const OdePathConstraint& pc : spec_.path_constraints)
    if (!pc.evaluate_hd) return;
  for (const OdeBoundaryCondition& bc : spec_.boundary_conditions)
    if (!bc.evaluate_hd) return;
  std::vector<const std::vector<int>*> cols;
  for (const Block& b : blocks_) cols.push_back(&ColumnsOf(b).cols);
  internal::BlockHessianPattern(num_variables_, cols, &hessian_pattern_, &hessian_slots_);
}

void OdeCollocation::BlockHessianByPairs(const Block& b, const Eigen::VectorXd& X,
                                         const double* weights, Eigen::MatrixXd* h) const {
  std::vector<HyperDual> in = Gather<HyperDual>(ColumnsOf(b), X);
  const int k = static_cast<int>(in.size());
  std::vector<HyperDual> out(b.rows);
  h->setZero(k, k);
  ForEachPair(&in, [&](int a, int c) {
    EvalBlock<HyperDual>(b, in.data(), out.data());
    double sum = 0.0;
    for (int r = 0; r < b.rows; ++r) sum += weights[r] * out[r].d;
    (*h)(c, a) = sum;
  });
}

void OdeCollocation::DefectHessian(const Block& b, const Eigen::VectorXd& X, const double* lambda,
                                   Eigen::MatrixXd* h) const {
  const auto& g = GaussLobatto7Constants();
  const Columns& cols = segment_cols_[b.index];
  const int n = n_, m = m_, k = static_cast<int>(cols.cols.size());
  const bool timed = cols.t0_pos >= 0 || cols.tf_pos >= 0;
  const int q = n + m + (timed ? 1 : 0);  // a point's inputs: x, u, (t)
  std::vector<double> in(k);
  for (int i = 0; i < k; ++i) in[i] = X[cols.cols[i]];
  const double t0 = cols.t0_pos >= 0 ? in[cols.t0_pos] : spec_.t0;
  const double tf = cols.tf_pos >= 0 ? in[cols.tf_pos] : spec_.tf;
  const double span = tf - t0, s0 = sigma_[b.index], ds = sigma_[b.index + 1] - s0;
  const double dt = ds * span;
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(k);
  if (cols.t0_pos >= 0) delta[cols.t0_pos] = -ds;
  if (cols.tf_pos >= 0) delta[cols.tf_pos] = ds;
  const std::array<int, 4> x_off = {0, n + m, 2 * n + m, 3 * n + m};
  const int u0 = n, u1 = 4 * n + m;
  // The control and time rows of p_k and P_k: u linear in tau, t affine in t0 and tf.
  auto set_rows = [&](int kp, internal::LobattoPoint* pt) {
    const double tau = g.tau[kp];
    for (int r = 0; r < m; ++r) {
      pt->p[n + r] = (1.0 - tau) * in[u0 + r] + tau * in[u1 + r];
      pt->P(n + r, u0 + r) = 1.0 - tau;
      pt->P(n + r, u1 + r) = tau;
    }
    if (timed) {
      const double frac = s0 + tau * ds;
      pt->p[n + m] = t0 + frac * span;
      if (cols.t0_pos >= 0) pt->P(n + m, cols.t0_pos) = 1.0 - frac;
      if (cols.tf_pos >= 0) pt->P(n + m, cols.tf_pos) = frac;
    }
  };
  // f, J and D at a point by hyper-dual pairs over its q inputs.
  std::vector<HyperDual> pin(q), fout(n), uin(m), xin(n);
  auto evaluate = [&](int kp, internal::LobattoPoint* pt) {
    for (int i = 0; i < q; ++i) pin[i] = HyperDual(pt->p[i]);
    const double t_fixed = t0 + (s0 + g.tau[kp] * ds) * span;
    pt->f.resize(n);
    pt->J.setZero(n, q);
    pt->D.assign(n, Eigen::MatrixXd::Zero(q, q));
    ForEachPair(&pin, [&](int a, int c) {
      std::copy(pin.begin(), pin.begin() + n, xin.begin());
      std::copy(pin.begin() + n, pin.begin() + n + m, uin.begin());
      const HyperDual t = timed ? pin[n + m] : HyperDual(t_fixed);
      Dynamics(t, xin.data(), m > 0 ? uin.data() : nullptr, fout.data());
      for (int r = 0; r < n; ++r) {
        pt->D[r](a, c) = pt->D[r](c, a) = fout[r].d;
        if (a == c) pt->J(r, a) = fout[r].b;
        pt->f[r] = fout[r].a;
      }
    });
  };
  *h = internal::LobattoDefectHessian(n, q, k, in.data(), x_off, dt, delta, lambda, set_rows,
                                      evaluate);
}

bool OdeCollocation::EvaluateLagrangianHessian(const Eigen::VectorXd& x,
                                               const Eigen::VectorXd& lambda,
                                               SparseMatrixd* hessian) const {
  if (!hessian_pattern_.nonZeros() || lambda.size() != num_constraints_) return false;
  double* values = hessian->valuePtr();
  std::fill(values, values + hessian->nonZeros(), 0.0);
  Eigen::MatrixXd h;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    const Block& b = blocks_[i];
    const double* w = lambda.data() + b.row0;
    if (std::all_of(w, w + b.rows, [](double v) { return v == 0.0; })) continue;
    if (b.kind == Kind::kDefect)
      DefectHessian(b, x, w, &h);
    else
      BlockHessianByPairs(b, x, w, &h);
    internal::ScatterBlockHessian(h, hessian_slots_[i], values);
  }
  return internal::AllFinite(values, static_cast<int>(hessian->nonZeros()));
}

// --- Objective ---------------------------------------------------------------------------

bool OdeObjective::HasHessian() const {
  return (!mayer_ || mayer_hd_) && (!lagrange_ || lagrange_hd_);
}

bool OdeObjective::AddHessian(const Eigen::VectorXd& x, double factor,
                              const HessianSink& add) const {
  if (!HasHessian()) return false;
  const OdeCollocation& oc = collocation_;
  const int n = oc.n_, m = oc.m_;
  bool finite = true;
  // Pairs over a column set of term(in); each entry into the lower triangle.
  auto accumulate = [&](const OdeCollocation::Columns& cols, const auto& term) {
    std::vector<HyperDual> in = OdeCollocation::Gather<HyperDual>(cols, x);
    ForEachPair(&in, [&](int a, int c) {
      const double v = factor * term(in.data()).d;
      if (!std::isfinite(v)) finite = false;
      if (v != 0.0)
        add(std::max(cols.cols[a], cols.cols[c]), std::min(cols.cols[a], cols.cols[c]), v);
    });
  };
  if (mayer_hd_) {
    const OdeCollocation::Columns& c = oc.endpoint_cols_;
    accumulate(c, [&](const HyperDual* in) {
      return mayer_hd_(oc.StartTime(c, in), in, oc.EndTime(c, in), in + n);
    });
  }
  if (lagrange_hd_) {
    const std::array<double, 7>& W = QuadratureWeights();
    OdeCollocation::SegmentPoints<HyperDual> p;
    for (int i = 0; i < oc.NumSegments(); ++i)
      accumulate(oc.segment_cols_[i], [&](const HyperDual* in) {
        oc.EvalSegment(i, in, false, &p);
        HyperDual sum = 0.0;
        for (int k = 0; k < 7; ++k)
          sum += W[k] * lagrange_hd_(p.t[k], &p.x[k * n], m > 0 ? &p.u[k * m] : nullptr);
        return p.dt * sum;
      });
  }
  return finite;
}

}  // namespace sailtraj
