// The continuation stages of the design process (transfer_pipeline.h): the Designer runs one
// guess from its collocation problem through the rate, GEO, perigee and HEO stages, with the
// trims to GEO, the lengthenings past a fold (D104) and the altitude back-off.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "sailtraj/lib/continuation_step.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/trajectory_guess.h"
#include "sailtraj/scenarios/transfer/arc_crossing.h"
#include "sailtraj/scenarios/transfer/secant_predictor.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double WrapPi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// The problem being continued: its spec (phases, point constraints), the transcription built
// from it and the current decision vector.
struct Problem {
  TranscriptionSpec spec;
  std::unique_ptr<Transcription> tr;
  Eigen::VectorXd X;
  int Segments() const {
    int s = 0;
    for (int p = 0; p < tr->NumPhases(); ++p) s += tr->NumSegments(p);
    return s;
  }
  void Rebuild() { tr = std::make_unique<Transcription>(spec); }
  Problem Copy() const {
    Problem q;
    q.spec = spec;
    q.tr = std::make_unique<Transcription>(*tr);
    q.X = X;
    return q;
  }
};

Solution Snapshot(const Problem& problem, double phi20, const GaussNewtonSummary& s) {
  Solution sol = MakeSolution(*problem.tr, problem.X, phi20 * kRadToDeg);
  sol.summary = MakeSolutionSummary(s);
  return sol;
}

// Osculating elements of the first node at phi20.
KeplerElements ElementsAt(const SailModel& m, double t, const State6d& x, double phi20,
                          double earth_gm_km3_s2) {
  return CartesianToElements(SynodicToEci(m.mu, t, phi20, x), earth_gm_km3_s2);
}

class Designer {
 public:
  Designer(const OrbitTable& sso, const TransferOptions& o, const TransferProgress& progress,
           TransferResult* result)
      : sso_(sso), options_(o), progress_(progress), result_(*result) {}

  void Run(double arrival_phase, int window) {
    if (!BuildGuess(arrival_phase, window)) return;
    result_.stage = TransferStage::kGuess;
    if (!RateStage()) return;
    if (!GeoStage()) return;
    result_.stage = TransferStage::kGeo;
    if (!PerigeeStage()) return;
    result_.stage = TransferStage::kPerigee;
    if (options_.stop_after_perigee) {
      Complete("completed (stopped after the perigee stage)");
      return;
    }
    if (!HeoStage()) return;
    result_.stage = TransferStage::kHeo;
    Complete("completed");
  }

 private:
  void Complete(const std::string& message) {
    result_.status = Status::kOk;
    result_.message = message;
  }

  // The design stops: `why` in the result's message (false, for `return Fail(...)`).
  bool Fail(const std::string& why, Status status = Status::kNotConverged) {
    result_.status = status;
    result_.message = why;
    return false;
  }

  void Record(TransferStepRecord rec) {
    result_.steps.push_back(rec);
    if (progress_) progress_(rec);
  }

  // Solves the current problem; records it. True when converged. `retried`: a failure is
  // retried with a shorter step (a continuation step), else the solve keeps the whole
  // iteration budget (TransferOptions::UnretriedSolverOptions).
  bool Solve(StepStage stage, int step, double target, GaussNewtonSummary* out,
             bool retried = true) {
    const Eigen::VectorXd x_start = options_.on_solve ? problem_.X : Eigen::VectorXd();
    const GaussNewtonSummary s = SolveTransferStep(
        retried ? options_.solver : options_.UnretriedSolverOptions(), *problem_.tr, &problem_.X,
        stage, step, target, &result_.steps, progress_);
    if (options_.on_solve)
      options_.on_solve(*problem_.tr, x_start, problem_.X, result_.steps.back());
    if (out) *out = s;
    return s.converged();
  }

  bool BuildGuess(double arrival_phase, int window) {
    const auto t0 = Clock::now();
    TransferGuess g = BuildTransferGuess(sso_, arrival_phase, window, options_);
    result_.timings.guess_s += Seconds(t0);
    if (!g.ok()) return Fail(g.message, g.status);
    result_.cutoff_distance_km = g.cutoff_distance_km;
    problem_.spec = std::move(g.spec);
    problem_.X = std::move(g.X);
    departure_distance_ = std::move(g.departure_distance);
    arrival_ = std::move(g.arrival);
    problem_.Rebuild();
    return true;
  }

