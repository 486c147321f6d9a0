// The options of the transfer design process (paper Secs. 7.1-7.3 and sailtraj's additions):
// path constraints, the parking orbit, the continuation schedule and its step control, the guess
// grid, the solver and the Earth GM; their validation and the path constraints they imply.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/scenarios/transfer/initial_guess.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {

struct TransferStepRecord;

struct TransferOptions {
  bool rate_limit = true;  // Eq. 45 on (false: --no-rate-limit)
  double max_rotation_rate_deg_per_day = kMaxSailRateDegPerDay;  // [deg/day]
  double min_earth_altitude_km = kMinEarthAltitudeKm;            // Eq. 43 [km]
  double min_moon_altitude_km = kMinMoonAltitudeKm;              // Eq. 44 [km]
  // With the rate limit on, the bound of Eq. 45 is first brought from the guess's largest
  // rate down to max_rotation_rate_deg_per_day in this many steps (geometric), at the guess's
  // departure distance, before the GEO stage. 0: enforce the limit at once.
  int rate_steps = 10;
  int geo_steps = 10;      // departure radius -> GEO in this many steps
  int perigee_steps = 20;  // perigee altitude -> target in this many steps
  int heo_steps = 1;       // (i, argp) -> HEO values in this many steps
  double perigee_altitude_km = kHeoPerigeeAltitudeKm;  // [km]
  double inclination_deg = kHeoInclinationDeg;         // ECI inclination of the HEO [deg]
  double argp_deg = kHeoArgPerigeeDeg;                 // ECI argument of perigee [deg]
  double phi20_grid_step_deg = 0.25;                   // grid of the phi_2,0 search [deg]
  // HEO stage attempts: phi_2,0 candidates from the grid search tried in turn until one
  // converges (local minima of the (i, argp) miss, then of the inclination miss alone).
  int phi20_candidates = 3;
  double ballistic_days = 1.0;  // sail deployment after departure [days]
  double node_spacing = 2.0 * 3.14159265358979323846 / 100.0;  // guess grid [TU]
  double trim_tolerance_km = 1.0;   // trim the start when |r_dep - r_GEO| exceeds it
  bool refine_mesh = true;          // equidistribute the mesh after every step
  int max_segments = 1500;          // refinement never exceeds this per phase
  bool stop_after_perigee = false;  // skip the HEO stage
  int max_step_halvings = 6;        // failed continuation steps retried per stage
  // Step-length control of the continuation (0: off, the paper's fixed schedule with
  // halving on failure). A step converged in at most fast_step_iterations doubles the next
  // one (beyond the nominal step); one that took more than slow_step_iterations halves it.
  int fast_step_iterations = 0;
  int slow_step_iterations = 0;
  // Secant predictor (default since D100): each continuation step after the stage's second
  // starts from the last converged solution extrapolated along the line through the one
  // before it (re-interpolated onto the current mesh), instead of from the last solution
  // itself (false: the paper's natural-parameter continuation); in spacecraft 1's stages and
  // spacecraft 2's departure continuation. A predicted step that fails is retried once from
  // the last solution itself with the same step, and only then halved as any failed step
  // (D94).
  bool secant_predictor = true;
  // Past a fold (D104): when a step of the GEO, perigee or HEO stage still fails after
  // max_step_halvings, the departure moves fold_lengthen_days earlier with the same arrival
  // (the ballistic phase shifted, the sail phase stretched), the stage's last target is
  // solved again on that longer transfer and the continuation resumes from it with a fresh
  // step; at most max_fold_lengthenings times in a design. At fixed times the stage's target
  // can stop at a fold (the perigee of the quick transfers, D98); a longer sail phase moves
  // it. 0 days: off, the default (the times move only by the trims, as in the paper);
  // data/lengthen-mission.json sets 0.5 days (D104: more transfers, a slower study).
  double fold_lengthen_days = 0.0;
  int max_fold_lengthenings = 8;
  // The altitude bounds hold at the nodes only. When the re-propagated arcs of a converged
  // stage dip below a bound by more than `verify`'s 1 km tolerance (a close flyby between
  // nodes), that body's node bound is raised by the dip plus this margin [km] and the stage
  // solved again, at most altitude_backoff_rounds times.
  double altitude_backoff_margin_km = 2.0;
  int altitude_backoff_rounds = 3;
  GaussNewtonOptions solver = DefaultSolverOptions();  // every step's Gauss-Newton solve
  // Called after every spacecraft-1 solve with the problem, the start and end iterates and
  // the step's record (diagnostics, capturing benchmark problems). The point constraints are
  // live: copy what you need during the call. May be empty.
  std::function<void(const Transcription& problem, const Eigen::VectorXd& x_start,
                     const Eigen::VectorXd& x_end, const TransferStepRecord& record)>
      on_solve;
  LoslArcOptions arc;  // the backward LOSL propagation
  // The guess grid (paper Sec. 9.1): guess K arrives at arrival phase (K mod arrival_phases) /
  // arrival_phases of the target orbit's period, within the maximum transfer time
  // windows_tu[K div arrival_phases]; DesignTransfer's `window` indexes windows_tu.
  int arrival_phases = 40;
  std::vector<double> windows_tu = {TransferWindow(0), TransferWindow(1), TransferWindow(2),
                                    TransferWindow(3)};  // 3 pi .. 6 pi [TU]
  // Earth's gravitational parameter of the osculating departure elements (perigee altitude,
  // argument of perigee, apogee) [km^3/s^2]: the CR3BP-consistent value by default
  // (docs/DECISIONS.md D3), kMuEarthStandardKm3S2 on request.
  double earth_gm_km3_s2 = kMuEarthCr3bpKm3S2;
  int NumGuesses() const { return arrival_phases * static_cast<int>(windows_tu.size()); }
  // Guess id -> (arrival phase [-], window index); std::invalid_argument naming the id when it
  // is outside 0..NumGuesses()-1.
  std::pair<double, int> Guess(int id) const;
  // windows_tu[window] [TU]; std::invalid_argument naming the index when out of range.
  double WindowTu(int window) const;
  // True when valid; else false with *message (may be null) naming the field and its value.
  bool Validate(std::string* message) const;
  // Gauss-Newton defaults for the transfer (D100): the dogleg trust region on the
  // minimum-norm step, at most 100 iterations, and a solve that creeps (||F||_2 down by less
  // than 5x in 20 iterations) ends as stalled, so that its step is retried or halved early;
  // chord steps after a full step that contracted ||F||_2 10x (D105).
  static GaussNewtonOptions DefaultSolverOptions() {
    GaussNewtonOptions g = PaperSolverOptions();
    g.globalization = Globalization::kDogleg;
    g.progress_window = 20;
    g.progress_min_reduction = 5.0;
    g.reuse_factorization_ratio = 0.1;
    return g;
  }
  // `solver` for a solve whose failure is not retried with a shorter step (the altitude
  // back-off, a stage's closing solves on its final mesh): the progress rule off, so that it
  // keeps the whole iteration budget.
  GaussNewtonOptions UnretriedSolverOptions() const {
    GaussNewtonOptions g = solver;
    g.progress_window = 0;
    return g;
  }
  // The paper's solver (the default before D100): the line search of Eq. 55, 100 iterations
  // (large min-norm steps near flybys make it take short steps for a while before converging
  // quadratically), no progress rule. data/paper-mission.json selects it, with the paper's
  // natural-parameter continuation (secant_predictor = false).
  static GaussNewtonOptions PaperSolverOptions() {
    GaussNewtonOptions g;
    g.max_iterations = 100;
    return g;
  }
};

// The path constraints of the design process from its options: the sail phase's (Eqs. 38-45,
// the rate limit when on) and the ballistic phase's (Earth and Moon altitudes only).
PathConstraintOptions SailPathOptions(const TransferOptions& options);
PathConstraintOptions BallisticPathOptions(const TransferOptions& options);

}  // namespace sailtraj
