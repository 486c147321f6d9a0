// The minimum-propellant SEP transfers of an out-of-plane displaced GEO (thesis Secs. 4.1-4.4,
// Tables 4.1-4.3): from GEO, between north and south, from and to a parking orbit, optionally
// keeping a distance from GEO (Eq. 4.23); on the ODE transcription with exact Hessians and mesh
// refinement (mesh/ode_collocation.h, mesh/ode_refinement.h).
//
// Units inside: r_GEO, 1 / omega_GEO and mu_E = 1. States [r, theta, phi, V_r, V_theta, V_phi, q]
// (Eq. 4.4, spherical, frame E of Fig. 4.1), q the thrust-on time int Gamma dt [1/omega], so the
// propellant is m0 k q with k = (T_max / m0) (r_GEO omega) / (Isp g0). Controls [d (3), Gamma]:
// the thrust T = T_max Gamma d in (r, theta, phi) components, Gamma in [0, 1], |d|^2 = 1 at the
// nodes (Eq. 4.6 as magnitude and direction, D128; the thesis's Cartesian components with
// |T| <= T_max stalled IPOPT on refined meshes). The acceleration is T / m with
// m = m0 (1 - k q) and the mass flow Gamma: between the nodes the linear d is a chord
// (|d| <= 1), so the thrust there is at most Gamma T_max, never more than what is paid for.
// Boundary conditions (Eqs. 4.11, 4.19-4.20, 4.24-4.25): r, phi and V = [0, V_theta, 0] at both
// ends, theta0 = 0, theta_f free (or omega tf north-to-south); t0 = 0, tf free in
// (0, MaxDays()], theta <= 4 pi (Eq. 4.9). The thesis frees theta0 too, but the two-body
// dynamics do not depend on theta: a shift of every theta is a null direction of the NLP (IPOPT
// regularised by up to 1e13 with it free), so theta0 = 0, which loses nothing (theta_f - theta0
// <= 4 pi either way). The propellant objective carries direction_regularization (below).
//
// As the thesis: the guess is the straight line of Sec. 4.2.1 in the frame rotating with GEO
// (parabolic speed, tf = guess_days); a minimum-energy solve (min int Gamma^2 dt, no thrust
// limit) first; then the thrust-limited minimum-propellant solve, refined until every segment
// re-propagates to refine.state_tolerance, the bang-off-bang switches sit in short segments
// and the objective settles. A refinement that fails is the result's status (never a
// solution); IPOPT's "locally infeasible" on the first mesh is the thesis's "infeasible".
//
// Hybrid sail + SEP (Sec. 4.5, Fig. 4.10; beta0 > 0): the controls gain the sail normal n in
// (r, theta, phi) components, [d (3), Gamma, n (3)], with |n|^2 = 1 and n.r_s >= 0 at the
// nodes (Eqs. 4.7-4.8), and the acceleration gains the ideal sail's beta0 (m0 / m) mu_sun / AU^2
// (n.r_s)^2 n (Eqs. 4.5, 2.42-2.43; r_s = 1 AU). The Sun line is fixed in frame E during the
// transfer at the elevation psi (Sec. 4.5: winter for GEO to a north displaced GEO, spring or
// autumn for the parking-orbit transfers). theta0 is then free (the Sun breaks the symmetry that
// fixed it), with every node's theta in Eq. 4.9's [0, 4 pi]. As the thesis, the SEP optimum is
// the first guess (its n the normal that pushes hardest along the thrust direction, by a
// brute-force search); then a continuation in beta0 of steps beta0_step, each from the last
// step's optimum on its mesh and refined again (D190).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/mesh/ode_refinement.h"

