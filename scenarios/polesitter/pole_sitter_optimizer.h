// The direct method of Ceriotti & McInnes (2011), Sec. II.B-C: the one-year periodic hybrid
// sail/SEP pole-sitter of maximum final mass, on the Gauss-Lobatto transcription of a general
// ODE (mesh/ode_collocation.h) with IPOPT (solver/nlp_solver.h), from an inverse-method guess
// (scenarios/polesitter/inverse_method.h).
//
// Problem (units of lib/hybrid_dynamics.h, t in [0, 2 pi] TU fixed, N equal segments):
//   states   x = [r (3), v (3), m] (m in m0),
//   controls u = [n^(B) (3), q^(B) (3), s]: the sail normal (used as n / |n| in the dynamics),
//            the SEP force's direction q and its magnitude s [m0 LU/TU^2], T = s q / |q|, so
//            that a ballistic arc is the bound s = 0 and the mass flow -s / v_e is -|T| / v_e
//            (docs/DECISIONS.md D77, D79, D85),
//   path     |n|^2 = |q|^2 = 1, (r - r_E) . a_1(t) = (r - r_E) . a_2(t) = 0 with a_1, a_2
//            the unit vectors orthogonal to the polar axis p(t) of Eq. 13 (the paper's Eq. 22
//            without its atan2 wrap), d_min <= d = (r - r_E) . p(t) <= d_max,
//   bounds   n_r1 >= 0 (cone 0..90 deg, Eq. 7), s >= 0,
//   boundary m(0) = 1, d(tf) = d(0), v(tf) = v(0): the paper's r(tf) = r(0), v(tf) = v(0) with
//            r(0), v(0) free (r_y(0) = 0 follows from the axis constraint at t = 0); at tf the
//            axis constraint already holds, so of r(tf) = r(0) only the distance is left
//            (the other two rows would be linearly dependent, D80),
//   cost     maximise m(tf).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "sailtraj/lib/hybrid_dynamics.h"
#include "sailtraj/mesh/ode_collocation.h"
#include "sailtraj/solver/nlp_solver.h"

