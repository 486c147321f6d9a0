// The instantaneous Earth-Moon rotating-pulsating frame of a date (the CR3BP's synodic frame on
// that date) and its transformation to and from the geocentric inertial frame of the ephemeris
// model (lib/ephemeris.h: GCRS axes, km, km/s).
//
// The frame at time t, from the Moon's geocentric state (r_M, v_M, a_M):
//   origin  the Earth-Moon barycentre b = mu r_M (mu the CR3BP's mass fraction, kMuEarthMoon,
//           so that the Earth is at [-mu, 0, 0] and the Moon at [1 - mu, 0, 0], as in
//           lib/sail_model.h and lib/frames.h);
//   axes    x = r_M / |r_M|, z = h / |h| (h = r_M x v_M, the Moon's orbital angular momentum),
//           y = z x x, the columns of C;
//   length  l = |r_M|, the instantaneous Earth-Moon distance (pulsating);
//   time    the CR3BP's TU (kTimeUnitS), fixed: the synodic velocity is d rho / dt in l / TU.
// rho = C^T (r - b) / l and r = b + l C rho; with w = [w_x, 0, w_z] the frame's angular velocity
// in its own axes, w_z = (v_M . y) / l and w_x = l (a_M . z) / |h| (the turning of the Moon's
// orbital plane; it needs the Moon's acceleration), and l' = v_M . x:
//   v = b' + l' C rho + l C (w x rho) + l C rho',  b' = mu v_M.
// Templated on the scalar of the state (double, std::complex<double>, HyperDual; explicit
// instantiations in ephemeris_frames.cc); the frame itself is double.
#pragma once

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/ephemeris.h"
#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

// The Moon's geocentric state that defines the frame [km, km/s, km/s^2].
struct EarthMoonFrame {
  Vec3d moon_r_km;
  Vec3d moon_v_kms;
  Vec3d moon_a_kms2;
  double mu = kMuEarthMoon;         // [-]
  double time_unit_s = kTimeUnitS;  // [s]
};
// The frame at a TT date from SunMoonEphemeris; the Moon's acceleration by a central
// difference of ERFA's (analytic) velocities over +-600 s (truncation ~1e-12 km/s^2, 4e-7 of
// the acceleration). std::invalid_argument naming `field` outside the ephemeris range.
EarthMoonFrame EarthMoonFrameAt(const TtJulianDate& epoch, const std::string& field = "epoch");

// Inertial [km, km/s] -> synodic [l, l/TU].
template <typename T>
State<T> InertialToSynodic(const EarthMoonFrame& f, const State<T>& x);
// Synodic [l, l/TU] -> inertial [km, km/s].
template <typename T>
State<T> SynodicToInertial(const EarthMoonFrame& f, const State<T>& rho);

}  // namespace sailtraj
