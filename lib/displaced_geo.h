// Displaced geostationary orbits in the two-body Earth problem (Heiligers 2012 thesis, Ch. 2.1.2
// and Ch. 3): the acceleration that holds a circular non-Keplerian orbit of projected radius rho
// at height h above the equatorial plane (Eqs. 2.10-2.12), the minimum-acceleration radius of an
// out-of-plane displaced GEO (Eq. 3.1, Table 3.1), the Type I acceleration (Eq. 3.2), the
// seasonal Sun-sail direction in the Earth-fixed frame E of Fig. 3.8 (Eq. 3.14; the printed
// Eq. 3.15 is lost: r_s = [cos psi, 0, sin psi]) and the SEP acceleration a hybrid sail leaves
// (Eqs. 3.12, 3.16-3.17). Units: km, s, km/s^2, rad. Scalar-generic where a derivative is taken.
//
// Frame E: centred at the Earth, x_E in the equatorial plane pointing away from the Sun's
// projection, z_E along the Earth's spin axis; it turns with the Earth's orbit so that r_s stays
// in the (x_E, z_E) plane. chi is the Earth's position on its orbit, 0 at the northern winter
// solstice, where psi = +obliquity (the sunlight comes from below the equator).
#pragma once

#include <cmath>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

// The GEO radius of the thesis (Sec. 3.1.1: one sidereal day, 23 h 56 min 4.091 s) [km].
inline constexpr double kThesisGeoRadiusKm = 42164.1696;
// The obliquity of the thesis's seasonal model (Eq. 3.14: 23.5 deg) [deg].
inline constexpr double kThesisObliquityDeg = 23.5;
// The solar gravitational acceleration at 1 AU, mu_sun / AU^2: the factor of beta in Eq. 2.24
// with r_s = 1 AU (the thesis's approximation for the displaced GEO) [km/s^2].
inline constexpr double kSunGravityAt1AuKmS2 = kMuSunKm3S2 / (kAuKm * kAuKm);

// omega_GEO = sqrt(mu / r_GEO^3) [rad/s].
inline double GeoAngularVelocity(double mu_km3_s2 = kMuEarthStandardKm3S2,
                                 double r_geo_km = kThesisGeoRadiusKm) {
  return std::sqrt(mu_km3_s2 / (r_geo_km * r_geo_km * r_geo_km));
}

// Eq. 2.11: the acceleration magnitude that holds the circular orbit (rho, h) at angular velocity
// omega, with omega_*^2 = mu / (rho^2 + h^2)^(3/2) (Eq. 2.12) [km/s^2].
template <typename T>
T DisplacedOrbitAcceleration(const T& rho, const T& h, double omega, double mu_km3_s2) {
  using std::sqrt;
  const T r2 = rho * rho + h * h;
  const T w2 = mu_km3_s2 / (r2 * sqrt(r2));
  const T d = omega * omega - w2;
  return sqrt(rho * rho * d * d + h * h * w2 * w2);
}

// Eq. 2.10: the thrust pitch angle from the z axis, tan(alpha) = rho / h (1 - (omega/omega_*)^2)
// [rad], in (-pi/2, pi/2] for h > 0.
template <typename T>
T DisplacedOrbitPitch(const T& rho, const T& h, double omega, double mu_km3_s2) {
  using std::atan2;
  using std::sqrt;
  const T r2 = rho * rho + h * h;
  const T w2 = mu_km3_s2 / (r2 * sqrt(r2));
  return atan2(rho * (T(1) - omega * omega / w2), h);
}

// The projected radius rho that minimises Eq. 2.11 at omega_GEO for the displacement h: the one
// positive root r of Eq. 3.1, r^6 + k r^3 - 3 k h^2 r - 2 k^2 = 0 with k = mu / omega^2 = r_GEO^3,
// by Newton's method, then rho = sqrt(r^2 - h^2) [km] (mu cancels: k is r_GEO^3 for any mu).
// std::invalid_argument unless |h| < r_GEO.
double OptimalDisplacedGeoRadiusKm(double h_km, double r_geo_km = kThesisGeoRadiusKm);

// Eq. 3.2: the Type I displaced GEO (omega = omega_* , r = r_GEO) needs a = mu h / r_GEO^3 along
// z_E [km/s^2] (signed as h).
inline double TypeIDisplacedGeoAccelerationKmS2(double h_km,
                                                double mu_km3_s2 = kMuEarthStandardKm3S2,
                                                double r_geo_km = kThesisGeoRadiusKm) {
  return mu_km3_s2 * h_km / (r_geo_km * r_geo_km * r_geo_km);
}

// Eq. 3.14: psi(chi) = asin(sin(obliquity) cos(chi)), the angle of r_s above the equatorial plane
// [rad] (chi, obliquity in rad).
inline double SeasonalSunElevation(double chi, double obliquity) {
  return std::asin(std::sin(obliquity) * std::cos(chi));
}

