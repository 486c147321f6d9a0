// The secant predictor of the design's continuations (D92, D94): the start of the next step
// extrapolated along the line through the last two converged solutions, the one before
// re-interpolated onto the last one's mesh (mesh refinements and trims move the nodes between
// steps, so the two vectors cannot be subtracted as they are). The formula is
// lib/continuation_step.h's SecantExtrapolate, shared with the optimiser's continuation
// (whose steps keep the mesh) and the orbit families'.
#pragma once

#include <Eigen/Core>

#include "sailtraj/mesh/transcription.h"

namespace sailtraj {

// X + (next - done) / (done - done_before) (X - X_before), with X_before (a solution on
// `before`) resampled onto `mesh`, X's transcription. X itself when done == done_before.
// Throws std::invalid_argument when the two transcriptions' phases do not correspond.
Eigen::VectorXd SecantPrediction(const Transcription& before, const Eigen::VectorXd& X_before,
                                 double done_before, const Transcription& mesh,
                                 const Eigen::VectorXd& X, double done, double next);

}  // namespace sailtraj
