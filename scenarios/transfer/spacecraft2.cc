#include "sailtraj/scenarios/transfer/spacecraft2.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sailtraj/lib/continuation_step.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/transfer/secant_predictor.h"

namespace sailtraj {

State6d MirrorInEarthMoonPlane(const State6d& x) {
  State6d m = x;
  m(2) = -m(2);
  m(5) = -m(5);
  return m;
}

Vec3d MirrorControlInEarthMoonPlane(const Vec3d& u) { return Vec3d(u(0), u(1), -u(2)); }

std::string ToString(PairDeparture departure) {
  return departure == PairDeparture::kSameHeo ? "same-heo" : "same-state";
}

namespace {

PhaseValues MirrorPhase(const PhaseValues& p) {
  PhaseValues m = p;
  for (auto& x : m.x) x = MirrorInEarthMoonPlane(x);
  for (auto& xi : m.x_internal) {
    xi[0] = MirrorInEarthMoonPlane(xi[0]);
    xi[1] = MirrorInEarthMoonPlane(xi[1]);
  }
  for (auto& u : m.u) u = MirrorControlInEarthMoonPlane(u);
  for (auto& ud : m.udot) ud = MirrorControlInEarthMoonPlane(ud);
  return m;
}

bool IsTwoPhaseTransfer(const Solution& sc1) {
  return sc1.phases.size() == 2 && sc1.phases[1].control == ControlMode::kFree;
}

// Throws std::invalid_argument on an invalid option.
void ValidatePairOptions(const PairOptions& options) {
  if (std::string invalid; !options.transfer.Validate(&invalid))
    throw std::invalid_argument(invalid);
  if (options.departure_steps < 1)
    throw std::invalid_argument("departure_steps: value " +
                                std::to_string(options.departure_steps) + " must be at least 1");
  if (options.turn_nodes < 3)
    throw std::invalid_argument("turn_nodes: value " + std::to_string(options.turn_nodes) +
                                " must be at least 3");
}

// A spacecraft-1 phase for spacecraft 2: its times and control mode with spacecraft 1's path
// constraints.
PhaseSpec Spacecraft1PhaseSpec(const PhaseValues& phase, const TransferOptions& o) {
  PhaseSpec ph;
  ph.name = phase.name;
  ph.t = phase.t;
  ph.control = phase.control;
  ph.path = PathConstraintOptions::None();
  ph.path.earth_altitude = ph.path.moon_altitude = true;
  ph.path.min_earth_altitude_km = o.min_earth_altitude_km;
  ph.path.min_moon_altitude_km = o.min_moon_altitude_km;
  if (ph.control == ControlMode::kFree) {
    ph.path.cone = ph.path.unit_norm = ph.path.control_continuity = true;
    ph.path.rotation_rate = o.rate_limit;
    ph.path.max_rotation_rate_deg_per_day = o.max_rotation_rate_deg_per_day;
  }
  return ph;
}

// The turn phase: the sail phase's constraints on `nodes` equally spaced times t_arr..t_end.
PhaseSpec TurnPhaseSpec(const PhaseSpec& sail, double t_arr, double t_end, int nodes) {
  PhaseSpec turn = sail;
  turn.name = "turn";
  turn.t.resize(nodes);
  for (int i = 0; i < nodes; ++i) turn.t[i] = t_arr + (t_end - t_arr) * i / (nodes - 1);
  turn.t.back() = t_end;
  return turn;
}

// Phases: the mirrored spacecraft-1 phases, then the turn phase along the orbit.
TranscriptionSpec PairPhases(const Solution& sc1, const TransferOptions& o, double t_arr,
                             double t_end, int turn_nodes) {
  TranscriptionSpec spec;
  spec.model = sc1.model;
  for (int p = 0; p < 2; ++p) spec.phases.push_back(Spacecraft1PhaseSpec(sc1.phases[p], o));
  spec.phases.push_back(TurnPhaseSpec(spec.phases[1], t_arr, t_end, turn_nodes));
  return spec;
}

// The departure point constraints and how to move their targets: set(f) puts them the fraction
// f of the way from the mirrored departure to spacecraft 1's.
struct DepartureTargets {
  std::vector<PointConstraintSpec> rows;
  std::function<void(double)> set;
};

DepartureTargets SameStateDeparture(const State6d& x_dep, const State6d& x_dep_mirror) {
  auto departure = std::make_shared<FixedStateConstraint>(x_dep_mirror);
  DepartureTargets d;
  d.rows = {{{0, 0}, departure}};
  d.set = [=](double f) { departure->set_target(x_dep_mirror + f * (x_dep - x_dep_mirror)); };
  return d;
}

// Spacecraft 1's HEO constraint set (GEO radius, perigee, i, argp at its phi_2,0); e1 and em
// are the osculating elements of spacecraft 1's departure and of its mirror image.
DepartureTargets SameHeoDeparture(double mu, const State6d& x_dep, const State6d& x_dep_mirror,
                                  const KeplerElements& e1, const KeplerElements& em, double phi20,
                                  double gm) {
  const double r1 = EarthDistance<double>(mu, x_dep.head<3>());
  const double rm = EarthDistance<double>(mu, x_dep_mirror.head<3>());
  const double hp1 = e1.PerigeeRadiusKm() - kEarthRadiusKm;
  const double hpm = em.PerigeeRadiusKm() - kEarthRadiusKm;
  const double dw = std::remainder(e1.argp - em.argp, 2.0 * std::numbers::pi);
  auto radius = std::make_shared<EarthDistanceConstraint>(rm);
  auto perigee = std::make_shared<PerigeeAltitudeConstraint>(hpm, phi20, gm);
  auto incl = std::make_shared<InclinationConstraint>(em.i, phi20);
  auto argp = std::make_shared<ArgPerigeeConstraint>(em.argp, phi20, ArgPerigeeForm::kAtan2, gm);
  DepartureTargets d;
  d.rows = {{{0, 0}, radius}, {{0, 0}, incl}, {{0, 0}, argp}, {{0, 0}, perigee}};
  d.set = [=](double f) {
    radius->set_distance(rm + f * (r1 - rm));
    perigee->set_target_km(hpm + f * (hp1 - hpm));
    incl->set_target(em.i + f * (e1.i - em.i));
    argp->set_target(em.argp + f * dw);
  };
  return d;
}

// The guess: the mirrored spacecraft-1 phases; in the turn phase the orbit's states half a
// period ahead and the normal turning semilinearly from the mirrored attitude to the orbit's
// (Eq. 31). Its slacks computed.
Eigen::VectorXd PairGuess(Transcription& tr, const OrbitTable& sso, const Solution& sc1,
                          const Vec3d& u_sso, double t_arr, double t_end, double half) {
  const Vec3d u0 = MirrorControlInEarthMoonPlane(u_sso);
  auto state = [&](double t) -> State6d {
    const OrbitStateResult s = OrbitStateAt(sso, t + half);
    return s.x;
  };
  auto control = [&](double t) -> Vec3d {
    const double f = (t - t_arr) / (t_end - t_arr);
    return u0 + f * (u_sso - u0);
  };
  std::vector<PhaseValues> vals = {MirrorPhase(sc1.phases[0]), MirrorPhase(sc1.phases[1])};
  vals.push_back(tr.Unpack(tr.InitialGuess(state, control))[2]);
  Eigen::VectorXd X = tr.Pack(vals);
  tr.ComputeSlacks(&X);
  return X;
}

// One pair design: set up the problem, continue the departure targets from the mirrored
// departure to spacecraft 1's, solve on the refined mesh, back off the altitudes. Each step
// returns false when the design ends there (result_ then says why).
class PairDesign {
 public:
  PairDesign(const OrbitTable& sso, const Solution& sc1, const PairOptions& options,
             const TransferProgress& progress)
      : start_(std::chrono::steady_clock::now()),
        sso_(sso),
        sc1_(sc1),
        options_(options),
        o_(options.transfer),
        progress_(progress),
        gm_(options.transfer.earth_gm_km3_s2) {}