  // Equidistributes the error over the same number of segments (paper Sec. 6, 7.2): the
  // refined transcription keeps the blocks and the shared point constraints.
  bool Refine() {
    const auto t0 = Clock::now();
    struct Timer {
      Clock::time_point t0;
      double* into;
      ~Timer() { *into += Seconds(t0); }
    } timer{t0, &result_.timings.refine_s};
    try {
      RefinedMesh rm = RefineSameSize(*problem_.tr, problem_.X, options_.max_segments);
      problem_.tr = std::move(rm.transcription);
      problem_.X = std::move(rm.guess);
      problem_.spec = problem_.tr->spec();
    } catch (const std::exception& e) {
      return Fail(std::string("mesh refinement: ") + e.what(), Status::kFailed);
    }
    return true;
  }

  // Continuation of one target from `from` to `to` in `nsteps` nominal steps (paper Sec. 7.2).
  // Each converged step is followed by the stage's trim (perigee stage) and a mesh
  // refinement; a step that does not converge is retried from the last converged solution
  // with half the step (at most max_step_halvings times in the stage; the step grows back
  // after two successes). With the secant predictor, a step whose predicted start fails is
  // first retried from the last solution itself, with the same step. Ends with a converged
  // solve on the final mesh.
  // `shown` maps the continuation parameter to the target recorded per step (identity when
  // empty).
  bool Continue(StepStage stage, double from, double to, int nsteps,
                const std::function<void(double)>& set_target, bool trim, GaussNewtonSummary* s,
                const std::function<double(double)>& shown = {}) {
    auto recorded = [&](double v) { return shown ? shown(v) : v; };
    ContinuationStep control((to - from) / nsteps, options_.max_step_halvings,
                             options_.fast_step_iterations, options_.slow_step_iterations);
    double done = from;
    int k = 0;
    Problem saved = problem_.Copy();
    std::optional<Problem> before;  // the converged solution before `saved` (secant)
    double done_before = from;
    int converged_k = 0;             // the stage's last converged step (0: none yet)
    GaussNewtonSummary converged_s;  // its solve
    // A stop by the caller: the last converged step (`saved`) kept as the partial solution.
    auto stopped = [&] { return Stopped(stage, converged_k, saved, converged_s); };
    while (done != to) {
      const double next = control.Next(done, to);
      set_target(next);
      const bool predicted = options_.secant_predictor && before && control.MayPredict();
      if (predicted && !Predict(*before, done_before, done, next)) return false;
      if (!Solve(stage, ++k, recorded(next), s)) {
        if (s->termination == GaussNewtonTermination::kAborted) return stopped();
        if (!control.OnFailure(predicted)) {
          std::ostringstream when;
          when << nsteps << " planned, " << control.halvings() - 1 << " step halvings"
               << LengtheningsText();
          const std::string failure = StepFailure(stage, k, when.str(), *s);
          // Past a fold (D104): the last converged solution on a longer transfer.
          problem_ = saved.Copy();
          set_target(done);
          if (!PastFold(stage, k, recorded(done), s)) {
            if (s->termination == GaussNewtonTermination::kAborted) return stopped();
            return Fail(failure);
          }
          saved = problem_.Copy();
          converged_k = k;
          converged_s = *s;
          before.reset();
          control = ContinuationStep((to - from) / nsteps, options_.max_step_halvings,
                                     options_.fast_step_iterations, options_.slow_step_iterations);
          if (!AfterStep(trim, k)) return false;
          continue;
        }
        problem_ = saved.Copy();
        continue;
      }
      if (options_.secant_predictor) {
        before = std::move(saved);
        done_before = done;
      }
      done = next;
      saved = problem_.Copy();
      converged_k = k;
      converged_s = *s;
      ++advanced_;
      control.OnSuccess(s->num_iterations);
      if (!AfterStep(trim, k)) return false;
    }
    if (!(options_.refine_mesh || trim)) return true;
    if (SolveOnFinalMesh(stage, k, recorded(to), trim, s)) return true;
    if (s->termination == GaussNewtonTermination::kAborted) return stopped();
    return false;
  }

