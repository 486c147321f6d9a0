#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include "sailtraj/lib/continuation_step.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/mesh_refiner.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/trajectory_guess.h"
#include "sailtraj/scenarios/transfer/arc_crossing.h"
#include "sailtraj/scenarios/transfer/secant_predictor.h"
#include "sailtraj/scenarios/transfer/verify.h"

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

}  // namespace

PathConstraintOptions SailPathOptions(const TransferOptions& o) {
  PathConstraintOptions p;
  p.min_earth_altitude_km = o.min_earth_altitude_km;
  p.min_moon_altitude_km = o.min_moon_altitude_km;
  p.rotation_rate = o.rate_limit;
  p.max_rotation_rate_deg_per_day = o.max_rotation_rate_deg_per_day;
  return p;
}

PathConstraintOptions BallisticPathOptions(const TransferOptions& o) {
  PathConstraintOptions p = PathConstraintOptions::None();
  p.earth_altitude = true;
  p.min_earth_altitude_km = o.min_earth_altitude_km;
  p.moon_altitude = true;
  p.min_moon_altitude_km = o.min_moon_altitude_km;
  return p;
}

namespace {

Solution Snapshot(const Problem& pb, double phi20, const GaussNewtonSummary& s) {
  Solution sol = MakeSolution(*pb.tr, pb.X, phi20 * kRadToDeg);
  sol.summary = MakeSolutionSummary(s);
  return sol;
}

// Osculating elements of the first node at phi20.
KeplerElements ElementsAt(const SailModel& m, double t, const State6d& x, double phi20,
                          double earth_gm_km3_s2) {
  return CartesianToElements(SynodicToEci(m.mu, t, phi20, x), earth_gm_km3_s2);
}

}  // namespace

std::string ToString(TransferStage stage) {
  switch (stage) {
    case TransferStage::kNone:
      return "none";
    case TransferStage::kGuess:
      return "guess";
    case TransferStage::kGeo:
      return "geo";
    case TransferStage::kPerigee:
      return "perigee";
    case TransferStage::kHeo:
      return "heo";
    case TransferStage::kPair:
      return "pair";
  }
  return "unknown";
}

std::string TransferOptions::Validate() const {
  std::ostringstream os;
  auto bad = [&](const char* field, double v) {
    os << field << ": invalid value " << v;
    return os.str();
  };
  if (geo_steps < 1) return bad("geo_steps", geo_steps);
  if (rate_steps < 0) return bad("rate_steps", rate_steps);
  if (perigee_steps < 1) return bad("perigee_steps", perigee_steps);
  if (!(perigee_altitude_km > -kEarthRadiusKm))
    return bad("perigee_altitude_km", perigee_altitude_km);
  if (!(inclination_deg >= 0 && inclination_deg <= 180))
    return bad("inclination_deg", inclination_deg);
  if (!std::isfinite(argp_deg)) return bad("argp_deg", argp_deg);
  if (!(phi20_grid_step_deg > 0 && phi20_grid_step_deg <= 90))
    return bad("phi20_grid_step_deg", phi20_grid_step_deg);
  if (!(ballistic_days > 0)) return bad("ballistic_days", ballistic_days);
  if (!(node_spacing > 0)) return bad("node_spacing", node_spacing);
  if (!(trim_tolerance_km > 0)) return bad("trim_tolerance_km", trim_tolerance_km);
  if (!(max_rotation_rate_deg_per_day > 0))
    return bad("max_rotation_rate_deg_per_day", max_rotation_rate_deg_per_day);
  if (max_segments < 10) return bad("max_segments", max_segments);
  if (heo_steps < 1) return bad("heo_steps", heo_steps);
  if (phi20_candidates < 1) return bad("phi20_candidates", phi20_candidates);
  if (max_step_halvings < 0) return bad("max_step_halvings", max_step_halvings);
  if (fast_step_iterations < 0) return bad("fast_step_iterations", fast_step_iterations);
  if (slow_step_iterations < 0 ||
      (slow_step_iterations > 0 && slow_step_iterations <= fast_step_iterations))
    return bad("slow_step_iterations", slow_step_iterations);
  if (!(fold_lengthen_days >= 0 && fold_lengthen_days <= 30))
    return bad("fold_lengthen_days", fold_lengthen_days);
  if (max_fold_lengthenings < 0) return bad("max_fold_lengthenings", max_fold_lengthenings);
  if (!(altitude_backoff_margin_km >= 0))
    return bad("altitude_backoff_margin_km", altitude_backoff_margin_km);
  if (altitude_backoff_rounds < 0) return bad("altitude_backoff_rounds", altitude_backoff_rounds);
  if (arrival_phases < 1 || arrival_phases > 100000) return bad("arrival_phases", arrival_phases);
  if (windows_tu.empty()) return "windows_tu: empty list";
  for (size_t k = 0; k < windows_tu.size(); ++k)
    if (!(windows_tu[k] > 0 && windows_tu[k] < 1e3)) {
      os << "windows_tu[" << k << "]: invalid value " << windows_tu[k] << " (0 < window < 1000 TU)";
      return os.str();
    }
  if (!(earth_gm_km3_s2 > 0 && std::isfinite(earth_gm_km3_s2)))
    return bad("earth_gm_km3_s2", earth_gm_km3_s2);
  std::string msg;
  if (!solver.Validate(&msg)) return "solver." + msg;
  return "";
}

