// One continuation step of the transfer design process: the record of its solve (or of a move
// of the start without a solve), the recorded Gauss-Newton solve itself and the mesh
// refinement that follows a converged step. Shared by spacecraft 1's stages, spacecraft 2's
// departure continuation and the optimiser's continuation.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "sailtraj/mesh/mesh_refiner.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {

// What a step record is: the continuation stage its solve belongs to, or a move of the start
// without a solve (trim, lengthen). The stages of spacecraft 1 (rate, geo, perigee, heo),
// spacecraft 2's departure continuation (pair), a solve on a refined mesh (refine), the altitude
// back-off's re-solves (altitude), and the optimiser's continuation and restoring solves
// (continuation, restore). Not TransferStage: that is how far a design got (none, guess, ...,
// pair); this is what one record is.
enum class StepStage {
  kRate,
  kGeo,
  kPerigee,
  kHeo,
  kTrim,
  kLengthen,
  kRefine,
  kAltitude,
  kPair,
  kContinuation,
  kRestore,
};
// The text of records and progress lines: "rate", "geo", "perigee", "heo", "trim", "lengthen",
// "refine", "altitude", "pair", "continuation", "restore".
std::string ToString(StepStage stage);
bool FromString(std::string_view text, StepStage* stage);  // false when `text` is none of them
// Every stage, in declaration order (tests, tables).
const std::vector<StepStage>& AllStepStages();

// One continuation step's solve, or a move of the start.
struct TransferStepRecord {
  StepStage stage = StepStage::kGeo;
  int step = 0;       // 1-based within the stage
  double target = 0;  // the stage's target value at this step ([km] or [deg])
  bool converged = false;
  // Gauss-Newton termination of the solve (kNotRun for a move of the start).
  GaussNewtonTermination termination = GaussNewtonTermination::kNotRun;
  int iterations = 0;
  double max_constraint = 0;  // max|F| at the end of the solve
  int segments = 0;           // total segments of the mesh solved on
  double wall_s = 0;
  // The solve's time split (GaussNewtonSummary) [s]: Jacobian evaluations; J J^T (or J^T)
  // values, symbolic analysis and numeric factorization; triangular solves and the step
  // check; line search or trust-region trials.
  double jacobian_s = 0, factorization_s = 0, solve_s = 0, line_search_s = 0;
  // False for a record of a move of the start without a solve: a trim to GEO or a
  // lengthening past a fold (D104), whose target is the shift [days].
  bool solved() const { return stage != StepStage::kTrim && stage != StepStage::kLengthen; }
  // The termination as records print it: ToString(termination), "" for a move of the start.
  std::string termination_text() const { return solved() ? ToString(termination) : ""; }
};

using TransferProgress = std::function<void(const TransferStepRecord&)>;

// One Gauss-Newton solve of a continuation step, recorded (stage, step, target, outcome,
// segments, time) and reported to `progress`. Shared by the transfer and spacecraft-2 stages.
GaussNewtonSummary SolveTransferStep(const GaussNewtonOptions& options,
                                     const Transcription& transcription, Eigen::VectorXd* X,
                                     StepStage stage, int step, double target,
                                     std::vector<TransferStepRecord>* records,
                                     const TransferProgress& progress);

// Mesh refinement of the design process (paper Secs. 6, 7.2): the error equidistributed over
// the same number of segments (capped at max_segments), at least 3 per phase. Throws what
// RefineMesh throws.
RefinedMesh RefineSameSize(const Transcription& transcription, const Eigen::VectorXd& X,
                           int max_segments);

}  // namespace sailtraj