  PairResult Run() {
    if (!IsTwoPhaseTransfer(sc1_)) {
      Stop("spacecraft 1: expected a two-phase transfer (ballistic, free-control sail)",
           Status::kInvalidInput);
      return std::move(result_);
    }
    ValidatePairOptions(options_);
    if (!SetUpProblem() || !ContinueDeparture()) return std::move(result_);
    std::string note = SolveOnRefinedMesh();
    // Altitude back-off: the arcs between the nodes kept above the minimum altitudes.
    if (!BackOffAltitudes(sso_, o_, half_, sc1_.phi20_deg, tr_.get(), &X_, &s_,
                          StepStage::kAltitude, &k_, &result_.steps, progress_))
      note += " (raising the node altitude bounds to keep the arcs above them did not converge)";
    KeepSolution(*tr_, X_, s_);
    Stop("completed" + note, Status::kOk);
    return std::move(result_);
  }

 private:
  // Ends the design: its status, message and time. Returns false.
  bool Stop(const std::string& why, Status status) {
    result_.status = status;
    result_.message = why;
    result_.wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return false;
  }

  // The transcription with the arrival half a period from spacecraft 1, and its guess.
  bool SetUpProblem() {
    t_arr_ = sc1_.phases[1].t.back();
    t_end_ = t_arr_ + std::numbers::pi / sso_.model.omega_s;
    half_ = 0.5 * sso_.period;
    TranscriptionSpec spec = PairPhases(sc1_, o_, t_arr_, t_end_, options_.turn_nodes);
    u_sso_ = ConeClockToSsf(sso_.cone, sso_.clock);
    const OrbitStateResult target = OrbitStateAt(sso_, t_end_ + half_);
    if (!target.ok())
      return Stop("target state on the orbit: " + ToString(target.status), Status::kFailed);
    DepartureTargets departure = DepartureConstraints();
    set_departure_ = std::move(departure.set);
    spec.point_constraints = departure.rows;
    spec.point_constraints.push_back(
        {{2, -1}, std::make_shared<TargetStateControlConstraint>(target.x, u_sso_)});
    try {
      tr_ = std::make_unique<Transcription>(spec);
      X_ = PairGuess(*tr_, sso_, sc1_, u_sso_, t_arr_, t_end_, half_);
    } catch (const std::invalid_argument& e) {
      return Stop(std::string("spacecraft 2 guess: ") + e.what(), Status::kFailed);
    }
    return true;
  }

