// North-south pole-sitter transfer files, JSON "sailtraj.pole_sitter_transfer.v1"
// (docs/pole-sitter-transfer.md): the problem (options), the summary (propellant, times,
// verified, certified, switches), every mesh of the refinement, the final mesh's node fractions
// and decision vector (the transcription of scenarios/polesitter/pole_sitter_transfer.h), and
// the node history in physical units for plotting. The layout follows the pole-sitter's file
// (pole_sitter_solution_io.h): problem, summary, the solver's variables, derived columns.
#pragma once

#include <nlohmann/json.hpp>

#include "sailtraj/scenarios/polesitter/pole_sitter_transfer.h"

namespace sailtraj {

inline constexpr char kPoleSitterTransferFormatV1[] = "sailtraj.pole_sitter_transfer.v1";

nlohmann::ordered_json PoleSitterTransferToJson(const PoleSitterTransferResult& result);

}  // namespace sailtraj
