// Solution files: a collocated trajectory (the transcription's variables in physical form,
// paper Eqs. 48-50 per phase) with its model and solver summary, as JSON
// "sailtraj.solution.v1" (docs/solution-format.md).
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {

inline constexpr char kSolutionFormatV1[] = "sailtraj.solution.v1";

// A malformed solution file. The message names the source, the field (e.g.
// "phases[1].x[3]") and what is wrong with it.
class SolutionFormatError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The solve's summary, in the result shape of lib/outcome.h: status kOk when the solve converged
// (the file's "converged": true), kNotConverged when it did not (false), kNotRun for a solution
// not made by a solve (written as false); message is not written; wall_s is the wall-clock time
// of the solve(s) [s], -1 when unknown.
struct SolutionSummary : Outcome {
  SolutionSummary() { wall_s = -1; }
  int iterations = -1;         // Gauss-Newton steps
  double max_constraint = -1;  // max|F| at the written solution
};

struct Solution {
  SailModel model;
  double phi20_deg = 0.0;  // Moon's ecliptic longitude at t = 0 (Eq. 16) [deg]
  std::vector<PhaseValues> phases;
  SolutionSummary summary;
  // How the solution was made (written by the design process, docs/solution-format.md:
  // guess, stage, mission, target orbit, target-time offset, ...). An object; empty = none,
  // and then not written, so files without it read and write as before.
  nlohmann::json design = nlohmann::json::object();
};

// From a transcription and its decision vector (summary fields left at their defaults).
Solution MakeSolution(const Transcription& transcription, const Eigen::VectorXd& X,
                      double phi20_deg = 0.0);
SolutionSummary MakeSolutionSummary(const GaussNewtonSummary& summary);

// Shape checks (lengths n, n-1, 6, 3, equal slack counts, finite numbers, increasing t).
// Throws SolutionFormatError naming the field.
void ValidateSolution(const Solution& solution, const std::string& source = "solution");

nlohmann::json SolutionToJson(const Solution& solution);
std::string SolutionToText(const Solution& solution);  // indented JSON text
// Parses and validates; `source` names the input in error messages.
Solution SolutionFromJson(const nlohmann::json& json, const std::string& source = "<json>");
Solution SolutionFromText(const std::string& text, const std::string& source = "<string>");
// Reads a file (std::runtime_error if it cannot be opened).
Solution ReadSolutionFile(const std::string& path);
// Validates, then writes atomically (lib/text_file.h): SolutionFormatError for an invalid
// solution, std::runtime_error when the file cannot be written; `path` is untouched on error.
void WriteSolutionFile(const Solution& solution, const std::string& path);

}  // namespace sailtraj
