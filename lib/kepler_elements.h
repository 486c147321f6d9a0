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

#include "lib/constants.h"
#include "lib/frames.h"

namespace sailtraj {

struct KeplerElements {
  double a_km = 0;      // semi-major axis [km]; negative for hyperbolic orbits
  double e = 0;         // eccentricity [-]
  double i = 0;         // inclination [rad], in [0, pi]
  double raan = 0;      // right ascension of the ascending node [rad], in [0, 2 pi)
  double argp = 0;      // argument of perigee [rad], in [0, 2 pi)
  double ta = 0;        // true anomaly [rad], in [0, 2 pi)
  double PerigeeRadiusKm() const { return a_km * (1.0 - e); }
  double ApogeeRadiusKm() const;  // +inf for e >= 1
};

inline constexpr double kDegenerateTol = 1e-11;

KeplerElements CartesianToElements(const CartesianKm& s,
                                   double mu_km3s2 = kMuEarthCr3bpKm3S2);
CartesianKm ElementsToCartesian(const KeplerElements& k, double mu_km3s2 = kMuEarthCr3bpKm3S2);

// Scalar-generic inclination, argument of perigee and perigee radius from an ECI state,
// for use inside constraints (complex-step friendly; no branches on degenerate cases,
// so callers must stay away from circular or equatorial orbits).
template <typename T>
void InclinationArgpPerigee(const Vec3<T>& r, const Vec3<T>& v, double mu_km3s2, T* incl,
                            T* cos_argp, T* sin_argp, T* perigee_km) {
  using internal::Sqrt;
  const Vec3<T> h = r.cross(v);
  const T hn = Sqrt(h.squaredNorm());
  const T rn = Sqrt(r.squaredNorm());
  // cos i = hz / |h|; use the acos-free form i = atan2(|h_xy|, hz) via components.
  const T hxy = Sqrt(h(0) * h(0) + h(1) * h(1));
  using std::atan2;
  *incl = atan2(hxy, h(2));
  const Vec3<T> e_vec = (v.cross(h)) / T(mu_km3s2) - r / rn;
  const T en = Sqrt(e_vec.squaredNorm());
  // Node vector n = z x h = [-hy, hx, 0]; argp is the angle from n to e in the orbit plane.
  const Vec3<T> nvec(-h(1), h(0), T(0));
  const T nn = hxy;
  *cos_argp = nvec.dot(e_vec) / (nn * en);
  *sin_argp = (nvec.cross(e_vec)).dot(h) / (nn * en * hn);
  const T p = h.squaredNorm() / T(mu_km3s2);
  *perigee_km = p / (T(1) + en);
}

}  // namespace sailtraj
