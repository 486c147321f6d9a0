#include "sailtraj/scenarios/polesitter/pole_sitter_design.h"

#include <chrono>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sailtraj/lib/continuation_step.h"

namespace sailtraj {
namespace {

// A bound counts as inactive when every node is this far inside it [AU] (1500 km; an active
// bound ends within 1e-7 AU of it, the interior point's distance).
constexpr double kInactiveMargin = 1e-5;
// The re-solve of a direct start's uncertified optimum (D161) gets this many iterations: it
// starts at an optimum (0.016 AU: certified after 12); at 0.014 AU it does not settle, and the
// first optimum stands.
constexpr int kRecertifyIterations = 30;

}  // namespace

bool PoleSitterDesignOptions::Validate(std::string* message) const {
  std::ostringstream os;
  if (const std::string e = problem.Validate(); !e.empty())
    os << e;
  else if (problem.warm_start != nullptr)
    os << "problem.warm_start must be null (the process makes its own starts)";
  else if (!(d_start > problem.d_min))
    os << "d_start " << d_start << " must be > d_min " << problem.d_min;
  else if (!(d_step > 0.0))
    os << "d_step " << d_step << " must be > 0";
  else if (warm_max_iterations < 1)
    os << "warm_max_iterations " << warm_max_iterations << " must be >= 1";
  else if (refine_max_iterations < 1)
    os << "refine_max_iterations " << refine_max_iterations << " must be >= 1";
  else if (!(warm_max_infeasibility_factor > 0.0))
    os << "warm_max_infeasibility_factor " << warm_max_infeasibility_factor << " must be > 0";
  else if (max_halvings < 0)
    os << "max_halvings " << max_halvings << " must be >= 0";
  else if (!(direct_max_infeasibility_factor > 0.0))
    os << "direct_max_infeasibility_factor " << direct_max_infeasibility_factor << " must be > 0";
  else if (!(refine_barrier > 0.0))
    os << "refine_barrier " << refine_barrier << " must be > 0";
  else if (!(warm_barrier > 0.0))
    os << "warm_barrier " << warm_barrier << " must be > 0";
  else if (!(d_cap > d_start))
    os << "d_cap " << d_cap << " must be > d_start " << d_start;
  else {
    int previous = problem.segments;
    for (int n : refine_segments) {
      if (n <= previous) {
        os << "refine_segments " << n << " must be > the previous mesh's " << previous;
        break;
      }
      previous = n;
    }
  }
  if (message) *message = os.str();
  return os.str().empty();
}

std::string PoleSitterDesignStep::ToString() const {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "beta0 %.3f d_max %s N=%d: %s, %d it, %.1f s | m_f %.3f kg, d %.6f..%.6f AU, T_max "
                "%.1f mN",
                beta0, d_max > 0 ? (std::to_string(d_max).substr(0, 6) + " AU").c_str() : "none",
                segments,
                converged ? (certified ? "converged (second-order certified)" : "converged")
                          : ("FAILED (" + termination + ")").c_str(),
                iterations, seconds, final_mass_kg, min_d, max_d, peak_thrust_mN);
  return buf;
}

