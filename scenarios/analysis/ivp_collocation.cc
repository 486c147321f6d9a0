#include "sailtraj/scenarios/analysis/ivp_collocation.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/lib/validation.h"
#include "sailtraj/mesh/mesh_refiner.h"
#include "sailtraj/mesh/trajectory_guess.h"

namespace sailtraj {

bool IvpCollocationOptions::Validate(std::string* message) const {
  std::ostringstream os;
  os.precision(17);
  if (!x0.allFinite())
    os << "x0 is not finite";
  else if (!std::isfinite(t0))
    os << "t0 = " << t0 << " is not finite";
  else if (!std::isfinite(tf) || !(tf > t0))
    os << "tf = " << tf << " must be finite and greater than t0 = " << t0;
  else if (!(model.a0 >= 0) || !std::isfinite(model.a0))
    os << "model.a0 = " << model.a0 << " must be finite and >= 0";
  else if (!std::isfinite(model.theta_s0))
    os << "model.theta_s0 = " << model.theta_s0 << " is not finite";
  else if (segments < 1)
    os << "segments = " << segments << " must be >= 1";
  else if (refine < 0)
    os << "refine = " << refine << " must be >= 0";
  else if (!(guess_rtol > 0))
    os << "guess_rtol = " << guess_rtol << " must be positive";
  else {
    std::string why;
    if (!solver.Validate(&why)) os << "solver: " << why;
  }
  return ValidIfEmpty(os.str(), message);
}

State6d IvpCollocationResult::FinalState() const {
  const int p = transcription->NumPhases() - 1;
  return transcription->state(X, p, transcription->NumNodes(p) - 1);
}

namespace {

IvpCollocationResult CollocateUntimed(const IvpCollocationOptions& o) {
  std::shared_ptr<const SteeringLaw> law = ParseSteeringLaw(o.steering);
  if (!law->StateIndependent())
    throw std::invalid_argument("IvpCollocationOptions: steering = '" + o.steering +
                                "' depends on the state; use off or cone-clock");
  IvpCollocationResult r;
  // Initial guess: a coarse propagation of the same problem.
  PropagatorOptions po;
  po.rtol = po.atol = o.guess_rtol;
  const SailTrajectory guess = PropagateSail(o.model, *law, o.t0, o.x0, o.tf, {}, po);
  if (guess.status != PropagationStatus::kReachedFinalTime) {
    r.status = Status::kFailed;
    r.message = "the initial-guess propagation failed: " + guess.StopDescription();
    return r;
  }
  TranscriptionSpec spec;
  spec.model = o.model;
  PhaseSpec ph;
  ph.name = law->SailOn() ? "sail" : "ballistic";
  ph.t.resize(o.segments + 1);
  for (int i = 0; i <= o.segments; ++i)
    ph.t[i] = o.t0 + (o.tf - o.t0) * static_cast<double>(i) / o.segments;
  ph.t.back() = o.tf;
  ph.path = PathConstraintOptions::None();
  if (law->SailOn()) {
    ph.control = ControlMode::kFixed;
    const SailModel m = o.model;
    ph.fixed_control = [law, m](double t) { return law->NormalSsf(m, t, State6d::Zero()); };
  }
  spec.phases = {ph};
  spec.point_constraints.push_back({{0, 0}, std::make_shared<FixedStateConstraint>(o.x0)});
  r.transcription = std::make_unique<Transcription>(spec);
  r.X = r.transcription->InitialGuess(DenseStateFunction(guess));

  GaussNewtonSolver solver(o.solver);
  for (int pass = 0; pass <= o.refine; ++pass) {
    if (pass > 0) {
      MeshRefinerOptions mo;
      mo.num_segments = o.segments;
      RefinedMesh rm = RefineMesh(*r.transcription, r.X, mo);
      r.transcription = std::move(rm.transcription);
      r.X = std::move(rm.guess);
    }
    r.solves.push_back(solver.Solve(*r.transcription, &r.X));
    if (!r.solves.back().converged()) {
      r.message =
          (pass == 0 ? std::string("solve") : "solve after refinement " + std::to_string(pass)) +
          " did not converge: " + r.solves.back().message;
      break;
    }
  }
  r.status = r.message.empty() ? Status::kOk : Status::kNotConverged;
  double max_err = 0;
  for (const auto& e : EstimateSegmentErrors(*r.transcription, r.X))
    max_err = std::max(max_err, e.MaxError());
  r.max_segment_error = max_err;
  r.solution = MakeSolution(*r.transcription, r.X);
  r.solution.summary = MakeSolutionSummary(r.solves.back());
  r.solution.summary.status = r.ok() ? Status::kOk : Status::kNotConverged;
  int iterations = 0;
  double wall = 0;
  for (const auto& s : r.solves) {
    iterations += s.num_iterations;
    wall += s.time_total;
  }
  r.solution.summary.iterations = iterations;
  r.solution.summary.wall_s = wall;
  return r;
}

}  // namespace

IvpCollocationResult CollocateIvp(const IvpCollocationOptions& o) {
  if (std::string why; !o.Validate(&why))
    throw std::invalid_argument("IvpCollocationOptions: " + why);
  const auto start = std::chrono::steady_clock::now();
  IvpCollocationResult r = CollocateUntimed(o);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace sailtraj
