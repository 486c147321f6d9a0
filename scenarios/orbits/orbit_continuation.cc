#include "sailtraj/scenarios/orbits/orbit_continuation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "sailtraj/lib/continuation_step.h"

namespace sailtraj {
namespace {

// Largest component change between the shooting nodes of two orbits on the same grid.
double NodeChange(const PeriodicOrbit& a, const PeriodicOrbit& b) {
  double m = 0.0;
  const size_t n = std::min(a.nodes.size(), b.nodes.size());
  for (size_t k = 0; k < n; ++k)
    m = std::max(m, (a.nodes[k] - b.nodes[k]).lpNorm<Eigen::Infinity>());
  return m;
}

// The secant through the last two members (lib/continuation_step.h), for nodes and period,
// evaluated at the parameter value `next`.
PeriodicOrbit Extrapolate(const PeriodicOrbit& prev, double prev_value, const PeriodicOrbit& cur,
                          double value, double next) {
  PeriodicOrbit p = cur;
  for (size_t k = 0; k < p.nodes.size(); ++k)
    p.nodes[k] = SecantExtrapolate<State6d>(prev.nodes[k], prev_value, cur.nodes[k], value, next);
  if (cur.problem.free_period)
    p.problem.period =
        SecantExtrapolate(prev.problem.period, prev_value, cur.problem.period, value, next);
  // Keep the tip on the symmetry plane exactly.
  p.nodes[0](1) = 0.0;
  p.nodes[0](3) = 0.0;
  p.nodes[0](5) = 0.0;
  return p;
}

void RefreshNodeTimes(PeriodicOrbit* o) {
  const int n = static_cast<int>(o->nodes.size());
  o->node_times.resize(n);
  for (int k = 0; k < n; ++k) o->node_times[k] = k * o->problem.period / (2.0 * n);
}

}  // namespace

std::string ToString(ContinuationParameter p) {
  switch (p) {
    case ContinuationParameter::kA0:
      return "a0";
    case ContinuationParameter::kOmegaSun:
      return "omega-s";
    case ContinuationParameter::kCone:
      return "cone";
    case ContinuationParameter::kTipHeight:
      return "z0";
  }
  return "unknown";
}

bool FromString(std::string_view text, ContinuationParameter* p) {
  for (ContinuationParameter c :
       {ContinuationParameter::kA0, ContinuationParameter::kOmegaSun, ContinuationParameter::kCone,
        ContinuationParameter::kTipHeight}) {
    if (text == ToString(c)) {
      *p = c;
      return true;
    }
  }
  return false;
}

std::string ToString(ContinuationStatus s) {
  switch (s) {
    case ContinuationStatus::kReachedTarget:
      return "reached-target";
    case ContinuationStatus::kStepTooSmall:
      return "step-too-small";
    case ContinuationStatus::kStartFailed:
      return "start-failed";
    case ContinuationStatus::kMaxAttempts:
      return "max-attempts";
    case ContinuationStatus::kInvalidInput:
      return "invalid-input";
  }
  return "unknown";
}

bool ContinuationOptions::Validate(std::string* message) const {
  std::ostringstream os;
  if (!(initial_step > 0.0 && std::isfinite(initial_step)))
    os << "initial_step = " << initial_step << " must be finite and > 0";
  else if (!(max_step >= initial_step && std::isfinite(max_step)))
    os << "max_step = " << max_step << " must be finite and >= initial_step = " << initial_step;
  else if (!(min_step > 0.0 && min_step <= initial_step))
    os << "min_step = " << min_step << " must lie in (0, initial_step = " << initial_step << "]";
  else if (!(shrink > 0.0 && shrink < 1.0))
    os << "shrink = " << shrink << " must lie in (0, 1)";
  else if (!(grow >= 1.0 && std::isfinite(grow)))
    os << "grow = " << grow << " must be finite and >= 1";
  else if (!(max_node_change > 0.0))
    os << "max_node_change = " << max_node_change << " must be > 0";
  else if (!(max_period_change > 0.0))
    os << "max_period_change = " << max_period_change << " must be > 0";
  else if (max_attempts < 1)
    os << "max_attempts = " << max_attempts << " must be >= 1";
  if (message) *message = os.str();
  return os.str().empty();
}

std::string ContinuationResult::BriefReport() const {
  std::ostringstream os;
  os << ToString(status) << ": " << members.size() << " members, " << accepted_steps
     << " accepted / " << rejected_steps << " rejected steps, " << total_iterations
     << " Gauss-Newton iterations";
  if (!parameters.empty())
    os << ", parameter " << parameters.front() << " -> " << parameters.back();
  if (!ok()) os << " (" << message << ")";
  return os.str();
}

double GetParameter(const PeriodicOrbit& orbit, ContinuationParameter p) {
  switch (p) {
    case ContinuationParameter::kA0:
      return orbit.problem.model.a0;
    case ContinuationParameter::kOmegaSun:
      return orbit.problem.model.omega_s;
    case ContinuationParameter::kCone:
      return orbit.problem.cone;
    case ContinuationParameter::kTipHeight:
      return orbit.nodes.front()(2);
  }
  return 0.0;
}

void SetParameter(ContinuationParameter p, double value, PeriodicOrbit* orbit) {
  switch (p) {
    case ContinuationParameter::kA0:
      orbit->problem.model.a0 = value;
      break;
    case ContinuationParameter::kOmegaSun: {
      const double cycles =
          orbit->problem.model.omega_s * orbit->problem.period / (2.0 * std::numbers::pi);
      orbit->problem.model.omega_s = value;
      orbit->problem.period = std::round(cycles) * 2.0 * std::numbers::pi / value;
      RefreshNodeTimes(orbit);
      break;
    }
    case ContinuationParameter::kCone:
      orbit->problem.cone = value;
      break;
    case ContinuationParameter::kTipHeight:
      orbit->nodes.front()(2) = value;
      break;
  }
}

namespace {

ContinuationResult Continue(const PeriodicOrbit& start, ContinuationParameter parameter,
                            double target, const ContinuationOptions& options,
                            const ShootingOptions& shooting, const ContinuationCallback& callback) {
  ContinuationResult res;
  std::string err;
  options.Validate(&err);
  if (err.empty()) shooting.Validate(&err);
  if (err.empty() && !std::isfinite(target)) err = "target is not finite";
  if (err.empty() && parameter == ContinuationParameter::kTipHeight && !start.problem.free_period)
    err = "z0 continuation needs a free-period problem (a0 = 0)";
  if (err.empty() && parameter != ContinuationParameter::kTipHeight && start.problem.free_period)
    err = "continuation in " + ToString(parameter) + " needs a fixed-period problem";
  if (!err.empty()) {
    res.status = ContinuationStatus::kInvalidInput;
    res.message = err;
    return res;
  }

  PeriodicOrbit current = start;
  const CorrectionSummary c0 = CorrectSymmetricOrbit(shooting, &current);
  if (!c0.converged()) {
    res.status = ContinuationStatus::kStartFailed;
    res.message = "the start orbit did not converge: " + c0.message;
    return res;
  }
  res.members.push_back(current);
  res.parameters.push_back(GetParameter(current, parameter));
  res.iterations.push_back(c0.iterations);
  res.total_iterations += c0.iterations;

  double value = GetParameter(current, parameter);
  const double direction = target >= value ? 1.0 : -1.0;
  // The orbit families' rule of the one step controller (lib/continuation_step.h).
  ContinuationStep::Options rule;
  rule.from_taken_step = true;
  rule.shrink = options.shrink;
  rule.grow = options.grow;
  rule.fast_iterations = options.fast_iterations;
  rule.min_step = options.min_step;
  rule.max_step = options.max_step;
  ContinuationStep control(options.initial_step, rule);
  double last_step = 0.0;  // last accepted step, for the secant predictor
  double previous_value = value;
  int attempts = 0;
  const double eps = 1e-14 * std::max(1.0, std::abs(target));
  while (std::abs(target - value) > eps) {
    if (attempts >= options.max_attempts) {
      res.status = ContinuationStatus::kMaxAttempts;
      std::ostringstream os;
      os << "gave up after " << attempts << " attempts at " << ToString(parameter) << " = "
         << value;
      res.message = os.str();
      return res;
    }
    ++attempts;
    const double h = direction * std::min(control.step(), std::abs(target - value));
    const double next = (std::abs(target - value) <= std::abs(h) + eps) ? target : value + h;
    ContinuationAttempt at;
    at.parameter = next;
    at.step = next - value;

    PeriodicOrbit trial = current;
    if (options.secant_predictor && res.members.size() >= 2 && last_step != 0.0)
      trial =
          Extrapolate(res.members[res.members.size() - 2], previous_value, current, value, next);
    SetParameter(parameter, next, &trial);
    RefreshNodeTimes(&trial);

    const CorrectionSummary c = CorrectSymmetricOrbit(shooting, &trial);
    at.iterations = c.iterations;
    at.residual = c.final_residual;
    bool accept = c.converged();
    if (!accept) {
      at.note = c.message;
    } else {
      at.node_change = NodeChange(trial, current);
      if (at.node_change > options.max_node_change) {
        accept = false;
        std::ostringstream os;
        os << "shooting nodes moved by " << at.node_change << " > max_node_change "
           << options.max_node_change << " (possible jump to another family)";
        at.note = os.str();
      } else if (trial.problem.free_period &&
                 std::abs(trial.problem.period - current.problem.period) >
                     options.max_period_change * current.problem.period) {
        accept = false;
        std::ostringstream os;
        os << "period changed from " << current.problem.period << " to " << trial.problem.period
           << " (relative change > max_period_change " << options.max_period_change << ")";
        at.note = os.str();
      }
    }
    at.accepted = accept;
    res.attempts.push_back(at);
    if (callback) callback(at);
    if (c.iterations > 0) res.total_iterations += c.iterations;
    if (!accept) {
      ++res.rejected_steps;
      if (!control.OnFailureOfTaken(at.step)) {
        res.status = ContinuationStatus::kStepTooSmall;
        std::ostringstream os;
        os.precision(10);
        os << "cannot continue " << ToString(parameter) << " from " << value << " towards "
           << target << ": a step of " << std::abs(at.step) << " failed (" << at.note
           << ") and a smaller one would be below min_step " << options.min_step;
        res.message = os.str();
        return res;
      }
      continue;
    }
    ++res.accepted_steps;
    last_step = at.step;
    previous_value = value;
    value = next;
    current = trial;
    res.members.push_back(current);
    res.parameters.push_back(value);
    res.iterations.push_back(c.iterations);
    control.OnSuccessOfTaken(at.step, c.iterations);
  }
  res.status = ContinuationStatus::kReachedTarget;
  res.message = "reached " + ToString(parameter) + " target";
  return res;
}

}  // namespace

ContinuationResult ContinueOrbit(const PeriodicOrbit& start, ContinuationParameter parameter,
                                 double target, const ContinuationOptions& options,
                                 const ShootingOptions& shooting,
                                 const ContinuationCallback& callback) {
  const auto t0 = std::chrono::steady_clock::now();
  ContinuationResult res = Continue(start, parameter, target, options, shooting, callback);
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace sailtraj
