// The sail CR3BP's propagation (lib/sail_model.h's dynamics under a SteeringLaw) by the DOP853
// integrator of lib/dop853.h: trajectories with stop events at the Earth and the Moon, and the
// state-transition matrix by the variational equations. lib/dop853.h's types (options,
// status, dense steps) come with this header.
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/dop853.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/lib/steering_law.h"

namespace sailtraj {

enum class StopEventKind {
  kEarthAltitudeBelow,  // |r13| - R_E < value_km
  kEarthDistanceAbove,  // |r13| > value_du
  kMoonAltitudeBelow,   // |r23| - R_M < value_km
};
struct StopEvent {
  StopEventKind kind;
  double value;  // [km] for altitudes, [DU] for the distance
};

struct SailTrajectory {
  PropagationStatus status = PropagationStatus::kMaxSteps;
  int event_index = -1;  // index into the events passed in
  std::vector<double> t;
  std::vector<State6d> x;
  std::vector<Vec3d> n_syn;  // sail normal in SYN at each t (zeros when the sail is off)
  std::vector<DenseStep> dense;
  int accepted_steps = 0, rejected_steps = 0, rhs_evaluations = 0;
  std::string StopDescription() const;  // one human-readable line
};

SailTrajectory PropagateSail(const SailModel& model, const SteeringLaw& steering, double t0,
                             const State6d& x0, double tf, const std::vector<StopEvent>& events,
                             const PropagatorOptions& options);

// Final state and the 6x6 state-transition matrix dx(tf)/dx(t0) for a state-independent
// steering law (variational equations with the exact Jacobian of SailDynamics).
struct StmResult {
  PropagationStatus status = PropagationStatus::kMaxSteps;
  State6d x_final;
  Eigen::Matrix<double, 6, 6> stm;
  // d x(tf) / d a0 (sensitivity to the characteristic acceleration), for continuation.
  State6d dx_da0;
  double t_final = 0;  // time actually reached [TU] (tf unless it failed)
  int accepted_steps = 0, rejected_steps = 0;
};
StmResult PropagateWithStm(const SailModel& model, const SteeringLaw& steering, double t0,
                           const State6d& x0, double tf, const PropagatorOptions& options);

}  // namespace sailtraj
