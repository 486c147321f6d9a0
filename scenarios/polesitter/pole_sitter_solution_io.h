// Pole-sitter solution files, JSON "sailtraj.polesitter.v1" (docs/solution-format.md, section
// "Pole-sitter solutions"): the GL7 transcription's variables of an OptimizePoleSitter result
// (nodes, internal states, controls, slacks) with the problem it solved and the solver's
// summary, plus derived columns for plotting (d, |T|, cone, mass in kg). Read back, it becomes a
// PoleSitterResult again (transcription and decision vector rebuilt), so that VerifyPoleSitter
// checks the file itself (pole_sitter_checks.h).
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sailtraj/scenarios/polesitter/pole_sitter_design.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_optimizer.h"

namespace sailtraj {

inline constexpr char kPoleSitterFormatV1[] = "sailtraj.polesitter.v1";

// A malformed file: the message names the source and the field (e.g. "x[3]").
class PoleSitterFormatError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A solution and what made it.
struct PoleSitterSolution {
  PoleSitterOptions problem;  // beta0, d_max, d_min, isp, m0, segments, slack (warm_start unused)
  PoleSitterResult result;
  std::vector<PoleSitterDesignStep> steps;  // the design process's solves; may be empty
};

// The derived node columns of the file, for plotting: d along the polar axis [AU], |T| [mN],
// the sail cone angle [deg] and the mass [kg].
struct PoleSitterColumns {
  std::vector<double> d_au, thrust_mN, cone_deg, mass_kg;
};
PoleSitterColumns ColumnsOf(const PoleSitterSolution& solution);

nlohmann::ordered_json PoleSitterToJson(const PoleSitterSolution& solution);
std::string PoleSitterToText(const PoleSitterSolution& solution);
// Parses, validates the shapes and numbers and rebuilds the transcription; `source` names the
// input in errors (PoleSitterFormatError).
PoleSitterSolution PoleSitterFromJson(const nlohmann::json& json,
                                      const std::string& source = "<json>");
PoleSitterSolution ReadPoleSitterFile(const std::string& path);  // + std::runtime_error on I/O
// Writes atomically (lib/text_file.h); `path` is untouched on error.
void WritePoleSitterFile(const PoleSitterSolution& solution, const std::string& path);

}  // namespace sailtraj
