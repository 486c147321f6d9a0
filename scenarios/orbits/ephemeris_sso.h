// The target orbit's counterpart in the Sun-Earth-Moon ephemeris model (issue 36): the CR3BP
// SSO (scenarios/orbits/sso.h) continued by multiple shooting over several synodic periods in
// the geocentric inertial model of lib/ephemeris_dynamics.h, with the same steering law (the
// orbit file's fixed cone and clock in the Sun-sail frame of the true Sun direction) and the
// patch epochs fixed.
//
// Phase: the SSO is locked to the Sun angle theta_s(t) = omega_s t + theta_s0 (Eq. 13). Its
// counterpart's epoch is the first date at or after a given one whose true synodic Sun angle
// (the Sun's direction from the barycentre in the Earth-Moon frame of the date,
// lib/ephemeris_frames.h, read as Eq. 13's [cos theta, -sin theta, 0]) equals the orbit file's
// theta_s0. Patch point j (j = 0 .. periods * patches) is at the date whose true Sun angle has
// advanced by 2 pi j / patches from there, and starts from the CR3BP state at the same Sun
// angle, tau_j = (j / patches) P_syn (mod the period), mapped to GCRS by the frame of its date
// (docs/DECISIONS.md D180-D181).
//
// Shooting: unknowns the patch states (scaled by 1 DU = 384,400 km and 1 DU/TU), residuals
// the continuity defects in the same units; the system has 6 more unknowns than residuals and
// is solved by minimum-norm Gauss-Newton (solver/gauss_newton.h) from the CR3BP patch points
// (D182). Arcs and their state-transition matrices by DOP853 with the variational equations,
// the Jacobian of the right-hand side by complex step.
//
// Time: t [s] of TT from the orbit's epoch. The Sun and the Moon come from a SunMoonSource
// (ERFA through lib/third_body_table.h by default; tests give an analytic circular one).
#pragma once

#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "sailtraj/lib/dop853.h"
#include "sailtraj/lib/ephemeris.h"
#include "sailtraj/lib/ephemeris_dynamics.h"
#include "sailtraj/lib/ephemeris_frames.h"
#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {

// The Sun and the Moon at t [s] after a reference date (the date the orbit's epoch is searched
// from): the geocentric states for the dynamics, and the Earth-Moon frame of that date.
struct SunMoonSource {
  std::function<SunMoonState(double t_s)> state;
  std::function<EarthMoonFrame(double t_s)> frame;
  // The spacing of the nodes of a piecewise interpolated `state` [s] (0: smooth). Arcs are
  // integrated node to node, so that DOP853 never steps across a jump of the interpolant's
  // second derivative (D182).
  double node_step_s = 0.0;
};
// ERFA from `start` over [0, span_s]: the states from an hourly ThirdBodyTable, the frame by
// EarthMoonFrameAt of the date. std::invalid_argument naming `field` outside the ephemeris range.
SunMoonSource ErfaSunMoonSource(const TtJulianDate& start, double span_s,
                                const std::string& field = "epoch");

// The true synodic Sun angle of Eq. 13 [rad, in (-pi, pi]]: the Sun's direction from the
// barycentre in the frame f is [cos theta, -sin theta, *].
double TrueSunAngle(const EarthMoonFrame& f, const Vec3d& sun_km);

struct EphemerisSsoOptions {
  std::string epoch = "2027-03-01T00:00:00";  // UTC; the orbit's epoch is the first match after
  int periods = 4;                            // synodic periods spanned, [4, 36]
  int patches = 8;                            // patch points per synodic period, [4, 64]
  double step_hours = 1.0;                    // sampling of the reported orbit, (0, 24] [h]
  // Patch epochs: false (the default) where the true Sun angle has advanced by 2 pi j /
  // patches; true at the CR3BP's times, epoch + j P_syn / patches (D181).
  bool patches_at_cr3bp_times = false;
  // The member of the six-parameter family: false (the default) where the minimum-norm
  // Gauss-Newton steps end; true: then projected to the member nearest to the CR3BP patch
  // points in the scaled norm (stationary ||X - X_CR3BP|| on F(X) = 0; D186).
  bool nearest_member = false;
  double tolerance = 1e-10;  // max |defect| [DU, DU/TU]
  int max_iterations = 30;
  PropagatorOptions propagator = [] {
    PropagatorOptions p;
    p.rtol = 1e-12;
    p.atol = 1e-12;  // scaled state [DU, DU/TU], time in TU
    p.record_steps = false;
    return p;
  }();
  // True when valid, else false with *message naming the field ("ephemeris_orbit.<name>") and
  // its value.
  bool Validate(std::string* message) const;
};