  // The caller stopped the design during `stage` (status kAborted): after step `step`
  // converged, its solution `converged` is kept as the result's partial solution; with no
  // converged step in the stage, the last completed stage's solution is the design's last.
  bool Stopped(StepStage stage, int step, const Problem& converged, const GaussNewtonSummary& s) {
    if (step == 0)
      return Fail(ToString(stage) + ": stopped by the caller before a step of the stage converged",
                  Status::kAborted);
    result_.partial = Snapshot(converged, phi20_, s);
    result_.partial_stage = stage;
    Summarise(*result_.partial);
    return Fail(ToString(stage) + ": stopped by the caller after step " + std::to_string(step) +
                    " converged (its solution kept, partial)",
                Status::kAborted);
  }

  // After a converged step (or a lengthening): the stage's trim (perigee stage), then the mesh
  // refinement.
  bool AfterStep(bool trim, int k) {
    if (trim && !TrimToGeo(k)) return false;
    if (options_.refine_mesh && !Refine()) return false;
    return true;
  }

  // Converged solution on the final (refined, trimmed) mesh; trimming moves the start a
  // little, so trim and solve until it stays at GEO altitude.
  bool SolveOnFinalMesh(StepStage stage, int k, double shown, bool trim, GaussNewtonSummary* s) {
    for (int round = 0; round < 3; ++round) {
      if (!Solve(stage, k, shown, s, /*retried=*/false))
        return Fail(StepFailure(stage, k, "the stage's last, solved again on the final mesh", *s));
      if (!trim || (DepartureMissKm() <= options_.trim_tolerance_km && DepartureOutbound()))
        return true;
      // This solve is the stage's last: the trim keeps the refined spacing (D62).
      if (!TrimToGeo(k, /*keep_spacing=*/true)) return false;
    }
    return Fail(ToString(stage) + ": the departure does not stay at GEO altitude after trimming");
  }

  double phi20_ = 0.0;  // of the stage being continued (the HEO attempt's; 0 before)
  int fold_lengthenings_ = 0;
  // Continuation steps converged since the last lengthening: another needs two (one small
  // step after each lengthening let hopeless guesses creep for hundreds of steps, D104).
  int advanced_ = 2;
  // The departure moved options_.fold_lengthen_days earlier and the current target solved again
  // (D104), when lengthenings are on and left, in the GEO, perigee and HEO stages of a
  // ballistic-then-sail transfer, and the last one let the continuation advance. False when
  // not tried or not converged.
  bool PastFold(StepStage stage, int k, double shown, GaussNewtonSummary* s) {
    if (!(options_.fold_lengthen_days > 0) ||
        fold_lengthenings_ >= options_.max_fold_lengthenings || advanced_ < 2 ||
        stage == StepStage::kRate || problem_.tr->NumPhases() != 2 ||
        problem_.tr->HasControlVariables(0))
      return false;
    ++fold_lengthenings_;
    advanced_ = 0;
    result_.fold_lengthenings = fold_lengthenings_;
    Lengthen(options_.fold_lengthen_days, k);
    return Solve(stage, k, shown, s, /*retried=*/false);
  }

  std::string LengtheningsText() const {
    if (fold_lengthenings_ == 0) return "";
    std::ostringstream os;
    os << " and " << fold_lengthenings_ << " lengthenings of " << options_.fold_lengthen_days
       << " days";
    return os.str();
  }

  // Moves the departure `days` earlier with the same arrival: the ballistic phase shifted in
  // time (the CR3BP is autonomous, so it stays a solution), the sail phase stretched over
  // the longer span with every node keeping its fraction; the node values are kept, so the
  // sail phase's defects (segment lengths, Sun direction) are what the next solve corrects.
  void Lengthen(double days, int step) {
    const double d = DaysToTu(days);
    const Transcription old = *problem_.tr;
    std::vector<PhaseValues> vals = old.Unpack(problem_.X);
    std::vector<double>& ballistic = problem_.spec.phases[0].t;
    for (double& t : ballistic) t -= d;
    std::vector<double>& sail = problem_.spec.phases[1].t;
    const double end = sail.back(), span = end - sail.front();
    for (double& t : sail) t = end - (end - t) * (span + d) / span;
    sail.front() = ballistic.back();
    sail.back() = end;
    vals[0].t = ballistic;
    vals[1].t = sail;
    problem_.Rebuild();
    problem_.X = problem_.tr->Pack(vals);
    problem_.tr->ComputeSlacks(&problem_.X);
    TransferStepRecord rec;
    rec.stage = StepStage::kLengthen;
    rec.step = step;
    rec.target = -days;  // shift of the departure [days]
    rec.converged = true;
    rec.segments = problem_.Segments();
    Record(rec);
  }

