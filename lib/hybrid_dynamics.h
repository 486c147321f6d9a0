// The Sun-Earth circular restricted three-body problem with a hybrid solar-sail / solar-electric
// (SEP) spacecraft: Ceriotti & McInnes (2011), Eqs. 1, 5, 8, 10 and 12, templated on the scalar
// (double, std::complex<double> for complex-step derivatives).
//
// Frame (A): synodic, origin at the barycentre, x from the Sun (at -mu) to the Earth (at 1 - mu),
// z along the angular velocity omega = 1. Units (docs/DECISIONS.md D76): 1 LU = 1 AU,
// 1 TU = 1/omega = 58.13 days (one year = 2 pi TU), mass in units of the reference mass m0 (the
// paper's 1000 kg, so the state m is m / m0), force in m0 LU/TU^2 (5.930 N for m0 = 1000 kg).
//
// State x = [r (3) [LU], v (3) [LU/TU], m [m0]]. Control u = [n^(B) (3), T^(B) (3)]: the sail
// normal and the SEP thrust force [m0 LU/TU^2] by their Cartesian components in frame (B) =
// [r1_hat, theta1_hat, phi1_hat] (Eq. 8), the parametrisation of the paper's direct method
// (Sec. II.B): no angle wraps, and |n| = 1, n_r1 >= 0 (the cone limit 0 <= alpha <= pi/2 of
// Eq. 7) are a path constraint and a bound of the optimiser; the thrust is unbounded.
// The mass flow -|T| / v_e has no derivative at T = 0 (a collocation that lets the SEP switch
// off needs a slack |T| = s >= 0 or a smoothed norm; docs/DECISIONS.md D77).
#pragma once

#include <Eigen/Core>
#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/nonideal_sail.h"
#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

template <typename T>
using HybridState = Eigen::Matrix<T, 7, 1>;  // [r, v, m] in frame (A) [LU, LU/TU, m0]
template <typename T>
using HybridControl = Eigen::Matrix<T, 6, 1>;  // [n^(B), T^(B)] [-, m0 LU/TU^2]
using HybridState7d = HybridState<double>;
using HybridControl6d = HybridControl<double>;

// Exhaust velocity v_e = Isp g0 [LU/TU] (Eq. 12): 1.0540 LU/TU for 3200 s and g0 = 9.81 m/s^2.
constexpr double ExhaustVelocityLuTu(double isp_s, double g0_m_s2 = kPoleSitterStandardGravityMS2) {
  return isp_s * g0_m_s2 / kSunEarthVelocityUnitMS;
}
// The force unit m0 LU/TU^2 [N] for a reference mass m0 [kg].
constexpr double ThrustUnitNewtons(double m0_kg) { return m0_kg * kSunEarthAccelerationUnitMS2; }

