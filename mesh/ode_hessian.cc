// Exact second derivatives of OdeCollocation's constraints and of OdeObjective (D122).
//
// A defect block's Lagrangian part is L(z) = sum_d lambda_d . zeta_d(z) with (Eqs. 32-37)
//   zeta_d = sum_j b_dj x_j + dt (sum_j w_dj f_j + w_self,d f_d),
//   f_j = f(p_j) at the 4 state points, p_j = (x_j, u_j, t_j) affine in z,
//   f_d = f(p_d) at the 3 defect points, p_d = (y_d, u_d, t_d), y_d = sum_j a_dj x_j
//         + dt sum_j v_dj f_j, and dt = ds (tf - t0) affine in z (slope delta).
// With nu_j = sum_d w_dj lambda_d, rho_d = w_self,d lambda_d, P_k = d p_k / d z, J_k = df/dp at
// point k, sigma_d = (d f_d / d y_d)^T rho_d and g = sum_j nu_j . f_j + sum_d rho_d . f_d:
//   grad g = sum_j P_j^T J_j^T nu_j + sum_d P_d^T J_d^T rho_d,
//   d2L = dt [sum_j P_j^T H_j(mu_j) P_j + sum_d P_d^T H_d(rho_d) P_d + sum_d (delta a_d^T + a_d
//         delta^T)] + delta grad g^T + grad g delta^T,
//   mu_j = nu_j + dt sum_d v_dj sigma_d, a_d = sum_j v_dj P_j^T J_j^T sigma_d,
// where H_k(w) = sum_r w_r d^2 f_r / dp^2 at point k comes from hyper-dual pairs over the point's
// n + m (+1 with free times) inputs: 7 small Hessians of f per segment instead of pairs over the
// segment's 4n + 2m inputs.
#include <Eigen/Dense>
#include <algorithm>
#include <vector>

#include "sailtraj/mesh/gauss_lobatto7.h"
#include "sailtraj/mesh/ode_collocation.h"