// One sample of the converged orbit.
struct EphemerisSsoSample {
  double t_s = 0.0;                 // TT seconds since the orbit's epoch
  int patch = -1;                   // the patch point's index when the sample is one, else -1
  State6d x = State6d::Zero();      // GCRS [km, km/s]
  State6d rho = State6d::Zero();    // Earth-Moon frame of the date [l, l/TU], l = earth_moon_km
  double sun_advance = 0.0;         // true Sun angle minus theta_s0, unwrapped, >= 0 [rad]
  double cr3bp_t = 0.0;             // the CR3BP orbit's time at the same Sun angle [TU]
  State6d cr3bp = State6d::Zero();  // the CR3BP orbit's state there [DU, DU/TU]
  double deviation_km = 0.0;        // |rho_r - cr3bp_r| l
  double earth_moon_km = 0.0;       // l
  double moon_distance_km = 0.0;
  double earth_lit = 1.0, moon_lit = 1.0;  // exact conical lit fractions behind each body
  // The steering: the sail normal in the axes of the frame of the date, its angle from the
  // CR3BP orbit's normal at the same Sun angle [rad], and the Sun's latitude above the Moon's
  // orbital plane [rad] (the cone and clock are the orbit file's by construction).
  Vec3d normal_syn = Vec3d::Zero();
  double normal_offset = 0.0;
  double sun_latitude = 0.0;
};

struct EphemerisSsoPeriodStats {
  double max_deviation_km = 0.0;
  double rms_deviation_km = 0.0;
};

struct EphemerisSsoResult : Outcome {
  TtJulianDate epoch;                    // the orbit's epoch (TT)
  std::string epoch_utc;                 // the same as UTC text
  double search_days = 0.0;              // from the searched-from date to the epoch [days]
  double theta_s0 = 0.0;                 // the orbit file's Sun angle at t = 0 [rad]
  double cone = 0.0, clock = 0.0;        // the steering in the true Sun-sail frame [rad]
  double a0_kms2 = 0.0;                  // the sail's characteristic acceleration at 1 AU [km/s^2]
  std::vector<double> patch_t_s;         // patch epochs [s since the epoch]
  std::vector<double> patch_tau;         // the CR3BP times the patch points started from [TU]
  std::vector<State6d> initial_patches;  // GCRS [km, km/s], mapped from the CR3BP
  std::vector<State6d> patches;          // GCRS [km, km/s], converged
  GaussNewtonSummary solve;
  double initial_max_defect = 0.0;  // [DU, DU/TU] scaled, before the solve
  // ||X - X_CR3BP|| (scaled) where the Gauss-Newton solve ended and, with nearest_member, after
  // the projection (its iterations: -1 when not asked).
  double distance_solved = 0.0, distance = 0.0;
  int projection_iterations = -1;
  // The converged defects re-propagated (a fresh propagation of every arc without the
  // variational equations): max over the arcs [km], [km/s].
  double max_position_defect_km = 0.0;
  double max_velocity_defect_kms = 0.0;
  double max_patch_correction_km = 0.0;  // max |converged - initial| patch position [km]
  std::vector<EphemerisSsoSample> samples;
  std::vector<EphemerisSsoPeriodStats> per_period;  // per synodic period of the span
  double min_moon_distance_km = 0.0, max_moon_distance_km = 0.0;
  double earth_shadow_hours = 0.0, moon_shadow_hours = 0.0;  // lit < 1, by the samples
  double max_normal_offset = 0.0;                            // max over the samples [rad]
  double max_sun_latitude = 0.0;                             // max |sun_latitude| [rad]
};

// Builds the counterpart of the CR3BP orbit (its period a whole number of synodic periods, its
// steering fixed). source: nullptr = ERFA from options.epoch. Bad options, an orbit that is not
// Sun-locked and epochs outside the ephemeris range throw std::invalid_argument naming the
// field; a solve that does not converge returns kNotConverged with what it reached.
EphemerisSsoResult BuildEphemerisSso(const OrbitTable& orbit, const EphemerisSsoOptions& options,
                                     const SunMoonSource* source = nullptr,
                                     const EphemerisModel* model = nullptr);

// The model the orbit is continued in: the orbit file's a0 (DU/TU^2 -> km/s^2), ideal optics,
// the Moon's and the Sun's gravity, no eclipses (D183).
EphemerisModel EphemerisSsoModel(const OrbitTable& orbit);

// The samples as CSV (header line, then one line per sample; columns in docs/ephemeris.md).
void WriteEphemerisSsoCsv(const EphemerisSsoResult& r, std::ostream& out);

}  // namespace sailtraj