struct HybridModel {
  double mu = kMuSunEarth;  // mass ratio of the Earth (+ Moon) [-]
  double beta0 = 0.05;      // system lightness number at mass m0 (Eq. 4) [-]; 0 = pure SEP
  double m0 = 1.0;          // mass at which beta0 is defined (Eq. 2's m0) [m0]
  NonIdealSailOptics optics;
  double exhaust_velocity = ExhaustVelocityLuTu(kPoleSitterIspS);  // v_e [LU/TU]
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

namespace internal {
// a . b without conjugation (Eigen's dot() conjugates complex entries).
template <typename T>
T Dot3(const Vec3<T>& a, const Vec3<T>& b) {
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}
}  // namespace internal

// Position from the Sun r1 = r + [mu, 0, 0] and from the Earth r2 = r - [1 - mu, 0, 0] [LU].
template <typename T>
Vec3<T> FromSun(double mu, const Vec3<T>& r) {
  return Vec3<T>(r(0) + mu, r(1), r(2));
}
template <typename T>
Vec3<T> FromEarth(double mu, const Vec3<T>& r) {
  return Vec3<T>(r(0) - (1.0 - mu), r(1), r(2));
}

// Frame (B) as the columns [r1_hat, theta1_hat, phi1_hat] in (A), so u^(A) = R u^(B) (Eq. 8):
// theta1 = z x r1_hat / |z x r1_hat|, phi1 = r1_hat x theta1. Undefined on the z axis through the
// Sun (r1 parallel to z), which no Earth pole-sitter approaches.
template <typename T>
Mat3<T> SunLineFrame(double mu, const Vec3<T>& r) {
  const Vec3<T> r1 = FromSun<T>(mu, r);
  const Vec3<T> e_r = r1 / internal::Sqrt(internal::Dot3<T>(r1, r1));
  const T rho = internal::Sqrt(e_r(0) * e_r(0) + e_r(1) * e_r(1));
  const Vec3<T> e_theta(-e_r(1) / rho, e_r(0) / rho, T(0));
  // e_r x e_theta written out (Eigen's cross() conjugates complex entries).
  const Vec3<T> e_phi(e_r(1) * e_theta(2) - e_r(2) * e_theta(1),
                      e_r(2) * e_theta(0) - e_r(0) * e_theta(2),
                      e_r(0) * e_theta(1) - e_r(1) * e_theta(0));
  Mat3<T> R;
  R.col(0) = e_r;
  R.col(1) = e_theta;
  R.col(2) = e_phi;
  return R;
}

// -grad U of Eq. 1 [LU/TU^2], U = -(1 - mu)/r1 - mu/r2 - (x^2 + y^2)/2: gravity of both
// primaries plus the centrifugal term.
template <typename T>
Vec3<T> PotentialAcceleration(double mu, const Vec3<T>& r) {
  const Vec3<T> r1 = FromSun<T>(mu, r), r2 = FromEarth<T>(mu, r);
  const T d1sq = internal::Dot3<T>(r1, r1), d2sq = internal::Dot3<T>(r2, r2);
  const T k1 = T(1.0 - mu) / (d1sq * internal::Sqrt(d1sq));
  const T k2 = T(mu) / (d2sq * internal::Sqrt(d2sq));
  return Vec3<T>(r(0), r(1), T(0)) - k1 * r1 - k2 * r2;
}

// The sail acceleration [LU/TU^2] for the normal n^(B) and the mass m [m0] (Eqs. 2, 5, 8), by
// its components in (B), where r1_hat = [1, 0, 0]: a_s^(B) = k [(g - h) n_r1^2 n + h n_r1 e_1].
template <typename T>
Vec3<T> HybridSailAccelerationB(const HybridModel& model, const Vec3<T>& r, const T& m,
                                const Vec3<T>& n_b) {
  if (model.beta0 == 0.0) return Vec3<T>::Zero();
  const Vec3<T> r1 = FromSun<T>(model.mu, r);
  const T k = SailAccelerationScale<T>(model.beta0, model.m0, model.mu, m,
                                       internal::Sqrt(internal::Dot3<T>(r1, r1)));
  return NonIdealSailAcceleration<T>(ForceCoefficients(model.optics), k, n_b, Vec3<T>::UnitX());
}
// The same in (A).
template <typename T>
Vec3<T> HybridSailAcceleration(const HybridModel& model, const Vec3<T>& r, const T& m,
                               const Vec3<T>& n_b) {
  return SunLineFrame<T>(model.mu, r) * HybridSailAccelerationB<T>(model, r, m, n_b);
}

// The right-hand side x' = f(x, u) of Eq. 12: [v, -grad U - 2 omega x v + a_s + T/m, -|T|/v_e].
// The system is autonomous (the Sun is fixed in (A)).
template <typename T>
HybridState<T> HybridDynamics(const HybridModel& model, const HybridState<T>& x,
                              const HybridControl<T>& u) {
  const Vec3<T> r = x.template head<3>();
  const T m = x(6);
  const Vec3<T> n_b = u.template head<3>(), thrust_b = u.template tail<3>();
  const Mat3<T> R = SunLineFrame<T>(model.mu, r);
  Vec3<T> acc = PotentialAcceleration<T>(model.mu, r);
  acc(0) += T(2) * x(4);  // -2 omega x v = [2 v_y, -2 v_x, 0]
  acc(1) -= T(2) * x(3);
  acc += R * (thrust_b / m + HybridSailAccelerationB<T>(model, r, m, n_b));
  HybridState<T> f;
  f.template head<3>() = x.template segment<3>(3);
  f.template segment<3>(3) = acc;
  f(6) = -internal::Sqrt(internal::Dot3<T>(thrust_b, thrust_b)) / T(model.exhaust_velocity);
  return f;
}

// The acceleration a that thrust and sail must supply on a prescribed path (Eqs. 1 and 14):
// a = r'' + 2 omega x r' + grad U [LU/TU^2].
template <typename T>
Vec3<T> RequiredAcceleration(double mu, const Vec3<T>& r, const Vec3<T>& v, const Vec3<T>& a) {
  Vec3<T> req = a - PotentialAcceleration<T>(mu, r);
  req(0) -= T(2) * v(1);  // 2 omega x v = [-2 v_y, 2 v_x, 0]
  req(1) += T(2) * v(0);
  return req;
}

}  // namespace sailtraj
