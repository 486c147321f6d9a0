#include "sailtraj/mesh/ode_refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "sailtraj/lib/dop853.h"
#include "sailtraj/mesh/ode_multipliers.h"

namespace sailtraj {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

// The largest change of a bounded control across segment i, as a fraction of its range
// (hi - lo); controls without both bounds do not count.
double ControlJump(const OdeCollocation& oc, const Eigen::VectorXd& X, const NlpBounds& bounds,
                   int i) {
  double jump = 0.0;
  if (!bounds.x_lower.size() || !bounds.x_upper.size()) return jump;
  for (int k = 0; k < oc.NumControls(); ++k) {
    const int a = oc.ControlIndex(i) + k, b = oc.ControlIndex(i + 1) + k;
    const double range = bounds.x_upper[a] - bounds.x_lower[a];
    if (std::isfinite(range) && range > 0) jump = std::max(jump, std::abs(X[b] - X[a]) / range);
  }
  return jump;
}

}  // namespace

std::string OdeRefinementOptions::Validate() const {
  auto bad = [](const char* field, double v, const char* rule) {
    return std::string("OdeRefinementOptions: ") + field + " " + Num(v) + " " + rule;
  };
  if (!(state_tolerance > 0)) return bad("state_tolerance", state_tolerance, "must be > 0");
  if (!(objective_tolerance > 0))
    return bad("objective_tolerance", objective_tolerance, "must be > 0");
  if (!(min_switch_fraction > 0 && min_switch_fraction < 1))
    return bad("min_switch_fraction", min_switch_fraction, "must be in (0, 1)");
  if (!(switch_jump > 0 && switch_jump <= 1))
    return bad("switch_jump", switch_jump, "must be in (0, 1]");
  if (max_meshes < 1) return bad("max_meshes", max_meshes, "must be >= 1");
  if (max_segments < 1) return bad("max_segments", max_segments, "must be >= 1");
  if (!(warm_barrier > 0)) return bad("warm_barrier", warm_barrier, "must be > 0");
  return nlp.Validate();
}

bool PropagateSegment(const OdeCollocation& oc, const Eigen::VectorXd& X, int segment,
                      const Eigen::VectorXd& x0, Eigen::VectorXd* x1) {
  const int n = oc.NumStates(), m = oc.NumControls();
  const std::vector<double> t = oc.NodeTimes(X);
  std::vector<Complex> xc(n), uc(m), fc(n);
  // The collocated control of this segment: linear between its nodes.
  const Eigen::VectorXd u0 = oc.control(X, segment), u1 = oc.control(X, segment + 1);
  const double ta = t[segment], span = t[segment + 1] - t[segment];
  const Rhs f = [&](double time, const Eigen::VectorXd& x, Eigen::VectorXd* dx) {
    const double tau = (time - ta) / span;
    for (int r = 0; r < n; ++r) xc[r] = x[r];
    for (int k = 0; k < m; ++k) uc[k] = (1.0 - tau) * u0[k] + tau * u1[k];
    oc.spec().dynamics(Complex(time), xc.data(), m > 0 ? uc.data() : nullptr, fc.data());
    dx->resize(n);
    for (int r = 0; r < n; ++r) (*dx)[r] = fc[r].real();
  };
  PropagatorOptions po;
  po.record_steps = false;
  const GenericResult r = IntegrateDop853(f, ta, x0, t[segment + 1], {}, po);
  if (r.status != PropagationStatus::kReachedFinalTime) return false;
  *x1 = r.x_final;
  return true;
}

std::vector<double> SegmentErrors(const OdeCollocation& oc, const Eigen::VectorXd& X) {
  std::vector<double> errors(oc.NumSegments(), 0.0);
  Eigen::VectorXd end;
  for (int i = 0; i < oc.NumSegments(); ++i)
    errors[i] = PropagateSegment(oc, X, i, oc.state(X, i), &end)
                    ? (end - oc.state(X, i + 1)).cwiseAbs().maxCoeff()
                    : INFINITY;
  return errors;
}

bool PropagateTrajectory(const OdeCollocation& oc, const Eigen::VectorXd& X, Eigen::VectorXd* end) {
  Eigen::VectorXd x = oc.state(X, 0);
  for (int i = 0; i < oc.NumSegments(); ++i)
    if (!PropagateSegment(oc, X, i, x, &x)) return false;
  *end = x;
  return true;
}

