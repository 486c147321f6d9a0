// Optimal transfers (D71, D130, docs/optimization.md): from a feasible transfer solution (a
// design's HEO stage, or a pair's spacecraft 2), the minimum-time or minimum-apogee transfer on
// the same Gauss-Lobatto transcription, in three steps:
//  1. Continuation to the fold: the departure epoch moved later (min-time) or an apogee target
//     lowered (min-apogee) in adaptive steps, each solved by Gauss-Newton from the last
//     feasible point, until no step of min_step converges. Where the feasible set ends in the
//     objective's direction, its Jacobian loses rank: the fold is the local optimum, found to
//     the step's resolution (docs/DECISIONS.md D72).
//  2. A verified start: the fold restored to the Gauss-Newton form (slacks recomputed, the mesh
//     equidistributed and re-solved to max|F| <= 1e-10 at the final times, the altitude
//     back-off) and verified against the target orbit; when it does not re-propagate, the last
//     point of the continuation's path that does. With nlp.max_iterations = 0 it is the result.
//  3. The NLP from there (solver/nlp_solver.h, IPOPT, the transcription's exact Hessian) inside
//     a moving trust box (solver/nlp_trust_box.h, D133) with mesh refinement: segments where its
//     optimum does not re-propagate are bisected and the NLP solved again, until it does and the
//     objective settles between two meshes (the second from the first's optimum, every segment
//     bisected); a converged, verifying optimum no worse than the start is KKT-certified and is
//     the result, restored and verified as in step 2. Otherwise the call is kNotConverged, and
//     OptimizeResult::partial is the last mesh optimum that re-propagated and verifies, else the
//     verified start; never the solution.
//
// The problem: the solution's phases with the mission's path constraints (Eqs. 38, 43-45:
// slacks for Gauss-Newton, inequalities for the NLP); at the first node the HEO departure set
// of paper Sec. 7.3 (GEO radius, perigee altitude, inclination, argument of perigee at the
// solution's phi_2,0); at the last node the solution's own arrival state and sail normal
// (Eq. 46; the arrival epoch is fixed, so the arrival point on the target orbit does not
// move). The departure epoch is free; the ballistic phases keep their duration (the one-day
// deployment) and the sail phases scale, so the Sun direction and the departure elements
// move with it.
#pragma once

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"
#include "sailtraj/scenarios/transfer/verify.h"
#include "sailtraj/solver/gauss_newton.h"
#include "sailtraj/solver/nlp_solver.h"

