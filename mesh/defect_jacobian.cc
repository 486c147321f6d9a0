// The defect blocks' Jacobian in closed form (Eqs. 32-37 differentiated by the chain rule),
// the part of Transcription that dominates the Jacobian's cost. Per segment it needs f and
// d f / d x at the 7 points (BallisticStateJacobian plus the sail term's derivative with
// respect to the control variables of Eq. 31), instead of one complex evaluation of the
// whole segment per input column. EvaluateJacobianByComplexStep keeps the complex-step form
// of every block as the reference (tests/mesh compare the two to rounding).
#include <Eigen/Core>
#include <cmath>

#include "sailtraj/mesh/gauss_lobatto7.h"
#include "sailtraj/mesh/transcription.h"

namespace sailtraj {

namespace {
using Mat6d = Eigen::Matrix<double, 6, 6>;
using Mat63d = Eigen::Matrix<double, 6, 3>;
}  // namespace

void Transcription::DefectJacobian(const BlockInfo& b, const double* in, double* out,
                                   double* jac) const {
  const auto& g = GaussLobatto7Constants();
  const PhaseSpec& ph = spec_.phases[b.phase];
  const PhaseLayout& L = layout_[b.phase];
  const SailModel& model = spec_.model;
  const int seg = b.index;
  const double t0 = ph.t[seg];
  const double dt = ph.t[seg + 1] - t0;
  const bool sail = ph.sail_on() && model.a0 != 0.0;
  const bool free = L.free;
  const int nc = static_cast<int>(b.cols.size());
  // Inputs: x_i, [u_i, udot_i], x_i2, x_i3, x_i+1 (as EvalDefect).
  const int xs_off[4] = {0, free ? 12 : 6, free ? 18 : 12, free ? 24 : 18};
  std::array<State6d, 4> xs;
  for (int j = 0; j < 4; ++j) xs[j] = Eigen::Map<const State6d>(in + xs_off[j]);
  const Vec3d u0 = free ? Vec3d(in[6], in[7], in[8]) : Vec3d::Zero();
  const Vec3d udot = free ? Vec3d(in[9], in[10], in[11]) : Vec3d::Zero();

  // f, d f / d x and (free phases) d f / d u_i at point k; d f / d udot_i = s_k d f / d u_i
  // with s_k = tau_k dt (Eq. 31: w = u_i + s udot_i, n = w / |w|).
  auto point = [&](int k, const State6d& x, State6d* f, Mat6d* A, Mat63d* C) {
    *f = SailDynamics<double>(model, t0 + g.tau[k] * dt, x, Vec3d::Zero(), false);
    *A = BallisticStateJacobian<double>(model, x);
    C->setZero();
    if (!sail) return;
    const Mat3d& R = L.frames[seg][k];
    Vec3d n;
    Mat3d dn_dw = Mat3d::Zero();
    if (free) {
      const Vec3d w = u0 + (g.tau[k] * dt) * udot;
      const double wn = std::sqrt(w(0) * w(0) + w(1) * w(1) + w(2) * w(2));
      n = w / wn;
      dn_dw = (Mat3d::Identity() - n * n.transpose()) / wn;
    } else if (ph.control == ControlMode::kFixed) {
      n = L.fixed_u[seg][k];
    } else {
      return;
    }
    const Vec3d n_syn = R * n;
    f->tail<3>() += (model.a0 * n(0) * n(0)) * n_syn;
    if (!free) return;
    // a = a0 n_x^2 R n: d a / d n = a0 (2 n_x (R n) e_x^T + n_x^2 R).
    Mat3d da_dn = (model.a0 * n(0) * n(0)) * R;
    da_dn.col(0) += (2.0 * model.a0 * n(0)) * n_syn;
    C->bottomRows<3>() = da_dn * dn_dw;
  };

  std::array<State6d, 4> fs;
  std::array<Mat6d, 4> As;
  std::array<Mat63d, 4> Cs;
  for (int j = 0; j < 4; ++j) point(GaussLobatto7::kStatePoint[j], xs[j], &fs[j], &As[j], &Cs[j]);
  const double s_state[4] = {
      g.tau[GaussLobatto7::kStatePoint[0]] * dt, g.tau[GaussLobatto7::kStatePoint[1]] * dt,
      g.tau[GaussLobatto7::kStatePoint[2]] * dt, g.tau[GaussLobatto7::kStatePoint[3]] * dt};

  // Row-major 18 x nc dense block; structural zeros are dropped by the slots.
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jac, 18, nc);
  J.setZero();
  for (int d = 0; d < 3; ++d) {
    const int k = GaussLobatto7::kDefectPoint[d];
    const double s_d = g.tau[k] * dt;
    // Eqs. 32-34: x_d = sum_j a_dj x_j + dt sum_j v_dj f_j, and Eqs. 35-37:
    // zeta_d = sum_j b_dj x_j + dt (sum_j w_dj f_j + w_self f_d), summed in EvalDefect's
    // order so that the residual is EvaluateResidual's to the bit.
    State6d xd = State6d::Zero(), fsum = State6d::Zero();
    for (int j = 0; j < 4; ++j) {
      xd += g.a[d][j] * xs[j];
      fsum += g.v[d][j] * fs[j];
    }
    xd += dt * fsum;
    State6d fd;
    Mat6d Ad;
    Mat63d Cd;
    point(k, xd, &fd, &Ad, &Cd);
    State6d zeta = State6d::Zero(), wsum = g.w_self[d] * fd;
    for (int j = 0; j < 4; ++j) {
      zeta += g.b[d][j] * xs[j];
      wsum += g.w[d][j] * fs[j];
    }
    zeta += dt * wsum;
    for (int c = 0; c < 6; ++c) out[6 * d + c] = zeta(c);

    const Mat6d Ad_self = (dt * g.w_self[d]) * Ad;
    Mat63d dxd_du = Mat63d::Zero(), dxd_dudot = Mat63d::Zero();
    Mat63d dz_du = Mat63d::Zero(), dz_dudot = Mat63d::Zero();
    for (int j = 0; j < 4; ++j) {
      // d zeta_d / d x_j = b_dj I + dt w_dj A_j + dt w_self A_d (a_dj I + dt v_dj A_j).
      Mat6d dz = (g.b[d][j] * Mat6d::Identity() + (dt * g.w[d][j]) * As[j]) +
                 Ad_self * (g.a[d][j] * Mat6d::Identity() + (dt * g.v[d][j]) * As[j]);
      J.block<6, 6>(6 * d, xs_off[j]) = dz;
      if (free) {
        dxd_du += (dt * g.v[d][j]) * Cs[j];
        dxd_dudot += (dt * g.v[d][j] * s_state[j]) * Cs[j];
        dz_du += (dt * g.w[d][j]) * Cs[j];
        dz_dudot += (dt * g.w[d][j] * s_state[j]) * Cs[j];
      }
    }
    if (free) {
      dz_du += Ad_self * dxd_du + (dt * g.w_self[d]) * Cd;
      dz_dudot += Ad_self * dxd_dudot + (dt * g.w_self[d] * s_d) * Cd;
      J.block<6, 3>(6 * d, 6) = dz_du;
      J.block<6, 3>(6 * d, 9) = dz_dudot;
    }
  }
}

}  // namespace sailtraj
