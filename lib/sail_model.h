// The solar-sail augmented Earth-Moon CR3BP: model parameters, Sun direction, Sun-sail
// frame and the equations of motion (paper Eqs. 2-10 and 13), templated on the scalar
// (double, std::complex<double> for complex-step derivatives, or any Eigen scalar).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <complex>

#include "sailtraj/lib/constants.h"

namespace sailtraj {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T>
using State = Eigen::Matrix<T, 6, 1>;  // [x, y, z, vx, vy, vz] in SYN [DU, DU/TU]

using Vec3d = Vec3<double>;
using Mat3d = Mat3<double>;
using State6d = State<double>;

// Model parameters. Dimensionless units throughout (constants.h).
struct SailModel {
  double mu = kMuEarthMoon;    // mass fraction [-]
  double a0 = 0.0;             // characteristic sail acceleration [DU/TU^2]; 0 = ballistic
  double omega_s = kOmegaSun;  // Sun rate in the synodic frame [rad/TU]
  double theta_s0 = 0.0;       // Sun angle since full Moon at t = 0 [rad] (Eq. 13)
};

namespace internal {
// std::sqrt / std::cos etc. for real and complex scalars alike (ADL picks std::).
using std::cos;
using std::sin;
using std::sqrt;
template <typename T>
T Sqrt(const T& v) {
  return sqrt(v);
}
template <typename T>
T Cos(const T& v) {
  return cos(v);
}
template <typename T>
T Sin(const T& v) {
  return sin(v);
}
}  // namespace internal

// Sun direction seen from the barycentre, r4_hat (Eq. 13).
template <typename T>
Vec3<T> SunDirection(const SailModel& m, const T& t) {
  const T ang = m.omega_s * t + m.theta_s0;
  return Vec3<T>(internal::Cos(ang), -internal::Sin(ang), T(0));
}

// Sun-sail frame axes as columns [r43_hat, theta_hat, phi_hat] in SYN (Eqs. 6-8).
// r43_hat = -r4_hat is the incoming radiation direction; theta_hat = z x r43 / |z x r43|
// and phi_hat = r43 x theta_hat = +z because the Sun stays in the x-y plane.
template <typename T>
Mat3<T> SunSailFrame(const SailModel& m, const T& t) {
  const T ang = m.omega_s * t + m.theta_s0;
  const T c = internal::Cos(ang), s = internal::Sin(ang);
  Mat3<T> R;
  R << -c, -s, T(0), s, -c, T(0), T(0), T(0), T(1);
  return R;
}

// Cone/clock angles [rad] -> unit normal in SSF: [cos a, sin a sin d, sin a cos d].
template <typename T>
Vec3<T> ConeClockToSsf(const T& cone, const T& clock) {
  using internal::Cos;
  using internal::Sin;
  return Vec3<T>(Cos(cone), Sin(cone) * Sin(clock), Sin(cone) * Cos(clock));
}

// Unit SSF normal -> cone in [0, pi], clock in (-pi, pi]; clock = 0 when cone = 0.
struct ConeClock {
  double cone;   // [rad]
  double clock;  // [rad]
};
ConeClock SsfToConeClock(const Vec3d& n_ssf);

// Ideal-sail acceleration in SYN for an SSF normal n (Eq. 10 with Eq. 9):
// a = a0 (r43_hat . n_syn)^2 n_syn, and r43_hat . n_syn = n_x in SSF. The normal is used
// as given (callers normalise); a normal with n_x < 0 is unphysical and is guarded by the
// cone constraint, not here, so that the function stays smooth for the collocation.
template <typename T>
Vec3<T> SailAcceleration(const SailModel& m, const T& t, const Vec3<T>& n_ssf) {
  const Vec3<T> n_syn = SunSailFrame(m, t) * n_ssf;
  return (T(m.a0) * n_ssf(0) * n_ssf(0)) * n_syn;
}

// Right-hand side f(t, x, n) of the sail CR3BP (Eqs. 2-5). sail_on = false is the
// ballistic phase (sail not deployed); then n is ignored.
template <typename T>
State<T> SailDynamics(const SailModel& m, const T& t, const State<T>& x, const Vec3<T>& n_ssf,
                      bool sail_on = true) {
  const T mu = T(m.mu);
  const T one_m_mu = T(1.0 - m.mu);
  const T dx1 = x(0) + mu, dx2 = x(0) - one_m_mu;
  const T yz2 = x(1) * x(1) + x(2) * x(2);
  const T r1sq = dx1 * dx1 + yz2, r2sq = dx2 * dx2 + yz2;
  const T r1 = internal::Sqrt(r1sq), r2 = internal::Sqrt(r2sq);
  const T k1 = one_m_mu / (r1sq * r1), k2 = mu / (r2sq * r2);
  State<T> f;
  f(0) = x(3);
  f(1) = x(4);
  f(2) = x(5);
  f(3) = T(2) * x(4) + x(0) - k1 * dx1 - k2 * dx2;
  f(4) = -T(2) * x(3) + x(1) - (k1 + k2) * x(1);
  f(5) = -(k1 + k2) * x(2);
  if (sail_on && m.a0 != 0.0) f.template tail<3>() += SailAcceleration(m, t, n_ssf);
  return f;
}

// d f / d x of Eqs. 2-5 in closed form, the sail term left out (it does not depend on x):
//   [[0, I], [G, W]], G = diag(1, 1, 0) - sum_i m_i (I / r_i^3 - 3 d_i d_i^T / r_i^5)
// (m_1 = 1 - mu at -mu, m_2 = mu at 1 - mu, d_i = r - p_i) and W the Coriolis block
// [[0, 2, 0], [-2, 0, 0], [0, 0, 0]]. The collocation's defect Jacobian uses it
// (tests/lib compare it with complex-step derivatives of SailDynamics).
template <typename T>
Eigen::Matrix<T, 6, 6> BallisticStateJacobian(const SailModel& m, const State<T>& x) {
  Eigen::Matrix<T, 6, 6> A = Eigen::Matrix<T, 6, 6>::Zero();
  A(0, 3) = A(1, 4) = A(2, 5) = T(1);
  A(3, 4) = T(2);
  A(4, 3) = T(-2);
  A(3, 0) = A(4, 1) = T(1);
  const double masses[2] = {1.0 - m.mu, m.mu};
  const double xs[2] = {-m.mu, 1.0 - m.mu};
  for (int i = 0; i < 2; ++i) {
    const Vec3<T> d(x(0) - T(xs[i]), x(1), x(2));
    const T r2 = d(0) * d(0) + d(1) * d(1) + d(2) * d(2);
    const T r = internal::Sqrt(r2);
    const T k3 = T(masses[i]) / (r2 * r);
    const T k5 = T(3) * k3 / r2;
    for (int a = 0; a < 3; ++a) {
      A(3 + a, a) -= k3;
      for (int b = 0; b < 3; ++b) A(3 + a, b) += k5 * d(a) * d(b);
    }
  }
  return A;
}

// Effective potential U of Eq. 3 (gravity plus centrifugal), and the Jacobi constant
// C = -2U - v^2, conserved on ballistic arcs.
template <typename T>
T EffectivePotential(double mu, const Vec3<T>& r) {
  const T d1 = internal::Sqrt((r(0) + mu) * (r(0) + mu) + r(1) * r(1) + r(2) * r(2));
  const T d2 = internal::Sqrt((r(0) - 1.0 + mu) * (r(0) - 1.0 + mu) + r(1) * r(1) + r(2) * r(2));
  return -(1.0 - mu) / d1 - mu / d2 - (r(0) * r(0) + r(1) * r(1)) / 2.0;
}
template <typename T>
T JacobiConstant(double mu, const State<T>& x) {
  // Explicit sum: Eigen's squaredNorm() conjugates complex entries (|z|^2), which would
  // break complex-step derivatives.
  return -2.0 * EffectivePotential<T>(mu, x.template head<3>()) -
         (x(3) * x(3) + x(4) * x(4) + x(5) * x(5));
}

// Distances to the Earth and the Moon [DU].
template <typename T>
T EarthDistance(double mu, const Vec3<T>& r) {
  return internal::Sqrt((r(0) + mu) * (r(0) + mu) + r(1) * r(1) + r(2) * r(2));
}
template <typename T>
T MoonDistance(double mu, const Vec3<T>& r) {
  return internal::Sqrt((r(0) - 1.0 + mu) * (r(0) - 1.0 + mu) + r(1) * r(1) + r(2) * r(2));
}

}  // namespace sailtraj
