// The non-ideal solar sail of Ceriotti & McInnes (2011), Eqs. 2-9 (after McInnes 1999, p. 49,
// and Baig & McInnes 2008): specular reflection and absorption only, on a reflective film of
// which a fraction is covered by thin-film solar cells (TFSC). Scalar-generic.
//
// With the Sun-line unit vector r1_hat (from the Sun to the sail), the sail normal n (unit,
// cos(alpha) = n . r1_hat >= 0) and the in-plane tangent t = (r1_hat - cos(alpha) n) / sin(alpha)
// (in the sail plane and in the plane of r1_hat and n; the paper calls it "perpendicular to the
// sail", a slip), Eq. 2 is
//   a_s = k [g cos(alpha) n + h sin(alpha) t] cos(alpha),  k = 1/2 beta0 (m0/m) (1 - mu) / r1^2,
// and, with t eliminated, k [(g - h) cos^2(alpha) n + h cos(alpha) r1_hat]: reflection along n,
// absorption along the sunlight. At alpha = 0 the acceleration is k g along r1_hat, the largest;
// an ideal reflector (reflectivity 1: g = 2, h = 0) gives beta0 (m0/m)(1-mu)/r1^2 cos^2(alpha) n.
#pragma once

#include <cmath>
#include <string>
#include <type_traits>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

// Optical properties (paper Sec. I.A: r_s = 0.9, r_TF = 0.4 from Ref. 7, A_TF / A = 0.05).
struct NonIdealSailOptics {
  double sail_reflectivity = 0.9;    // r~_s of the reflective film [-], in [0, 1]
  double film_reflectivity = 0.4;    // r~_TF of the thin-film solar cells [-], in [0, 1]
  double film_area_fraction = 0.05;  // A_TF / A [-], in [0, 1]
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// The coefficients g, h of Eqs. 2-3. With the area-weighted reflectivity
// r = r_s + (A_TF/A)(r_TF - r_s): g = 1 + r, h = 1 - r (g = 1.875, h = 0.125 by default).
struct SailForceCoefficients {
  double g = 0;  // [-]
  double h = 0;  // [-]
};
SailForceCoefficients ForceCoefficients(const NonIdealSailOptics& optics);

// Angle theta [rad] between the force direction m_hat and the Sun line r1_hat for a cone angle
// alpha [rad] (Eq. 6): tan(theta) = (g - h) tan(alpha) / (g + h tan^2(alpha)), written as
// atan2((g - h) sin(alpha) cos(alpha), g cos^2(alpha) + h sin^2(alpha)) so that alpha = pi/2
// is regular. theta <= alpha: the force lags the normal towards the Sun line. For complex T
// (complex step) atan(y / x), equal to atan2 while x = g cos^2 + h sin^2 > 0.
template <typename T>
T SailForceAngle(const SailForceCoefficients& c, const T& alpha) {
  const T ca = internal::Cos(alpha), sa = internal::Sin(alpha);
  const T y = (c.g - c.h) * sa * ca, x = c.g * ca * ca + c.h * sa * sa;
  if constexpr (std::is_floating_point_v<T>) {
    return std::atan2(y, x);
  } else {
    using std::atan;
    return atan(y / x);
  }
}

// |a_s| / k of Eq. 5: sqrt(g^2 cos^2(alpha) + h^2 sin^2(alpha)) cos(alpha) [-].
template <typename T>
T SailForceMagnitudeFactor(const SailForceCoefficients& c, const T& alpha) {
  const T ca = internal::Cos(alpha), sa = internal::Sin(alpha);
  return internal::Sqrt(c.g * c.g * ca * ca + c.h * c.h * sa * sa) * ca;
}

// The acceleration scale k = 1/2 beta0 (m0 / m) (1 - mu) / r1^2 of Eq. 2 [LU/TU^2], with r1 the
// Sun distance [LU], m the mass and m0 the mass at which beta0 is defined (same unit).
template <typename T>
T SailAccelerationScale(double beta0, double m0, double mu, const T& m, const T& r1) {
  return T(0.5 * beta0 * m0 * (1.0 - mu)) / (m * r1 * r1);
}

// a_s = k [(g - h)(n . r1_hat)^2 n + h (n . r1_hat) r1_hat] (Eq. 2 without t), with n and
// r1_hat in the same frame. n is used as given: the optimiser keeps |n| = 1 and n . r1_hat >= 0
// (Eq. 7) as constraints; the formula stays smooth for any n.
template <typename T>
Vec3<T> NonIdealSailAcceleration(const SailForceCoefficients& c, const T& k, const Vec3<T>& n,
                                 const Vec3<T>& r1_hat) {
  // Explicit dot product: Eigen's dot() conjugates complex entries.
  const T cn = n(0) * r1_hat(0) + n(1) * r1_hat(1) + n(2) * r1_hat(2);
  return (k * (c.g - c.h) * cn * cn) * n + (k * c.h * cn) * r1_hat;
}

// The force direction m_hat in the Sun-line frame of a normal given by its cone alpha and clock
// delta there (Eq. 9): m_hat = [cos theta, sin theta sin delta, sin theta cos delta], theta from
// Eq. 6; the normal itself is ConeClockToSsf(alpha, delta) (same component convention).
template <typename T>
Vec3<T> SailForceDirection(const SailForceCoefficients& c, const T& alpha, const T& delta) {
  return ConeClockToSsf<T>(SailForceAngle<T>(c, alpha), delta);
}

}  // namespace sailtraj