  // X <- the secant prediction from the solution before the last (scenarios/transfer/
  // secant_predictor.h).
  bool Predict(const Problem& before, double done_before, double done, double next) {
    try {
      problem_.X =
          SecantPrediction(*before.tr, before.X, done_before, *problem_.tr, problem_.X, done, next);
    } catch (const std::exception& e) {
      return Fail(std::string("secant predictor: ") + e.what(), Status::kFailed);
    }
    return true;
  }

  bool DepartureOutbound() const {
    const State6d x = DepartureState();
    return (x(0) + problem_.spec.model.mu) * x(3) + x(1) * x(4) + x(2) * x(5) > 0;
  }

  double DepartureMissKm() const {
    return std::abs(EarthDistance<double>(problem_.spec.model.mu, DepartureState().head<3>()) *
                        kLengthUnitKm -
                    kGeoRadiusKm);
  }

  // Largest sail rotation rate |udot_i| of the sail phase [deg/day].
  double MaxRateDegPerDay() const {
    double w = 0;
    const std::vector<PhaseValues> values = problem_.tr->Unpack(problem_.X);  // outlives the loop
    for (const Vec3d& ud : values[1].udot) w = std::max(w, ud.norm());
    return w * kRadToDeg / TuToDays(1.0);
  }

  void SetRateBound(double deg_per_day) {
    PathConstraintOptions& p = problem_.spec.phases[1].path;
    p.max_rotation_rate_deg_per_day = deg_per_day;
    problem_.tr->SetPathBounds(1, p.min_earth_altitude_km, p.min_moon_altitude_km, deg_per_day);
  }

  // Rate-limit continuation (sailtraj's addition to paper Sec. 7.2): the LOSL guess turns the
  // sail at up to thousands of deg/day near flybys, and enforcing 20 deg/day at once together
  // with every other path constraint is the commonest failure of the first GEO step. The
  // bound of Eq. 45 starts at the guess's largest rate (the guess satisfies it) and moves
  // geometrically (linearly in its logarithm) to the limit, each step solved and refined.
  bool RateStage() {
    if (!options_.rate_limit || options_.rate_steps == 0) return true;
    const double limit = options_.max_rotation_rate_deg_per_day;
    const double start = 1.01 * MaxRateDegPerDay();
    if (!(start > limit)) return true;
    SetRateBound(start);
    problem_.tr->ComputeSlacks(&problem_.X);
    GaussNewtonSummary s;
    auto set = [this](double log_rate) { SetRateBound(std::exp(log_rate)); };
    auto rate = [](double log_rate) { return std::exp(log_rate); };
    if (!Continue(StepStage::kRate, std::log(start), std::log(limit), options_.rate_steps, set,
                  false, &s, rate))
      return false;
    SetRateBound(limit);  // exactly, whatever exp(log(limit)) rounds to
    return true;
  }

  bool GeoStage() {
    const double d0 = departure_distance_->distance() * kLengthUnitKm - kEarthRadiusKm;
    GaussNewtonSummary s;
    auto set = [this](double alt_km) {
      departure_distance_->set_distance(KmToDu(kEarthRadiusKm + alt_km));
    };
    if (!Continue(StepStage::kGeo, d0, kGeoAltitudeKm, options_.geo_steps, set, false, &s))
      return false;
    // An inbound departure is moved through the perigee to the outbound crossing (TrimToGeo).
    for (int round = 0; round < 3 && !DepartureOutbound(); ++round) {
      if (!TrimToGeo(options_.geo_steps)) return false;
      if (!Solve(StepStage::kGeo, options_.geo_steps, kGeoAltitudeKm, &s, /*retried=*/false)) {
        if (s.termination == GaussNewtonTermination::kAborted)
          return Fail("geo: stopped by the caller while the trimmed departure was solved again",
                      Status::kAborted);
        return Fail(StepFailure(StepStage::kGeo, options_.geo_steps,
                                "the stage's last, solved again after trimming", s));
      }
    }
    if (!DepartureOutbound()) return Fail("geo: the departure stays on the inbound leg");
    result_.geo = Snapshot(problem_, 0.0, s);
    Summarise(*result_.geo);
    return true;
  }

