// Earth-centred inertial equations of motion of a solar sail in the Sun-Earth-Moon ephemeris
// model (issue 36): the Earth as a point mass, the Moon and the Sun as third bodies, and solar
// radiation pressure on the sail with the true Sun-sail vector, a0 scaled by (1 AU / r)^2, the
// sail optics of lib/sail_optics.h and the lit fraction of lib/eclipse.h.
//
// Frame: geocentric, GCRS axes (lib/ephemeris.h); state x = [r [km], v [km/s]], time in
// seconds. The third bodies' positions are inputs (ThirdBodies, from SunMoonEphemeris or a
// table of it: the ephemerides stay double), so that the function is templated on the scalar
// of the state and control only (double, std::complex<double>, HyperDual; explicit
// instantiations in ephemeris_dynamics.cc). Accelerations [km/s^2]:
//   r'' = -mu_E r / |r|^3 + sum_{k = Moon, Sun} mu_k [(s_k - r) / |s_k - r|^3 - s_k / |s_k|^3]
//         + nu a0 (AU / |r - s_sun|)^2 F(n, u)
// (the third-body terms in the standard form: the body's pull on the sail minus its pull on the
// Earth, the indirect term of the non-inertial geocentric frame), nu the lit fraction (1 when
// eclipses are off), u = (r - s_sun) / |r - s_sun| the incoming light and F the optics formula.
//
// Sail controls: the same as the CR3BP sail model (lib/sail_model.h), the normal n by its
// components in the Sun-sail frame [r43_hat, theta_hat, phi_hat], now with r43_hat = u (the
// true Sun-sail direction), theta_hat = z x u / |z x u| and phi_hat = u x theta_hat, where z
// is the Moon's orbital angular momentum direction (r_Moon x v_Moon), the synodic z of the CR3BP.
// In the CR3BP the Sun stays in the Moon's orbital plane and phi_hat = z exactly; here the Sun
// is up to 5.3 deg out of it and phi_hat leans by as much. The frame is undefined when u is
// parallel to z, which the geometry never gives (the Sun stays within 5.3 deg of the plane).
#pragma once

#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/lib/sail_optics.h"

namespace sailtraj {

// The positions of the third bodies at the time of an evaluation, geocentric GCRS [km, km/s].
struct ThirdBodies {
  Vec3d sun_km;
  Vec3d moon_km;
  Vec3d moon_v_kms;  // for the synodic z of the sail's controls
};

struct EphemerisModel {
  double mu_earth = kMuEarthStandardKm3S2;  // [km^3/s^2]
  double mu_moon = kMuMoonKm3S2;            // [km^3/s^2]
  double mu_sun = kMuSunKm3S2;              // [km^3/s^2]
  bool moon_gravity = true;                 // the Moon's third-body term
  bool sun_gravity = true;                  // the Sun's third-body term
  // Characteristic acceleration of the sail at 1 AU for the ideal reflector [km/s^2]; 0 = no
  // sail. The paper's a0 = 0.1 DU/TU^2 is 0.1 kAccelerationUnitKmS2 = 2.698e-7 km/s^2.
  double a0_kms2 = 0.0;
  SailOptics optics;
  // Eclipses: off (lit fraction 1), or the exact conical lit fraction (shadow_width <= 0), or
  // the smoothed one of that width [Sun radii] (lib/eclipse.h).
  bool eclipses = false;
  double shadow_width = 0.0;
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// The Sun-sail frame's axes as columns [r43_hat, theta_hat, phi_hat] in GCRS at the sail's
// position r [km] (the header comment).
template <typename T>
Mat3<T> EphemerisSunSailFrame(const ThirdBodies& bodies, const Vec3<T>& r);

// The gravitational acceleration (Earth, and the Moon's and the Sun's third-body terms when
// on) at r [km] [km/s^2].
template <typename T>
Vec3<T> EphemerisGravity(const EphemerisModel& m, const ThirdBodies& bodies, const Vec3<T>& r);

// The sail's acceleration for the normal n_ssf in the Sun-sail frame [km/s^2], the lit
// fraction included when eclipses are on.
template <typename T>
Vec3<T> EphemerisSailAcceleration(const EphemerisModel& m, const ThirdBodies& bodies,
                                  const Vec3<T>& r, const Vec3<T>& n_ssf);

// x' = f(x, n) [km/s, km/s^2]; sail_on = false: the ballistic phase (n ignored).
template <typename T>
State<T> EphemerisDynamics(const EphemerisModel& m, const ThirdBodies& bodies, const State<T>& x,
                           const Vec3<T>& n_ssf, bool sail_on = true);

}  // namespace sailtraj
