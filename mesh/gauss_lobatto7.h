// Constants of the 12th-order Gauss-Lobatto collocation segment (paper Sec. 5.1-5.2, Table 3,
// Eqs. 28-37 and 60): the 7 Legendre-Gauss-Lobatto points on [0, 1] and the coefficients of the
// degree-7 Hermite interpolant through value and Delta_t*f at the 4 state points. This is
// Lobatto IIIA collocation with 7 stages (order 12 at the nodes).
//
// Point numbering on a segment (tau in [0, 1], Eq. 27):
//   point   0     1       2       3      4       5       6
//   name    x_i   x_i1    x_i2    x_ic   x_i3    x_i4    x_i+1
//   role    state defect  state   defect state   defect  state
// State data (in this order): [x_i, x_i2, x_i3, x_i+1] and their x' = Delta_t f.
// All constants are computed at start-up in long double from the explicit Hermite basis
// H_j(tau) = (1 - 2 l_j'(z_j)(tau - z_j)) l_j(tau)^2, K_j(tau) = (tau - z_j) l_j(tau)^2
// (l_j the cubic Lagrange basis of the 4 state points), never typed in (docs/DECISIONS.md).
#pragma once

#include <array>

namespace sailtraj {

struct GaussLobatto7 {
  static constexpr int kNumPoints = 7;
  static constexpr int kNumStatePoints = 4;
  static constexpr int kNumDefectPoints = 3;
  // Indices of the state points (0, tau_i2, tau_i3, 1) and defect points (tau_i1, tau_ic,
  // tau_i4) into tau.
  static constexpr std::array<int, 4> kStatePoint = {0, 2, 4, 6};
  static constexpr std::array<int, 3> kDefectPoint = {1, 3, 5};

  // The 7 LGL points on [0, 1]: (1 + x) / 2 with x = the roots of P6' and +-1 (Table 3).
  std::array<double, 7> tau{};

  // Interpolation at defect point d (Eqs. 32-34):
  //   x_d = sum_j a[d][j] x_j + Delta_t sum_j v[d][j] f_j, j over the 4 state points.
  std::array<std::array<double, 4>, 3> a{}, v{};

  // Defect at point d (Eqs. 35-37), sailtraj's scaling: zeta_d = p'(tau_d) - Delta_t f_d with
  // p the degree-7 interpolant, i.e.
  //   zeta_d = sum_j b[d][j] x_j + Delta_t (sum_j w[d][j] f_j + w_self[d] f_d),
  // so w_self = -1 and zeta has the units of the state.
  std::array<std::array<double, 4>, 3> b{}, w{};
  std::array<double, 3> w_self{};

  // Eighth column of B^-1 (Eq. 60): the tau^7 coefficient of the interpolant is
  //   A_7 = sum_j (seventh[2j] x_j + seventh[2j+1] x'_j), x'_j = Delta_t f_j,
  // in the data order [x_i, x_i', x_i2, x_i2', x_i3, x_i3', x_i+1, x_i+1'].
  std::array<double, 8> seventh{};

  // Mesh-error constant of Eq. 56.
  static constexpr double kErrorConstant = 2.935793951e-9;

  // Hermite basis at an arbitrary tau (used for re-interpolation, Eq. 28):
  //   x(tau) = sum_j (value[j] x_j + slope[j] x'_j).
  // dvalue/dslope: the d/dtau of the same combination.
  void Basis(double tau_eval, std::array<double, 4>* value, std::array<double, 4>* slope,
             std::array<double, 4>* dvalue = nullptr,
             std::array<double, 4>* dslope = nullptr) const;
};

// The constants, computed once (thread-safe static).
const GaussLobatto7& GaussLobatto7Constants();

}  // namespace sailtraj