  // "perigee step 35 (20 planned, 6 step halvings) did not converge: ...": k is the step's
  // number in the stage's records (every solve attempt counts, so after halvings it exceeds
  // the planned count); `which` says what the step was.
  static std::string StepFailure(StepStage stage, int k, const std::string& which,
                                 const GaussNewtonSummary& s) {
    std::ostringstream os;
    os << ToString(stage) << " step " << k << " (" << which << ")"
       << " did not converge: " << ToString(s.termination) << " after " << s.num_iterations
       << " iterations, max|F| = " << s.final_max_abs_residual;
    return os.str();
  }

  // Swaps the departure point constraints (rebuilds the transcription; X keeps its layout).
  void SetDepartureConstraints(std::vector<std::shared_ptr<PointConstraint>> cs) {
    std::vector<PointConstraintSpec> pcs;
    for (auto& c : cs) pcs.push_back({{0, 0}, c});
    pcs.push_back({{1, -1}, arrival_});
    problem_.spec.point_constraints = pcs;
    problem_.Rebuild();
  }

  State6d DepartureState() const { return problem_.tr->state(problem_.X, 0, 0); }
  double DepartureTime() const { return problem_.tr->time(0, 0); }

  // Moves the start of the ballistic phase to the outbound GEO crossing of the ballistic arc
  // through the current departure state: a Soyuz HEO departure at GEO altitude is on the way
  // up from perigee (an inbound start would fly through the parking orbit's perigee and the
  // 3,000 km minimum altitude would block the perigee reduction). Outbound above GEO: the
  // crossing is in the past; otherwise it is ahead, possibly beyond the perigee. Phase 0 is
  // rebuilt on the new interval from the ballistic arc; phase 1 keeps its values.
  bool TrimToGeo(int step, bool keep_spacing = false) {
    const auto t0 = Clock::now();
    const bool ok = TrimToGeoTimed(step, keep_spacing);
    result_.timings.trim_s += Seconds(t0);
    return ok;
  }
  bool TrimToGeoTimed(int step, bool keep_spacing) {
    const SailModel& m = problem_.spec.model;
    const State6d x0 = DepartureState();
    const double t0 = DepartureTime();
    const double r0_km = EarthDistance<double>(m.mu, x0.head<3>()) * kLengthUnitKm;
    const double rdot = (x0(0) + m.mu) * x0(3) + x0(1) * x0(4) + x0(2) * x0(5);
    if (std::abs(r0_km - kGeoRadiusKm) <= options_.trim_tolerance_km && rdot > 0) return true;
    const double t_deploy = problem_.tr->time(1, 0);
    const double span = t_deploy - t0;
    const bool backward = rdot > 0 && r0_km > kGeoRadiusKm;
    PropagatorOptions po;
    po.rtol = po.atol = 1e-12;
    const SailTrajectory search =
        PropagateSail(m, SailOffSteering(), t0, x0, backward ? t0 - span : t0 + 0.9 * span, {}, po);
    const double t_new = OutboundCrossing(search, m.mu, KmToDu(kGeoRadiusKm));
    if (!std::isfinite(t_new))
      return Fail("trim: no outbound GEO crossing within the ballistic phase (departure at " +
                  std::to_string(r0_km) + " km, " + (rdot > 0 ? "outbound" : "inbound") + ")");
    // Ballistic arc over the new phase: from the old start to the deployment, and back.
    const SailTrajectory fwd = PropagateSail(m, SailOffSteering(), t0, x0, t_deploy, {}, po);
    const auto fwd_state = DenseStateFunction(fwd);
    const auto back_state = backward ? DenseStateFunction(search) : fwd_state;
    const Transcription old = *problem_.tr;
    const Eigen::VectorXd X_old = problem_.X;
    auto state = [&](double t) -> State6d {
      if (t >= t_deploy - 1e-12) return old.InterpolateState(X_old, 1, t);
      if (t < t0) return back_state(t);
      return fwd_state(t);
    };
    auto control = [&](double t) -> Vec3d { return old.InterpolateControl(X_old, 1, t); };
    // Phase 0 on equal segments (the paper's continuation path; a refinement follows), or,
    // for the stage's last solve, the old nodes mapped affinely onto [t_new, t_deploy]: the
    // shift is a small part of the phase, so the refined spacing carries over. Equal
    // segments there left up to 2e-7 DU of collocation error in the first segment (D62).
    const int n0 = old.NumNodes(0);
    const std::vector<double>& t_old = old.spec().phases[0].t;
    std::vector<double> t_ball(n0);
    for (int i = 0; i < n0; ++i)
      t_ball[i] = keep_spacing ? t_new + (t_deploy - t_new) * (t_old[i] - t0) / (t_deploy - t0)
                               : t_new + (t_deploy - t_new) * i / (n0 - 1);
    t_ball.front() = t_new;
    t_ball.back() = t_deploy;
    problem_.spec.phases[0].t = t_ball;
    problem_.Rebuild();
    // Phase 1 keeps its exact values; phase 0 comes from the ballistic arc.
    std::vector<PhaseValues> vals = old.Unpack(X_old);
    const std::vector<PhaseValues> fresh =
        problem_.tr->Unpack(problem_.tr->InitialGuess(state, control));
    vals[0] = fresh[0];
    problem_.X = problem_.tr->Pack(vals);
    problem_.tr->ComputeSlacks(&problem_.X);
    TransferStepRecord rec;
    rec.stage = StepStage::kTrim;
    rec.step = step;
    rec.target = TuToDays(t_new - t0);  // shift of the departure [days]
    rec.converged = true;
    rec.segments = problem_.Segments();
    Record(rec);
    return true;
  }