  // The departure targets move from the mirrored departure (where the guess starts) to
  // spacecraft 1's by continuation: mirroring flips z and vz, which at the HEO's inclination
  // to the ecliptic is far from a small violation.
  DepartureTargets DepartureConstraints() {
    const State6d x_dep = sc1_.phases[0].x.front(), x_dep_mirror = MirrorInEarthMoonPlane(x_dep);
    const double t_dep = sc1_.phases[0].t.front(), phi20 = sc1_.phi20_deg * kDegToRad;
    result_.sc1_departure = DepartureElements(sc1_, gm_);
    const KeplerElements& e1 = result_.sc1_departure;
    const KeplerElements em =
        CartesianToElements(SynodicToEci(sc1_.model.mu, t_dep, phi20, x_dep_mirror), gm_);
    if (options_.departure == PairDeparture::kSameState)
      return SameStateDeparture(x_dep, x_dep_mirror);
    return SameHeoDeparture(sc1_.model.mu, x_dep, x_dep_mirror, e1, em, phi20, gm_);
  }

  // The departure continuation. The step grows back after successes, as in spacecraft 1's
  // stages (before D63 it only halved: one hard step early left 200 steps of 1/640 for the
  // rest of the way). Target recorded per step: the fraction of the way from the mirrored
  // departure to spacecraft 1's.
  bool ContinueDeparture() {
    ContinuationStep control(1.0 / options_.departure_steps, o_.max_step_halvings,
                             o_.fast_step_iterations, o_.slow_step_iterations);
    saved_tr_ = std::make_unique<Transcription>(*tr_);
    saved_X_ = X_;
    while (done_ < 1.0) {
      const double next = control.Next(done_, 1.0);
      set_departure_(next);
      const bool predicted = o_.secant_predictor && before_tr_ && control.MayPredict();
      if (predicted && !PredictBySecant(next)) return false;
      s_ = SolveTransferStep(o_.solver, *tr_, &X_, StepStage::kPair, ++k_, next, &result_.steps,
                             progress_);
      if (!s_.converged()) {
        if (!RestoreAfterFailedStep(&control, predicted)) return false;
        continue;
      }
      if (!AcceptStep(&control, next)) return false;
    }
    return true;
  }

  // With the secant predictor (D94): the guess for the step done_ -> next from the two last
  // converged solutions.
  bool PredictBySecant(double next) {
    try {
      X_ = SecantPrediction(*before_tr_, before_X_, done_before_, *tr_, X_, done_, next);
    } catch (const std::exception& e) {
      return Stop(std::string("pair: secant predictor: ") + e.what(), Status::kFailed);
    }
    return true;
  }

  // A step that did not converge: stop (the caller's stop, or no halvings left), or go back to
  // the last converged solution for a shorter step.
  bool RestoreAfterFailedStep(ContinuationStep* control, bool predicted) {
    if (s_.termination == GaussNewtonTermination::kAborted) return StopByTheCaller();
    if (!control->OnFailure(predicted))
      return Stop("pair: departure continuation step " + std::to_string(k_) +
                      " did not converge: " + ToString(s_.termination) +
                      ", max|F| = " + std::to_string(s_.final_max_abs_residual) + " (after " +
                      std::to_string(control->halvings() - 1) + " step halvings)",
                  Status::kNotConverged);
    tr_ = std::make_unique<Transcription>(*saved_tr_);
    X_ = saved_X_;
    return true;
  }