namespace sailtraj {

enum class TransferObjective {
  kMinTime,    // the transfer time, departure to arrival [TU]
  kMinApogee,  // the departure orbit's apogee altitude (launcher mass, paper Fig. 6) [DU]
};
std::string ToString(TransferObjective objective);  // "min-time", "min-apogee"
bool FromString(std::string_view text, TransferObjective* objective);

struct OptimizeOptions {
  TransferObjective objective = TransferObjective::kMinTime;
  // Path constraints, parking orbit targets, refinement cap, Gauss-Newton options and Earth GM
  // (a mission's `transfer` block).
  TransferOptions transfer;
  // IPOPT's settings; the defaults here are the transfer's (DefaultNlpOptions, D71).
  NlpOptions nlp = DefaultNlpOptions();
  // The checks of the result when a target orbit is given (a mission's VerifyOptionsOf()).
  VerifyOptions verify;
  // The start must satisfy the constraints to this max|F| (a converged solution: 1e-10).
  double feasibility_tolerance = 1e-8;
  // Departure at least this long before the arrival minus the ballistic phases [days].
  double min_sail_days = 1.0;
  // The latest departure epoch allowed [TU] (the pair's shared launch, pair_optimizer.h): the
  // min-time continuation stops there and it bounds the NLP's departure; +inf: none. It must
  // not be before the start's departure.
  double latest_departure_tu = std::numeric_limits<double>::infinity();
  // The continuation to the fold: the first step of the departure epoch [days] or of the
  // apogee target [fraction of the start's apogee altitude]; a step converged in at most
  // fast_step_iterations doubles the next, a failed one is halved; the continuation ends when
  // the step is below min_step_days / min_step_km or after max_continuation_steps.
  double initial_step_days = 0.5;
  double initial_step_fraction = 0.05;
  double min_step_days = 0.01;
  double min_step_km = 10.0;
  int fast_step_iterations = 8;
  int max_continuation_steps = 80;
  // Weight of the control-rate regularisation, the integral of |udot|^2 over the sail phases,
  // added to the objective (TranscriptionObjective::AddControlRateIntegral, the same term on
  // every mesh) [objective unit * TU]; 0: none.
  double rate_regularization = 2e-5;
  // Mesh refinement inside the optimisation (D130): the NLP is solved again on a mesh with the
  // segments bisected whose re-propagation misses their end node by more than
  // nlp_mesh_tolerance [DU, DU/TU], until none does and (nlp_objective_check) the objective
  // moved by at most nlp_objective_tolerance (relative) from the previous mesh; at most
  // nlp_max_meshes solves. The objective tolerance is 1e-3, not 1e-7 (D133): with the rate
  // limit active on most segments the piecewise-linear control converges slowly on uniformly
  // bisected meshes (guess 52: 2.0e-4 from 193 to 386 segments, 1.7e-5 from 386 to 772).
  double nlp_mesh_tolerance = 1e-9;
  double nlp_objective_tolerance = 1e-3;
  bool nlp_objective_check = true;
  int nlp_max_meshes = 8;
  // The NLP inside a moving trust box of this half-width about its start, in every variable's
  // own unit (DU, DU/TU, the normal's components, 1/TU, TU); the box moves to each optimum
  // that touches it, until one does not (solver/nlp_trust_box.h, D133); 0: no box. The boxes
  // of one mesh share nlp.max_iterations.
  double nlp_trust_radius = 0.05;
  // After the NLP: equidistribute the mesh and re-solve (false: keep the NLP's mesh).
  bool refine_mesh = true;
  // True when valid; else false, and *message (when given) names the field and its value.
  bool Validate(std::string* message) const;
  // Exact Hessian, the objective scaled by 0.01 and a monotone barrier from mu = 1e-6 (a
  // feasible start with active inequalities; the measurements of D71).
  static NlpOptions DefaultNlpOptions() {
    NlpOptions n;
    n.hessian = NlpHessian::kExact;
    n.objective_scale = 0.01;
    n.initial_barrier = 1e-6;
    n.adaptive_barrier = false;
    return n;
  }
};

// One NLP solve of the mesh refinement (D130).
struct NlpMeshRecord {
  int segments = 0, iterations = 0;
  bool converged = false, second_order_certified = false;
  double objective = 0;     // at the KKT point, without the regularisation [objective unit]
  double max_mismatch = 0;  // the worst segment's re-propagation [DU, DU/TU]
  int flagged = 0;          // segments above nlp_mesh_tolerance
  double seconds = 0;
};

// The shared result shape (lib/outcome.h). status: kOk when the NLP's optimum (or, with
// nlp.max_iterations = 0, the verified continuation point) is restored to max|F| <= 1e-10 and
// (with a target) verified; kNotConverged when the NLP gave no verified optimum (partial holds
// the verified start); kInvalidInput when the start or the options were unusable (the CLI's
// exit 2); kFailed otherwise (no point verifies). message: "optimal ..." or why not (the
// records' and the Python dict's "reason"). wall_s: the whole call.
struct OptimizeResult : Outcome {
  bool bad_input() const { return status == Status::kInvalidInput; }
  int continuation_steps = 0, continuation_iterations = 0;  // the fold's Gauss-Newton work
  bool kkt_certified = false;  // IPOPT converged from the verified start (a KKT point, no worse)
  NlpSummary nlp;              // IPOPT from the verified start (the last mesh's solve)
  std::vector<NlpMeshRecord> meshes;  // every NLP solve, in order (D130)
  std::string nlp_refine_failure;     // why the refinement stopped short ("" when it did not)
  GaussNewtonSummary restore;         // the last Gauss-Newton solve at the optimal times
  int restore_iterations = 0;         // every Gauss-Newton iteration after the NLP
  // Accepted continuation steps dropped because the restored file did not verify.
  int rejected_steps = 0;
  std::optional<Solution> solution;  // only when ok
  // Not ok after an NLP that gave no verified optimum: the verified continuation point it
  // started from, its design block marked "partial" (what the command line writes to
  // OUT.partial.json); never a solution. days_after, apogee_after_km, objective_after,
  // restore and `verified` then describe this point; verify_failure is the NLP optimum's failed
  // check when its restoration ran.
  std::optional<Solution> partial;
  double days_before = 0, days_after = 0;            // transfer time [days]
  double apogee_before_km = 0, apogee_after_km = 0;  // departure apogee altitude [km]
  double objective_before = 0, objective_after = 0;  // in the objective's unit
  bool verified = false;       // VerifyTransfer passed (false without a target orbit)
  std::string verify_failure;  // the first failed check, when not verified
};

// One line per NLP iteration and per restoration step.
using OptimizeProgress = std::function<void(const std::string& line)>;

// target: the target orbit for the altitude back-off and verification (may be null: then
// neither runs and `verified` stays false). target_time_offset: the arrival's offset on it
// [TU] (spacecraft 2: half a period). Never throws for numerical failure.
OptimizeResult OptimizeTransfer(const Solution& start, const OrbitTable* target,
                                double target_time_offset, const OptimizeOptions& options,
                                const OptimizeProgress& progress = {});

}  // namespace sailtraj