  bool PerigeeStage() {
    const SailModel& m = problem_.spec.model;
    const double h0 =
        ElementsAt(m, DepartureTime(), DepartureState(), 0.0, options_.earth_gm_km3_s2)
            .PerigeeRadiusKm() -
        kEarthRadiusKm;
    perigee_ = std::make_shared<PerigeeAltitudeConstraint>(h0, 0.0, options_.earth_gm_km3_s2);
    SetDepartureConstraints({perigee_});
    GaussNewtonSummary s;
    auto set = [this](double h_km) { perigee_->set_target_km(h_km); };
    if (!Continue(StepStage::kPerigee, h0, options_.perigee_altitude_km, options_.perigee_steps,
                  set, true, &s))
      return false;
    BackOff(0.0, &s);
    result_.perigee = Snapshot(problem_, 0.0, s);
    Summarise(*result_.perigee);
    return true;
  }

  // phi_2,0 candidates for the HEO stage, best first: the local minima over the grid of the
  // departure's squared miss of the HEO inclination and argument of perigee [rad^2] (the
  // global minimum first), then those of the inclination miss alone (a plane change is
  // hard for the sail; rotating the line of apsides in the plane is often easier), without
  // repeats closer than 5 deg.
  std::vector<double> Phi20Candidates() const {
    const SailModel& m = problem_.spec.model;
    const double i_t = options_.inclination_deg * kDegToRad, w_t = options_.argp_deg * kDegToRad;
    const int n = static_cast<int>(std::ceil(360.0 / options_.phi20_grid_step_deg));
    std::vector<double> both(n), incl(n);
    for (int k = 0; k < n; ++k) {
      const KeplerElements e =
          ElementsAt(m, DepartureTime(), DepartureState(), Phi(k, n), options_.earth_gm_km3_s2);
      incl[k] = std::pow(e.i - i_t, 2);
      both[k] = incl[k] + std::pow(WrapPi(e.argp - w_t), 2);
    }
    std::vector<double> out;
    auto add_minima = [&](const std::vector<double>& cost) {
      std::vector<int> minima;
      for (int k = 0; k < n; ++k)
        if (cost[k] <= cost[(k + n - 1) % n] && cost[k] < cost[(k + 1) % n]) minima.push_back(k);
      std::sort(minima.begin(), minima.end(), [&](int a, int b) { return cost[a] < cost[b]; });
      for (int k : minima) {
        const double phi = Phi(k, n);
        bool repeat = false;
        for (double q : out) repeat |= std::abs(WrapPi(phi - q)) < 5.0 * kDegToRad;
        if (!repeat) out.push_back(phi);
      }
    };
    add_minima(both);
    add_minima(incl);
    if (static_cast<int>(out.size()) > options_.phi20_candidates)
      out.resize(options_.phi20_candidates);
    return out;
  }
  static double Phi(int k, int n) { return k * 2.0 * std::numbers::pi / n; }

