#include "sailtraj/scenarios/optimize/transfer_optimizer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/continuation_step.h"
#include "sailtraj/mesh/mesh_refiner.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/segment_bisection.h"
#include "sailtraj/mesh/transcription_objective.h"
#include "sailtraj/scenarios/formats/elements_json.h"
#include "sailtraj/scenarios/transfer/verify.h"
#include "sailtraj/solver/nlp_trust_box.h"

namespace sailtraj {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

// The optimisation problem of the module comment, in Gauss-Newton form (slacks, fixed times)
// or NLP form (inequalities, free departure epoch).
TranscriptionSpec ProblemSpec(const Solution& s, const TransferOptions& o, bool nlp_form,
                              std::shared_ptr<PointConstraint> extra = nullptr) {
  TranscriptionSpec spec;
  spec.model = s.model;
  for (size_t p = 0; p < s.phases.size(); ++p) {
    const PhaseValues& v = s.phases[p];
    PhaseSpec ph;
    ph.name = v.name;
    ph.t = v.t;
    ph.control = v.control;
    ph.path = v.control == ControlMode::kFree ? SailPathOptions(o) : BallisticPathOptions(o);
    ph.path.slack_form = !nlp_form;
    spec.phases.push_back(ph);
    if (nlp_form && v.control == ControlMode::kNone)
      spec.free_time.fixed_duration.push_back(static_cast<int>(p));
  }
  const double phi20 = s.phi20_deg * kDegToRad, gm = o.earth_gm_km3_s2;
  spec.point_constraints = {
      {{0, 0}, std::make_shared<EarthDistanceConstraint>(KmToDu(kGeoRadiusKm))},
      {{0, 0}, std::make_shared<InclinationConstraint>(o.inclination_deg * kDegToRad, phi20)},
      {{0, 0},
       std::make_shared<ArgPerigeeConstraint>(o.argp_deg * kDegToRad, phi20, ArgPerigeeForm::kAtan2,
                                              gm)},
      {{0, 0}, std::make_shared<PerigeeAltitudeConstraint>(o.perigee_altitude_km, phi20, gm)}};
  if (extra) spec.point_constraints.push_back({{0, 0}, std::move(extra)});
  const PhaseValues& last = s.phases.back();
  spec.point_constraints.push_back(
      {{static_cast<int>(s.phases.size()) - 1, -1},
       std::make_shared<TargetStateControlConstraint>(last.x.back(), last.u.back())});
  spec.free_time.start = nlp_form;
  return spec;
}

std::vector<PhaseValues> WithoutSlacks(std::vector<PhaseValues> phases) {
  for (PhaseValues& v : phases) v.slack.clear();
  return phases;
}

double ApogeeKm(const Solution& s, double gm) {
  return DepartureElements(s, gm).ApogeeRadiusKm() - kEarthRadiusKm;
}

// The objective of the module comment on a transcription in NLP form (free departure epoch).
void AddObjective(const OptimizeOptions& o, double phi20_rad, TranscriptionObjective* f) {
  if (o.objective == TransferObjective::kMinTime)
    f->AddDuration(1.0);  // [TU]
  else
    f->AddNodeFunction(
        {0, 0},
        std::make_shared<ApogeeAltitudeConstraint>(0.0, phi20_rad, o.transfer.earth_gm_km3_s2),
        1.0);  // [DU]
}

double ObjectiveOf(const Solution& s, const OptimizeOptions& o) {
  const Transcription tr(ProblemSpec(s, o.transfer, true));
  TranscriptionObjective f(tr);
  AddObjective(o, s.phi20_deg * kDegToRad, &f);
  double v = NAN;
  f.Evaluate(tr.Pack(WithoutSlacks(s.phases)), &v, nullptr);
  return v;
}

// The solution's phases with the departure epoch moved to t0 [TU] (ballistic phases shifted,
// sail phases scaled: the NLP form's time map), the values kept.
std::vector<PhaseValues> Retimed(const Solution& s, const TransferOptions& o, double t0) {
  const Transcription tr(ProblemSpec(s, o, true));
  Eigen::VectorXd Y = tr.Pack(WithoutSlacks(s.phases));
  Y[tr.StartTimeIndex()] = t0;
  return tr.Unpack(Y);
}

// Progress lines of the Gauss-Newton steps.
TransferProgress StepProgressOf(const OptimizeProgress& say) {
  return [say](const TransferStepRecord& rec) {
    if (say)
      say(ToString(rec.stage) + " step " + std::to_string(rec.step) + " (" + Fixed(rec.target, 8) +
          "): " + ToString(rec.termination) + " after " + std::to_string(rec.iterations) +
          " iterations, max|F| " + Fixed(rec.max_constraint, 2));
  };
}

// Why the options or the solution's phases cannot be optimised; "" when they can.
std::string ShapeProblem(const Solution& start, const OptimizeOptions& options) {
  std::string invalid;
  if (!options.Validate(&invalid)) return invalid;
  if (start.phases.size() < 2 || start.phases.front().control != ControlMode::kNone ||
      start.phases.back().control != ControlMode::kFree)
    return "the solution is not a transfer: it needs a ballistic first phase and a free-control "
           "last phase (a transfer's or a pair's spacecraft-2 file)";
  for (const PhaseValues& v : start.phases)
    if (v.control == ControlMode::kFixed)
      return "phase '" + v.name + "' has control 'fixed', which optimisation does not support";
  return "";
}

// Why the start is not a feasible point of the problem as posed (the mission's parking orbit
// too); "" when it is.
std::string FeasibilityProblem(const Solution& start, const OptimizeOptions& options) {
  std::unique_ptr<Transcription> gn;
  Eigen::VectorXd X;
  try {
    gn = std::make_unique<Transcription>(ProblemSpec(start, options.transfer, false));
    X = gn->Pack(WithoutSlacks(start.phases));
  } catch (const std::exception& e) {
    return std::string("the solution does not fit the problem: ") + e.what();
  }
  Eigen::VectorXd F;
  if (!gn->EvaluateResidual(X, &F)) return "the start's constraints are not finite";
  Eigen::Index row = 0;
  const double worst = F.cwiseAbs().maxCoeff(&row);
  // Slacks recomputed from the bounds: a violated inequality shows as a non-zero row.
  if (worst > options.feasibility_tolerance)
    return "the start is not feasible: max|F| = " + Fixed(worst, 3) + " at " +
           gn->RowLabel(static_cast<int>(row)) + " (tolerance " +
           Fixed(options.feasibility_tolerance, 3) +
           "; optimise a converged HEO-stage or spacecraft-2 solution of this mission)";
  return "";
}

// The parameter the continuation to the fold moves: the departure epoch (min-time, later, up
// to latest_t0) or an apogee target (min-apogee, lower).
struct FoldParameter {
  bool min_time = true;
  double start = 0, first_step = 0, floor = 0;
  double latest_t0 = 0;  // the latest departure epoch [TU] (also the NLP's bound)
};

// The parameter of the continuation, or why the start leaves it no room (then "" is not
// returned and `p` is unusable).
std::string FoldParameterOf(const Solution& start, const OptimizeOptions& options,
                            double apogee_before_km, FoldParameter* p) {
  p->min_time = options.objective == TransferObjective::kMinTime;
  double fixed_tu = 0;
  for (const PhaseValues& v : start.phases)
    if (v.control == ControlMode::kNone) fixed_tu += v.t.back() - v.t.front();
  const double t0_start = start.phases.front().t.front();
  const double sail_limit =
      start.phases.back().t.back() - fixed_tu - DaysToTu(options.min_sail_days);
  if (!(sail_limit > t0_start))
    return "the start's sail phase is shorter than min_sail_days (" +
           Fixed(options.min_sail_days, 6) + " days): nothing to shorten";
  if (options.latest_departure_tu < t0_start)
    return "latest_departure_tu: value " + Fixed(options.latest_departure_tu, 17) +
           " TU is before the start's departure, " + Fixed(t0_start, 17) + " TU";
  p->latest_t0 = std::min(sail_limit, options.latest_departure_tu);
  p->start = p->min_time ? t0_start : apogee_before_km;
  p->first_step = p->min_time ? DaysToTu(options.initial_step_days)
                              : options.initial_step_fraction * apogee_before_km;
  p->floor = p->min_time ? DaysToTu(options.min_step_days) : options.min_step_km;
  return "";
}

// The continuation's end and the way there.
struct Fold {
  Solution current;            // the last accepted point: the fold
  std::vector<Solution> path;  // every accepted point, in order (path[0] = the start)
  int steps = 0, iterations = 0;
};

// 1. Continuation to the fold: the parameter moved in steps, each solved by Gauss-Newton from
// the last feasible point, the step doubled after quick solves and halved after failed ones
// (the one controller, lib/continuation_step.h, without regrowth; the floor ends it), a failed
// secant prediction retried once from the last point itself.
Fold ContinueToFold(const Solution& start, const OptimizeOptions& options, const FoldParameter& p,
                    const TransferProgress& step_progress) {
  const TransferOptions& o = options.transfer;
  const double phi20 = start.phi20_deg * kDegToRad, gm = o.earth_gm_km3_s2;
  ContinuationStep::Options rule;
  rule.fast_iterations = options.fast_step_iterations;
  rule.regrow = false;
  ContinuationStep control(p.first_step, rule);
  Fold fold{start, {start}};
  std::vector<TransferStepRecord> records;
  std::optional<Solution> previous;  // the point before the last, for the secant predictor
  double value = p.start, previous_value = value;
  int k = 0;
  for (; k < options.max_continuation_steps && control.step() >= p.floor; ++k) {
    const double trial =
        p.min_time ? std::min(value + control.step(), p.latest_t0) : value - control.step();
    if (p.min_time && !(trial > value)) break;
    Solution moved = fold.current;
    std::shared_ptr<PointConstraint> apogee;
    if (p.min_time)
      moved.phases = Retimed(fold.current, o, trial);
    else
      apogee = std::make_shared<ApogeeAltitudeConstraint>(trial, phi20, gm);
    const Transcription tr(ProblemSpec(moved, o, false, apogee));
    Eigen::VectorXd Xk = tr.Pack(WithoutSlacks(moved.phases));
    const bool predict = previous.has_value() && control.MayPredict();
    if (predict) {
      Solution before = *previous;
      if (p.min_time) before.phases = Retimed(*previous, o, trial);
      const Eigen::VectorXd Xp = tr.Pack(WithoutSlacks(before.phases));
      Xk = SecantExtrapolate<Eigen::VectorXd>(Xp, previous_value, Xk, value, trial);
      tr.ComputeSlacks(&Xk);
    }
    const GaussNewtonSummary sk =
        SolveTransferStep(o.solver, tr, &Xk, StepStage::kContinuation, k + 1,
                          p.min_time ? TuToDays(start.phases.back().t.back() - trial) : trial,
                          &records, step_progress);
    if (!sk.converged()) {
      if (sk.termination == GaussNewtonTermination::kAborted) {  // the caller stopped it
        ++k;
        break;
      }
      control.OnFailure(/*retry=*/predict);
      continue;
    }
    previous = fold.current;
    previous_value = value;
    fold.current = MakeSolution(tr, Xk, start.phi20_deg);
    fold.current.design = start.design;
    fold.path.push_back(fold.current);
    value = trial;
    control.OnSuccess(sk.num_iterations);
  }
  fold.steps = k;
  for (const TransferStepRecord& rec : records) fold.iterations += rec.iterations;
  return fold;
}

// 3. The NLP from a verified start (the continuation's last point that re-propagates): a KKT
// point certifies the optimum (and may improve on the start). Mesh refinement inside the
// optimisation (D130): when the KKT point does not re-propagate to options.nlp_mesh_tolerance in
// some segments, those segments of the start's mesh are bisected, the start is re-converged on
// the finer mesh and the NLP solved again from it, until every segment re-propagates and the
// objective moved by at most options.nlp_objective_tolerance (relative) from the previous mesh.
// Returns the point chosen: the last mesh's KKT point when it is certified (kkt_certified);
// else the last earlier mesh's KKT point that re-propagated and was no worse than the start, or
// the start when there is none. Sets r->nlp, r->meshes, r->nlp_refine_failure and
// r->kkt_certified.
Solution SolveNlpWithRefinement(const Solution& start, double start_objective,
                                const OptimizeOptions& options, double latest_t0,
                                const OptimizeProgress& say, OptimizeResult* r) {
  if (options.nlp.max_iterations <= 0) return start;
  // The last mesh's optimum that re-propagates and is no worse than the start: what a
  // refinement that stops short returns (not certified: the objective had not settled).
  std::optional<Solution> best;
  auto fail = [&]() { return best ? *best : start; };
  Solution base = start;  // the start on the current mesh
  auto tr = std::make_unique<Transcription>(ProblemSpec(base, options.transfer, true));
  Eigen::VectorXd Y = tr->Pack(WithoutSlacks(base.phases));
  double previous = std::numeric_limits<double>::quiet_NaN();
  for (int mesh = 1;; ++mesh) {
    TranscriptionObjective objective(*tr);
    AddObjective(options, start.phi20_deg * kDegToRad, &objective);
    if (options.rate_regularization > 0)
      objective.AddControlRateIntegral(options.rate_regularization);
    NlpBounds bounds;
    tr->ConstraintBounds(&bounds.f_lower, &bounds.f_upper);
    const double inf = std::numeric_limits<double>::infinity();
    bounds.x_lower = Eigen::VectorXd::Constant(Y.size(), -inf);
    bounds.x_upper = Eigen::VectorXd::Constant(Y.size(), inf);
    bounds.x_upper[tr->StartTimeIndex()] = latest_t0;
    // Min-time: no earlier than the verified start (an earlier departure is a longer transfer
    // than a feasible one; without the bound IPOPT can wander to departures hundreds of TU
    // earlier, D130).
    if (options.objective == TransferObjective::kMinTime)
      bounds.x_lower[tr->StartTimeIndex()] = start.phases.front().t.front();
    NlpOptions nlp = options.nlp;
    auto user_progress = nlp.progress;
    nlp.progress = [&](const NlpIterate& it) {
      if (it.iteration % 10 == 0 && say)
        say("NLP iteration " + std::to_string(it.iteration) + ": objective " +
            Fixed(it.objective, 10) + ", inf_pr " + Fixed(it.constraint_violation, 2) +
            ", inf_du " + Fixed(it.dual_infeasibility, 2));
      return user_progress ? user_progress(it) : true;
    };
    const auto t_mesh = Clock::now();
    int iterations = 0;
    if (options.nlp_trust_radius > 0) {
      TrustBoxOptions box;
      box.radius = options.nlp_trust_radius;
      const TrustBoxSummary tb = SolveNlpInTrustBox(*tr, objective, bounds, nlp, box, &Y, say);
      r->nlp = tb.last;
      r->nlp.converged = tb.converged();  // a box side still active is no optimum
      if (tb.last.converged && !tb.converged())
        r->nlp.termination =
            "the optimum still touches the trust box after " + std::to_string(tb.boxes) + " boxes";
      iterations = tb.iterations;
    } else {
      r->nlp = SolveNlp(*tr, objective, bounds, nlp, &Y);
      iterations = r->nlp.iterations;
    }
    if (say) say(r->nlp.ToString());
    NlpMeshRecord rec;
    rec.segments = 0;
    for (int p = 0; p < tr->NumPhases(); ++p) rec.segments += tr->NumSegments(p);
    rec.iterations = iterations;
    rec.converged = r->nlp.converged;
    rec.second_order_certified = r->nlp.second_order_certified;
    if (!r->nlp.converged) {
      rec.seconds = Seconds(t_mesh);
      r->meshes.push_back(rec);
      return fail();
    }
    Solution at_kkt = start;
    at_kkt.phases = tr->Unpack(Y);
    const SegmentMismatch m = PhaseSegmentMismatch(start.model, at_kkt.phases);
    const double tol = options.nlp_mesh_tolerance;
    // The altitude bounds hold at the nodes: the lowest point of the re-propagated arcs against
    // them, printed (a dip is lifted, after the NLP, by the restoration's altitude back-off).
    double lowest = std::numeric_limits<double>::infinity();
    for (const std::vector<double>& phase : SegmentAltitudeMargins(at_kkt, options.verify))
      for (double v : phase) lowest = std::min(lowest, v);
    rec.flagged = m.CountAbove(tol);
    rec.max_mismatch = m.max;
    rec.objective = ObjectiveOf(at_kkt, options);
    rec.seconds = Seconds(t_mesh);
    r->meshes.push_back(rec);
    const bool settled = std::abs(rec.objective - previous) <=
                         options.nlp_objective_tolerance * std::max(1.0, std::abs(rec.objective));
    if (say)
      say("mesh " + std::to_string(mesh) + ": " + std::to_string(rec.segments) +
          " segments, objective " + Fixed(rec.objective, 12) + ", worst re-propagation " +
          Fixed(m.max, 3) + " at phase " + std::to_string(m.worst_phase) + " segment " +
          std::to_string(m.worst_segment) + ", " + std::to_string(rec.flagged) +
          " segments above " + Fixed(tol, 2) +
          (std::isfinite(lowest)
               ? ", lowest arc " + Fixed(lowest, 3) + " km above an altitude bound"
               : std::string(", an arc's altitude unknown (its propagation failed)")));
    // Kept before the mesh-limit check, so that a refinement stopped there returns this mesh's
    // optimum rather than the previous one's.
    if (rec.flagged == 0 && rec.objective <= start_objective + 1e-9 * std::abs(start_objective))
      best = at_kkt;
    if (rec.flagged == 0 && (settled || !options.nlp_objective_check)) {
      if (rec.objective > start_objective + 1e-9 * std::abs(start_objective)) {
        r->nlp_refine_failure = "IPOPT's optimum " + Fixed(rec.objective, 12) +
                                " is worse than the verified start's " + Fixed(start_objective, 12);
        return fail();
      }
      r->kkt_certified = true;
      return at_kkt;
    }
    // The next mesh's size: the flagged segments bisected, or (nothing flagged, the objective
    // not yet compared between two meshes) every segment.
    const int next_segments = rec.segments + (rec.flagged ? rec.flagged : rec.segments);
    if (mesh >= options.nlp_max_meshes || next_segments > options.transfer.max_segments) {
      r->nlp_refine_failure =
          (rec.flagged ? "the optimum did not re-propagate to " + Fixed(tol, 2) + " (worst " +
                             Fixed(m.max, 3) + ")"
                       : "the objective was not yet compared between two meshes") +
          " after " + std::to_string(mesh) + " meshes (at most " +
          std::to_string(options.nlp_max_meshes) + ", and " +
          std::to_string(options.transfer.max_segments) + " segments)";
      if (say) say(r->nlp_refine_failure);
      return fail();
    }
    previous = rec.objective;
    // The next mesh. Flagged segments: the start's (physically accurate) mesh with the same
    // segments bisected (the KKT point has the start's mesh, scaled in time), the start
    // re-interpolated onto it and re-converged by Gauss-Newton at its own times, so that IPOPT
    // starts again from a point that re-propagates rather than from the flagged one (D130).
    // Nothing flagged but the objective not yet settled: the KKT point itself, which
    // re-propagates, with every segment bisected (D133).
    if (rec.flagged == 0) base = at_kkt;
    std::vector<std::vector<double>> times =
        BisectedNodeTimes(base.phases, m, rec.flagged ? tol : -1.0);
    Solution grid = base;
    for (size_t p = 0; p < grid.phases.size(); ++p) grid.phases[p].t = times[p];
    const Transcription base_tr(ProblemSpec(base, options.transfer, false));
    const Transcription gn(ProblemSpec(grid, options.transfer, false));
    Eigen::VectorXd Xg = ResampleSolution(base_tr, base_tr.Pack(WithoutSlacks(base.phases)), gn);
    std::vector<TransferStepRecord> recs;
    const GaussNewtonSummary sg =
        SolveTransferStep(options.transfer.UnretriedSolverOptions(), gn, &Xg, StepStage::kRestore,
                          mesh, 0.0, &recs, StepProgressOf(say));
    if (!sg.converged()) {
      r->nlp_refine_failure =
          "the start could not be re-converged on the refined mesh: " + sg.message;
      if (say) say(r->nlp_refine_failure);
      return fail();
    }
    base = MakeSolution(gn, Xg, start.phi20_deg);
    base.design = start.design;
    tr = std::make_unique<Transcription>(ProblemSpec(base, options.transfer, true));
    Y = tr->Pack(WithoutSlacks(base.phases));
  }
}

// A point restored to the Gauss-Newton form, and whether it verifies.
struct Finished {
  bool verified = false;
  bool equidistributed = false;  // restored on an equidistributed mesh (not the point's own)
  std::string failure;
  GaussNewtonSummary summary;
  int iterations = 0;
  std::optional<Solution> solution;
};

// What restoring needs besides the point.
struct RestoreContext {
  const Solution& start;
  const OrbitTable* target;
  double target_time_offset;
  const OptimizeOptions& options;
  TransferProgress step_progress;
};

// The first failed check of a verification, in words ("" when it passed).
std::string FirstFailure(const VerificationReport& v) {
  for (const VerifyCheck& c : v.checks)
    if (!c.pass && c.relation != "info")
      return c.name + " " + Fixed(c.value, 6) + " " + c.unit + " (" + c.detail + ")";
  return v.failure;
}

// 2. and 3.: back to the Gauss-Newton form: slacks from the margins, a solve, the mesh
// equidistributed (unless `equidistribute` is false or the options say not to) and solved
// again, the altitude back-off between nodes, `verify`.
Finished Restore(const Solution& chosen, const RestoreContext& c, bool equidistribute = true) {
  const TransferOptions& o = c.options.transfer;
  Finished f;
  auto tr = std::make_unique<Transcription>(ProblemSpec(chosen, o, false));
  Eigen::VectorXd Xf = tr->Pack(WithoutSlacks(chosen.phases));
  std::vector<TransferStepRecord> recs;
  int n = 0;
  GaussNewtonSummary s = SolveTransferStep(o.UnretriedSolverOptions(), *tr, &Xf,
                                           StepStage::kRestore, ++n, 0.0, &recs, c.step_progress);
  if (s.converged() && c.options.refine_mesh && equidistribute) {
    RefinedMesh rm = RefineSameSize(*tr, Xf, o.max_segments);
    Eigen::VectorXd Xr = rm.guess;
    const GaussNewtonSummary sr = SolveTransferStep(
        o.solver, *rm.transcription, &Xr, StepStage::kRefine, ++n, 0.0, &recs, c.step_progress);
    if (sr.converged()) {
      tr = std::move(rm.transcription);
      Xf = std::move(Xr);
      s = sr;
      f.equidistributed = true;
    }
  }
  if (s.converged() && c.target)
    BackOffAltitudes(*c.target, o, c.target_time_offset, c.start.phi20_deg, tr.get(), &Xf, &s,
                     StepStage::kAltitude, &n, &recs, c.step_progress);
  for (const TransferStepRecord& rec : recs) f.iterations += rec.iterations;
  f.summary = s;
  if (!s.converged()) {
    f.failure = "the point could not be restored to max|F| <= 1e-10: " + s.message;
    return f;
  }
  Solution sol = MakeSolution(*tr, Xf, c.start.phi20_deg);
  sol.summary = MakeSolutionSummary(s);
  sol.design = c.start.design;
  f.verified = !c.target;
  if (c.target) {
    VerifyOptions vo = c.options.verify;
    vo.target_time_offset = c.target_time_offset;
    const VerificationReport v = VerifyTransfer(sol, *c.target, vo);
    f.verified = v.ok();
    f.failure = FirstFailure(v);
  }
  f.solution = std::move(sol);
  return f;
}

// Restore, and when the point restored on an equidistributed mesh fails verification, the
// point on its own mesh (D135: the equidistributed mesh moves the nodes, and its arcs can dip
// below an altitude bound that the NLP's own mesh keeps, as on guess 152 of the no-rate study),
// taken when that verifies. The iterations of both count.
Finished RestoreVerified(const Solution& chosen, const RestoreContext& c,
                         const OptimizeProgress& say) {
  Finished f = Restore(chosen, c);
  if (f.verified || !f.equidistributed || !c.target) return f;
  if (say)
    say("restored on the equidistributed mesh it fails verification (" + f.failure +
        "); restoring it on its own mesh");
  Finished own = Restore(chosen, c, /*equidistribute=*/false);
  own.iterations += f.iterations;
  if (own.verified) return own;
  f.iterations = own.iterations;
  return f;
}

// A continuation step can converge to a collocation solution that does not re-propagate (a
// segment stretched across a close flyby): the last point of the path that restores and
// verifies, assuming the later ones fail first: bisection over [0, hi), hi the first index
// known to fail (the path's end when it was the one tried; the start, path[0], is a candidate
// too). Sets *rejected_steps when one is found; nullopt when none is.
std::optional<Finished> LastVerifiedOnPath(const std::vector<Solution>& path, bool tried_end,
                                           const RestoreContext& c, int* rejected_steps) {
  long lo = -1, hi = static_cast<long>(path.size()) - (tried_end ? 1 : 0);
  std::optional<Finished> best;
  while (hi - lo > 1) {
    const long mid = lo + (hi - lo) / 2;
    Finished f = Restore(path[mid], c);
    if (f.verified) {
      lo = mid;
      best = std::move(f);
    } else {
      hi = mid;
    }
  }
  if (best) *rejected_steps = static_cast<int>(path.size()) - 1 - static_cast<int>(lo);
  return best;
}

// The result's figures, the file's design block and the message, from the restored solution.
void Conclude(Solution sol, const Finished& done, const OptimizeOptions& options,
              OptimizeResult* r) {
  const double gm = options.transfer.earth_gm_km3_s2;
  r->days_after = TransferDays(sol);
  r->apogee_after_km = ApogeeKm(sol, gm);
  r->objective_after = ObjectiveOf(sol, options);
  // The design block describes this file: its own departure and transfer time.
  if (sol.design.is_object() && sol.design.contains("transfer_days"))
    sol.design["transfer_days"] = r->days_after;
  if (sol.design.is_object() && sol.design.contains("departure"))
    sol.design["departure"] = ElementsToJson(DepartureElements(sol, gm));
  sol.design["optimization"] = {{"objective", ToString(options.objective)},
                                {"days_before", r->days_before},
                                {"days_after", r->days_after},
                                {"apogee_altitude_before_km", r->apogee_before_km},
                                {"apogee_altitude_after_km", r->apogee_after_km},
                                {"continuation_steps", r->continuation_steps},
                                {"continuation_iterations", r->continuation_iterations},
                                {"kkt_certified", r->kkt_certified},
                                {"nlp_termination", r->nlp.termination},
                                {"nlp_iterations", r->nlp.iterations},
                                {"kkt_error", r->nlp.kkt_error},
                                {"second_order_certified", r->nlp.second_order_certified},
                                {"regularized_iterations", r->nlp.regularized_iterations},
                                {"hessian", ToString(options.nlp.hessian)},
                                {"restore_iterations", r->restore_iterations},
                                {"rejected_steps", r->rejected_steps}};
  if (!done.verified) {
    r->status = Status::kFailed;
    r->message = "the optimised transfer fails verification: " + r->verify_failure;
    return;
  }
  r->solution = std::move(sol);
  r->status = Status::kOk;
  r->message =
      r->kkt_certified
          ? "optimal: IPOPT's KKT conditions hold at the result"
          : "the continuation's end: Gauss-Newton found no feasible point a step further" +
                (r->rejected_steps ? "; its last " + std::to_string(r->rejected_steps) +
                                         " accepted steps did not verify and were dropped"
                                   : std::string()) +
                (options.nlp.max_iterations > 0 ? "; IPOPT from there: " + r->nlp.termination
                                                : std::string("; no NLP run")) +
                " (not KKT-certified)";
}

}  // namespace

