// Pole-sitter solution files, JSON "sailtraj.polesitter.v1" (docs/solution-format.md, section
// "Pole-sitter solutions"): the GL7 transcription's variables of an OptimizePoleSitter result
// (nodes, internal states, controls, slacks) with the problem it solved and the solver's
// summary, plus derived columns for plotting (d, |T|, cone, mass in kg). Read back, it becomes a
// PoleSitterResult again (transcription and decision vector rebuilt), so that VerifyPoleSitter
// checks the file itself.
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

// The checks of a pole-sitter solution (VerifyPoleSitter's figures against tolerances), for
// `sailtraj verify` and Python.
struct PoleSitterCheck {
  std::string name, unit, relation;  // relation "<=", ">=", "=" or "info"
  double value = 0, bound = 0;
  bool pass = true;
};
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
struct PoleSitterVerifyReport {
  PoleSitterVerification figures;
  std::vector<PoleSitterCheck> checks;
  bool passed() const;
};
PoleSitterVerifyReport CheckPoleSitter(const PoleSitterSolution& solution,
                                       const PoleSitterVerifyOptions& options = {});

}  // namespace sailtraj