std::pair<double, int> TransferOptions::Guess(int id) const {
  if (id < 0 || id >= NumGuesses())
    throw std::invalid_argument("guess: value " + std::to_string(id) + " is outside 0.." +
                                std::to_string(NumGuesses() - 1));
  return {static_cast<double>(id % arrival_phases) / arrival_phases, id / arrival_phases};
}

double TransferOptions::WindowTu(int window) const {
  if (window < 0 || window >= static_cast<int>(windows_tu.size()))
    throw std::invalid_argument("window: value " + std::to_string(window) + " is outside 0.." +
                                std::to_string(static_cast<int>(windows_tu.size()) - 1));
  return windows_tu[window];
}

GaussNewtonSummary SolveTransferStep(const GaussNewtonOptions& options,
                                     const Transcription& transcription, Eigen::VectorXd* X,
                                     const std::string& stage, int step, double target,
                                     std::vector<TransferStepRecord>* records,
                                     const TransferProgress& progress) {
  const auto t0 = Clock::now();
  GaussNewtonSolver solver(options);
  const GaussNewtonSummary s = solver.Solve(transcription, X);
  TransferStepRecord rec;
  rec.stage = stage;
  rec.step = step;
  rec.target = target;
  rec.converged = s.converged();
  rec.termination = ToString(s.termination);
  rec.iterations = s.num_iterations;
  rec.max_constraint = s.final_max_abs_residual;
  for (int p = 0; p < transcription.NumPhases(); ++p) rec.segments += transcription.NumSegments(p);
  rec.wall_s = Seconds(t0);
  rec.jacobian_s = s.time_jacobian;
  rec.factorization_s = s.time_normal_matrix + s.time_symbolic + s.time_numeric;
  rec.solve_s = s.time_solve;
  rec.line_search_s = s.time_line_search;
  records->push_back(rec);
  if (progress) progress(rec);
  return s;
}

RefinedMesh RefineSameSize(const Transcription& transcription, const Eigen::VectorXd& X,
                           int max_segments) {
  int segments = 0;
  for (int p = 0; p < transcription.NumPhases(); ++p) segments += transcription.NumSegments(p);
  MeshRefinerOptions ro;
  ro.num_segments = std::min(segments, max_segments);
  ro.max_segments = max_segments;
  ro.min_segments_per_phase = 3;
  return RefineMesh(transcription, X, ro);
}