std::string ToString(TransferObjective objective) {
  return objective == TransferObjective::kMinApogee ? "min-apogee" : "min-time";
}

bool FromString(std::string_view text, TransferObjective* objective) {
  if (text == "min-time") {
    *objective = TransferObjective::kMinTime;
    return true;
  }
  if (text == "min-apogee") {
    *objective = TransferObjective::kMinApogee;
    return true;
  }
  return false;
}

bool OptimizeOptions::Validate(std::string* message) const {
  std::string why;
  if (transfer.Validate(&why)) why = nlp.Validate();
  if (!why.empty()) {
  } else if (!(feasibility_tolerance > 0)) {
    why = "feasibility_tolerance: value " + Fixed(feasibility_tolerance, 6) + " must be > 0";
  } else if (!(rate_regularization >= 0) || !std::isfinite(rate_regularization)) {
    why = "rate_regularization: value " + Fixed(rate_regularization, 6) + " must be >= 0";
  } else if (!(min_sail_days > 0)) {
    why = "min_sail_days: value " + Fixed(min_sail_days, 6) + " must be > 0";
  } else if (std::isnan(latest_departure_tu) || latest_departure_tu == -HUGE_VAL) {
    why = "latest_departure_tu: value " + Fixed(latest_departure_tu, 17) +
          " must be a number or +inf";
  } else if (latest_departure_tu != HUGE_VAL && objective != TransferObjective::kMinTime) {
    why = "latest_departure_tu: a departure bound needs objective min-time";
  } else if (!(nlp_mesh_tolerance > 0) || !std::isfinite(nlp_mesh_tolerance)) {
    why = "nlp_mesh_tolerance: value " + Fixed(nlp_mesh_tolerance, 6) + " must be > 0";
  } else if (!(nlp_objective_tolerance > 0) || !std::isfinite(nlp_objective_tolerance)) {
    why = "nlp_objective_tolerance: value " + Fixed(nlp_objective_tolerance, 6) + " must be > 0";
  } else if (nlp_max_meshes < 1) {
    why = "nlp_max_meshes: value " + std::to_string(nlp_max_meshes) + " must be >= 1";
  } else if (!(nlp_trust_radius >= 0) || !std::isfinite(nlp_trust_radius)) {
    why = "nlp_trust_radius: value " + Fixed(nlp_trust_radius, 6) + " must be >= 0";
  }
  if (message) *message = why;
  return why.empty();
}

