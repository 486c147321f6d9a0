// The pole-sitter design process: the optimum of scenarios/polesitter/pole_sitter_optimizer.h
// for a target d_max (or none) reached by continuation in d_max, then refined on finer meshes.
//
// From the inverse method's flat orbit only the nearly flat problem converges (D84): the flat
// orbit at d_start = 0.012 AU is feasible and close to that optimum. Each later step raises
// d_max by d_step and starts from the previous optimum, which is feasible for the looser bound;
// a step that fails is retried with a tighter limit on IPOPT's infeasibility, then with half
// the increment.
// Without a target (d_max = 0) the steps go on until the bound is no longer active (the
// optimum's max d more than 1e-5 AU below it at every node): with zero multipliers on it, that
// optimum is the unconstrained problem's KKT point too, and the bound stays in place (D85). Each
// mesh of `refine_segments` then starts from the previous one's optimum at the same bound.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_optimizer.h"

namespace sailtraj {

struct PoleSitterDesignOptions {
  // The problem: beta0, d_max (the target; 0 = none), isp, m0, d_min, the first mesh
  // (segments) and the solver's settings. warm_start must be null.
  PoleSitterOptions problem;
  double d_start = 0.012;  // the first bound, with the flat guess at it [AU]
  double d_step = 0.002;   // the bound's increment between steps [AU]
  double d_cap = 0.05;     // without a target: fail if the bound is still active here [AU]
  std::vector<int> refine_segments;  // finer meshes after the continuation, increasing
  // IPOPT's mu_init for the warm-started solves (the first uses problem.initial_barrier): a
  // start that is an optimum of a nearby problem wants a small barrier (D85).
  double warm_barrier = 1e-4;
  // The warm-started solves converge in 7-30 iterations (D85); one that has not by this many
  // is counted as failed, and a failed continuation step is retried from the last optimum
  // with half the increment, up to max_halvings times in all.
  int warm_max_iterations = 100;
  // The same cap for the refinements (refine_segments): a mesh three times finer needs more
  // (120 segments from the 60-segment optimum: 119 iterations, 13.9 s with the exact Hessian,
  // D122).
  int refine_max_iterations = 300;
  // The refinements' warm start: the previous optimum's multipliers moved to the new mesh
  // (true) or the primal point only (false; before D160), and IPOPT's mu_init there. The
  // monotone barrier's first subproblem at mu_init is solved before mu falls: at 1e-4 its
  // optimum is 6-14 kg below the optimum (Table 2's 0.018 AU row on 120 and 240 segments went
  // to 890-898 kg first, and 240 segments did not come back in 300 iterations, D160).
  bool refine_multipliers = true;
  double refine_barrier = 1e-8;
  // A failed continuation step is first retried from the same start with IPOPT's
  // theta_max_fact at this value (problem.max_infeasibility_factor otherwise): from a
  // feasible start, IPOPT's 1e4 can let the steps leave the feasible region for good (inf_pr
  // 5e3 at Isp 3000 s, beta0 = 0.05, d_max 0.018 -> 0.020), while 1e-2 on every step makes
  // some converge 3-4x slower (D85). Then the increment is halved.
  double warm_max_infeasibility_factor = 1e-2;
  // IPOPT's theta_max_fact for a first solve at the target bound (d_start >= d_max > 0: the
  // flat inverse-method orbit solved directly, no continuation); a continuation's first solve
  // (at d_start < the target, or without a target) and the later ones use
  // problem.max_infeasibility_factor. With IPOPT's 1e4 the flat start at d_max = 0.018 AU
  // wanders to d = 0.003 AU and 1.2 N and does not come back (500 iterations, 722 kg); with
  // 1e-2 every Table 2 row converges from it. On every first solve 1e-2 would change the
  // continuations' paths (Isp 3000 s, beta0 = 0: the 0.012 AU start stalls at inf_pr 5e-4;
  // beta0 = 0.1: 18 solves instead of 10), so it is the direct start's only (D161).
  double direct_max_infeasibility_factor = 1e-2;
  // A direct start's converged but uncertified optimum is solved again from itself at the same
  // bound (a warm step at warm_barrier, at most 30 iterations), so that its last step is a warm
  // step's; if that does not converge the first optimum stands, not certified (D161).
  bool recertify_direct = true;
  int max_halvings = 3;
  // True when valid; else false, and *message (when given) names the field and its value.
  bool Validate(std::string* message) const;
  // The same as a string ("" when valid), for the callers outside this file.
  std::string Validate() const {
    std::string m;
    Validate(&m);
    return m;
  }
};

// One solve of the process.
struct PoleSitterDesignStep {
  double beta0 = 0;
  double d_max = 0;  // the bound of this solve [AU]; 0 = none
  int segments = 0;
  bool converged = false;
  bool certified = false;  // NlpSummary::second_order_certified
  int iterations = 0;
  double seconds = 0;  // [s]
  double final_mass_kg = 0, min_d = 0, max_d = 0, peak_thrust_mN = 0;
  std::string termination;
  std::string ToString() const;  // one line
};

// The shared result shape (lib/outcome.h): status kOk when every step converged (`result` is
// then the optimum), kAborted when on_iteration stopped it, else kNotConverged; message: why
// not, else empty; wall_s: the process.
struct PoleSitterDesign : Outcome {
  std::vector<PoleSitterDesignStep> steps;
  // The optimum when converged, else the failed solve's last iterate; when the caller stopped
  // the process (on_iteration false: status kAborted) after a converged step, that step's
  // optimum (partial).
  PoleSitterResult result;
  bool partial = false;
  int total_iterations = 0;
};

// Runs the process; `on_step` sees each finished solve (progress), `on_iteration` every IPOPT
// iteration (returning false stops the solve, which then has not converged). Throws
// std::invalid_argument for invalid options; a solve that does not converge ends the process
// with ok() false and the message naming the step.
PoleSitterDesign DesignPoleSitter(
    const PoleSitterDesignOptions& options,
    const std::function<void(const PoleSitterDesignStep&)>& on_step = {},
    const std::function<bool(const NlpIterate&)>& on_iteration = {});

}  // namespace sailtraj
