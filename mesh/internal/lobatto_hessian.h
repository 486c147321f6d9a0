// The exact Hessian of a Gauss-Lobatto segment's defects by the chain rule through its 7
// points (D122), shared by the general-ODE transcription (mesh/ode_hessian.cc) and the sail
// transcription (mesh/transcription_hessian.cc).
//
// A defect block's Lagrangian part is L(z) = sum_d lambda_d . zeta_d(z) with (Eqs. 32-37)
//   zeta_d = sum_j b_dj x_j + dt (sum_j w_dj f_j + w_self,d f_d),
//   f_j = f(p_j) at the 4 state points, p_j = (x_j, other inputs) with d p_j / d z = P_j
//         constant (the other inputs are variables of z or affine in them),
//   f_d = f(p_d) at the 3 defect points, p_d = (y_d, other inputs), y_d = sum_j a_dj x_j
//         + dt sum_j v_dj f_j, and dt affine in z (slope delta).
// With nu_j = sum_d w_dj lambda_d, rho_d = w_self,d lambda_d, J_k = df/dp at point k,
// sigma_d = (d f_d / d y_d)^T rho_d and g = sum_j nu_j . f_j + sum_d rho_d . f_d:
//   grad g = sum_j P_j^T J_j^T nu_j + sum_d P_d^T J_d^T rho_d,
//   d2L = dt [sum_j P_j^T H_j(mu_j) P_j + sum_d P_d^T H_d(rho_d) P_d + sum_d (delta a_d^T + a_d
//         delta^T)] + delta grad g^T + grad g delta^T,
//   mu_j = nu_j + dt sum_d v_dj sigma_d, a_d = sum_j v_dj P_j^T J_j^T sigma_d,
// where H_k(w) = sum_r w_r d^2 f_r / dp^2 at point k: 7 small Hessians of f per segment
// instead of pairs over the segment's inputs.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sailtraj/lib/hyper_dual.h"
#include "sailtraj/mesh/gauss_lobatto7.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj::internal {

