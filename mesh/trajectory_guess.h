// Initial guesses for the transcription from propagated trajectories (paper Sec. 7.1): the
// state as a function of time from DOP853 dense output, and the SSF control of a steering law
// along it. Both feed Transcription::InitialGuess.
#pragma once

#include <functional>
#include <memory>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/lib/steering_law.h"

namespace sailtraj {

// x(t) [DU, DU/TU] anywhere in the propagated interval (forward or backward propagation),
// from the recorded dense output; outside it the nearest end step is extrapolated.
// Throws std::invalid_argument when the trajectory has no dense output.
std::function<State6d(double)> DenseStateFunction(const SailTrajectory& trajectory);

// u(t) = steering.NormalSsf(model, t, state(t)) (SSF unit normal).
std::function<Vec3d(double)> SteeringControlFunction(const SailModel& model,
                                                     std::shared_ptr<const SteeringLaw> steering,
                                                     std::function<State6d(double)> state);

}  // namespace sailtraj