  // HEO stage (paper Sec. 7.3): phi_2,0 from the grid search, then the departure radius
  // (GEO), inclination, argument of perigee and perigee altitude enforced together. The paper
  // takes one step; sailtraj moves (i, argp) from the departure's values at that phi_2,0 to the
  // targets in heo_steps steps with the same step control as the other stages. When that
  // fails, the next phi_2,0 candidate is tried from the perigee-stage solution.
  bool HeoStage() {
    const std::vector<double> candidates = Phi20Candidates();
    const Problem perigee_problem = problem_.Copy();
    std::string failures;
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (c > 0) problem_ = perigee_problem.Copy();
      if (HeoAttempt(candidates[c])) return true;
      if (result_.status == Status::kAborted) return false;  // no other candidate: stopped
      std::ostringstream os;
      os.precision(5);
      os << (c ? "; " : "") << "phi20 " << candidates[c] * kRadToDeg << " deg: " << result_.message;
      failures += os.str();
    }
    problem_ = perigee_problem.Copy();
    return Fail(failures, result_.status);  // the last attempt's status
  }

  bool HeoAttempt(double phi20) {
    phi20_ = phi20;
    const KeplerElements e0 = ElementsAt(problem_.spec.model, DepartureTime(), DepartureState(),
                                         phi20, options_.earth_gm_km3_s2);
    const double i_t = options_.inclination_deg * kDegToRad, w_t = options_.argp_deg * kDegToRad;
    auto radius = std::make_shared<EarthDistanceConstraint>(KmToDu(kGeoRadiusKm));
    auto incl = std::make_shared<InclinationConstraint>(e0.i, phi20);
    // One row (atan2 form): the sin/cos pair is rank one in a single angle, so J J^T would
    // be singular.
    auto argp = std::make_shared<ArgPerigeeConstraint>(e0.argp, phi20, ArgPerigeeForm::kAtan2,
                                                       options_.earth_gm_km3_s2);
    perigee_->set_phi20(phi20);
    perigee_->set_target_km(options_.perigee_altitude_km);
    SetDepartureConstraints({radius, incl, argp, perigee_});
    const double di = i_t - e0.i, dw = WrapPi(w_t - e0.argp);
    auto set = [&](double lambda) {
      incl->set_target(e0.i + lambda * di);
      argp->set_target(e0.argp + lambda * dw);
    };
    GaussNewtonSummary s;
    if (!Continue(StepStage::kHeo, 0.0, 1.0, options_.heo_steps, set, false, &s)) return false;
    BackOff(phi20, &s);
    result_.heo = Snapshot(problem_, phi20, s);
    Summarise(*result_.heo);
    return true;
  }

  // The altitude back-off on the stage's converged solution; a re-solve that does not
  // converge leaves the solution as it was (`verify` then reports the dip).
  void BackOff(double phi20, GaussNewtonSummary* s) {
    int k = 0;
    BackOffAltitudes(sso_, options_, 0.0, phi20 * kRadToDeg, problem_.tr.get(), &problem_.X, s,
                     StepStage::kAltitude, &k, &result_.steps, progress_,
                     &result_.timings.altitude_check_s);
    problem_.spec = problem_.tr->spec();
  }

  void Summarise(const Solution& sol) {
    result_.departure = DepartureElements(sol, options_.earth_gm_km3_s2);
    result_.transfer_days = TransferDays(sol);
    result_.apogee_altitude_km = result_.departure.ApogeeRadiusKm() - kEarthRadiusKm;
  }

  const OrbitTable& sso_;
  const TransferOptions& options_;
  const TransferProgress& progress_;
  TransferResult& result_;
  Problem problem_;
  std::shared_ptr<EarthDistanceConstraint> departure_distance_;
  std::shared_ptr<TargetStateControlConstraint> arrival_;
  std::shared_ptr<PerigeeAltitudeConstraint> perigee_;
};

}  // namespace

TransferResult DesignTransfer(const OrbitTable& sso, double arrival_phase, int window,
                              const TransferOptions& options, const TransferProgress& progress) {
  if (std::string invalid; !options.Validate(&invalid)) throw std::invalid_argument(invalid);
  options.WindowTu(window);  // validates the index
  const auto t0 = Clock::now();
  TransferResult result;
  result.arrival_phase = arrival_phase;
  result.window = window;
  Designer(sso, options, progress, &result).Run(arrival_phase, window);
  result.wall_s = Seconds(t0);
  return result;
}

}  // namespace sailtraj
