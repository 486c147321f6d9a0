#include "sailtraj/scenarios/optimize/transfer_optimizer.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "sailtraj/lib/constants.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/transcription_objective.h"
#include "sailtraj/scenarios/formats/elements_json.h"
#include "sailtraj/scenarios/transfer/verify.h"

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

std::string OptimizeOptions::Validate() const {
  std::string why = transfer.Validate();
  if (!why.empty()) return why;
  why = nlp.Validate();
  if (!why.empty()) return why;
  if (!(feasibility_tolerance > 0))
    return "feasibility_tolerance: value " + Fixed(feasibility_tolerance, 6) + " must be > 0";
  if (!(rate_regularization >= 0) || !std::isfinite(rate_regularization))
    return "rate_regularization: value " + Fixed(rate_regularization, 6) + " must be >= 0";
  if (!(min_sail_days > 0))
    return "min_sail_days: value " + Fixed(min_sail_days, 6) + " must be > 0";
  if (std::isnan(latest_departure_tu) || latest_departure_tu == -HUGE_VAL)
    return "latest_departure_tu: value " + Fixed(latest_departure_tu, 17) +
           " must be a number or +inf";
  if (latest_departure_tu != HUGE_VAL && objective != TransferObjective::kMinTime)
    return "latest_departure_tu: a departure bound needs objective min-time";
  return "";
}