bool BackOffAltitudes(const OrbitTable& sso, const TransferOptions& o, double target_time_offset,
                      double phi20_deg, Transcription* tr, Eigen::VectorXd* X,
                      GaussNewtonSummary* summary, const std::string& stage, int* step,
                      std::vector<TransferStepRecord>* records, const TransferProgress& progress,
                      double* check_s) {
  VerifyOptions vo;
  vo.rate_limit = false;  // only the altitudes are used
  vo.min_earth_altitude_km = o.min_earth_altitude_km;
  vo.min_moon_altitude_km = o.min_moon_altitude_km;
  vo.target_time_offset = target_time_offset;
  vo.expect_heo = false;
  vo.earth_gm_km3_s2 = o.earth_gm_km3_s2;
  const double tol = vo.altitude_tolerance_km;
  double earth_km = o.min_earth_altitude_km, moon_km = o.min_moon_altitude_km;
  for (int round = 0; round < o.altitude_backoff_rounds; ++round) {
    const auto t_check = Clock::now();
    const VerificationReport v = VerifyTransfer(MakeSolution(*tr, *X, phi20_deg), sso, vo);
    if (check_s != nullptr) *check_s += Seconds(t_check);
    const double earth_dip = o.min_earth_altitude_km - v.min_earth_altitude_km;
    const double moon_dip = o.min_moon_altitude_km - v.min_moon_altitude_km;
    if (!(earth_dip > tol || moon_dip > tol)) return true;
    double raised = 0;  // the bound raised in this round (recorded as the step's target)
    if (earth_dip > tol) raised = earth_km += earth_dip + o.altitude_backoff_margin_km;
    if (moon_dip > tol) raised = moon_km += moon_dip + o.altitude_backoff_margin_km;
    for (int p = 0; p < tr->NumPhases(); ++p)
      tr->SetPathBounds(p, earth_km, moon_km,
                        tr->spec().phases[p].path.max_rotation_rate_deg_per_day);
    Eigen::VectorXd X_try = *X;
    const GaussNewtonSummary s = SolveTransferStep(o.UnretriedSolverOptions(), *tr, &X_try, stage,
                                                   ++*step, raised, records, progress);
    if (!s.converged()) return false;
    *X = std::move(X_try);
    *summary = s;
  }
  return true;
}

KeplerElements DepartureElements(const Solution& s, double earth_gm_km3_s2) {
  return ElementsAt(s.model, s.phases.front().t.front(), s.phases.front().x.front(),
                    s.phi20_deg * kDegToRad, earth_gm_km3_s2);
}

double TransferDays(const Solution& s) {
  return TuToDays(s.phases.back().t.back() - s.phases.front().t.front());
}

TransferGuess BuildTransferGuess(const OrbitTable& sso, double arrival_phase, int window,
                                 const TransferOptions& o) {
  TransferGuess g;
  LoslArcOptions arc_opt = o.arc;
  const double window_tu = o.WindowTu(window);
  arc_opt.max_transfer_time = std::max(arc_opt.max_transfer_time, window_tu);
  const LoslArc arc = PropagateLoslArc(sso, arrival_phase, arc_opt);
  if (!arc.ok) {
    g.error = "initial guess: backward LOSL propagation failed (" + arc.stop_reason + ")";
    return g;
  }
  const Cutoff cut = FindCutoff(arc, window_tu);
  if (!cut.found) {
    g.error = "initial guess: no cut-off point within the window";
    return g;
  }
  g.cutoff_distance_km = cut.earth_distance_km;
  try {
    const TransferGrid grid =
        MakeTransferGrid(cut.t, arc.t_arrival, o.ballistic_days, o.node_spacing);
    g.spec.model = sso.model;
    PhaseSpec ballistic;
    ballistic.name = "ballistic";
    ballistic.t = grid.ballistic_t;
    ballistic.control = ControlMode::kNone;
    ballistic.path = BallisticPathOptions(o);
    PhaseSpec sail;
    sail.name = "sail";
    sail.t = grid.sail_t;
    sail.control = ControlMode::kFree;
    sail.path = SailPathOptions(o);
    g.spec.phases = {ballistic, sail};
    const auto state = DenseStateFunction(arc.trajectory);
    g.departure_distance = std::make_shared<EarthDistanceConstraint>(
        EarthDistance<double>(sso.model.mu, state(cut.t).head<3>()));
    const Vec3d u_sso = ConeClockToSsf(sso.cone, sso.clock);
    g.arrival = std::make_shared<TargetStateControlConstraint>(arc.x_arrival, u_sso);
    g.spec.point_constraints = {{{0, 0}, g.departure_distance}, {{1, -1}, g.arrival}};
    const Transcription tr(g.spec);
    const auto control =
        SteeringControlFunction(sso.model, std::make_shared<LoslSteering>(), state);
    g.X = tr.InitialGuess(state, control);
  } catch (const std::invalid_argument& e) {
    g = TransferGuess();
    g.error = std::string("initial guess: ") + e.what();
  }
  return g;
}

