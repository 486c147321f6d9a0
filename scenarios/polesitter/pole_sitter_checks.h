// The checks of a pole-sitter solution for `sailtraj verify` and Python: VerifyPoleSitter's
// re-propagation figures (scenarios/polesitter/pole_sitter_optimizer.h) of a solution, usually
// read from a sailtraj.polesitter.v1 file (pole_sitter_solution_io.h), against tolerances.
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/check.h"
#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_optimizer.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_solution_io.h"

namespace sailtraj {

using PoleSitterCheck = Check;  // the one check type (lib/check.h); tolerances 0
struct PoleSitterVerifyOptions {
  double max_segment_position = 1e-9;  // per-segment re-propagation mismatch [AU] (150 m)
  double max_segment_mass = 1e-9;      // [m0]
  double max_unit_error = 1e-6;        // | |n| - 1 | at the nodes
  // Off the axis and above d_max between the nodes: the constraints hold at the nodes only
  // (D83: 4.2e-6 AU at 20 segments, ~h^2).
  double max_axis_error = 2e-5;  // [AU] (3000 km)
  double d_tolerance = 5e-5;     // on d_max and d_min between the nodes [AU]
  // |m(tf) re-propagated with -|T| / v_e - m(tf) of the file| [m0] (D79, D85).
  double mass_tolerance = 2e-4;
};
// Status kOk when every check passes, else kFailed with message "failed: " and the names of
// the failed checks (FailedCheckNames); wall_s the time of the re-propagation and the checks.
struct PoleSitterVerifyReport : Outcome {
  PoleSitterVerification figures;
  std::vector<PoleSitterCheck> checks;
};
PoleSitterVerifyReport CheckPoleSitter(const PoleSitterSolution& solution,
                                       const PoleSitterVerifyOptions& options = {});

}  // namespace sailtraj