// The Sun-sail unit vector in E: [cos psi, 0, sin psi] (Fig. 3.8; Eq. 3.15 of the seed is lost).
inline Vec3d SunSailDirection(double psi) { return Vec3d(std::cos(psi), 0.0, std::sin(psi)); }

// Eq. 3.16: the sail normal in E from the pitch alpha (from z_E) and yaw delta (from x_E).
template <typename T>
Vec3<T> SailNormalFromAngles(const T& alpha, const T& delta) {
  using std::cos;
  using std::sin;
  return Vec3<T>(sin(alpha) * cos(delta), sin(alpha) * sin(delta), cos(alpha));
}

// Eqs. 3.12 and 3.17: the acceleration the SEP system must add to the ideal sail's,
// a_SEP = a_required - sail_gravity (n.r_s)^2 n, for the normal of (alpha, delta), the Sun
// elevation psi and sail_gravity = beta mu_sun / r_s^2 [km/s^2] (beta the current lightness
// number, beta0 m0 / m, Eq. 2.43). A normal facing away from the Sun (n.r_s < 0) is the
// caller's to exclude: the formula does not.
template <typename T>
Vec3<T> HybridSepAcceleration(const T& alpha, const T& delta, double psi, double sail_gravity,
                              const Vec3d& a_required) {
  const Vec3<T> n = SailNormalFromAngles(alpha, delta);
  const T c = n.x() * std::cos(psi) + n.z() * std::sin(psi);
  return a_required.cast<T>() - (sail_gravity * c * c) * n;
}

// The Sun-sail unit vector [cos psi, 0, sin psi] of frame E in the local (r, theta, phi) basis
// of the spherical state (theta from x_E in the equatorial plane, phi from it towards z_E), for
// the Sun line held fixed in E (the thesis's Sec. 4.5: a transfer of about a day) into rs[0, 3).
template <typename T>
void SunSailDirectionSpherical(const T& theta, const T& phi, double psi, T* rs) {
  using std::cos;
  using std::sin;
  const double cp = std::cos(psi), sp = std::sin(psi);
  const T ct = cos(theta), st = sin(theta), cf = cos(phi), sf = sin(phi);
  rs[0] = cp * cf * ct + sp * sf;   // e_r = [cf ct, cf st, sf]
  rs[1] = -cp * st;                 // e_theta = [-st, ct, 0]
  rs[2] = -cp * sf * ct + sp * cf;  // e_phi = [-sf ct, -sf st, cf]
}

// Eq. 4.5's sail term: the ideal sail's acceleration sail_gravity (n.r_s)^2 n for the normal n
// and the Sun-sail unit vector r_s (any common basis), sail_gravity = beta mu_sun / r_s^2 with
// beta = beta0 m0 / m (Eq. 2.43); added into a[0, 3). n.r_s >= 0 is the caller's constraint.
template <typename T>
void AddIdealSailAcceleration(const T* n, const T* rs, const T& sail_gravity, T* a) {
  const T c = n[0] * rs[0] + n[1] * rs[1] + n[2] * rs[2];
  const T g = sail_gravity * c * c;
  for (int i = 0; i < 3; ++i) a[i] += g * n[i];
}

// Eq. 4.4: two-body motion in spherical coordinates x = [r, theta, phi, V_r, V_theta, V_phi]
// (theta the in-plane angle, phi the out-of-plane angle, V the velocity components along
// r, theta and phi) under the extra acceleration a = [a_r, a_theta, a_phi]; rates into f[0, 6).
template <typename T>
void SphericalTwoBodyRates(const T* x, const T* a, double mu, T* f) {
  using std::cos;
  using std::tan;
  const T& r = x[0];
  const T& phi = x[2];
  const T &vr = x[3], &vt = x[4], &vp = x[5];
  const T tp = tan(phi);
  f[0] = vr;
  f[1] = vt / (r * cos(phi));
  f[2] = vp / r;
  f[3] = (vt * vt + vp * vp) / r - mu / (r * r) + a[0];
  f[4] = (-vr * vt + vt * vp * tp) / r + a[1];
  f[5] = (-vr * vp - vt * vt * tp) / r + a[2];
}

// The Cartesian state [x, y, z, vx, vy, vz] of a spherical one (same frame: theta from x in the
// x-y plane, phi from that plane towards z).
inline Eigen::Matrix<double, 6, 1> SphericalToCartesian(const double* x) {
  const double r = x[0], th = x[1], ph = x[2];
  const Vec3d er(std::cos(ph) * std::cos(th), std::cos(ph) * std::sin(th), std::sin(ph));
  const Vec3d et(-std::sin(th), std::cos(th), 0.0);
  const Vec3d ep(-std::sin(ph) * std::cos(th), -std::sin(ph) * std::sin(th), std::cos(ph));
  Eigen::Matrix<double, 6, 1> c;
  c.head<3>() = r * er;
  c.tail<3>() = x[3] * er + x[4] * et + x[5] * ep;
  return c;
}

}  // namespace sailtraj