namespace {

class Designer {
 public:
  Designer(const OrbitTable& sso, const TransferOptions& o, const TransferProgress& progress,
           TransferResult* result)
      : sso_(sso), o_(o), progress_(progress), r_(*result) {}

  void Run(double arrival_phase, int window) {
    if (!BuildGuess(arrival_phase, window)) return;
    r_.stage = TransferStage::kGuess;
    if (!RateStage()) return;
    if (!GeoStage()) return;
    r_.stage = TransferStage::kGeo;
    if (!PerigeeStage()) return;
    r_.stage = TransferStage::kPerigee;
    if (o_.stop_after_perigee) {
      r_.reason = "completed (stopped after the perigee stage)";
      return;
    }
    if (!HeoStage()) return;
    r_.stage = TransferStage::kHeo;
    r_.reason = "completed";
  }

 private:
  bool Fail(const std::string& why) {
    r_.reason = why;
    return false;
  }

  void Record(TransferStepRecord rec) {
    r_.steps.push_back(rec);
    if (progress_) progress_(rec);
  }

  // Solves the current problem; records it. True when converged. `retried`: a failure is
  // retried with a shorter step (a continuation step), else the solve keeps the whole
  // iteration budget (TransferOptions::UnretriedSolverOptions).
  bool Solve(const std::string& stage, int step, double target, GaussNewtonSummary* out,
             bool retried = true) {
    const Eigen::VectorXd x_start = o_.on_solve ? pb_.X : Eigen::VectorXd();
    const GaussNewtonSummary s =
        SolveTransferStep(retried ? o_.solver : o_.UnretriedSolverOptions(), *pb_.tr, &pb_.X, stage,
                          step, target, &r_.steps, progress_);
    if (o_.on_solve) o_.on_solve(*pb_.tr, x_start, pb_.X, r_.steps.back());
    if (out) *out = s;
    return s.converged();
  }