OptimizeResult OptimizeTransfer(const Solution& start, const OrbitTable* target,
                                double target_time_offset, const OptimizeOptions& options,
                                const OptimizeProgress& progress) {
  const auto t_start = Clock::now();
  OptimizeResult r;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  auto bad = [&](const std::string& why) {
    r.bad_input = true;
    r.reason = why;
    r.wall_s = Seconds(t_start);
    return r;
  };
  const std::string invalid = options.Validate();
  if (!invalid.empty()) return bad(invalid);
  const TransferOptions& o = options.transfer;
  if (start.phases.size() < 2 || start.phases.front().control != ControlMode::kNone ||
      start.phases.back().control != ControlMode::kFree)
    return bad(
        "the solution is not a transfer: it needs a ballistic first phase and a free-control "
        "last phase (a transfer's or a pair's spacecraft-2 file)");
  for (const PhaseValues& v : start.phases)
    if (v.control == ControlMode::kFixed)
      return bad("phase '" + v.name + "' has control 'fixed', which optimisation does not support");
  const double gm = o.earth_gm_km3_s2, phi20 = start.phi20_deg * kDegToRad;
  r.days_before = TransferDays(start);
  r.apogee_before_km = ApogeeKm(start, gm);

  // The start must be feasible for the problem as posed (the mission's parking orbit too).
  std::unique_ptr<Transcription> gn;
  Eigen::VectorXd X;
  try {
    gn = std::make_unique<Transcription>(ProblemSpec(start, o, false));
    X = gn->Pack(WithoutSlacks(start.phases));
  } catch (const std::exception& e) {
    return bad(std::string("the solution does not fit the problem: ") + e.what());
  }
  {
    Eigen::VectorXd F;
    if (!gn->EvaluateResidual(X, &F)) return bad("the start's constraints are not finite");
    Eigen::Index row = 0;
    const double worst = F.cwiseAbs().maxCoeff(&row);
    // Slacks recomputed from the bounds: a violated inequality shows as a non-zero row.
    if (worst > options.feasibility_tolerance)
      return bad("the start is not feasible: max|F| = " + Fixed(worst, 3) + " at " +
                 gn->RowLabel(static_cast<int>(row)) + " (tolerance " +
                 Fixed(options.feasibility_tolerance, 3) +
                 "; optimise a converged HEO-stage or spacecraft-2 solution of this mission)");
  }
  r.objective_before = ObjectiveOf(start, options);

  // 1. Continuation to the fold: the objective's parameter (the departure epoch, later; or an
  // apogee target, lower) moved in steps, each solved by Gauss-Newton from the last feasible
  // point, the step grown after quick solves and halved after failed ones.
  Solution current = start;
  std::vector<TransferStepRecord> records;
  auto step_progress = [&](const TransferStepRecord& rec) {
    say(rec.stage + " step " + std::to_string(rec.step) + " (" + Fixed(rec.target, 8) +
        "): " + rec.termination + " after " + std::to_string(rec.iterations) +
        " iterations, max|F| " + Fixed(rec.max_constraint, 2));
  };
  const bool min_time = options.objective == TransferObjective::kMinTime;
  double fixed_tu = 0;
  for (const PhaseValues& v : start.phases)
    if (v.control == ControlMode::kNone) fixed_tu += v.t.back() - v.t.front();
  const double t0_start = start.phases.front().t.front();
  const double sail_limit =
      start.phases.back().t.back() - fixed_tu - DaysToTu(options.min_sail_days);
  if (!(sail_limit > t0_start))
    return bad("the start's sail phase is shorter than min_sail_days (" +
               Fixed(options.min_sail_days, 6) + " days): nothing to shorten");
  if (options.latest_departure_tu < t0_start)
    return bad("latest_departure_tu: value " + Fixed(options.latest_departure_tu, 17) +
               " TU is before the start's departure, " + Fixed(t0_start, 17) + " TU");
  const double latest_t0 = std::min(sail_limit, options.latest_departure_tu);
  double value = min_time ? t0_start : r.apogee_before_km;
  double step = min_time ? DaysToTu(options.initial_step_days)
                         : options.initial_step_fraction * r.apogee_before_km;
  const double floor = min_time ? DaysToTu(options.min_step_days) : options.min_step_km;
  std::vector<Solution> path = {start};  // every accepted point, in order
  // Secant predictor: the last two accepted points, extrapolated to the trial value.
  std::optional<Solution> previous;
  double previous_value = value;
  bool retry_without_predictor = false;
  int k = 0;
  for (; k < options.max_continuation_steps && step >= floor; ++k) {
    const double trial = min_time ? std::min(value + step, latest_t0) : value - step;
    if (min_time && !(trial > value)) break;
    Solution moved = current;
    std::shared_ptr<PointConstraint> apogee;
    if (min_time)
      moved.phases = Retimed(current, o, trial);
    else
      apogee = std::make_shared<ApogeeAltitudeConstraint>(trial, phi20, gm);
    const Transcription tr(ProblemSpec(moved, o, false, apogee));
    Eigen::VectorXd Xk = tr.Pack(WithoutSlacks(moved.phases));
    const bool predict = previous.has_value() && !retry_without_predictor;
    retry_without_predictor = false;
    if (predict) {
      Solution before = *previous;
      if (min_time) before.phases = Retimed(*previous, o, trial);
      const Eigen::VectorXd Xp = tr.Pack(WithoutSlacks(before.phases));
      Xk += ((trial - value) / (value - previous_value)) * (Xk - Xp);
      tr.ComputeSlacks(&Xk);
    }
    const GaussNewtonSummary sk = SolveTransferStep(
        o.solver, tr, &Xk, "continuation", k + 1,
        min_time ? TuToDays(start.phases.back().t.back() - trial) : trial, &records, step_progress);
    if (!sk.converged()) {
      // A failed prediction is tried once more from the last point itself, then halved.
      if (predict)
        retry_without_predictor = true;
      else
        step *= 0.5;
      continue;
    }
    previous = current;
    previous_value = value;
    current = MakeSolution(tr, Xk, start.phi20_deg);
    current.design = start.design;
    path.push_back(current);
    value = trial;
    if (sk.num_iterations <= options.fast_step_iterations) step *= 2.0;
  }
  r.continuation_steps = k;
  for (const TransferStepRecord& rec : records) r.continuation_iterations += rec.iterations;
  const double fold_objective = ObjectiveOf(current, options);
  say("continuation: " + std::to_string(k) + " steps, " +
      std::to_string(r.continuation_iterations) + " Gauss-Newton iterations, objective " +
      Fixed(r.objective_before, 10) + " -> " + Fixed(fold_objective, 10));

  // 2. The NLP from the fold: a KKT point certifies the optimum (and may improve on the fold).
  Solution chosen = current;
  if (options.nlp.max_iterations > 0) {
    const Transcription nlp_tr(ProblemSpec(current, o, true));
    Eigen::VectorXd Y = nlp_tr.Pack(WithoutSlacks(current.phases));
    TranscriptionObjective objective(nlp_tr);
    AddObjective(options, phi20, &objective);
    if (options.rate_regularization > 0)
      objective.AddControlRateSquares(options.rate_regularization);
    NlpBounds bounds;
    nlp_tr.ConstraintBounds(&bounds.f_lower, &bounds.f_upper);
    const double inf = std::numeric_limits<double>::infinity();
    bounds.x_lower = Eigen::VectorXd::Constant(Y.size(), -inf);
    bounds.x_upper = Eigen::VectorXd::Constant(Y.size(), inf);
    bounds.x_upper[nlp_tr.StartTimeIndex()] = latest_t0;
    NlpOptions nlp = options.nlp;
    auto user_progress = nlp.progress;
    nlp.progress = [&](const NlpIterate& it) {
      if (it.iteration % 10 == 0)
        say("NLP iteration " + std::to_string(it.iteration) + ": objective " +
            Fixed(it.objective, 10) + ", inf_pr " + Fixed(it.constraint_violation, 2) +
            ", inf_du " + Fixed(it.dual_infeasibility, 2));
      return user_progress ? user_progress(it) : true;
    };
    r.nlp = SolveNlp(nlp_tr, objective, bounds, nlp, &Y);
    say(r.nlp.ToString());
    if (r.nlp.converged) {
      Solution at_kkt = current;
      at_kkt.phases = nlp_tr.Unpack(Y);
      if (ObjectiveOf(at_kkt, options) <= fold_objective + 1e-9 * std::abs(fold_objective)) {
        chosen = at_kkt;
        r.kkt_certified = true;
      }
    }
  }

  // 3. Back to the Gauss-Newton form: slacks from the margins, a solve, the mesh
  // equidistributed and solved again, the altitude back-off between nodes, `verify`. A
  // continuation step can converge to a collocation solution that does not re-propagate (a
  // segment stretched across a close flyby): then the accepted path is searched (bisection)
  // for the last point whose restored file verifies.
  struct Finished {
    bool verified = false;
    std::string failure;
    GaussNewtonSummary summary;
    int iterations = 0;
    std::optional<Solution> solution;
  };
  auto finish = [&](const Solution& chosen) {
    Finished f;
    auto tr = std::make_unique<Transcription>(ProblemSpec(chosen, o, false));
    Eigen::VectorXd Xf = tr->Pack(WithoutSlacks(chosen.phases));
    std::vector<TransferStepRecord> recs;
    int n = 0;
    GaussNewtonSummary s = SolveTransferStep(o.UnretriedSolverOptions(), *tr, &Xf, "restore", ++n,
                                             0.0, &recs, step_progress);
    if (s.converged() && options.refine_mesh) {
      RefinedMesh rm = RefineSameSize(*tr, Xf, o.max_segments);
      Eigen::VectorXd Xr = rm.guess;
      const GaussNewtonSummary sr = SolveTransferStep(o.solver, *rm.transcription, &Xr, "refine",
                                                      ++n, 0.0, &recs, step_progress);
      if (sr.converged()) {
        tr = std::move(rm.transcription);
        Xf = std::move(Xr);
        s = sr;
      }
    }
    if (s.converged() && target)
      BackOffAltitudes(*target, o, target_time_offset, start.phi20_deg, tr.get(), &Xf, &s,
                       "altitude", &n, &recs, step_progress);
    for (const TransferStepRecord& rec : recs) f.iterations += rec.iterations;
    f.summary = s;
    if (!s.converged()) {
      f.failure = "the point could not be restored to max|F| <= 1e-10: " + s.message;
      return f;
    }
    Solution sol = MakeSolution(*tr, Xf, start.phi20_deg);
    sol.summary = MakeSolutionSummary(s);
    sol.design = start.design;
    f.verified = !target;
    if (target) {
      VerifyOptions vo = options.verify;
      vo.target_time_offset = target_time_offset;
      const VerificationReport v = VerifyTransfer(sol, *target, vo);
      f.verified = v.passed();
      for (const VerifyCheck& c : v.checks)
        if (!c.pass && c.relation != "info" && f.failure.empty())
          f.failure = c.name + " " + Fixed(c.value, 6) + " " + c.unit + " (" + c.detail + ")";
      if (!v.failure.empty() && f.failure.empty()) f.failure = v.failure;
    }
    f.solution = std::move(sol);
    return f;
  };
  const bool nlp_chosen = r.kkt_certified;
  Finished done = finish(chosen);
  if (!done.verified) {
    // The last point of the path that restores and verifies, assuming the later ones fail
    // first: bisection over [0, hi), hi the first index known to fail (the path's end when
    // it was the one tried; the start, path[0], is a candidate too).
    say("the result does not verify (" + done.failure +
        "): searching the continuation's path for the last point that does");
    r.kkt_certified = false;
    const bool tried_end = !nlp_chosen;  // chosen was the path's end itself
    long lo = -1, hi = static_cast<long>(path.size()) - (tried_end ? 1 : 0);
    std::optional<Finished> best;
    while (hi - lo > 1) {
      const long mid = lo + (hi - lo) / 2;
      Finished f = finish(path[mid]);
      if (f.verified) {
        lo = mid;
        best = std::move(f);
      } else {
        hi = mid;
      }
    }
    if (best) {
      r.rejected_steps = static_cast<int>(path.size()) - 1 - static_cast<int>(lo);
      done = std::move(*best);
    }
  }
  r.restore = done.summary;
  r.restore_iterations = done.iterations;
  r.verified = done.verified && target;
  r.verify_failure = done.verified ? "" : done.failure;
  if (!done.solution) {
    r.reason = done.failure;
    r.wall_s = Seconds(t_start);
    return r;
  }
  Solution sol = std::move(*done.solution);
  r.days_after = TransferDays(sol);
  r.apogee_after_km = ApogeeKm(sol, gm);
  r.objective_after = ObjectiveOf(sol, options);
  // The design block describes this file: its own departure and transfer time.
  if (sol.design.is_object() && sol.design.contains("transfer_days"))
    sol.design["transfer_days"] = r.days_after;
  if (sol.design.is_object() && sol.design.contains("departure"))
    sol.design["departure"] = ElementsToJson(DepartureElements(sol, gm));
  sol.design["optimization"] = {{"objective", ToString(options.objective)},
                                {"days_before", r.days_before},
                                {"days_after", r.days_after},
                                {"apogee_altitude_before_km", r.apogee_before_km},
                                {"apogee_altitude_after_km", r.apogee_after_km},
                                {"continuation_steps", r.continuation_steps},
                                {"continuation_iterations", r.continuation_iterations},
                                {"kkt_certified", r.kkt_certified},
                                {"nlp_termination", r.nlp.termination},
                                {"nlp_iterations", r.nlp.iterations},
                                {"kkt_error", r.nlp.kkt_error},
                                {"hessian", ToString(options.nlp.hessian)},
                                {"restore_iterations", r.restore_iterations},
                                {"rejected_steps", r.rejected_steps}};
  r.solution = std::move(sol);
  r.ok = done.verified;
  if (!r.ok) {
    r.reason = "the optimised transfer fails verification: " + r.verify_failure;
    r.solution.reset();
  } else {
    r.reason =
        r.kkt_certified
            ? "optimal: IPOPT's KKT conditions hold at the result"
            : "the continuation's end: Gauss-Newton found no feasible point a step further" +
                  (r.rejected_steps ? "; its last " + std::to_string(r.rejected_steps) +
                                          " accepted steps did not verify and were dropped"
                                    : std::string()) +
                  (options.nlp.max_iterations > 0 ? "; IPOPT from there: " + r.nlp.termination
                                                  : std::string("; no NLP run")) +
                  " (not KKT-certified)";
  }
  r.wall_s = Seconds(t_start);
  return r;
}

}  // namespace sailtraj