PoleSitterDesign DesignPoleSitter(const PoleSitterDesignOptions& options,
                                  const std::function<void(const PoleSitterDesignStep&)>& on_step,
                                  const std::function<bool(const NlpIterate&)>& on_iteration) {
  if (std::string e; !options.Validate(&e))
    throw std::invalid_argument("PoleSitterDesignOptions: " + e);
  const auto start = std::chrono::steady_clock::now();
  PoleSitterDesign design;
  const double target = options.problem.d_max;  // 0 = none
  PoleSitterResult previous, failed;            // the last converged solve; the last failed one
  bool have_previous = false;
  // on_iteration returned false: the caller stopped the process (no retry, no further step).
  bool stopped = false;
  // One solve; false ends the process.
  auto solve = [&](double d_max, int segments, bool restrained = false, bool refining = false,
                   int cap = 0) {
    PoleSitterOptions o = options.problem;
    o.d_max = d_max;
    o.segments = segments;
    o.warm_start = have_previous ? &previous : nullptr;
    if (!have_previous && target > 0.0 && d_max >= target)
      o.max_infeasibility_factor = options.direct_max_infeasibility_factor;
    if (have_previous) {
      o.initial_barrier = options.warm_barrier;
      o.max_iterations = std::min(
          o.max_iterations, refining ? options.refine_max_iterations : options.warm_max_iterations);
      if (restrained) o.max_infeasibility_factor = options.warm_max_infeasibility_factor;
      if (cap > 0) o.max_iterations = std::min(o.max_iterations, cap);
      if (refining) {
        o.initial_barrier = options.refine_barrier;
        o.warm_multipliers = options.refine_multipliers;
      }
    }
    PoleSitterResult r = OptimizePoleSitter(o, on_iteration);
    PoleSitterDesignStep step;
    step.beta0 = o.beta0;
    step.d_max = d_max;
    step.segments = segments;
    step.converged = r.summary.converged;
    step.certified = r.summary.second_order_certified;
    step.iterations = r.summary.iterations;
    step.seconds = r.seconds;
    step.final_mass_kg = r.final_mass_kg;
    step.min_d = r.min_d;
    step.max_d = r.max_d;
    step.peak_thrust_mN = r.peak_thrust_mN;
    step.termination = r.summary.termination;
    design.steps.push_back(step);
    design.total_iterations += step.iterations;
    if (on_step) on_step(step);
    if (!step.converged) {
      stopped = r.summary.termination == "aborted";
      design.message = "step " + step.ToString();
      failed = std::move(r);
      return false;
    }
    previous = std::move(r);
    have_previous = true;
    return true;
  };
  auto finish = [&](bool converged) {
    design.status = converged ? Status::kOk : Status::kNotConverged;
    if (stopped) {
      // The last converged step's optimum is the design's last work: kept, marked partial.
      design.status = Status::kAborted;
      design.partial = have_previous;
      design.message = "stopped by the caller after " + std::to_string(design.steps.size() - 1) +
                       " converged steps" +
                       (have_previous ? " (the last one's optimum kept, partial)" : "");
      design.result = have_previous ? std::move(previous) : std::move(failed);
    } else {
      design.result = converged ? std::move(previous) : std::move(failed);
    }
    design.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::move(design);
  };

  const int n0 = options.problem.segments;
  // The continuation in d_max at the first mesh; a failed step is retried from the last
  // optimum with half the increment, up to max_halvings times in all.
  double bound = target > 0.0 ? std::min(target, options.d_start) : options.d_start;
  if (!solve(bound, n0)) return finish(false);
  // A direct start's optimum whose last step was regularised: solved once more at the same
  // bound from itself, as a continuation step of zero increment (D161). If that solve fails,
  // the first optimum stands (recorded as the step before it), not certified.
  if (options.recertify_direct && target > 0.0 && bound >= target &&
      !design.steps.back().certified &&
      !solve(bound, n0, /*restrained=*/false, /*refining=*/false, kRecertifyIterations)) {
    if (stopped) return finish(false);
    design.message.clear();
  }
  // The one step controller (lib/continuation_step.h): halving within the budget, no regrowth.
  ContinuationStep::Options rule;
  rule.max_halvings = options.max_halvings;
  rule.regrow = false;
  ContinuationStep control(options.d_step, rule);
  while (true) {
    if (target > 0.0 && bound >= target) break;
    // Inactive at every node: the bound's multipliers are zero, so this KKT point is the
    // unconstrained problem's too. The bound stays for the refinements: dropping it lets
    // IPOPT's first steps leave the region (inf_pr 1e2 from this very point, D85).
    if (target == 0.0 && previous.max_d < bound - kInactiveMargin) break;
    const double next =
        target > 0.0 ? std::min(target, bound + control.step()) : bound + control.step();
    if (target == 0.0 && next > options.d_cap + 1e-12) {
      design.message = "the distance bound is still active at d_cap " +
                       std::to_string(options.d_cap) + " AU (max d " +
                       std::to_string(previous.max_d) + " AU)";
      failed = previous;  // converged, but for a bound that is still active
      failed.summary.converged = false;
      failed.summary.termination = "distance bound active at d_cap";
      return finish(false);
    }
    if (solve(next, n0) || (!stopped && solve(next, n0, /*restrained=*/true))) {
      bound = next;
      control.OnSuccess(0);
    } else if (stopped || !control.OnFailure()) {
      return finish(false);
    }
  }
  for (int n : options.refine_segments)
    if (!solve(bound, n, /*restrained=*/false, /*refining=*/true)) return finish(false);
  return finish(true);
}

}  // namespace sailtraj
