// Local refinement of a sail transcription's mesh by re-propagation (issue 34 goal 2,
// docs/DECISIONS.md D130): every segment of a solution is re-propagated with DOP853 from its
// start node under its own control (Eq. 31, as `sailtraj verify` does), and the segments that
// miss their end node by more than a tolerance are bisected; the solution is re-interpolated
// onto the finer mesh (ResampleSolution, Eq. 28), so an optimiser can start again from it.
// Unlike the equidistribution of mesh_refiner.h, the segments that are accurate keep their
// nodes, so an optimum that is right except in a few segments changes only there.
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/sail_model.h"
#include "sailtraj/mesh/transcription.h"

namespace sailtraj {

// The re-propagation mismatch of every segment: error[p][i] = max-abs component of
// x_prop(t_i+1) - x_i+1 [DU, DU/TU] (+inf when the propagation fails).
struct SegmentMismatch {
  std::vector<std::vector<double>> error;
  double max = 0;        // the worst segment's
  int worst_phase = -1;  // where it is (-1: no segment)
  int worst_segment = -1;
  // Segments above `tolerance`.
  int CountAbove(double tolerance) const;
};
// rtol: DOP853's relative and absolute tolerance (verify's default, 1e-12).
SegmentMismatch PhaseSegmentMismatch(const SailModel& model, const std::vector<PhaseValues>& phases,
                                     double rtol = 1e-12);

// The node times of every phase with each segment whose mismatch exceeds `tolerance` split in
// two at its midpoint (the other nodes kept).
std::vector<std::vector<double>> BisectedNodeTimes(const std::vector<PhaseValues>& phases,
                                                   const SegmentMismatch& mismatch,
                                                   double tolerance);

}  // namespace sailtraj
