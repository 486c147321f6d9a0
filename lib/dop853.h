// Adaptive Dormand-Prince 8(5,3) integration (Hairer, Norsett & Wanner, "Solving ODEs I",
// DOP853) of a generic N-dimensional dx/dt = f(t, x) with its 7th-order dense output, forward
// or backward in time, with event location on the dense output (docs/DECISIONS.md D11). The
// sail CR3BP's propagation on top of it is lib/propagator.h.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace sailtraj {

struct PropagatorOptions {
  double rtol = 1e-12;        // relative tolerance per component (> 0)
  double atol = 1e-12;        // absolute tolerance per component (> 0)
  double initial_step = 0.0;  // |h0| [TU]; 0 = automatic (Hairer's estimate)
  double max_step = std::numeric_limits<double>::infinity();  // |h| <= max_step [TU]
  int max_steps = 10'000'000;      // accepted + rejected steps before giving up
  double event_tolerance = 1e-12;  // event time located to this [TU]
  bool record_steps = true;        // keep every accepted step in the result
  // Returns an empty string when valid, else a message naming the field and its value.
  std::string Validate() const;
};

enum class PropagationStatus {
  kReachedFinalTime,
  kEvent,  // a terminal event fired; see event_index
  kMaxSteps,
  kStepTooSmall,
  kNonFinite,  // the right-hand side produced NaN/inf
};
std::string ToString(PropagationStatus s);

// A scalar event function g(t, x) whose sign change (any direction) stops the propagation.
struct EventFunction {
  std::string name;
  std::function<double(double t, const Eigen::VectorXd& x)> g;
};

// Dense output of one accepted step: evaluate the state anywhere in [t_begin, t_end]
// (either order for backward steps).
class DenseStep {
 public:
  double t_begin = 0, t_end = 0;
  Eigen::VectorXd Evaluate(double t) const;
  Eigen::MatrixXd coefficients;  // internal: DOP853 dense-output coefficients (n x 8)
  // internal: signed length of the step the coefficients were built for [TU]; it differs
  // from t_end - t_begin when an event truncated the step. 0 means t_end - t_begin.
  double h = 0;
};

struct GenericResult {
  PropagationStatus status = PropagationStatus::kMaxSteps;
  int event_index = -1;            // which event fired, else -1
  std::vector<double> t;           // accepted step ends (t[0] = t0); last = final time
  std::vector<Eigen::VectorXd> x;  // states at t
  std::vector<DenseStep> dense;    // dense.size() == t.size() - 1 when recorded
  double t_final = 0;
  Eigen::VectorXd x_final;
  int accepted_steps = 0, rejected_steps = 0, rhs_evaluations = 0;
};

using Rhs = std::function<void(double t, const Eigen::VectorXd& x, Eigen::VectorXd* dxdt)>;

// Integrates dx/dt = f(t, x) from t0 to tf (tf < t0 integrates backward).
GenericResult IntegrateDop853(const Rhs& f, double t0, const Eigen::VectorXd& x0, double tf,
                              const std::vector<EventFunction>& events,
                              const PropagatorOptions& options);

}  // namespace sailtraj
