#include "sailtraj/scenarios/transfer/transfer_step.h"

#include <algorithm>
#include <chrono>

namespace sailtraj {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The one table of the stages' texts.
struct StepStageName {
  StepStage stage;
  const char* text;
};
constexpr StepStageName kStepStageNames[] = {
    {StepStage::kRate, "rate"},       {StepStage::kGeo, "geo"},
    {StepStage::kPerigee, "perigee"}, {StepStage::kHeo, "heo"},
    {StepStage::kTrim, "trim"},       {StepStage::kLengthen, "lengthen"},
    {StepStage::kRefine, "refine"},   {StepStage::kAltitude, "altitude"},
    {StepStage::kPair, "pair"},       {StepStage::kContinuation, "continuation"},
    {StepStage::kRestore, "restore"},
};

}  // namespace

std::string ToString(StepStage stage) {
  for (const StepStageName& n : kStepStageNames)
    if (n.stage == stage) return n.text;
  return "unknown";
}

bool FromString(std::string_view text, StepStage* stage) {
  for (const StepStageName& n : kStepStageNames) {
    if (text == n.text) {
      *stage = n.stage;
      return true;
    }
  }
  return false;
}

const std::vector<StepStage>& AllStepStages() {
  static const std::vector<StepStage> all = [] {
    std::vector<StepStage> v;
    for (const StepStageName& n : kStepStageNames) v.push_back(n.stage);
    return v;
  }();
  return all;
}

GaussNewtonSummary SolveTransferStep(const GaussNewtonOptions& options,
                                     const Transcription& transcription, Eigen::VectorXd* X,
                                     StepStage stage, int step, double target,
                                     std::vector<TransferStepRecord>* records,
                                     const TransferProgress& progress) {
  const auto t0 = Clock::now();
  GaussNewtonSolver solver(options);
  const GaussNewtonSummary s = solver.Solve(transcription, X);
  TransferStepRecord rec;
  rec.stage = stage;
  rec.step = step;
  rec.target = target;
  rec.converged = s.converged();
  rec.termination = s.termination;
  rec.iterations = s.num_iterations;
  rec.max_constraint = s.final_max_abs_residual;
  for (int p = 0; p < transcription.NumPhases(); ++p) rec.segments += transcription.NumSegments(p);
  rec.wall_s = Seconds(t0);
  rec.jacobian_s = s.time_jacobian;
  rec.factorization_s = s.time_normal_matrix + s.time_symbolic + s.time_numeric;
  rec.solve_s = s.time_solve;
  rec.line_search_s = s.time_line_search;
  records->push_back(rec);
  if (progress) progress(rec);
  return s;
}

RefinedMesh RefineSameSize(const Transcription& transcription, const Eigen::VectorXd& X,
                           int max_segments) {
  int segments = 0;
  for (int p = 0; p < transcription.NumPhases(); ++p) segments += transcription.NumSegments(p);
  MeshRefinerOptions ro;
  ro.num_segments = std::min(segments, max_segments);
  ro.max_segments = max_segments;
  ro.min_segments_per_phase = 3;
  return RefineMesh(transcription, X, ro);
}

}  // namespace sailtraj
