// The pole-sitter condition of Ceriotti & McInnes (2011), Eq. 13: in the Sun-Earth synodic frame
// (A) (lib/hybrid_dynamics.h) the Earth's polar axis, fixed in inertial space, precesses once a
// year with angular velocity -omega; a pole-sitter at distance d(t) from the Earth's centre on
// that axis is at
//   r(t) = [d sin(delta_eq) cos(omega t) + 1 - mu, -d sin(delta_eq) sin(omega t), d cos(delta_eq)]
// with t = 0 at the northern winter solstice (the North pole tilted away from the Sun, towards
// +x), omega = 1 and the obliquity delta_eq = 23.5 deg of the paper. Its velocity and
// acceleration follow from d, d' and d''. Scalar-generic.
#pragma once

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

// d(t) and its first two time derivatives [LU, LU/TU, LU/TU^2].
template <typename T>
struct DistanceSample {
  T d = T(0);
  T d_dot = T(0);
  T d_ddot = T(0);
};

// Position, velocity and acceleration in (A) [LU, LU/TU, LU/TU^2].
template <typename T>
struct PathPoint {
  Vec3<T> r = Vec3<T>::Zero();
  Vec3<T> v = Vec3<T>::Zero();
  Vec3<T> a = Vec3<T>::Zero();
};

// The unit vector of the North polar axis in (A) at time t [TU]:
// p(t) = [sin(delta_eq) cos t, -sin(delta_eq) sin t, cos(delta_eq)] (obliquity in [rad]).
template <typename T>
Vec3<T> PolarAxis(double obliquity, const T& t) {
  const double se = std::sin(obliquity), ce = std::cos(obliquity);
  return Vec3<T>(se * internal::Cos(t), -se * internal::Sin(t), T(ce));
}

// Eq. 13 and its first two derivatives: r = r_E + d p, v = d' p + d p', a = d'' p + 2 d' p' + d p''
// with p' = [-s sin t, -s cos t, 0] and p'' = [-s cos t, s sin t, 0] (s = sin(delta_eq)).
template <typename T>
PathPoint<T> PoleSitterKinematics(double mu, double obliquity, const T& t,
                                  const DistanceSample<T>& d) {
  const double s = std::sin(obliquity);
  const T c = internal::Cos(t), sn = internal::Sin(t);
  const Vec3<T> p = PolarAxis<T>(obliquity, t);
  const Vec3<T> p1(-s * sn, -s * c, T(0));
  const Vec3<T> p2(-s * c, s * sn, T(0));
  PathPoint<T> out;
  out.r = d.d * p;
  out.r(0) += 1.0 - mu;
  out.v = d.d_dot * p + d.d * p1;
  out.a = d.d_ddot * p + T(2) * d.d_dot * p1 + d.d * p2;
  return out;
}

}  // namespace sailtraj
