// The Sun-Earth-Moon ephemeris model of lib/ephemeris_dynamics.h written in the Earth-Moon
// rotating-pulsating frame of the date (the CR3BP's synodic frame on that date, lib/
// ephemeris_frames.h), with a homotopy from the sail CR3BP (lib/sail_model.h) to it, so that a
// CR3BP transfer can be carried into the ephemeris model by continuation (issue 36, item 5).
//
// Frame. r = b + l C rho (r geocentric GCRS [km]), b = mu r_M the barycentre with the CR3BP's
// mu (the Earth at [-mu, 0, 0], the Moon at [1 - mu, 0, 0]), l = |r_M|, C = [x, y, z] with
// x = r_M / l, z = h / |h|, h = r_M x v_M; time t in the CR3BP's TU (fixed), rho' = d rho / dt.
// The frame turns at w = [w_x, 0, w_z] in its own axes, w_z = |h| / l^2, w_x = l (a_M . z) / |h|.
// Differentiating r twice and solving for rho'' (all derivatives in seconds, then scaled to TU):
//   rho'' = C^T (r'' - b'') / l - (l'' / l) rho - 2 (l' / l)(w x rho + rho')
//           - w' x rho - w x (w x rho) - 2 w x rho',
// l' = v_M . x, l'' = (|v_M|^2 + r_M . a_M) / l - l'^2 / l, and w' needs the Moon's jerk. The
// Moon and the Sun come from SunMoonChebyshev (lib/sun_moon_chebyshev.h): piecewise polynomials
// of ERFA's positions, whose derivatives are consistent with the positions to all orders.
//
// r'' is the ephemeris model's acceleration: the Earth, the Moon (third body, direct minus
// indirect), the Sun (third body) and the sail (a0 at 1 AU scaled by (1 AU / d)^2, the optics of
// lib/sail_optics.h, the lit fraction of lib/eclipse.h), with the controls as in the CR3BP: the
// normal's components in the Sun-sail frame [u, theta, phi], u the incoming light, theta =
// z x u / |z x u| (z the Moon's orbital pole), phi = u x theta.
//
// Homotopy. Each feature has its own parameter in [0, 1] (EphemerisHomotopy), 0 the CR3BP's
// version of it, 1 the ephemeris model's:
//   moon      the Moon's path r_M = (1 - s) r_circ + s r_ERFA, r_circ the circular Moon of radius
//             1 DU turning at 1 rad/TU in the true Moon's plane of the reference date (through
//             the true Moon's direction there);
//   gravity   the GMs blended from the CR3BP's (GM_E + GM_M = DU^3 / TU^2 = 398,580.6 km^3/s^2
//             with the paper's units, GM_M / (GM_E + GM_M) = mu) to the true ones (403,503.2):
//             the paper's TU is 0.6 % longer than sqrt(DU^3 / (GM_E + GM_M)), so the CR3BP's
//             Earth pulls 1.2 % less than the true one (D173);
//   sun       the incoming light's direction blended (then normalised) from the CR3BP's Sun
//             (Eq. 13, omega_s and theta_s0 of the SailModel, parallel light) to the true
//             Sun-sail direction, the Sun's distance from the sail blended from 1 AU to the true
//             one (the 1/r^2 factor and the shadow geometry), and the Sun's third-body term
//             scaled by s;
//   eclipses  the lit fraction (1 - s) + s nu, nu the shadow of the Earth and the Moon
//             (smoothed of shadow_width Sun radii for the collocation, exact when <= 0);
//   optics    the optics coefficients blended (1 - s) ideal + s chosen (lib/sail_optics.h).
// With every parameter 0 the equations are the sail CR3BP's (Eqs. 2-5 and 13), to rounding
// (tests/lib/synodic_ephemeris_dynamics_test.cc); with every parameter 1 they are the ephemeris
// model's, and a state propagated in GCRS with lib/ephemeris_dynamics.h and converted here
// agrees with one propagated here.
//
// Templated on the scalar of the time, the state and the control (double, std::complex<double>,
// HyperDual; explicit instantiations in synodic_ephemeris_dynamics.cc).
#pragma once

#include <memory>
#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/eclipse.h"
#include "sailtraj/lib/ephemeris.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/lib/sail_optics.h"
#include "sailtraj/lib/sun_moon_chebyshev.h"

