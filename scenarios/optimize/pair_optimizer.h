// The quickest spacecraft-1 / spacecraft-2 pair with one launch (D71, docs/optimization.md; paper
// Sec. 7.4: 53.0 / 67.8 days for its quickest pair without the rate limit). Both spacecraft leave
// the parking orbit at the same epoch (the launch) with the same perigee altitude, inclination and
// argument of perigee, and each arrives at its own fixed point on the target orbit (spacecraft 2
// half a period from spacecraft 1, then its turn phase). With the arrivals fixed, shortening the
// pair means moving the shared departure epoch later, and the pair's feasible epochs are those
// feasible for both: the joint minimum-time optimum is the earlier of the two single-spacecraft
// optima (each a continuation fold, transfer_optimizer.h), with the other spacecraft re-solved
// with its departure bounded there (OptimizeOptions::latest_departure_tu). A spacecraft whose
// result does not verify at that epoch gives up some of it (the optimiser's path bisection);
// the two are then brought together again, a few rounds at most (docs/DECISIONS.md D87).
#pragma once

#include <string>

#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/optimize/transfer_optimizer.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"

namespace sailtraj {

// The shared result shape (lib/outcome.h). status: kOk when both are optimised, verified and
// depart at one epoch; kInvalidInput when the files or options are unusable (the CLI's exit
// 2); kFailed otherwise. message: what became of the pair (the Python dict's "reason").
struct PairOptimizeResult : Outcome {
  bool bad_input() const { return status == Status::kInvalidInput; }
  // The last run of each spacecraft (its before/after, continuation and NLP figures); the
  // solutions are set only when ok.
  OptimizeResult sc1, sc2;
  // The runs that bounded one spacecraft's departure by the other's (0: the two optima already
  // coincided).
  int bounded_runs = 0;
  double departure_shift_days = 0;  // the shared departure epoch moved later by [days]
  // Each spacecraft's own optimum, before the other bounded it [days]: the pair's
  // departure is the earlier of the two (the spacecraft with the smaller shift binds).
  double sc1_alone_days = 0, sc2_alone_days = 0;
  double sc1_alone_shift_days = 0, sc2_alone_shift_days = 0;
};

// sc1: a converged spacecraft-1 transfer (HEO stage); sc2: its spacecraft 2 (`pair`), which
// must depart at sc1's epoch and phi_2,0. sc2_time_offset: spacecraft 2's arrival offset on
// the target orbit [TU] (half its period). Only the min-time objective has a pair form (the
// apogee of spacecraft 2 is free in the paper's one-launch departure set): another objective is
// bad input. Never throws for numerical failure.
PairOptimizeResult OptimizePair(const Solution& sc1, const Solution& sc2, const OrbitTable& target,
                                double sc2_time_offset, const OptimizeOptions& options,
                                const OptimizeProgress& progress = {});

}  // namespace sailtraj