namespace sailtraj {

// The transfers of Secs. 4.2-4.4: GEO to the displaced GEO (Eq. 4.11); between the north and
// south displaced GEOs, keeping the longitude (Eqs. 4.19-4.20); between an equatorial parking
// orbit of radius r_GEO - h and the displaced GEO, both ways (Eqs. 4.24-4.25).
enum class DgeoTransferKind { kGeoToDgeo, kNorthToSouth, kParkingToDgeo, kDgeoToParking };
std::string ToString(DgeoTransferKind kind);  // "geo-to-dgeo", "north-to-south", ...
bool FromString(std::string_view text, DgeoTransferKind* kind);

struct DgeoTransferOptions {
  DgeoTransferKind kind = DgeoTransferKind::kGeoToDgeo;
  double h_km = 150.0;  // displacement of the displaced GEO, > 0 [km]
  // Delta d of Eq. 4.23: the transfer keeps at least this far from GEO [km], in [0, h_km].
  double keep_out_km = 0.0;
  double m0_kg = 0.0;     // initial mass [kg]; 0: Fig. 3.15b's maximum for beta0 = 0.2
  double t_max_n = 0.2;   // maximum SEP thrust [N]
  double isp_s = 3200.0;  // [s]
  // Upper bound on tf [days]; 0: the thesis's (1 day north-to-south, Eq. 4.21; else 10, Eqs.
  // 4.12, 4.26).
  double max_days = 0.0;
  double MaxDays() const;
  double guess_days = 1.0;  // tf of the straight-line guess [days] (Sec. 4.2.1)
  int segments = 40;        // the first mesh (equal segments)
  // eps of the term eps int (1 - |d|^2) dt added to the propellant objective: zero at the nodes
  // (|d| = 1), positive between them where neighbouring directions differ, so it gives the
  // direction of a coasting node (Gamma = 0, d otherwise undetermined) curvature (D128).
  double direction_regularization = 1e-5;
  OdeRefinementOptions refine = [] {
    OdeRefinementOptions r;
    r.nlp.hessian = NlpHessian::kExact;
    r.nlp.tolerance = 1e-10;
    r.nlp.acceptable_iterations = 0;
    r.nlp.max_iterations = 3000;
    r.min_switch_fraction = 1e-4;  // switch segments of 1e-4 of tf (7 s at 150 km)
    r.max_segments = 2000;
    return r;
  }();
  // Hybrid sail + SEP (header): the sail lightness number at m0, in [0, 1]; 0 is pure SEP (the
  // problem and the results of before, bit for bit).
  double beta0 = 0.0;
  // The fixed Sun line's elevation psi above the equatorial plane [deg], in [-90, 90]; NaN: the
  // thesis's season (Sec. 4.5: +23.5, winter, for geo-to-dgeo; 0, spring/autumn, for the
  // parking-orbit transfers). Only with beta0 > 0.
  double sun_elevation_deg = std::numeric_limits<double>::quiet_NaN();
  double SunElevationDeg() const;
  // The continuation's step in beta0 from the SEP optimum, in (0, 1]; the last step ends on
  // beta0 exactly.
  double beta0_step = 0.01;
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// One step of the hybrid continuation in beta0 (beta0 = 0: the SEP optimum it starts from).
struct DgeoHybridStep {
  double beta0 = 0;
  bool converged = false;
  double propellant_g = 0;
  double tf_days = 0;
  int segments = 0, meshes = 0, iterations = 0;
  bool second_order_certified = false;
  double max_segment_error = 0;
  double seconds = 0;
};

struct DgeoTransferResult : Outcome {
  DgeoTransferOptions options;  // as solved (m0 filled in)
  double propellant_g = 0;      // m_prop(tf) [g]
  // m0 (1 - exp(-V_GEO phi_f / c)), one impulsive plane change, a lower bound of the
  // GEO to displaced-GEO SEP transfer [g]; NaN for the other kinds and for hybrid transfers
  // (the sail's push is free).
  double impulsive_bound_g = 0;
  double tf_days = 0;
  double theta0_deg = 0, thetaf_deg = 0;
  int iterations = 0;  // IPOPT's, both solves and every mesh
  int segments = 0;    // of the final mesh
  bool second_order_certified = false;
  double kkt_error = 0;
  double max_segment_error = 0;  // worst re-propagation mismatch of a segment [r_GEO, ...]
  // The whole transfer propagated from x0 with the collocated control: its end against the
  // displaced GEO [km] and [m/s].
  double end_position_error_km = 0, end_velocity_error_m_s = 0;
  double max_thrust_n = 0;                  // at the nodes (<= t_max_n)
  std::vector<double> switch_days;          // where Gamma crosses 1/2 [days]
  std::vector<double> switch_segment_days;  // the length of the segment at each switch [days]
  std::vector<OdeMeshRecord> meshes;
  // Per node: time [days], r - r_GEO [km], theta, phi [deg], thrust (r, theta, phi) and |T| [N],
  // mass [kg].
  std::vector<double> t_days, dr_km, theta_deg, phi_deg, thrust_r_n, thrust_theta_n, thrust_phi_n,
      thrust_n, mass_kg;
  // Hybrid only (beta0 > 0): the continuation's steps, and per node the sail normal (r, theta,
  // phi), its cone angle acos(n.r_s) [deg] and the sail's acceleration [mm/s^2].
  std::vector<DgeoHybridStep> continuation;
  std::vector<double> sail_r, sail_theta, sail_phi, sail_cone_deg, sail_accel_mm_s2;
  // The final mesh and its optimum: what `sailtraj verify` re-propagates (written to the file
  // for hybrid transfers).
  std::vector<double> node_fractions;
  Eigen::VectorXd x;
};

DgeoTransferResult DesignDgeoTransfer(const DgeoTransferOptions& options);

// The transcription the design solves, for options (m0 filled in, as in a result's options) on
// the node fractions, with tf_guess [1 / omega_GEO]: what verification rebuilds. Also the
// unit of q: the propellant is m0 k q(tf) [kg] with k = PropellantPerThrustTime(options).
OdeCollocationSpec DgeoTransferSpec(const DgeoTransferOptions& options,
                                    const std::vector<double>& node_fractions, double tf_guess);
double PropellantPerThrustTime(const DgeoTransferOptions& options);

}  // namespace sailtraj
