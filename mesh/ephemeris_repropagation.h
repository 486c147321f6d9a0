// Re-propagation of a collocated sail trajectory (its phases' node states and Eq. 31 controls)
// in the ephemeris model of lib/synodic_ephemeris_dynamics.h: segment by segment from each node,
// as `sailtraj verify` does in the CR3BP (mesh/segment_bisection.h), and open loop from the
// first node to the end, with the time spent in shadow.
//
// With every homotopy parameter 0 the model is the CR3BP and the mismatches are the CR3BP's (to
// the integration's noise, tests/mesh/ephemeris_repropagation_test.cc); a CR3BP solution
// re-propagated with features on measures what those features do to it before any
// re-convergence (docs/ephemeris.md).
#pragma once

#include <vector>

#include "sailtraj/lib/synodic_ephemeris_dynamics.h"
#include "sailtraj/mesh/segment_bisection.h"
#include "sailtraj/mesh/transcription.h"

namespace sailtraj {

// The mismatch of every segment [DU, DU/TU] (DOP853 at rtol = atol).
SegmentMismatch EphemerisSegmentMismatch(const SynodicEphemerisModel& model,
                                         const std::vector<PhaseValues>& phases,
                                         double rtol = 1e-12);

struct EphemerisOpenLoop {
  bool ok = false;         // every phase reached its end time
  double t_reached = 0.0;  // where the propagation stopped [TU]
  State6d final_state;     // at the last phase's last node time [DU, DU/TU]
  State6d final_mismatch;  // final_state - the last node's state
  double shadow_tu = 0.0;  // integral of (1 - lit fraction) dt: the full-shadow equivalent [TU]
};
// From the first node of the first phase, through every phase with its controls.
EphemerisOpenLoop PropagateOpenLoop(const SynodicEphemerisModel& model,
                                    const std::vector<PhaseValues>& phases, double rtol = 1e-12);

}  // namespace sailtraj