// Calls eval(a, c) for every pair a <= c of the inputs in[idx[0..]] with in[idx[a]].b = 1 and
// in[idx[c]].c = 1 (both on one input when a == c), the other derivative parts zero.
template <typename Eval>
void ForEachPairOf(std::vector<HyperDual>* in, const std::vector<int>& idx, const Eval& eval) {
  const int k = static_cast<int>(idx.size());
  for (int a = 0; a < k; ++a)
    for (int c = a; c < k; ++c) {
      (*in)[idx[a]].b = 1.0;
      (*in)[idx[c]].c = 1.0;
      eval(idx[a], idx[c]);
      (*in)[idx[a]].b = 0.0;
      (*in)[idx[c]].c = 0.0;
    }
}
// The same over every input.
template <typename Eval>
void ForEachPair(std::vector<HyperDual>* in, const Eval& eval) {
  std::vector<int> idx(in->size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  ForEachPairOf(in, idx, eval);
}

// The lower triangle of the union of dense blocks, one per column list (nullptr: a block with no
// second derivatives), into *pattern (n x n), and per block the index of entry (a, c), a <= c,
// of its k x k lower triangle in the pattern's values (slots[i][a k + c]; empty for nullptr).
inline void BlockHessianPattern(int n, const std::vector<const std::vector<int>*>& blocks,
                                SparseMatrixd* pattern, std::vector<std::vector<int>>* slots) {
  std::vector<Eigen::Triplet<double>> entries;
  for (const std::vector<int>* cols : blocks) {
    if (!cols) continue;
    for (int a : *cols)
      for (int c : *cols)
        if (a >= c) entries.emplace_back(a, c, 1.0);
  }
  pattern->resize(n, n);
  pattern->setFromTriplets(entries.begin(), entries.end());
  pattern->makeCompressed();
  const int* outer = pattern->outerIndexPtr();
  const int* inner = pattern->innerIndexPtr();
  slots->assign(blocks.size(), {});
  for (size_t i = 0; i < blocks.size(); ++i) {
    if (!blocks[i]) continue;
    const std::vector<int>& cols = *blocks[i];
    const int k = static_cast<int>(cols.size());
    (*slots)[i].assign(static_cast<size_t>(k) * k, -1);
    for (int a = 0; a < k; ++a)
      for (int c = a; c < k; ++c) {
        const int row = std::max(cols[a], cols[c]), col = std::min(cols[a], cols[c]);
        const int* it = std::lower_bound(inner + outer[col], inner + outer[col + 1], row);
        (*slots)[i][static_cast<size_t>(a) * k + c] = static_cast<int>(it - inner);
      }
  }
}

// Adds the lower triangle of a block's dense k x k Hessian h to values through the block's
// slots (BlockHessianPattern).
inline void ScatterBlockHessian(const Eigen::MatrixXd& h, const std::vector<int>& slots,
                                double* values) {
  const int k = static_cast<int>(h.rows());
  for (int a = 0; a < k; ++a)
    for (int c = a; c < k; ++c) values[slots[static_cast<size_t>(a) * k + c]] += h(c, a);
}
inline bool AllFinite(const double* values, int n) {
  return std::all_of(values, values + n, [](double v) { return std::isfinite(v); });
}

// One of the 7 points: its inputs (the state first, n rows) and f's derivatives there.
struct LobattoPoint {
  Eigen::VectorXd p;               // q inputs
  Eigen::MatrixXd P;               // d p / d z, q x k
  Eigen::VectorXd f;               // n
  Eigen::MatrixXd J;               // d f / d p, n x q
  std::vector<Eigen::MatrixXd> D;  // d^2 f_r / dp^2, n of q x q
};

// The k x k Hessian of sum_d lambda_d . zeta_d (lambda: 3n values, point-major) at the block's
// inputs z (k values).
//   state_col[j]: the first of x_j's n columns in z (j = 0..3: tau = 0, tau_i2, tau_i3, 1);
//   set_rows(kp, pt): the rows of pt->p and pt->P after the state rows (both zero-sized to
//     q and q x k on entry), for point kp = 0..6;
//   evaluate(kp, pt): pt->f, J and D from pt->p.
template <typename SetRows, typename Evaluate>
Eigen::MatrixXd LobattoDefectHessian(int n, int q, int k, const double* z,
                                     const std::array<int, 4>& state_col, double dt,
                                     const Eigen::VectorXd& delta, const double* lambda,
                                     const SetRows& set_rows, const Evaluate& evaluate) {
  const auto& g = GaussLobatto7Constants();
  std::array<LobattoPoint, 7> pts;
  auto start = [&](int kp, LobattoPoint* pt) {
    pt->p.setZero(q);
    pt->P.setZero(q, k);
    set_rows(kp, pt);
  };
  for (int j = 0; j < 4; ++j) {
    const int kp = GaussLobatto7::kStatePoint[j];
    LobattoPoint& pt = pts[kp];
    start(kp, &pt);
    for (int r = 0; r < n; ++r) {
      pt.p[r] = z[state_col[j] + r];
      pt.P(r, state_col[j] + r) = 1.0;
    }
    evaluate(kp, &pt);
  }
  for (int d = 0; d < 3; ++d) {  // y_d and its derivative (Eqs. 32-34)
    const int kd = GaussLobatto7::kDefectPoint[d];
    LobattoPoint& pt = pts[kd];
    start(kd, &pt);
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n), fsum = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd Y = Eigen::MatrixXd::Zero(n, k);
    for (int j = 0; j < 4; ++j) {
      const LobattoPoint& sj = pts[GaussLobatto7::kStatePoint[j]];
      y += g.a[d][j] * sj.p.head(n);
      Y += g.a[d][j] * sj.P.topRows(n);
      fsum += g.v[d][j] * sj.f;
      Y += (dt * g.v[d][j]) * (sj.J * sj.P);
    }
    pt.p.head(n) = y + dt * fsum;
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
  auto weighted = [&](const LobattoPoint& pt, const Eigen::VectorXd& w) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(q, q);
    for (int r = 0; r < n; ++r)
      if (w[r] != 0.0) H += w[r] * pt.D[r];
    return H;
  };
  Eigen::VectorXd grad_g = Eigen::VectorXd::Zero(k);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(k, k);
  for (int j = 0; j < 4; ++j) {
    const LobattoPoint& pt = pts[GaussLobatto7::kStatePoint[j]];
    grad_g += pt.P.transpose() * (pt.J.transpose() * nu[j]);
    H += pt.P.transpose() * weighted(pt, mu[j]) * pt.P;
  }
  Eigen::VectorXd cross = Eigen::VectorXd::Zero(k);  // sum_d a_d
  for (int d = 0; d < 3; ++d) {
    const LobattoPoint& pt = pts[GaussLobatto7::kDefectPoint[d]];
    grad_g += pt.P.transpose() * (pt.J.transpose() * rho[d]);
    H += pt.P.transpose() * weighted(pt, rho[d]) * pt.P;
    for (int j = 0; j < 4; ++j) {
      const LobattoPoint& sj = pts[GaussLobatto7::kStatePoint[j]];
      cross += g.v[d][j] * (sj.P.transpose() * (sj.J.transpose() * sigma[d]));
    }
  }
  H += delta * cross.transpose() + cross * delta.transpose();
  H *= dt;
  H += delta * grad_g.transpose() + grad_g * delta.transpose();
  return H;
}

}  // namespace sailtraj::internal
