// The checks of a displaced-GEO transfer file for `sailtraj verify` (thesis Secs. 4.1-4.5): the
// transcription rebuilt from the file's options and final mesh, every segment re-propagated by
// DOP853 from its node with the collocated control, the whole transfer propagated from its
// start, the boundary conditions (Eqs. 4.11, 4.24-4.25), the path constraints at the nodes
// (|d| = 1, Gamma in [0, 1], and for the hybrid |n| = 1 and n.r_s >= 0, Eqs. 4.6-4.8), the time
// bound and the propellant the file claims against m0 k q(tf) of its own decision vector and of
// the re-propagated one.
#pragma once

#include <vector>

#include "sailtraj/lib/check.h"
#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/dgeo/dgeo_io.h"

namespace sailtraj {

struct DgeoTransferVerifyOptions {
  double max_segment_error = 1e-9;  // per segment [r_GEO, r_GEO omega, 1/omega]: the refiner's
  double max_end_position_m = 1.0;  // the whole transfer, from x(0), against the target [m]
  double max_end_velocity_m_s = 1e-3;
  double max_boundary_error = 1e-9;  // the node states against Eq. 4.11's ends [scaled]
  double max_unit_error = 1e-8;      // | |d|^2 - 1 |, | |n|^2 - 1 | at the nodes
  double max_propellant_error_g = 1e-6;
};

// Status kOk when every check passes, else kFailed naming the failed checks.
struct DgeoTransferVerifyReport : Outcome {
  std::vector<Check> checks;
  int segments = 0;
};
DgeoTransferVerifyReport CheckDgeoTransfer(const DgeoTransferSolution& solution,
                                           const DgeoTransferVerifyOptions& options = {});

}  // namespace sailtraj