  // Stopped by the caller: the last converged step's solution, if any, kept as a partial
  // result.
  bool StopByTheCaller() {
    if (converged_k_ == 0)
      return Stop("pair: stopped by the caller before a departure step converged",
                  Status::kAborted);
    KeepSolution(*saved_tr_, saved_X_, converged_s_);
    result_.partial = true;
    return Stop("pair: stopped by the caller after departure step " + std::to_string(converged_k_) +
                    " converged (its solution kept, partial)",
                Status::kAborted);
  }

  // A converged step: saved (the one before it too, with the secant predictor), and the next
  // step started on a mesh equidistributed for it, as in spacecraft 1's stages (the mirrored
  // trajectory drifts away from the mesh it was refined for).
  bool AcceptStep(ContinuationStep* control, double next) {
    if (o_.secant_predictor) {
      before_tr_ = std::move(saved_tr_);
      before_X_ = std::move(saved_X_);
      done_before_ = done_;
    }
    done_ = next;
    control->OnSuccess(s_.num_iterations);
    saved_tr_ = std::make_unique<Transcription>(*tr_);
    saved_X_ = X_;
    converged_k_ = k_;
    converged_s_ = s_;
    if (o_.refine_mesh && done_ < 1.0) {
      try {
        RefinedMesh rm = RefineSameSize(*tr_, X_, o_.max_segments);
        tr_ = std::move(rm.transcription);
        X_ = std::move(rm.guess);
      } catch (const std::exception& e) {
        return Stop(std::string("pair: mesh refinement: ") + e.what(), Status::kFailed);
      }
    }
    return true;
  }

  // Equidistribute the error and solve again. The refined mesh redistributes the segments
  // between the phases; when that solve fails the converged unrefined solution is kept (it
  // satisfies every constraint on its own mesh; `verify` checks it by re-propagation). Returns
  // the note for the message: empty, or why the unrefined solution is kept.
  std::string SolveOnRefinedMesh() {
    if (!o_.refine_mesh) return "";
    try {
      RefinedMesh rm = RefineSameSize(*tr_, X_, o_.max_segments);
      Eigen::VectorXd X_refined = std::move(rm.guess);
      const GaussNewtonSummary sr =
          SolveTransferStep(o_.solver, *rm.transcription, &X_refined, StepStage::kRefine, ++k_, 0.0,
                            &result_.steps, progress_);
      if (!sr.converged())
        return " (the solve on the refined mesh " + ToString(sr.termination) +
               "; the unrefined solution is kept)";
      tr_ = std::move(rm.transcription);
      X_ = std::move(X_refined);
      s_ = sr;
      return "";
    } catch (const std::exception& e) {
      return std::string(" (mesh refinement failed: ") + e.what() +
             "; the unrefined solution is kept)";
    }
  }

  // The solution of (tr, X), solved as s, with its transfer time and departure elements.
  void KeepSolution(const Transcription& tr, const Eigen::VectorXd& X,
                    const GaussNewtonSummary& s) {
    result_.solution = MakeSolution(tr, X, sc1_.phi20_deg);
    result_.solution.summary = MakeSolutionSummary(s);
    result_.transfer_days = TransferDays(result_.solution);
    result_.sc2_departure = DepartureElements(result_.solution, gm_);
  }

  const std::chrono::steady_clock::time_point start_;
  const OrbitTable& sso_;
  const Solution& sc1_;
  const PairOptions& options_;
  const TransferOptions& o_;
  const TransferProgress& progress_;
  const double gm_;
  PairResult result_;
  double t_arr_ = 0, t_end_ = 0, half_ = 0;
  Vec3d u_sso_;
  std::function<void(double)> set_departure_;
  std::unique_ptr<Transcription> tr_;  // the current problem and its solution or guess
  Eigen::VectorXd X_;
  GaussNewtonSummary s_;  // the last solve of tr_
  int k_ = 0;             // the steps so far
  // The continuation: the fraction done, the last converged step's problem and solution,
  // and (with the secant predictor) the converged solution before it.
  double done_ = 0.0;
  std::unique_ptr<Transcription> saved_tr_;
  Eigen::VectorXd saved_X_;
  std::unique_ptr<Transcription> before_tr_;
  Eigen::VectorXd before_X_;
  double done_before_ = 0.0;
  int converged_k_ = 0;             // the last converged step (0: none yet)
  GaussNewtonSummary converged_s_;  // its solve
};

}  // namespace

PairResult DesignPair(const OrbitTable& sso, const Solution& sc1, const PairOptions& options,
                      const TransferProgress& progress) {
  return PairDesign(sso, sc1, options, progress).Run();
}

}  // namespace sailtraj
