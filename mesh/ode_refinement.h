// Mesh refinement inside the optimisation (issue 34, docs/DECISIONS.md D123) for problems on
// OdeCollocation (mesh/ode_collocation.h): solve, check every segment, bisect the ones that
// fail, move the optimum to the new mesh and solve again from it, until
//   - every segment re-propagates: DOP853 (rtol 1e-12) from node i with the collocated control
//     reaches node i+1 within state_tolerance, and
//   - no segment longer than min_switch_fraction of the span holds a control switch: a bounded
//     control changing across it by more than switch_jump of its range (a bang-off-bang
//     switch, which the linear control cannot follow inside a segment), and
//   - the objective changed by at most objective_tolerance (relative) from the previous mesh.
// What is returned is the NLP's own optimum on the final mesh; a mesh whose solve does not
// converge ends the refinement with status kNotConverged and the last converged mesh's optimum
// marked partial (never as a solution).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/mesh/ode_collocation.h"
#include "sailtraj/solver/nlp_solver.h"

namespace sailtraj {

// An optimal-control problem the refiner can rebuild on any mesh.
struct OdeProblem {
  // The transcription on the node fractions sigma_0 = 0 < ... < sigma_N = 1.
  std::function<OdeCollocationSpec(const std::vector<double>& node_fractions)> spec;
  // The objective on a transcription (which outlives it).
  std::function<std::unique_ptr<NlpObjective>(const OdeCollocation&)> objective;
  // Bounds on a transcription; empty members as NlpBounds allows.
  std::function<NlpBounds(const OdeCollocation&)> bounds;
};

struct OdeRefinementOptions {
  double state_tolerance = 1e-9;      // re-propagation mismatch per segment [state units]
  double objective_tolerance = 1e-7;  // relative change between two meshes [-]
  double min_switch_fraction = 1e-6;  // a switch segment is bisected down to this [-]
  double switch_jump = 0.25;          // a switch: a change of this fraction of the range
  int max_meshes = 30;                // solves in all
  int max_segments = 4000;
  NlpOptions nlp;              // the first mesh's solve
  double warm_barrier = 1e-6;  // IPOPT's mu_init on the later meshes (warm starts)
  // The later meshes start from the previous optimum's multipliers too (TransferMultipliers,
  // mesh/ode_multipliers.h; IPOPT's warm start, D160), not only its primal point.
  bool carry_multipliers = false;
  // Empty when valid, else a message naming the field and its value.
  std::string Validate() const;
};

// One solved mesh.
struct OdeMeshRecord {
  int segments = 0;
  int iterations = 0;
  bool converged = false;
  double objective = 0;     // the NLP's objective at its optimum
  double max_error = 0;     // the worst segment's re-propagation mismatch
  int error_segments = 0;   // segments above state_tolerance
  int switch_segments = 0;  // switch segments still longer than min_switch_fraction
  double seconds = 0;
};

// status kOk (every criterion met), kNotConverged (a solve failed, or max_meshes /
// max_segments reached first: message says which), kInvalidInput (options).
struct OdeRefinementResult : Outcome {
  std::shared_ptr<const OdeCollocation> collocation;  // the last converged mesh
  Eigen::VectorXd x;                                  // its optimum
  NlpSummary nlp;                                     // its solve
  NlpMultipliers multipliers;                         // its multipliers at x
  std::vector<OdeMeshRecord> meshes;                  // every solve, in order
  bool partial = false;  // not ok, and x is the last converged mesh's optimum
};

// The re-propagation mismatch of every segment of (oc, X): DOP853 from x_i with the collocated
// control, compared with x_i+1 (max over the components).
std::vector<double> SegmentErrors(const OdeCollocation& oc, const Eigen::VectorXd& X);
// DOP853 (rtol 1e-12) over segment `segment` of (oc, X) from x0 with the collocated control;
// false if the integration fails.
bool PropagateSegment(const OdeCollocation& oc, const Eigen::VectorXd& X, int segment,
                      const Eigen::VectorXd& x0, Eigen::VectorXd* x1);
// The whole trajectory from x_0, segment after segment without resetting to the nodes: the
// state it reaches at tf; false if a segment fails.
bool PropagateTrajectory(const OdeCollocation& oc, const Eigen::VectorXd& X, Eigen::VectorXd* end);

// initial_fractions: the first mesh; guess: the decision vector on it.
OdeRefinementResult SolveWithMeshRefinement(
    const OdeProblem& problem, const std::vector<double>& initial_fractions,
    const std::function<Eigen::VectorXd(const OdeCollocation&)>& guess,
    const OdeRefinementOptions& options,
    const std::function<void(const OdeMeshRecord&)>& on_mesh = {});

}  // namespace sailtraj
