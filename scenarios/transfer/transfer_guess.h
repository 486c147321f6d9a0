// The initial guess of one transfer: the collocation problem a guess of the grid poses before
// any continuation.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/transfer/transfer_options.h"

namespace sailtraj {

// The collocation problem of a guess before any continuation (paper Secs. 7.1, 9.1): the
// backward LOSL arc cut at the flyby closest to GEO, a one-day ballistic phase and the sail
// phase on the guess grid, the departure Earth distance held at the cut-off value and the
// arrival on the target orbit in state and control (Eq. 46). The GEO stage moves
// `departure_distance` to the GEO radius. Outcome: kOk with the problem, else kFailed and a
// message that says why no guess exists.
struct TransferGuess : Outcome {
  double cutoff_distance_km = 0;  // Earth distance of the cut-off point [km]
  TranscriptionSpec spec;
  Eigen::VectorXd X;  // LOSL states and controls, slacks filled in
  std::shared_ptr<EarthDistanceConstraint> departure_distance;
  std::shared_ptr<TargetStateControlConstraint> arrival;
};
TransferGuess BuildTransferGuess(const OrbitTable& sso, double arrival_phase, int window,
                                 const TransferOptions& options);

}  // namespace sailtraj
