// Cartesian <-> classical Keplerian elements about the Earth (two-body, gravitational
// parameter mu_km3s2), valid for elliptic and hyperbolic orbits in every quadrant.
//
// Degenerate orbits have defined conventions (tolerance kDegenerateTol on e and sin i):
//  - equatorial (i = 0 or 180 deg): raan = 0 and argp is measured from the x-axis
//    (longitude of perigee);
//  - circular: argp = 0 and the true anomaly is measured from the ascending node
//    (argument of latitude);
//  - circular and equatorial: raan = argp = 0, true anomaly = true longitude.
// With these conventions ElementsToCartesian(CartesianToElements(s)) == s to rounding.
#pragma once

#include <cmath>
#include <complex>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {

struct KeplerElements {
  double a_km = 0;  // semi-major axis [km]; negative for hyperbolic orbits
  double e = 0;     // eccentricity [-]
  double i = 0;     // inclination [rad], in [0, pi]
  double raan = 0;  // right ascension of the ascending node [rad], in [0, 2 pi)
  double argp = 0;  // argument of perigee [rad], in [0, 2 pi)
  double ta = 0;    // true anomaly [rad], in [0, 2 pi)
  double PerigeeRadiusKm() const { return a_km * (1.0 - e); }
  double ApogeeRadiusKm() const;  // +inf for e >= 1
};

inline constexpr double kDegenerateTol = 1e-11;

KeplerElements CartesianToElements(const CartesianKm& s, double mu_km3s2 = kMuEarthCr3bpKm3S2);
CartesianKm ElementsToCartesian(const KeplerElements& k, double mu_km3s2 = kMuEarthCr3bpKm3S2);

namespace internal {
// Complex-step-safe helpers: Eigen's dot/squaredNorm/cross conjugate complex entries and
// std::atan2 has no complex overload, which breaks complex-step derivatives.
template <typename T>
T Dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}
template <typename T>
Vec3<T> Cross(const Vec3<T>& a, const Vec3<T>& b) {
  return Vec3<T>(a(1) * b(2) - a(2) * b(1), a(2) * b(0) - a(0) * b(2), a(0) * b(1) - a(1) * b(0));
}
inline double Atan2(double y, double x) { return std::atan2(y, x); }
// First-order (exact for complex steps): Re = atan2(Re y, Re x), Im = d atan2 applied to Im.
inline std::complex<double> Atan2(const std::complex<double>& y, const std::complex<double>& x) {
  const double re = std::atan2(y.real(), x.real());
  const double d = x.real() * x.real() + y.real() * y.real();
  return {re, (x.real() * y.imag() - y.real() * x.imag()) / d};
}
inline HyperDual Atan2(const HyperDual& y, const HyperDual& x) { return atan2(y, x); }
}  // namespace internal

// Scalar-generic inclination, argument of perigee and perigee radius from an ECI state,
// for use inside constraints (complex-step friendly; no branches on degenerate cases,
// so callers must stay away from circular or equatorial orbits).
template <typename T>
void InclinationArgpPerigee(const Vec3<T>& r, const Vec3<T>& v, double mu_km3s2, T* incl,
                            T* cos_argp, T* sin_argp, T* perigee_km) {
  using internal::Sqrt;
  const Vec3<T> h = internal::Cross(r, v);
  const T hn = Sqrt(internal::Dot(h, h));
  const T rn = Sqrt(internal::Dot(r, r));
  // cos i = hz / |h|; use the acos-free form i = atan2(|h_xy|, hz) via components.
  const T hxy = Sqrt(h(0) * h(0) + h(1) * h(1));
  *incl = internal::Atan2(hxy, h(2));
  const Vec3<T> e_vec = internal::Cross(v, h) / T(mu_km3s2) - r / rn;
  const T en = Sqrt(internal::Dot(e_vec, e_vec));
  // Node vector n = z x h = [-hy, hx, 0]; argp is the angle from n to e in the orbit plane.
  const Vec3<T> nvec(-h(1), h(0), T(0));
  const T nn = hxy;
  *cos_argp = internal::Dot(nvec, e_vec) / (nn * en);
  *sin_argp = internal::Dot(internal::Cross(nvec, e_vec), h) / (nn * en * hn);
  const T p = internal::Dot(h, h) / T(mu_km3s2);
  *perigee_km = p / (T(1) + en);
}

}  // namespace sailtraj