  bool BuildGuess(double arrival_phase, int window) {
    const auto t0 = Clock::now();
    TransferGuess g = BuildTransferGuess(sso_, arrival_phase, window, o_);
    r_.timings.guess_s += Seconds(t0);
    if (!g.ok()) return Fail(g.error);
    r_.cutoff_distance_km = g.cutoff_distance_km;
    pb_.spec = std::move(g.spec);
    pb_.X = std::move(g.X);
    departure_distance_ = std::move(g.departure_distance);
    arrival_ = std::move(g.arrival);
    pb_.Rebuild();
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
    } timer{t0, &r_.timings.refine_s};
    try {
      RefinedMesh rm = RefineSameSize(*pb_.tr, pb_.X, o_.max_segments);
      pb_.tr = std::move(rm.transcription);
      pb_.X = std::move(rm.guess);
      pb_.spec = pb_.tr->spec();
    } catch (const std::exception& e) {
      r_.reason = std::string("mesh refinement: ") + e.what();
      return false;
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
  bool Continue(const std::string& stage, double from, double to, int nsteps,
                const std::function<void(double)>& set_target, bool trim, GaussNewtonSummary* s,
                const std::function<double(double)>& shown = {}) {
    auto recorded = [&](double v) { return shown ? shown(v) : v; };
    ContinuationStep control((to - from) / nsteps, o_.max_step_halvings, o_.fast_step_iterations,
                             o_.slow_step_iterations);
    double done = from;
    int k = 0;
    Problem saved = pb_.Copy();
    std::optional<Problem> before;  // the converged solution before `saved` (secant)
    double done_before = from;
    while (done != to) {
      const double next = control.Next(done, to);
      set_target(next);
      const bool predicted = o_.secant_predictor && before && control.MayPredict();
      if (predicted && !Predict(*before, done_before, done, next)) return false;
      if (!Solve(stage, ++k, recorded(next), s)) {
        if (s->termination == GaussNewtonTermination::kAborted)
          return Fail(stage + ": stopped by the caller at step " + std::to_string(k));
        if (!control.OnFailure(predicted)) {
          const std::string failure = StepFailure(stage, k, nsteps, *s) + " (after " +
                                      std::to_string(control.halvings() - 1) + " step halvings" +
                                      LengtheningsText() + ")";
          // Past a fold (D104): the last converged solution on a longer transfer.
          pb_ = saved.Copy();
          set_target(done);
          if (!PastFold(stage, k, recorded(done), s)) return Fail(failure);
          saved = pb_.Copy();
          before.reset();
          control = ContinuationStep((to - from) / nsteps, o_.max_step_halvings,
                                     o_.fast_step_iterations, o_.slow_step_iterations);
          if (trim && !TrimToGeo(k)) return false;
          if (o_.refine_mesh && !Refine()) return false;
          continue;
        }
        pb_ = saved.Copy();
        continue;
      }
      if (o_.secant_predictor) {
        before = std::move(saved);
        done_before = done;
      }
      done = next;
      saved = pb_.Copy();
      ++advanced_;
      control.OnSuccess(s->num_iterations);
      if (trim && !TrimToGeo(k)) return false;
      if (o_.refine_mesh && !Refine()) return false;
    }
    if (!(o_.refine_mesh || trim)) return true;
    // Converged solution on the final (refined, trimmed) mesh; trimming moves the start a
    // little, so trim and solve until it stays at GEO altitude.
    for (int round = 0; round < 3; ++round) {
      if (!Solve(stage, k, recorded(to), s, /*retried=*/false))
        return Fail(StepFailure(stage, k, nsteps, *s));
      if (!trim || (DepartureMissKm() <= o_.trim_tolerance_km && DepartureOutbound())) return true;
      // This solve is the stage's last: the trim keeps the refined spacing (D62).
      if (!TrimToGeo(k, /*keep_spacing=*/true)) return false;
    }
    return Fail(stage + ": the departure does not stay at GEO altitude after trimming");
  }

  int fold_lengthenings_ = 0;
  // Continuation steps converged since the last lengthening: another needs two (one small
  // step after each lengthening let hopeless guesses creep for hundreds of steps, D104).
  int advanced_ = 2;
  // The departure moved o_.fold_lengthen_days earlier and the current target solved again
  // (D104), when lengthenings are on and left, in the GEO, perigee and HEO stages of a
  // ballistic-then-sail transfer, and the last one let the continuation advance. False when
  // not tried or not converged.
  bool PastFold(const std::string& stage, int k, double shown, GaussNewtonSummary* s) {
    if (!(o_.fold_lengthen_days > 0) || fold_lengthenings_ >= o_.max_fold_lengthenings ||
        advanced_ < 2 || stage == "rate" || pb_.tr->NumPhases() != 2 ||
        pb_.tr->HasControlVariables(0))
      return false;
    ++fold_lengthenings_;
    advanced_ = 0;
    r_.fold_lengthenings = fold_lengthenings_;
    Lengthen(o_.fold_lengthen_days, k);
    return Solve(stage, k, shown, s, /*retried=*/false);
  }

  std::string LengtheningsText() const {
    if (fold_lengthenings_ == 0) return "";
    std::ostringstream os;
    os << " and " << fold_lengthenings_ << " lengthenings of " << o_.fold_lengthen_days << " days";
    return os.str();
  }

  // Moves the departure `days` earlier with the same arrival: the ballistic phase shifted in
  // time (the CR3BP is autonomous, so it stays a solution), the sail phase stretched over
  // the longer span with every node keeping its fraction; the node values are kept, so the
  // sail phase's defects (segment lengths, Sun direction) are what the next solve corrects.
  void Lengthen(double days, int step) {
    const double d = DaysToTu(days);
    const Transcription old = *pb_.tr;
    std::vector<PhaseValues> vals = old.Unpack(pb_.X);
    std::vector<double>& ballistic = pb_.spec.phases[0].t;
    for (double& t : ballistic) t -= d;
    std::vector<double>& sail = pb_.spec.phases[1].t;
    const double end = sail.back(), span = end - sail.front();
    for (double& t : sail) t = end - (end - t) * (span + d) / span;
    sail.front() = ballistic.back();
    sail.back() = end;
    vals[0].t = ballistic;
    vals[1].t = sail;
    pb_.Rebuild();
    pb_.X = pb_.tr->Pack(vals);
    pb_.tr->ComputeSlacks(&pb_.X);
    TransferStepRecord rec;
    rec.stage = "lengthen";
    rec.step = step;
    rec.target = -days;  // shift of the departure [days]
    rec.converged = true;
    rec.segments = pb_.Segments();
    Record(rec);
  }

  // X <- the secant prediction from the solution before the last (scenarios/transfer/
  // secant_predictor.h).
  bool Predict(const Problem& before, double done_before, double done, double next) {
    try {
      pb_.X = SecantPrediction(*before.tr, before.X, done_before, *pb_.tr, pb_.X, done, next);
    } catch (const std::exception& e) {
      return Fail(std::string("secant predictor: ") + e.what());
    }
    return true;
  }

  bool DepartureOutbound() const {
    const State6d x = DepartureState();
    return (x(0) + pb_.spec.model.mu) * x(3) + x(1) * x(4) + x(2) * x(5) > 0;
  }

  double DepartureMissKm() const {
    return std::abs(EarthDistance<double>(pb_.spec.model.mu, DepartureState().head<3>()) *
                        kLengthUnitKm -
                    kGeoRadiusKm);
  }

  // Largest sail rotation rate |udot_i| of the sail phase [deg/day].
  double MaxRateDegPerDay() const {
    double w = 0;
    const std::vector<PhaseValues> values = pb_.tr->Unpack(pb_.X);  // outlives the loop
    for (const Vec3d& ud : values[1].udot) w = std::max(w, ud.norm());
    return w * kRadToDeg / TuToDays(1.0);
  }

  void SetRateBound(double deg_per_day) {
    PathConstraintOptions& p = pb_.spec.phases[1].path;
    p.max_rotation_rate_deg_per_day = deg_per_day;
    pb_.tr->SetPathBounds(1, p.min_earth_altitude_km, p.min_moon_altitude_km, deg_per_day);
  }

  // Rate-limit continuation (sailtraj's addition to paper Sec. 7.2): the LOSL guess turns the
  // sail at up to thousands of deg/day near flybys, and enforcing 20 deg/day at once together
  // with every other path constraint is the commonest failure of the first GEO step. The
  // bound of Eq. 45 starts at the guess's largest rate (the guess satisfies it) and moves
  // geometrically (linearly in its logarithm) to the limit, each step solved and refined.
  bool RateStage() {
    if (!o_.rate_limit || o_.rate_steps == 0) return true;
    const double limit = o_.max_rotation_rate_deg_per_day;
    const double start = 1.01 * MaxRateDegPerDay();
    if (!(start > limit)) return true;
    SetRateBound(start);
    pb_.tr->ComputeSlacks(&pb_.X);
    GaussNewtonSummary s;
    auto set = [this](double log_rate) { SetRateBound(std::exp(log_rate)); };
    auto rate = [](double log_rate) { return std::exp(log_rate); };
    if (!Continue("rate", std::log(start), std::log(limit), o_.rate_steps, set, false, &s, rate))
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
    if (!Continue("geo", d0, kGeoAltitudeKm, o_.geo_steps, set, false, &s)) return false;
    // An inbound departure is moved through the perigee to the outbound crossing (TrimToGeo).
    for (int round = 0; round < 3 && !DepartureOutbound(); ++round) {
      if (!TrimToGeo(o_.geo_steps)) return false;
      if (!Solve("geo", o_.geo_steps, kGeoAltitudeKm, &s, /*retried=*/false))
        return Fail(StepFailure("geo", o_.geo_steps, o_.geo_steps, s) + " (after trimming)");
    }
    if (!DepartureOutbound()) return Fail("geo: the departure stays on the inbound leg");
    r_.geo = Snapshot(pb_, 0.0, s);
    Summarise(*r_.geo);
    return true;
  }

  static std::string StepFailure(const std::string& stage, int k, int n,
                                 const GaussNewtonSummary& s) {
    std::ostringstream os;
    os << stage << " step " << k << "/" << n << " did not converge: " << ToString(s.termination)
       << " after " << s.num_iterations << " iterations, max|F| = " << s.final_max_abs_residual;
    return os.str();
  }

  // Swaps the departure point constraints (rebuilds the transcription; X keeps its layout).
  void SetDepartureConstraints(std::vector<std::shared_ptr<PointConstraint>> cs) {
    std::vector<PointConstraintSpec> pcs;
    for (auto& c : cs) pcs.push_back({{0, 0}, c});
    pcs.push_back({{1, -1}, arrival_});
    pb_.spec.point_constraints = pcs;
    pb_.Rebuild();
  }

  State6d DepartureState() const { return pb_.tr->state(pb_.X, 0, 0); }
  double DepartureTime() const { return pb_.tr->time(0, 0); }

  // Moves the start of the ballistic phase to the outbound GEO crossing of the ballistic arc
  // through the current departure state: a Soyuz HEO departure at GEO altitude is on the way
  // up from perigee (an inbound start would fly through the parking orbit's perigee and the
  // 3,000 km minimum altitude would block the perigee reduction). Outbound above GEO: the
  // crossing is in the past; otherwise it is ahead, possibly beyond the perigee. Phase 0 is
  // rebuilt on the new interval from the ballistic arc; phase 1 keeps its values.
  bool TrimToGeo(int step, bool keep_spacing = false) {
    const auto t0 = Clock::now();
    const bool ok = TrimToGeoTimed(step, keep_spacing);
    r_.timings.trim_s += Seconds(t0);
    return ok;
  }
  bool TrimToGeoTimed(int step, bool keep_spacing) {
    const SailModel& m = pb_.spec.model;
    const State6d x0 = DepartureState();
    const double t0 = DepartureTime();
    const double r0_km = EarthDistance<double>(m.mu, x0.head<3>()) * kLengthUnitKm;
    const double rdot = (x0(0) + m.mu) * x0(3) + x0(1) * x0(4) + x0(2) * x0(5);
    if (std::abs(r0_km - kGeoRadiusKm) <= o_.trim_tolerance_km && rdot > 0) return true;
    const double t_deploy = pb_.tr->time(1, 0);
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
    const Transcription old = *pb_.tr;
    const Eigen::VectorXd X_old = pb_.X;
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
    pb_.spec.phases[0].t = t_ball;
    pb_.Rebuild();
    // Phase 1 keeps its exact values; phase 0 comes from the ballistic arc.
    std::vector<PhaseValues> vals = old.Unpack(X_old);
    const std::vector<PhaseValues> fresh = pb_.tr->Unpack(pb_.tr->InitialGuess(state, control));
    vals[0] = fresh[0];
    pb_.X = pb_.tr->Pack(vals);
    pb_.tr->ComputeSlacks(&pb_.X);
    TransferStepRecord rec;
    rec.stage = "trim";
    rec.step = step;
    rec.target = TuToDays(t_new - t0);  // shift of the departure [days]
    rec.converged = true;
    rec.segments = pb_.Segments();
    Record(rec);
    return true;
  }

  bool PerigeeStage() {
    const SailModel& m = pb_.spec.model;
    const double h0 = ElementsAt(m, DepartureTime(), DepartureState(), 0.0, o_.earth_gm_km3_s2)
                          .PerigeeRadiusKm() -
                      kEarthRadiusKm;
    perigee_ = std::make_shared<PerigeeAltitudeConstraint>(h0, 0.0, o_.earth_gm_km3_s2);
    SetDepartureConstraints({perigee_});
    GaussNewtonSummary s;
    auto set = [this](double h_km) { perigee_->set_target_km(h_km); };
    if (!Continue("perigee", h0, o_.perigee_altitude_km, o_.perigee_steps, set, true, &s))
      return false;
    BackOff(0.0, &s);
    r_.perigee = Snapshot(pb_, 0.0, s);
    Summarise(*r_.perigee);
    return true;
  }

  // phi_2,0 candidates for the HEO stage, best first: the local minima over the grid of the
  // departure's squared miss of the HEO inclination and argument of perigee [rad^2] (the
  // global minimum first), then those of the inclination miss alone (a plane change is
  // hard for the sail; rotating the line of apsides in the plane is often easier), without
  // repeats closer than 5 deg.
  std::vector<double> Phi20Candidates() const {
    const SailModel& m = pb_.spec.model;
    const double i_t = o_.inclination_deg * kDegToRad, w_t = o_.argp_deg * kDegToRad;
    const int n = static_cast<int>(std::ceil(360.0 / o_.phi20_grid_step_deg));
    std::vector<double> both(n), incl(n);
    for (int k = 0; k < n; ++k) {
      const KeplerElements e =
          ElementsAt(m, DepartureTime(), DepartureState(), Phi(k, n), o_.earth_gm_km3_s2);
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
    if (static_cast<int>(out.size()) > o_.phi20_candidates) out.resize(o_.phi20_candidates);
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
    const Problem perigee_problem = pb_.Copy();
    std::string failures;
    for (size_t c = 0; c < candidates.size(); ++c) {
      if (c > 0) pb_ = perigee_problem.Copy();
      if (HeoAttempt(candidates[c])) return true;
      std::ostringstream os;
      os.precision(5);
      os << (c ? "; " : "") << "phi20 " << candidates[c] * kRadToDeg << " deg: " << r_.reason;
      failures += os.str();
    }
    pb_ = perigee_problem.Copy();
    return Fail(failures);
  }

  bool HeoAttempt(double phi20) {
    const KeplerElements e0 =
        ElementsAt(pb_.spec.model, DepartureTime(), DepartureState(), phi20, o_.earth_gm_km3_s2);
    const double i_t = o_.inclination_deg * kDegToRad, w_t = o_.argp_deg * kDegToRad;
    auto radius = std::make_shared<EarthDistanceConstraint>(KmToDu(kGeoRadiusKm));
    auto incl = std::make_shared<InclinationConstraint>(e0.i, phi20);
    // One row (atan2 form): the sin/cos pair is rank one in a single angle, so J J^T would
    // be singular.
    auto argp = std::make_shared<ArgPerigeeConstraint>(e0.argp, phi20, ArgPerigeeForm::kAtan2,
                                                       o_.earth_gm_km3_s2);
    perigee_->set_phi20(phi20);
    perigee_->set_target_km(o_.perigee_altitude_km);
    SetDepartureConstraints({radius, incl, argp, perigee_});
    const double di = i_t - e0.i, dw = WrapPi(w_t - e0.argp);
    auto set = [&](double lambda) {
      incl->set_target(e0.i + lambda * di);
      argp->set_target(e0.argp + lambda * dw);
    };
    GaussNewtonSummary s;
    if (!Continue("heo", 0.0, 1.0, o_.heo_steps, set, false, &s)) return false;
    BackOff(phi20, &s);
    r_.heo = Snapshot(pb_, phi20, s);
    Summarise(*r_.heo);
    return true;
  }

  // The altitude back-off on the stage's converged solution; a re-solve that does not
  // converge leaves the solution as it was (`verify` then reports the dip).
  void BackOff(double phi20, GaussNewtonSummary* s) {
    int k = 0;
    BackOffAltitudes(sso_, o_, 0.0, phi20 * kRadToDeg, pb_.tr.get(), &pb_.X, s, "altitude", &k,
                     &r_.steps, progress_, &r_.timings.altitude_check_s);
    pb_.spec = pb_.tr->spec();
  }

  void Summarise(const Solution& sol) {
    r_.departure = DepartureElements(sol, o_.earth_gm_km3_s2);
    r_.transfer_days = TransferDays(sol);
    r_.apogee_altitude_km = r_.departure.ApogeeRadiusKm() - kEarthRadiusKm;
  }

  const OrbitTable& sso_;
  const TransferOptions& o_;
  const TransferProgress& progress_;
  TransferResult& r_;
  Problem pb_;
  std::shared_ptr<EarthDistanceConstraint> departure_distance_;
  std::shared_ptr<TargetStateControlConstraint> arrival_;
  std::shared_ptr<PerigeeAltitudeConstraint> perigee_;
};

}  // namespace

TransferResult DesignTransfer(const OrbitTable& sso, double arrival_phase, int window,
                              const TransferOptions& options, const TransferProgress& progress) {
  const std::string invalid = options.Validate();
  if (!invalid.empty()) throw std::invalid_argument(invalid);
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
