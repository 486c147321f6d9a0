// The transfer design process of paper Secs. 7.1-7.3 for one initial guess: backward LOSL arc
// -> collocation problem (one-day ballistic phase, then the sail phase) -> departure radius
// brought to GEO in steps -> parking-orbit perigee brought to 250 km in steps, trimming the
// start at GEO altitude -> inclination and argument of perigee of the Soyuz HEO, with phi_2,0
// from a grid search. Every step is recorded, so a guess that fails reports how far it got.
// This header declares the result and the entry point; the design itself (the continuation
// stages) is in transfer_designer.cc.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/lib/outcome.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
// The pieces of the design process, included so that users of this header compile unchanged:
#include "sailtraj/scenarios/transfer/altitude_backoff.h"  // BackOffAltitudes
#include "sailtraj/scenarios/transfer/transfer_guess.h"    // TransferGuess, BuildTransferGuess
#include "sailtraj/scenarios/transfer/transfer_options.h"  // TransferOptions
#include "sailtraj/scenarios/transfer/transfer_step.h"     // TransferStepRecord, SolveTransferStep

namespace sailtraj {

enum class TransferStage { kNone, kGuess, kGeo, kPerigee, kHeo, kPair };
// (The rate-limit continuation, when it runs, is part of the GEO stage: a guess that fails
// in it ends at kGuess.)
std::string ToString(TransferStage stage);  // "none", "guess", "geo", "perigee", "heo", "pair"
bool FromString(std::string_view text, TransferStage* stage);  // false when none of them

// Where a design's wall time went [s], besides its solves (TransferStepRecord): the initial
// guess (backward LOSL arc and the collocation problem), mesh refinement, the trims to GEO
// and the re-propagations of the altitude back-off.
struct TransferTimings {
  double guess_s = 0, refine_s = 0, trim_s = 0, altitude_check_s = 0;
};

// Transfer time [days] and departure elements (first node of the first phase; ECI with the
// solution's phi20, CR3BP-consistent Earth GM) of a solution.
double TransferDays(const Solution& solution);
KeplerElements DepartureElements(const Solution& solution,
                                 double earth_gm_km3_s2 = kMuEarthCr3bpKm3S2);

// Outcome (lib/outcome.h): status kOk when the design completed (message "completed", or
// "completed (stopped after the perigee stage)"), else why it stopped: kNotConverged (a
// continuation or a solve), kFailed (no guess, a mesh refinement, the secant predictor),
// kAborted (stopped by the caller). message is the design's own words, as records print them.
// A design stopped by the caller keeps its last converged work: the completed stages' solutions
// and, when a step of the stage it was in had converged, that step's solution in `partial`.
struct TransferResult : Outcome {
  TransferStage stage = TransferStage::kNone;  // the last stage completed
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
  int fold_lengthenings = 0;  // departures moved earlier past a fold (TransferOptions, D104)
  // Only when stopped by the caller (kAborted) after a converged step of the stage it was in
  // (rate, geo, perigee or heo, partial_stage): that step's solution, a partial result. The
  // departure and transfer time above are then its own.
  std::optional<Solution> partial;
  StepStage partial_stage = StepStage::kRate;
  // The last completed stage's solution (null when none).
  const Solution* best() const { return heo ? &*heo : perigee ? &*perigee : geo ? &*geo : nullptr; }
  // The design's last converged work: `partial` when set, else best().
  const Solution* last() const { return partial ? &*partial : best(); }
};

// Runs the design process for the guess (arrival_phase, window). Never throws for numerical
// failure (the result says where it stopped); throws std::invalid_argument on invalid options.
TransferResult DesignTransfer(const OrbitTable& sso, double arrival_phase, int window,
                              const TransferOptions& options,
                              const TransferProgress& progress = {});

}  // namespace sailtraj
