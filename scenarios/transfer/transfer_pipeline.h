// The transfer design process of paper Secs. 7.1-7.3 for one initial guess: backward LOSL arc
// -> collocation problem (one-day ballistic phase, then the sail phase) -> departure radius
// brought to GEO in steps -> parking-orbit perigee brought to 250 km in steps, trimming the
// start at GEO altitude -> inclination and argument of perigee of the Soyuz HEO, with phi_2,0
// from a grid search. Every step is recorded, so a guess that fails reports how far it got.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/mesh/mesh_refiner.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/transfer/initial_guess.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {

enum class TransferStage { kNone, kGuess, kGeo, kPerigee, kHeo, kPair };
// (The rate-limit continuation, when it runs, is part of the GEO stage: a guess that fails
// in it ends at kGuess.)
std::string ToString(TransferStage stage);  // "none", "guess", "geo", "perigee", "heo", "pair"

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
  // Empty when valid, else a message naming the field and its value.
  std::string Validate() const;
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

// One continuation step's solve.
struct TransferStepRecord {
  std::string stage;  // "rate", "geo", "perigee", "heo", "trim", "lengthen", "refine"
  int step = 0;       // 1-based within the stage
  double target = 0;  // the stage's target value at this step ([km] or [deg])
  bool converged = false;
  std::string termination;  // Gauss-Newton termination
  int iterations = 0;
  double max_constraint = 0;  // max|F| at the end of the solve
  int segments = 0;           // total segments of the mesh solved on
  double wall_s = 0;
  // The solve's time split (GaussNewtonSummary) [s]: Jacobian evaluations; J J^T (or J^T)
  // values, symbolic analysis and numeric factorization; triangular solves and the step
  // check; line search or trust-region trials.
  double jacobian_s = 0, factorization_s = 0, solve_s = 0, line_search_s = 0;
  // False for a record of a move of the start without a solve: a trim to GEO or a
  // lengthening past a fold (D104), whose target is the shift [days].
  bool solved() const { return stage != "trim" && stage != "lengthen"; }
};

// Where a design's wall time went [s], besides its solves (TransferStepRecord): the initial
// guess (backward LOSL arc and the collocation problem), mesh refinement, the trims to GEO
// and the re-propagations of the altitude back-off.
struct TransferTimings {
  double guess_s = 0, refine_s = 0, trim_s = 0, altitude_check_s = 0;
};

// The path constraints of the design process from its options: the sail phase's (Eqs. 38-45,
// the rate limit when on) and the ballistic phase's (Earth and Moon altitudes only).
PathConstraintOptions SailPathOptions(const TransferOptions& options);
PathConstraintOptions BallisticPathOptions(const TransferOptions& options);

// Transfer time [days] and departure elements (first node of the first phase; ECI with the
// solution's phi20, CR3BP-consistent Earth GM) of a solution.
double TransferDays(const Solution& solution);
KeplerElements DepartureElements(const Solution& solution,
                                 double earth_gm_km3_s2 = kMuEarthCr3bpKm3S2);

struct TransferResult {
  TransferStage stage = TransferStage::kNone;  // the last stage completed
  std::string reason;                          // why the design stopped ("completed" on success)
  double arrival_phase = 0;                    // [fraction of the orbit period]
  int window = 0;                              // 0..3 -> maximum transfer time (3 + window) pi
  double cutoff_distance_km = 0;
  std::vector<TransferStepRecord> steps;
  TransferTimings timings;
  std::optional<Solution> geo, perigee, heo;  // converged solution of each stage reached
  // Departure of the last solution reached (ECI osculating elements, CR3BP Earth GM).
  KeplerElements departure;
  double transfer_days = 0;
  double apogee_altitude_km = 0;
  double wall_s = 0;
  int fold_lengthenings = 0;  // departures moved earlier past a fold (TransferOptions, D104)
  const Solution* best() const { return heo ? &*heo : perigee ? &*perigee : geo ? &*geo : nullptr; }
};

using TransferProgress = std::function<void(const TransferStepRecord&)>;

// One Gauss-Newton solve of a continuation step, recorded (stage, step, target, outcome,
// segments, time) and reported to `progress`. Shared by the transfer and spacecraft-2 stages.
GaussNewtonSummary SolveTransferStep(const GaussNewtonOptions& options,
                                     const Transcription& transcription, Eigen::VectorXd* X,
                                     const std::string& stage, int step, double target,
                                     std::vector<TransferStepRecord>* records,
                                     const TransferProgress& progress);

// Mesh refinement of the design process (paper Secs. 6, 7.2): the error equidistributed over
// the same number of segments (capped at max_segments), at least 3 per phase. Throws what
// RefineMesh throws.
RefinedMesh RefineSameSize(const Transcription& transcription, const Eigen::VectorXd& X,
                           int max_segments);

// The collocation problem of a guess before any continuation (paper Secs. 7.1, 9.1): the
// backward LOSL arc cut at the flyby closest to GEO, a one-day ballistic phase and the sail
// phase on the guess grid, the departure Earth distance held at the cut-off value and the
// arrival on the target orbit in state and control (Eq. 46). The GEO stage moves
// `departure_distance` to the GEO radius. `error` is empty on success, else it says why no
// guess exists.
struct TransferGuess {
  std::string error;
  double cutoff_distance_km = 0;  // Earth distance of the cut-off point [km]
  TranscriptionSpec spec;
  Eigen::VectorXd X;  // LOSL states and controls, slacks filled in
  std::shared_ptr<EarthDistanceConstraint> departure_distance;
  std::shared_ptr<TargetStateControlConstraint> arrival;
  bool ok() const { return error.empty(); }
};
TransferGuess BuildTransferGuess(const OrbitTable& sso, double arrival_phase, int window,
                                 const TransferOptions& options);

// The altitude back-off of TransferOptions on a converged solution (*X on *transcription): the
// arcs re-propagated as `verify` does (target orbit sampled at t_f + target_time_offset), the
// node bounds raised and the problem re-solved while they dip. *X and *summary change only on a
// converged re-solve. False when a re-solve did not converge.
// `check_s` (may be null) accumulates the time of the re-propagations [s].
bool BackOffAltitudes(const OrbitTable& sso, const TransferOptions& options,
                      double target_time_offset, double phi20_deg, Transcription* transcription,
                      Eigen::VectorXd* X, GaussNewtonSummary* summary, const std::string& stage,
                      int* step, std::vector<TransferStepRecord>* records,
                      const TransferProgress& progress, double* check_s = nullptr);

// Runs the design process for the guess (arrival_phase, window). Never throws for numerical
// failure (the result says where it stopped); throws std::invalid_argument on invalid options.
TransferResult DesignTransfer(const OrbitTable& sso, double arrival_phase, int window,
                              const TransferOptions& options,
                              const TransferProgress& progress = {});

}  // namespace sailtraj
