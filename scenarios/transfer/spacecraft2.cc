#include "sailtraj/scenarios/transfer/spacecraft2.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>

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

}  // namespace

PairResult DesignPair(const OrbitTable& sso, const Solution& sc1, const PairOptions& options,
                      const TransferProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  PairResult result;
  auto finish = [&](const std::string& why, Status status) {
    result.status = status;
    result.message = why;
    result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  if (sc1.phases.size() != 2 || sc1.phases[1].control != ControlMode::kFree)
    return finish("spacecraft 1: expected a two-phase transfer (ballistic, free-control sail)",
                  Status::kInvalidInput);
  const TransferOptions& o = options.transfer;
  if (std::string invalid; !o.Validate(&invalid)) throw std::invalid_argument(invalid);
  if (options.departure_steps < 1)
    throw std::invalid_argument("departure_steps: value " +
                                std::to_string(options.departure_steps) + " must be at least 1");
  if (options.turn_nodes < 3)
    throw std::invalid_argument("turn_nodes: value " + std::to_string(options.turn_nodes) +
                                " must be at least 3");

  // Phases: the mirrored spacecraft-1 phases, then the turn phase along the orbit.
  const double t_arr = sc1.phases[1].t.back();
  const double t_end = t_arr + std::numbers::pi / sso.model.omega_s;
  const double half = 0.5 * sso.period;
  TranscriptionSpec spec;
  spec.model = sc1.model;
  for (int p = 0; p < 2; ++p) {
    PhaseSpec ph;
    ph.name = sc1.phases[p].name;
    ph.t = sc1.phases[p].t;
    ph.control = sc1.phases[p].control;
    ph.path = PathConstraintOptions::None();
    ph.path.earth_altitude = ph.path.moon_altitude = true;
    ph.path.min_earth_altitude_km = o.min_earth_altitude_km;
    ph.path.min_moon_altitude_km = o.min_moon_altitude_km;
    if (ph.control == ControlMode::kFree) {
      ph.path.cone = ph.path.unit_norm = ph.path.control_continuity = true;
      ph.path.rotation_rate = o.rate_limit;
      ph.path.max_rotation_rate_deg_per_day = o.max_rotation_rate_deg_per_day;
    }
    spec.phases.push_back(ph);
  }
  PhaseSpec turn = spec.phases[1];
  turn.name = "turn";
  turn.t.resize(options.turn_nodes);
  for (int i = 0; i < options.turn_nodes; ++i)
    turn.t[i] = t_arr + (t_end - t_arr) * i / (options.turn_nodes - 1);
  turn.t.back() = t_end;
  spec.phases.push_back(turn);

  // Arrival: half a period from spacecraft 1.
  const Vec3d u_sso = ConeClockToSsf(sso.cone, sso.clock);
  const OrbitStateResult target = OrbitStateAt(sso, t_end + half);
  if (!target.ok())
    return finish("target state on the orbit: " + ToString(target.status), Status::kFailed);
  // The departure targets move from the mirrored departure (where the guess starts) to
  // spacecraft 1's by continuation: mirroring flips z and vz, which at the HEO's inclination
  // to the ecliptic is far from a small violation.
  const State6d x_dep = sc1.phases[0].x.front(), x_dep_mirror = MirrorInEarthMoonPlane(x_dep);
  const double t_dep = sc1.phases[0].t.front(), phi20 = sc1.phi20_deg * kDegToRad;
  const double gm = options.transfer.earth_gm_km3_s2;
  result.sc1_departure = DepartureElements(sc1, gm);
  auto elements = [&](const State6d& x) {
    return CartesianToElements(SynodicToEci(sc1.model.mu, t_dep, phi20, x), gm);
  };
  const KeplerElements e1 = result.sc1_departure, em = elements(x_dep_mirror);
  std::function<void(double)> set_departure;
  std::vector<PointConstraintSpec> departure_rows;
  if (options.departure == PairDeparture::kSameState) {
    auto departure = std::make_shared<FixedStateConstraint>(x_dep_mirror);
    departure_rows = {{{0, 0}, departure}};
    set_departure = [=](double f) {
      departure->set_target(x_dep_mirror + f * (x_dep - x_dep_mirror));
    };
  } else {
    // Spacecraft 1's HEO constraint set (GEO radius, perigee, i, argp at its phi_2,0).
    const double r1 = EarthDistance<double>(sc1.model.mu, x_dep.head<3>());
    const double rm = EarthDistance<double>(sc1.model.mu, x_dep_mirror.head<3>());
    const double hp1 = e1.PerigeeRadiusKm() - kEarthRadiusKm;
    const double hpm = em.PerigeeRadiusKm() - kEarthRadiusKm;
    const double dw = std::remainder(e1.argp - em.argp, 2.0 * std::numbers::pi);
    auto radius = std::make_shared<EarthDistanceConstraint>(rm);
    auto perigee = std::make_shared<PerigeeAltitudeConstraint>(hpm, phi20, gm);
    auto incl = std::make_shared<InclinationConstraint>(em.i, phi20);
    auto argp = std::make_shared<ArgPerigeeConstraint>(em.argp, phi20, ArgPerigeeForm::kAtan2, gm);
    departure_rows = {{{0, 0}, radius}, {{0, 0}, incl}, {{0, 0}, argp}, {{0, 0}, perigee}};
    set_departure = [=](double f) {
      radius->set_distance(rm + f * (r1 - rm));
      perigee->set_target_km(hpm + f * (hp1 - hpm));
      incl->set_target(em.i + f * (e1.i - em.i));
      argp->set_target(em.argp + f * dw);
    };
  }
  spec.point_constraints = departure_rows;
  spec.point_constraints.push_back(
      {{2, -1}, std::make_shared<TargetStateControlConstraint>(target.x, u_sso)});

  std::unique_ptr<Transcription> tr;
  Eigen::VectorXd X;
  try {
    tr = std::make_unique<Transcription>(spec);
    // Turn-phase guess: the orbit's states half a period ahead; the normal turning
    // semilinearly from the mirrored attitude to the orbit's (Eq. 31).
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
    vals.push_back(tr->Unpack(tr->InitialGuess(state, control))[2]);
    X = tr->Pack(vals);
    tr->ComputeSlacks(&X);
  } catch (const std::invalid_argument& e) {
    return finish(std::string("spacecraft 2 guess: ") + e.what(), Status::kFailed);
  }

  // Target recorded per step: the fraction of the way from the mirrored departure to
  // spacecraft 1's.
  auto solve = [&](int step, double fraction) {
    return SolveTransferStep(o.solver, *tr, &X, StepStage::kPair, step, fraction, &result.steps,
                             progress);
  };
  GaussNewtonSummary s;
  // The step grows back after successes, as in spacecraft 1's stages (before D63 it only
  // halved: one hard step early left 200 steps of 1/640 for the rest of the way).
  ContinuationStep control(1.0 / options.departure_steps, o.max_step_halvings,
                           o.fast_step_iterations, o.slow_step_iterations);
  double done = 0.0;
  int k = 0;
  std::unique_ptr<Transcription> saved_tr = std::make_unique<Transcription>(*tr);
  Eigen::VectorXd saved_X = X;
  // With the secant predictor (D94): the converged solution before the saved one.
  std::unique_ptr<Transcription> before_tr;
  Eigen::VectorXd before_X;
  double done_before = 0.0;
  int converged_k = 0;             // the last converged step (0: none yet)
  GaussNewtonSummary converged_s;  // its solve
  while (done < 1.0) {
    const double next = control.Next(done, 1.0);
    set_departure(next);
    const bool predicted = o.secant_predictor && before_tr && control.MayPredict();
    if (predicted) {
      try {
        X = SecantPrediction(*before_tr, before_X, done_before, *tr, X, done, next);
      } catch (const std::exception& e) {
        return finish(std::string("pair: secant predictor: ") + e.what(), Status::kFailed);
      }
    }
    s = solve(++k, next);
    if (!s.converged()) {
      if (s.termination == GaussNewtonTermination::kAborted) {
        if (converged_k == 0)
          return finish("pair: stopped by the caller before a departure step converged",
                        Status::kAborted);
        // The last converged step's solution, kept as a partial result.
        result.solution = MakeSolution(*saved_tr, saved_X, sc1.phi20_deg);
        result.solution.summary = MakeSolutionSummary(converged_s);
        result.transfer_days = TransferDays(result.solution);
        result.sc2_departure = DepartureElements(result.solution, gm);
        result.partial = true;
        return finish("pair: stopped by the caller after departure step " +
                          std::to_string(converged_k) + " converged (its solution kept, partial)",
                      Status::kAborted);
      }
      if (!control.OnFailure(predicted))
        return finish("pair: departure continuation step " + std::to_string(k) +
                          " did not converge: " + ToString(s.termination) +
                          ", max|F| = " + std::to_string(s.final_max_abs_residual) + " (after " +
                          std::to_string(control.halvings() - 1) + " step halvings)",
                      Status::kNotConverged);
      tr = std::make_unique<Transcription>(*saved_tr);
      X = saved_X;
      continue;
    }
    if (o.secant_predictor) {
      before_tr = std::move(saved_tr);
      before_X = std::move(saved_X);
      done_before = done;
    }
    done = next;
    control.OnSuccess(s.num_iterations);
    saved_tr = std::make_unique<Transcription>(*tr);
    saved_X = X;
    converged_k = k;
    converged_s = s;
    // As in spacecraft 1's stages, the next step starts on a mesh equidistributed for this
    // solution (the mirrored trajectory drifts away from the mesh it was refined for).
    if (o.refine_mesh && done < 1.0) {
      try {
        RefinedMesh rm = RefineSameSize(*tr, X, o.max_segments);
        tr = std::move(rm.transcription);
        X = std::move(rm.guess);
      } catch (const std::exception& e) {
        return finish(std::string("pair: mesh refinement: ") + e.what(), Status::kFailed);
      }
    }
  }
  // Equidistribute the error and solve again. The refined mesh redistributes the segments
  // between the phases; when that solve fails the converged unrefined solution is kept (it
  // satisfies every constraint on its own mesh; `verify` checks it by re-propagation).
  std::string note;
  if (o.refine_mesh) {
    try {
      RefinedMesh rm = RefineSameSize(*tr, X, o.max_segments);
      Eigen::VectorXd X_refined = std::move(rm.guess);
      const GaussNewtonSummary sr =
          SolveTransferStep(o.solver, *rm.transcription, &X_refined, StepStage::kRefine, ++k, 0.0,
                            &result.steps, progress);
      if (sr.converged()) {
        tr = std::move(rm.transcription);
        X = std::move(X_refined);
        s = sr;
      } else {
        note = " (the solve on the refined mesh " + ToString(sr.termination) +
               "; the unrefined solution is kept)";
      }
    } catch (const std::exception& e) {
      note = std::string(" (mesh refinement failed: ") + e.what() +
             "; the unrefined solution is kept)";
    }
  }
  // Altitude back-off: the arcs between the nodes kept above the minimum altitudes.
  if (!BackOffAltitudes(sso, o, half, sc1.phi20_deg, tr.get(), &X, &s, StepStage::kAltitude, &k,
                        &result.steps, progress))
    note += " (raising the node altitude bounds to keep the arcs above them did not converge)";
  result.solution = MakeSolution(*tr, X, sc1.phi20_deg);
  result.solution.summary = MakeSolutionSummary(s);
  result.transfer_days = TransferDays(result.solution);
  result.sc2_departure = DepartureElements(result.solution, gm);
  return finish("completed" + note, Status::kOk);
}

}  // namespace sailtraj