namespace sailtraj {

// The homotopy parameters (header comment), each in [0, 1].
struct EphemerisHomotopy {
  double moon = 1.0;
  double gravity = 1.0;
  double sun = 1.0;
  double eclipses = 1.0;
  double optics = 1.0;
  static EphemerisHomotopy Uniform(double lambda) {
    return {lambda, lambda, lambda, lambda, lambda};
  }
  // True when valid, else false with *message naming the field and its value.
  bool Validate(std::string* message) const;
};

struct SynodicEphemerisModel {
  std::shared_ptr<const SunMoonChebyshev> bodies;  // the Moon and the Sun over the span
  // The CR3BP time t_ref_tu [TU] is the table's time t_ref_s [s since bodies->epoch()]; the
  // circular Moon (homotopy.moon < 1) passes the true Moon's direction at that time.
  double t_ref_tu = 0.0;
  double t_ref_s = 0.0;
  double mu = kMuEarthMoon;    // the frame's barycentre and the CR3BP end's mass fraction [-]
  double a0 = 0.0;             // ideal sail's characteristic acceleration at 1 AU [DU/TU^2]
  double omega_s = kOmegaSun;  // the CR3BP Sun (homotopy.sun < 1) [rad/TU]
  double theta_s0 = 0.0;       // [rad]
  Vec3d circular_x = Vec3d::UnitX();        // the circular Moon's plane (GCRS unit vectors): its
  Vec3d circular_y = Vec3d::UnitY();        // direction at t_ref and 90 deg ahead
  double mu_earth = kMuEarthStandardKm3S2;  // the true GMs [km^3/s^2]
  double mu_moon = kMuMoonKm3S2;
  double mu_sun = kMuSunKm3S2;
  SailOptics optics;                          // the chosen optics (homotopy.optics > 0)
  double shadow_width = kDefaultShadowWidth;  // [Sun radii]; <= 0: the exact shadow
  EphemerisHomotopy homotopy;
  // True when valid, else false with *message naming the field and its value.
  bool Validate(std::string* message) const;
};

// The model for a CR3BP sail model (a0, omega_s, theta_s0, mu) whose time t_ref_tu is the TT
// date epoch_at_t_ref, with a table covering the CR3BP times [t_begin_tu, t_end_tu] and a day
// either side. std::invalid_argument naming `field` when a date is outside the ephemeris range.
SynodicEphemerisModel MakeSynodicEphemerisModel(const SailModel& cr3bp,
                                                const TtJulianDate& epoch_at_t_ref, double t_ref_tu,
                                                double t_begin_tu, double t_end_tu,
                                                const std::string& field = "epoch");

// The TT date of the CR3BP time t [TU].
TtJulianDate EpochOf(const SynodicEphemerisModel& m, double t_tu);

// The frame at t [TU] (all derivatives in seconds).
template <typename T>
struct SynodicEphemerisFrame {
  Vec3<T> moon_r, moon_a;  // the (blended) Moon [km, km/s^2]
  Vec3<T> b, b_dot;        // barycentre [km, km/s]
  T l, l_dot, l_ddot;      // [km, km/s, km/s^2]
  Mat3<T> C;               // columns x, y, z
  Vec3<T> w, w_dot;        // angular velocity in the frame's axes and its rate [rad/s, rad/s^2]
};
template <typename T>
SynodicEphemerisFrame<T> SynodicEphemerisFrameAt(const SynodicEphemerisModel& m, const T& t_tu);

// The (blended) Moon at t [TU] [km, km/s, km/s^2, km/s^3].
template <typename T>
BodyKinematics<T> HomotopyMoon(const SynodicEphemerisModel& m, const T& t_tu);

// Synodic [l, l/TU] <-> geocentric GCRS [km, km/s] at t [TU].
template <typename T>
State<T> SynodicToGcrs(const SynodicEphemerisModel& m, const T& t_tu, const State<T>& rho);
template <typename T>
State<T> GcrsToSynodic(const SynodicEphemerisModel& m, const T& t_tu, const State<T>& x);

// The lit fraction the model uses at synodic state rho and t [TU] (1 when homotopy.eclipses is
// 0), with the model's shadow width.
template <typename T>
T SynodicEphemerisLitFraction(const SynodicEphemerisModel& m, const T& t_tu, const State<T>& rho);

// x' = f(t, x, n) [l/TU, l/TU^2]; sail_on = false: the ballistic phase (n ignored).
template <typename T>
State<T> SynodicEphemerisDynamics(const SynodicEphemerisModel& m, const T& t_tu, const State<T>& x,
                                  const Vec3<T>& n_ssf, bool sail_on = true);

// The true Sun's angle in the synodic frame of the date at t [TU], in the CR3BP's convention
// (Eq. 13: the Sun's direction from the barycentre is [cos a, -sin a, .]) [rad, in (-pi, pi]].
double TrueSynodicSunAngle(const SynodicEphemerisModel& m, double t_tu);

}  // namespace sailtraj