namespace sailtraj {

enum class PoleSitterGuessShape {
  kFlat,    // d(t) = guess_d0 (Fig. 3a)
  kTilted,  // Eq. 21 from guess_d0 (winter) to guess_d1 (summer)
};

struct PoleSitterResult;

struct PoleSitterOptions {
  double beta0 = 0.05;    // lightness number at m0 [-]
  double d_max = 0.0;     // upper bound of d(t) [AU]; 0 = none
  double d_min = 0.002;   // lower bound of d(t) [AU] (> 0; the Earth's Hill radius is 0.01)
  double isp_s = 3200.0;  // SEP specific impulse [s] (g0 = 9.81 m/s^2)
  double m0_kg = 1000.0;  // the mass at which beta0 is defined, m(0) [kg] (reporting only)
  int segments = 20;      // N equal GL7 segments over the year (N + 1 nodes)
  NlpHessian hessian = NlpHessian::kExact;
  int max_iterations = 500;
  double max_wall_s = 0.0;  // 0 = no limit [s]
  double tolerance = 1e-8;  // NlpOptions::tolerance (scaled KKT error)
  double constraint_tolerance = 1e-10;
  // IPOPT's barrier: mu_init and monotone (false) or adaptive (true) update (D82).
  double initial_barrier = 1e-4;
  bool adaptive_barrier = false;
  double max_infeasibility_factor = 1e4;  // NlpOptions::max_infeasibility_factor (D85)
  int print_level = 0;                    // IPOPT's console output
  // The eps of the slack forms s >= sqrt(T . T + eps^2) - eps and s^2 = T . T + eps^2 tried
  // before the magnitude-direction controls (D84, D85) [m0 LU/TU^2]: no longer used by the
  // transcription, only recorded in solution files (problem.slack_epsilon, >= 0).
  double slack_epsilon = 1e-6;
  // The inverse-method guess: shape and distances [AU]; 0 = automatic (flat: min(d_max,
  // 0.0175), the best flat distance of Fig. 7; tilted: 0.0132 to min(d_max, 0.0234), Table 1's
  // beta0 = 0.05 extremes).
  PoleSitterGuessShape guess = PoleSitterGuessShape::kFlat;
  double guess_d0 = 0.0, guess_d1 = 0.0;
  int inverse_steps = 2000;  // N of Algorithm 1 for the guess
  // Mesh continuation: the guess is this solution interpolated (StateAt / ControlAt) instead.
  const PoleSitterResult* warm_start = nullptr;
  // With warm_start: its multipliers moved to this mesh too (TransferMultipliers,
  // mesh/ode_multipliers.h), IPOPT's warm start of the dual point (D160).
  bool warm_multipliers = false;
  // Empty when valid, else a message naming the field and its value.
  std::string Validate() const;
};

struct PoleSitterResult {
  NlpSummary summary;    // IPOPT's; summary.converged decides whether this is a solution
  double seconds = 0.0;  // wall time of SolveNlp [s]
  double guess_final_mass_kg = std::numeric_limits<double>::quiet_NaN();  // inverse method's
  double final_mass_kg = std::numeric_limits<double>::quiet_NaN();        // m(tf) m0 [kg]
  double propellant_fraction = std::numeric_limits<double>::quiet_NaN();  // 1 - m(tf)
  double min_d = 0.0, max_d = 0.0;                                        // over the nodes [AU]
  double peak_thrust_mN = 0.0;     // max over the nodes of s [mN]
  std::vector<double> t;           // node times [TU]
  std::vector<HybridState7d> x;    // node states
  std::vector<HybridControl6d> u;  // node controls [n^(B), T^(B)] (T = s q / |q|)
  std::vector<double> s;           // node thrust magnitudes |T| [m0 LU/TU^2]
  // The transcription and its decision vector (StateAt / ControlAt between nodes).
  std::shared_ptr<const OdeCollocation> collocation;
  Eigen::VectorXd decision;
  NlpMultipliers multipliers;  // IPOPT's at decision (empty when it returned no point)
  HybridModel model;
  std::string ToString() const;  // one line
};

// The model and the transcription of `options` (the problem OptimizePoleSitter solves), and
// the node figures of result->decision on result->collocation (t, x, u, s, d range, peak
// thrust, final mass): with them a decision vector read from a file is a result again.
HybridModel PoleSitterModel(const PoleSitterOptions& options);
std::shared_ptr<const OdeCollocation> PoleSitterTranscription(const PoleSitterOptions& options);
void DescribePoleSitter(const PoleSitterOptions& options, PoleSitterResult* result);

// Builds and solves the problem. Throws std::invalid_argument on invalid options; numerical
// failure is reported by summary.converged = false (the point is then not a solution).
PoleSitterResult OptimizePoleSitter(const PoleSitterOptions& options,
                                    std::function<bool(const NlpIterate&)> progress = {});

// The independent check of a solution: the dynamics re-propagated by DOP853
// (lib/dop853.h, rtol = atol = 1e-12) under the control of ControlAt (linear between the
// nodes, n normalised as in the transcription), segment by segment from each collocated node
// (local error) and over the whole year from x(0) (open loop, through the CR3BP's instability).
struct PoleSitterVerification {
  bool propagated = false;          // every propagation reached its end
  double max_segment_position = 0;  // max_i |r_prop(t_i+1) - r_i+1|, restart at each node [AU]
  double max_segment_velocity = 0;  // same for v [LU/TU]
  double max_segment_mass = 0;      // same for m [m0]
  double open_loop_position = 0;    // max over the nodes, one propagation from x(0) [AU]
  double open_loop_mass = 0;        // [m0]
  double open_loop_final_mass = 0;  // m(tf) of that propagation [m0]
  double norm_mass_final = 0;       // m(tf) with -|T| / v_e instead of -s / v_e, restarts [m0]
  double max_unit_error = 0;        // max | |n| - 1 | at the nodes
  double min_cone_deg = 0, max_cone_deg = 0;  // cone of n along the propagated path [deg]
  double max_axis_error = 0;    // distance of the propagated path from the polar axis [AU]
  double min_d = 0, max_d = 0;  // d along the propagated path [AU]
  double max_slack_gap = 0;     // max (s - |T|) along ControlAt [m0 LU/TU^2]
  std::string ToString() const;
};
PoleSitterVerification VerifyPoleSitter(const PoleSitterResult& result,
                                        int samples_per_segment = 10);

}  // namespace sailtraj
