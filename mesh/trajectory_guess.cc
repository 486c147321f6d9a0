#include "sailtraj/mesh/trajectory_guess.h"

#include <algorithm>
#include <stdexcept>

namespace sailtraj {

std::function<State6d(double)> DenseStateFunction(const SailTrajectory& trajectory) {
  if (trajectory.dense.empty())
    throw std::invalid_argument(
        "DenseStateFunction: the trajectory has no dense output "
        "(propagate with record_steps = true)");
  // Steps sorted by their lower end so that backward propagations work the same way.
  struct Step {
    double lo, hi;
    DenseStep dense;
  };
  auto steps = std::make_shared<std::vector<Step>>();
  for (const DenseStep& d : trajectory.dense)
    steps->push_back({std::min(d.t_begin, d.t_end), std::max(d.t_begin, d.t_end), d});
  std::sort(steps->begin(), steps->end(), [](const Step& a, const Step& b) { return a.lo < b.lo; });
  return [steps](double t) -> State6d {
    auto it = std::upper_bound(steps->begin(), steps->end(), t,
                               [](double v, const Step& s) { return v < s.lo; });
    if (it != steps->begin()) --it;
    return it->dense.Evaluate(t).head<6>();
  };
}

std::function<Vec3d(double)> SteeringControlFunction(const SailModel& model,
                                                     std::shared_ptr<const SteeringLaw> steering,
                                                     std::function<State6d(double)> state) {
  return [model, steering, state](double t) -> Vec3d {
    return steering->NormalSsf(model, t, state(t));
  };
}

}  // namespace sailtraj