OdeRefinementResult SolveWithMeshRefinement(
    const OdeProblem& problem, const std::vector<double>& initial_fractions,
    const std::function<Eigen::VectorXd(const OdeCollocation&)>& guess,
    const OdeRefinementOptions& options, const std::function<void(const OdeMeshRecord&)>& on_mesh) {
  const auto start = Clock::now();
  OdeRefinementResult result;
  auto finish = [&](Status status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    result.partial = status != Status::kOk && result.collocation != nullptr;
    result.wall_s = Seconds(start);
    return result;
  };
  if (const std::string why = options.Validate(); !why.empty())
    return finish(Status::kInvalidInput, why);
  if (!problem.spec || !problem.objective || !problem.bounds || !guess)
    return finish(Status::kInvalidInput,
                  "OdeProblem: spec, objective, bounds and the guess must all be set");

  std::vector<double> fractions = initial_fractions;
  std::shared_ptr<const OdeCollocation> previous;  // the last converged mesh and its optimum
  Eigen::VectorXd previous_x;
  NlpMultipliers previous_multipliers;
  double previous_objective = NAN;
  for (int mesh = 0; mesh < options.max_meshes; ++mesh) {
    const auto t_mesh = Clock::now();
    OdeCollocationSpec spec = problem.spec(fractions);
    spec.node_fractions = fractions;
    spec.num_segments = 0;
    if (previous) {  // the free times' guesses: the last optimum's
      spec.t0 = previous->t0(previous_x);
      spec.tf = previous->tf(previous_x);
    }
    std::shared_ptr<const OdeCollocation> oc;
    try {
      oc = std::make_shared<const OdeCollocation>(std::move(spec));
    } catch (const std::exception& e) {
      return finish(Status::kInvalidInput, e.what());
    }
    Eigen::VectorXd X =
        previous ? oc->InitialGuess([&](double t) { return previous->StateAt(previous_x, t); },
                                    [&](double t) { return previous->ControlAt(previous_x, t); })
                 : guess(*oc);
    const std::unique_ptr<NlpObjective> objective = problem.objective(*oc);
    const NlpBounds bounds = problem.bounds(*oc);
    NlpOptions nlp = options.nlp;
    if (previous) nlp.initial_barrier = options.warm_barrier;
    NlpMultipliers multipliers;
    if (previous && options.carry_multipliers)
      multipliers = TransferMultipliers(*previous, previous_multipliers, *oc);
    const NlpSummary summary = SolveNlp(*oc, *objective, bounds, nlp, &X, &multipliers);

    OdeMeshRecord record;
    record.segments = oc->NumSegments();
    record.iterations = summary.iterations;
    record.converged = summary.converged;
    record.objective = summary.objective;
    if (!summary.converged) {
      record.seconds = Seconds(t_mesh);
      result.meshes.push_back(record);
      if (on_mesh) on_mesh(record);
      return finish(
          summary.termination == "aborted" ? Status::kAborted : Status::kNotConverged,
          "the NLP on " + std::to_string(oc->NumSegments()) + " segments did not converge (" +
              summary.termination + ")" +
              (result.collocation ? "; the last converged mesh's optimum is kept, partial" : ""));
    }
    // Which segments fail: re-propagation, or a control switch in a long segment.
    const std::vector<double> errors = SegmentErrors(*oc, X);
    const std::vector<double> t = oc->NodeTimes(X);
    const double span = t.back() - t.front();
    std::vector<char> flag(oc->NumSegments(), 0);
    for (int i = 0; i < oc->NumSegments(); ++i) {
      record.max_error = std::max(record.max_error, errors[i]);
      if (!(errors[i] <= options.state_tolerance)) {
        flag[i] = 1;
        ++record.error_segments;
      }
      if (ControlJump(*oc, X, bounds, i) > options.switch_jump &&
          t[i + 1] - t[i] > options.min_switch_fraction * span) {
        flag[i] = 1;
        ++record.switch_segments;
      }
    }
    const bool objective_settled =
        previous && std::abs(summary.objective - previous_objective) <=
                        options.objective_tolerance * std::max(1.0, std::abs(summary.objective));
    record.seconds = Seconds(t_mesh);
    result.meshes.push_back(record);
    if (on_mesh) on_mesh(record);
    result.collocation = oc;
    result.x = X;
    result.nlp = summary;
    result.multipliers = multipliers;
    const bool none_flagged = std::none_of(flag.begin(), flag.end(), [](char f) { return f; });
    if (none_flagged && objective_settled)
      return finish(Status::kOk, "converged on " + std::to_string(oc->NumSegments()) +
                                     " segments after " + std::to_string(mesh + 1) +
                                     " meshes: worst segment mismatch " + Num(record.max_error) +
                                     ", objective change " +
                                     Num(std::abs(summary.objective - previous_objective)));
    // Nothing flagged but no previous mesh to compare with (or the objective still moved):
    // bisect every segment, so that the next mesh confirms the objective.
    if (none_flagged) std::fill(flag.begin(), flag.end(), 1);
    std::vector<double> next;
    const std::vector<double>& sigma = oc->node_fractions();
    for (int i = 0; i < oc->NumSegments(); ++i) {
      next.push_back(sigma[i]);
      if (flag[i]) next.push_back(0.5 * (sigma[i] + sigma[i + 1]));
    }
    next.push_back(1.0);
    if (static_cast<int>(next.size()) - 1 > options.max_segments)
      return finish(Status::kNotConverged,
                    "max_segments " + std::to_string(options.max_segments) +
                        " reached before every segment met the tolerances; the last optimum "
                        "is kept, partial");
    previous = oc;
    previous_x = X;
    previous_multipliers = multipliers;
    previous_objective = summary.objective;
    fractions = std::move(next);
  }
  return finish(Status::kNotConverged,
                "max_meshes " + std::to_string(options.max_meshes) +
                    " solved before every segment met the tolerances; the last optimum is kept, "
                    "partial");
}

}  // namespace sailtraj