OptimizeResult OptimizeTransfer(const Solution& start, const OrbitTable* target,
                                double target_time_offset, const OptimizeOptions& options,
                                const OptimizeProgress& progress) {
  const auto t_start = Clock::now();
  OptimizeResult r;
  auto finish = [&](Status status, const std::string& message) {
    r.status = status;
    r.message = message;
    r.wall_s = Seconds(t_start);
    return r;
  };
  if (const std::string why = ShapeProblem(start, options); !why.empty())
    return finish(Status::kInvalidInput, why);
  r.days_before = TransferDays(start);
  r.apogee_before_km = ApogeeKm(start, options.transfer.earth_gm_km3_s2);
  if (const std::string why = FeasibilityProblem(start, options); !why.empty())
    return finish(Status::kInvalidInput, why);
  r.objective_before = ObjectiveOf(start, options);
  FoldParameter parameter;
  if (const std::string why = FoldParameterOf(start, options, r.apogee_before_km, &parameter);
      !why.empty())
    return finish(Status::kInvalidInput, why);

  // The caller's stop (D50's hook; Python's Ctrl-C and progress callback set it): checked
  // between the phases, so that no later phase starts once a solve was stopped.
  const auto& should_abort = options.transfer.solver.should_abort;
  auto stopped = [&](const char* where) {
    if (!(should_abort && should_abort()) && r.nlp.termination != "aborted") return false;
    finish(Status::kAborted, std::string("stopped by the caller ") + where);
    return true;
  };
  const TransferProgress step_progress = StepProgressOf(progress);
  const Fold fold = ContinueToFold(start, options, parameter, step_progress);
  r.continuation_steps = fold.steps;
  r.continuation_iterations = fold.iterations;
  if (stopped("during the continuation to the fold")) return r;
  const double fold_objective = ObjectiveOf(fold.current, options);
  if (progress)
    progress("continuation: " + std::to_string(fold.steps) + " steps, " +
             std::to_string(fold.iterations) + " Gauss-Newton iterations, objective " +
             Fixed(r.objective_before, 10) + " -> " + Fixed(fold_objective, 10));
  // The NLP starts from a point that re-propagates (D130): the fold when it does, else the last
  // point of the continuation's path that does (a continuation step can converge to a
  // collocation solution that does not re-propagate).
  const RestoreContext context{start, target, target_time_offset, options, step_progress};
  Finished verified_start = Restore(fold.current, context);
  if (stopped("while the fold was restored")) return r;
  if (!verified_start.verified) {
    if (progress)
      progress("the continuation's end does not verify (" + verified_start.failure +
               "): searching its path for the last point that does");
    std::optional<Finished> best =
        LastVerifiedOnPath(fold.path, /*tried_end=*/true, context, &r.rejected_steps);
    if (best) verified_start = std::move(*best);
  }
  if (stopped("while the continuation's path was verified")) return r;
  auto conclude_with = [&](Finished done) {
    r.restore = done.summary;
    r.restore_iterations = done.iterations;
    r.verified = done.verified && target;
    r.verify_failure = done.verified ? "" : done.failure;
    if (!done.solution) return finish(Status::kFailed, done.failure);
    Conclude(std::move(*done.solution), done, options, &r);
    r.wall_s = Seconds(t_start);
    return r;
  };
  // The fold only (no NLP asked for): the verified continuation point is the result.
  if (options.nlp.max_iterations <= 0) return conclude_with(std::move(verified_start));
  if (!verified_start.verified) {
    conclude_with(std::move(verified_start));
    return finish(Status::kFailed,
                  "no point of the continuation verifies, so no NLP ran: " + r.verify_failure);
  }

  const Solution nlp_start = *verified_start.solution;
  const double start_objective = ObjectiveOf(nlp_start, options);
  if (progress) progress("NLP from the verified point at objective " + Fixed(start_objective, 10));
  const Solution chosen = SolveNlpWithRefinement(nlp_start, start_objective, options,
                                                 parameter.latest_t0, progress, &r);
  if (stopped("during the NLP")) return r;
  Finished done;
  if (r.kkt_certified) {
    done = RestoreVerified(chosen, context, progress);
    if (stopped("while the result was restored")) return r;
    if (!done.verified) r.kkt_certified = false;
  }
  if (r.kkt_certified) return conclude_with(std::move(done));
  // A fallback to the continuation's point is a failure that says so, never a success: the
  // verified point is kept as the partial result (OUT.partial.json on the command line).
  // The partial point: a coarser mesh's optimum that re-propagates when the refinement gave
  // one and it still verifies after restoration, else the verified start.
  Finished partial = std::move(verified_start);
  bool kept_mesh_optimum = false;
  if (!r.kkt_certified && done.failure.empty() && !r.meshes.empty() &&
      ObjectiveOf(chosen, options) < ObjectiveOf(*partial.solution, options)) {
    Finished coarser = RestoreVerified(chosen, context, progress);
    if (coarser.verified) partial = std::move(coarser), kept_mesh_optimum = true;
  }
  conclude_with(std::move(partial));
  r.partial = std::move(r.solution);
  r.solution.reset();
  r.partial->design["partial"] = true;
  if (!done.failure.empty()) r.verify_failure = done.failure;  // the NLP optimum's failed check
  const std::string why =
      !r.nlp.converged ? "IPOPT: " + r.nlp.termination
      : !r.nlp_refine_failure.empty()
          ? r.nlp_refine_failure
          : "the NLP's optimum did not verify after the Gauss-Newton restoration: " + done.failure;
  return finish(
      Status::kNotConverged,
      "no verified optimum (" + why + "); the best verified point is " +
          (kept_mesh_optimum ? "the last mesh optimum that re-propagated" : "the continuation's") +
          ", kept as partial");
}

}  // namespace sailtraj