namespace sailtraj {
namespace {

// Calls eval() for every pair a <= c of the k inputs with in[a].b = 1 and in[c].c = 1 (both on
// in[a] when a == c), the other derivative parts zero, and gives it (a, c).
template <typename Eval>
void ForEachPair(std::vector<HyperDual>* in, const Eval& eval) {
  const int k = static_cast<int>(in->size());
  for (int a = 0; a < k; ++a)
    for (int c = a; c < k; ++c) {
      (*in)[a].b = 1.0;
      (*in)[c].c = 1.0;
      eval(a, c);
      (*in)[a].b = 0.0;
      (*in)[c].c = 0.0;
    }
}

}  // namespace

void OdeCollocation::BuildHessianPattern() {
  if (!spec_.dynamics_hd) return;
  for (const OdePathConstraint& pc : spec_.path_constraints)
    if (!pc.evaluate_hd) return;
  for (const OdeBoundaryCondition& bc : spec_.boundary_conditions)
    if (!bc.evaluate_hd) return;
  std::vector<Eigen::Triplet<double>> entries;
  for (const Block& b : blocks_) {
    const std::vector<int>& cols = ColumnsOf(b).cols;
    for (int a : cols)
      for (int c : cols)
        if (a >= c) entries.emplace_back(a, c, 1.0);
  }
  hessian_pattern_.resize(num_variables_, num_variables_);
  hessian_pattern_.setFromTriplets(entries.begin(), entries.end());
  hessian_pattern_.makeCompressed();
  const int* outer = hessian_pattern_.outerIndexPtr();
  const int* inner = hessian_pattern_.innerIndexPtr();
  hessian_slots_.resize(blocks_.size());
  for (size_t i = 0; i < blocks_.size(); ++i) {
    const std::vector<int>& cols = ColumnsOf(blocks_[i]).cols;
    const int k = static_cast<int>(cols.size());
    hessian_slots_[i].assign(static_cast<size_t>(k) * k, -1);
    for (int a = 0; a < k; ++a)
      for (int c = a; c < k; ++c) {
        const int row = std::max(cols[a], cols[c]), col = std::min(cols[a], cols[c]);
        const int* it = std::lower_bound(inner + outer[col], inner + outer[col + 1], row);
        hessian_slots_[i][static_cast<size_t>(a) * k + c] = static_cast<int>(it - inner);
      }
  }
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
  const int x_off[4] = {0, n + m, 2 * n + m, 3 * n + m};
  const int u0 = n, u1 = 4 * n + m;

  struct Point {
    Eigen::VectorXd p;               // q inputs
    Eigen::MatrixXd P;               // d p / d z, q x k
    Eigen::VectorXd f;               // n
    Eigen::MatrixXd J;               // d f / d p, n x q
    std::vector<Eigen::MatrixXd> D;  // d^2 f_r / dp^2, n of q x q
  };
  std::array<Point, 7> pts;
  // The control and time rows of p_k and P_k (the state rows are the caller's).
  auto set_control_and_time = [&](int kp, Point* pt) {
    pt->p.setZero(q);
    pt->P.setZero(q, k);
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
  auto evaluate = [&](int kp, Point* pt) {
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
  for (int j = 0; j < 4; ++j) {
    Point& pt = pts[GaussLobatto7::kStatePoint[j]];
    set_control_and_time(GaussLobatto7::kStatePoint[j], &pt);
    for (int r = 0; r < n; ++r) {
      pt.p[r] = in[x_off[j] + r];
      pt.P(r, x_off[j] + r) = 1.0;
    }
    evaluate(GaussLobatto7::kStatePoint[j], &pt);
  }
  for (int d = 0; d < 3; ++d) {  // y_d and its derivative (Eqs. 32-34)
    const int kd = GaussLobatto7::kDefectPoint[d];
    Point& pt = pts[kd];
    set_control_and_time(kd, &pt);
    Eigen::VectorXd fsum = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, k);
    for (int j = 0; j < 4; ++j) {
      const Point& sj = pts[GaussLobatto7::kStatePoint[j]];
      pt.p.head(n) += g.a[d][j] * sj.p.head(n);
      Y += g.a[d][j] * sj.P.topRows(n);
      fsum += g.v[d][j] * sj.f;
      Y += (dt * g.v[d][j]) * (sj.J * sj.P);
    }
    pt.p.head(n) += dt * fsum;
    Y += fsum * delta.transpose();
    pt.P.topRows(n) = Y;
    evaluate(kd, &pt);
  }

  // The weights and the terms of the module comment.
  std::array<Eigen::VectorXd, 3> rho, sigma;
  std::array<Eigen::VectorXd, 4> nu, mu;
  for (int d = 0; d < 3; ++d) {
    rho[d] = g.w_self[d] * Eigen::Map<const Eigen::VectorXd>(lambda + d * n, n);
    sigma[d] = pts[GaussLobatto7::kDefectPoint[d]].J.leftCols(n).transpose() * rho[d];
  }
  for (int j = 0; j < 4; ++j) {
    nu[j] = Eigen::VectorXd::Zero(n);
    mu[j] = Eigen::VectorXd::Zero(n);
    for (int d = 0; d < 3; ++d) {
      nu[j] += g.w[d][j] * Eigen::Map<const Eigen::VectorXd>(lambda + d * n, n);
      mu[j] += (dt * g.v[d][j]) * sigma[d];
    }
    mu[j] += nu[j];
  }
  auto weighted = [&](const Point& pt, const Eigen::VectorXd& w) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(q, q);
    for (int r = 0; r < n; ++r)
      if (w[r] != 0.0) H += w[r] * pt.D[r];
    return H;
  };
  Eigen::VectorXd grad_g = Eigen::VectorXd::Zero(k);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(k, k);
  for (int j = 0; j < 4; ++j) {
    const Point& pt = pts[GaussLobatto7::kStatePoint[j]];
    grad_g += pt.P.transpose() * (pt.J.transpose() * nu[j]);
    H += pt.P.transpose() * weighted(pt, mu[j]) * pt.P;
  }
  Eigen::VectorXd cross = Eigen::VectorXd::Zero(k);  // sum_d a_d
  for (int d = 0; d < 3; ++d) {
    const Point& pt = pts[GaussLobatto7::kDefectPoint[d]];
    grad_g += pt.P.transpose() * (pt.J.transpose() * rho[d]);
    H += pt.P.transpose() * weighted(pt, rho[d]) * pt.P;
    for (int j = 0; j < 4; ++j) {
      const Point& sj = pts[GaussLobatto7::kStatePoint[j]];
      cross += g.v[d][j] * (sj.P.transpose() * (sj.J.transpose() * sigma[d]));
    }
  }
  H += delta * cross.transpose() + cross * delta.transpose();
  H *= dt;
  H += delta * grad_g.transpose() + grad_g * delta.transpose();
  *h = H;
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
    const int k = static_cast<int>(h.rows());
    for (int a = 0; a < k; ++a)
      for (int c = a; c < k; ++c)
        values[hessian_slots_[i][static_cast<size_t>(a) * k + c]] += h(c, a);
  }
  for (int p = 0; p < hessian->nonZeros(); ++p)
    if (!std::isfinite(values[p])) return false;
  return true;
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
