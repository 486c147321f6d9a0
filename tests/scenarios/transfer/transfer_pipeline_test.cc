// One guess through the whole design process (paper Secs. 7.1-7.3) on a target orbit built in
// the test, checked by independent re-propagation (scenarios/verify.h), plus the failure path:
// a guess that cannot converge ends with its stage and reason, never a crash or a solution.
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/orbits/sso.h"
#include "sailtraj/scenarios/transfer/initial_guess.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/verify.h"
#include "support/paper_sso.h"

namespace sailtraj {
namespace {

// The theta_s0 = 0 SSO: arrival phase 0.125 with the 4 pi window reaches the HEO stage
// without the rate limit in ~20 s (measured while developing the pipeline).
const OrbitTable& Target() {
  static const OrbitTable table = [] {
    SsoOptions o;
    o.theta_s0 = 0.0;
    const SsoResult r = GenerateSso(o);
    EXPECT_TRUE(r.ok()) << r.message;
    return r.table;
  }();
  return table;
}

// Arrival phase 0.125, window 1, no rate limit: designed once, shared by the tests below.
const TransferResult& ReferenceTransfer() {
  static const TransferResult r = [] {
    TransferOptions opt;
    opt.rate_limit = false;
    return DesignTransfer(Target(), 0.125, /*window=*/1, opt);
  }();
  return r;
}

TEST(TransferPipeline, OneGuessReachesTheHeoAndPassesIndependentVerification) {
  const TransferResult& r = ReferenceTransfer();
  ASSERT_EQ(r.stage, TransferStage::kHeo) << r.message;
  ASSERT_TRUE(r.heo.has_value());
  EXPECT_EQ(r.message, "completed");
  EXPECT_EQ(r.status, Status::kOk);
  // Every recorded solve of a stage that was reached converged at its last step.
  EXPECT_TRUE(r.geo && r.perigee);
  const Solution& s = *r.heo;
  EXPECT_TRUE(s.summary.ok());
  EXPECT_LE(s.summary.max_constraint, 1e-10);  // the solver's stopping test
  // The departure satisfies Eq. 47 and the HEO conditions to the solver tolerance, so to
  // well within 1 km / 1e-6 deg.
  EXPECT_NEAR(r.departure.PerigeeRadiusKm() - kEarthRadiusKm, kHeoPerigeeAltitudeKm, 1e-3);
  EXPECT_NEAR(r.departure.i * kRadToDeg, kHeoInclinationDeg, 1e-6);
  EXPECT_NEAR(r.departure.argp * kRadToDeg, kHeoArgPerigeeDeg, 1e-6);
  const Vec3d r0 = s.phases.front().x.front().head<3>();
  EXPECT_NEAR(EarthDistance<double>(s.model.mu, r0) * kLengthUnitKm, kGeoRadiusKm, 1e-3);
  // A plausible transfer (the paper's quickest pairs take 53-68 days; window 4 pi = 55 days).
  EXPECT_GT(r.transfer_days, 20.0);
  EXPECT_LT(r.transfer_days, TuToDays(TransferWindow(1)) + 1.0);
  // Independent check: every segment re-propagated under its own control, the path
  // constraints along the arcs, arrival on the orbit, the HEO elements.
  VerifyOptions v;
  v.rate_limit = false;
  const VerificationReport report = VerifyTransfer(s, Target(), v);
  for (const auto& c : report.checks) EXPECT_TRUE(c.pass) << c.name << " = " << c.value;
  EXPECT_TRUE(report.ok());
  // Every stage's file matches its re-propagation to 1e-9 DU at every node: the perigee
  // stage ends on a trim of the departure, which must keep the refined spacing (D62).
  VerifyOptions tight = v;
  tight.propagation_tolerance = 1e-9;
  tight.expect_heo = false;
  for (const Solution* stage : {&*r.perigee, &*r.heo}) {
    const VerificationReport t = VerifyTransfer(*stage, Target(), tight);
    for (const auto& c : t.checks) {
      if (c.name == "propagation_mismatch") {
        EXPECT_TRUE(c.pass) << c.value;
      }
    }
  }
  // Where the time went: every part measured, the solves within the design's wall time.
  EXPECT_GT(r.timings.guess_s, 0.0);
  EXPECT_GT(r.timings.refine_s, 0.0);
  EXPECT_GT(r.timings.trim_s, 0.0);
  double solves = 0, split = 0;
  for (const TransferStepRecord& step : r.steps) {
    solves += step.wall_s;
    split += step.jacobian_s + step.factorization_s + step.solve_s + step.line_search_s;
  }
  EXPECT_GT(split, 0.5 * solves);  // the solver's split covers most of each solve
  EXPECT_LE(split, solves);
  EXPECT_LE(solves + r.timings.guess_s + r.timings.refine_s + r.timings.trim_s, r.wall_s);
}

// The README's default case (theta_s0 = pi SSO, guess 52: arrival phase 0.3, 4 pi window) with
// the 20 deg/day limit: the rate stage brings the bound of Eq. 45 down geometrically from the
// LOSL guess's largest rate, then the GEO and perigee stages run at the limit.
TEST(TransferPipeline, RateStageTightensTheBoundToTheLimit) {
  SsoOptions so;
  so.theta_s0 = std::numbers::pi;
  const SsoResult sso = GenerateSso(so);
  ASSERT_TRUE(sso.ok()) << sso.message;
  TransferOptions opt;
  opt.stop_after_perigee = true;
  const TransferResult r = DesignTransfer(sso.table, 0.3, 1, opt);
  ASSERT_TRUE(r.perigee.has_value()) << r.message;
  std::vector<double> bounds;  // the converged rate steps' bounds, in order
  for (const TransferStepRecord& s : r.steps)
    if (s.stage == StepStage::kRate && s.converged) bounds.push_back(s.target);
  ASSERT_GE(bounds.size(), 2u);
  EXPECT_GT(bounds.front(), kMaxSailRateDegPerDay);  // the guess turns faster than the limit
  for (size_t k = 1; k < bounds.size(); ++k) EXPECT_LE(bounds[k], bounds[k - 1]);
  EXPECT_NEAR(bounds.back(), kMaxSailRateDegPerDay, 1e-9);  // exp(log(20)) to rounding
  // Independent check of the perigee-stage solution at the limit (no HEO elements yet).
  VerifyOptions v;
  v.expect_heo = false;
  const VerificationReport report = VerifyTransfer(*r.perigee, sso.table, v);
  for (const auto& c : report.checks) EXPECT_TRUE(c.pass) << c.name << " = " << c.value;
}

// The altitude back-off keeps the arcs between the nodes above the bound: the reference HEO
// solution re-posed with its departure state fixed and a minimum Earth altitude 20 km above
// the lowest point of its re-propagated arcs. The nodes alone cannot see that (the minimum is
// between nodes or the bound is new), so the back-off must raise the node bound and re-solve
// until `verify` finds the arcs above it.
TEST(TransferPipeline, AltitudeBackOffLiftsTheArcsAboveTheBound) {
  const TransferResult& r = ReferenceTransfer();
  ASSERT_TRUE(r.heo.has_value()) << r.message;
  const Solution& sol = *r.heo;
  VerifyOptions v;
  v.rate_limit = false;
  v.expect_heo = false;
  const double dense_min = VerifyTransfer(sol, Target(), v).min_earth_altitude_km;
  TransferOptions o;
  o.rate_limit = false;
  o.min_earth_altitude_km = dense_min + 20.0;
  TranscriptionSpec spec;
  spec.model = sol.model;
  for (const PhaseValues& pv : sol.phases) {
    PhaseSpec ph;
    ph.t = pv.t;
    ph.control = pv.control;
    ph.path =
        pv.control == ControlMode::kFree ? PathConstraintOptions() : PathConstraintOptions::None();
    ph.path.earth_altitude = ph.path.moon_altitude = true;
    ph.path.rotation_rate = false;
    ph.path.min_earth_altitude_km = o.min_earth_altitude_km;
    spec.phases.push_back(ph);
  }
  spec.point_constraints = {
      {{0, 0}, std::make_shared<FixedStateConstraint>(sol.phases.front().x.front())},
      {{1, -1},
       std::make_shared<TargetStateControlConstraint>(sol.phases.back().x.back(),
                                                      sol.phases.back().u.back())}};
  Transcription tr(spec);
  std::vector<PhaseValues> vals = sol.phases;
  for (size_t p = 0; p < vals.size(); ++p)  // slacks sized for this spec, filled below
    for (Eigen::VectorXd& sl : vals[p].slack) sl = Eigen::VectorXd::Zero(tr.NumSlacks(p));
  Eigen::VectorXd X = tr.Pack(vals);
  tr.ComputeSlacks(&X);
  GaussNewtonSummary s = Solve(tr, o.solver, &X);
  ASSERT_TRUE(s.converged()) << s.BriefReport();
  int step = 0;
  std::vector<TransferStepRecord> records;
  // The back-off's solve is not retried with a shorter step, so it runs without the default
  // progress rule (D100): with the rule this solve stalls after 21 iterations.
  EXPECT_EQ(o.solver.progress_window, 20);
  EXPECT_EQ(o.UnretriedSolverOptions().progress_window, 0);
  const bool lifted = BackOffAltitudes(Target(), o, 0.0, sol.phi20_deg, &tr, &X, &s,
                                       StepStage::kAltitude, &step, &records, {});
  std::string solves;
  for (const TransferStepRecord& rec : records)
    solves +=
        " [" + ToString(rec.termination) + ", " + std::to_string(rec.iterations) + " iterations]";
  ASSERT_TRUE(lifted) << "the back-off's solves:" << solves;
  EXPECT_TRUE(s.converged());
  const VerificationReport after = VerifyTransfer(MakeSolution(tr, X, sol.phi20_deg), Target(), v);
  // verify's own tolerance: the arcs may sit 1 km below the bound.
  EXPECT_GE(after.min_earth_altitude_km, o.min_earth_altitude_km - 1.0);
  EXPECT_GE(step, 1);  // it had to raise the bound at least once
  EXPECT_EQ(static_cast<int>(records.size()), step);
}

// The secant predictor (TransferOptions::secant_predictor) starts each continuation step from
// the line through the last two solutions, re-interpolated across the refinements and trims
// between them: the reference guess still reaches its perigee target, and the result passes
// the independent re-propagation check.
TEST(TransferPipeline, SecantPredictorReachesAVerifiedPerigeeStage) {
  TransferOptions opt;
  opt.rate_limit = false;
  opt.stop_after_perigee = true;
  opt.secant_predictor = true;
  const TransferResult r = DesignTransfer(Target(), 0.125, /*window=*/1, opt);
  ASSERT_TRUE(r.perigee.has_value()) << r.message;
  EXPECT_NEAR(r.departure.PerigeeRadiusKm() - kEarthRadiusKm, kHeoPerigeeAltitudeKm, 1e-3);
  int perigee_steps = 0;
  for (const TransferStepRecord& s : r.steps) perigee_steps += s.stage == StepStage::kPerigee;
  EXPECT_GE(perigee_steps, 3);  // at least one step was predicted
  VerifyOptions v;
  v.rate_limit = false;
  v.expect_heo = false;
  const VerificationReport report = VerifyTransfer(*r.perigee, Target(), v);
  for (const auto& c : report.checks) EXPECT_TRUE(c.pass) << c.name << " = " << c.value;
}

// Past the perigee fold (D104): guess 5 of the paper's grid (arrival phase 0.125, window 0,
// no rate limit) stops at a fold near 3,400 km of perigee altitude when the times move only
// by the trims; with the departure moved earlier in 0.25-day lengthenings it reaches 250 km
// (40.4 days when measured, against the studies' quickest 43.5 days without lengthenings),
// and the longer transfer passes the independent re-propagation check.
TEST(TransferPipeline, LengtheningsCarryAQuickGuessPastThePerigeeFold) {
  TransferOptions opt;
  opt.rate_limit = false;
  opt.stop_after_perigee = true;
  opt.fold_lengthen_days = 0.0;
  const TransferResult fixed = DesignTransfer(testing::PaperSso(), 0.125, 0, opt);
  ASSERT_EQ(fixed.stage, TransferStage::kGeo) << fixed.message;
  EXPECT_NE(fixed.message.find("perigee step"), std::string::npos) << fixed.message;
  EXPECT_EQ(fixed.fold_lengthenings, 0);

  opt.fold_lengthen_days = 0.25;
  const TransferResult r = DesignTransfer(testing::PaperSso(), 0.125, 0, opt);
  ASSERT_TRUE(r.perigee.has_value()) << r.message;
  ASSERT_TRUE(r.geo.has_value());
  EXPECT_NEAR(r.departure.PerigeeRadiusKm() - kEarthRadiusKm, kHeoPerigeeAltitudeKm, 1e-3);
  ASSERT_GE(r.fold_lengthenings, 1);
  int lengthenings = 0;
  for (size_t k = 0; k < r.steps.size(); ++k) {
    if (r.steps[k].stage != StepStage::kLengthen) continue;
    ++lengthenings;
    EXPECT_EQ(r.steps[k].target, -0.25);
    // Each is followed by a converged solve of the stage's last target.
    ASSERT_LT(k + 1, r.steps.size());
    EXPECT_TRUE(r.steps[k + 1].stage == StepStage::kPerigee ||
                r.steps[k + 1].stage == StepStage::kGeo);
    EXPECT_TRUE(r.steps[k + 1].converged);
  }
  EXPECT_EQ(lengthenings, r.fold_lengthenings);
  const double days = TransferDays(*r.perigee);
  ASSERT_TRUE(fixed.geo.has_value());
  EXPECT_GT(days, TransferDays(*fixed.geo));  // a longer transfer than the fold's
  EXPECT_GT(days, 38.0);
  EXPECT_LT(days, 42.0);
  VerifyOptions v;
  v.rate_limit = false;
  v.expect_heo = false;
  const VerificationReport report = VerifyTransfer(*r.perigee, testing::PaperSso(), v);
  for (const auto& c : report.checks) EXPECT_TRUE(c.pass) << c.name << " = " << c.value;
}

TEST(TransferPipeline, AGuessThatCannotConvergeReportsItsStageAndReason) {
  // Arrival phase 0.25 with the 4 pi window: the backward LOSL arc never comes near the Earth
  // (cut-off ~390,000 km), and the first GEO step cannot be solved.
  const TransferResult r = DesignTransfer(Target(), 0.25, 1, TransferOptions());
  EXPECT_LT(static_cast<int>(r.stage), static_cast<int>(TransferStage::kHeo));
  EXPECT_FALSE(r.heo.has_value());
  EXPECT_FALSE(r.message.empty());
  EXPECT_NE(r.message, "completed");
  ASSERT_FALSE(r.steps.empty());
  EXPECT_FALSE(r.steps.back().converged);
}

TEST(TransferPipeline, InvalidOptionsNameTheField) {
  TransferOptions opt;
  opt.perigee_steps = 0;
  try {
    DesignTransfer(Target(), 0.1, 0, opt);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("perigee_steps"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DesignTransfer(Target(), 0.1, 4, TransferOptions()), std::invalid_argument);
}

TEST(InitialGuess, GridHasOneBallisticDayAndAtMostTheNodeSpacing) {
  const double spacing = 2.0 * std::numbers::pi / 100.0;
  const TransferGrid g = MakeTransferGrid(-10.0, 0.0, 1.0, spacing);
  EXPECT_DOUBLE_EQ(g.ballistic_t.front(), -10.0);
  EXPECT_NEAR(g.ballistic_t.back() - g.ballistic_t.front(), DaysToTu(1.0), 1e-14);
  EXPECT_DOUBLE_EQ(g.sail_t.front(), g.ballistic_t.back());
  EXPECT_DOUBLE_EQ(g.sail_t.back(), 0.0);
  for (size_t i = 1; i < g.sail_t.size(); ++i)
    EXPECT_LE(g.sail_t[i] - g.sail_t[i - 1], spacing * (1 + 1e-12));
}

TEST(InitialGuess, CutoffIsAFlybyWithinTheWindow) {
  const LoslArc arc = PropagateLoslArc(Target(), 0.125);
  ASSERT_TRUE(arc.ok) << arc.stop_reason;
  for (int w = 0; w < kNumTransferWindows; ++w) {
    const Cutoff c = FindCutoff(arc, TransferWindow(w));
    ASSERT_TRUE(c.found);
    EXPECT_LE(arc.t_arrival - c.t, TransferWindow(w) + 1e-12);
    EXPECT_LT(c.t, arc.t_arrival);
  }
}

TEST(Spacecraft2, PairWithTheSameHeoPassesIndependentVerification) {
  const TransferResult& r1 = ReferenceTransfer();
  ASSERT_TRUE(r1.heo.has_value()) << r1.message;
  PairOptions opt;
  opt.transfer.rate_limit = false;
  const PairResult p = DesignPair(Target(), *r1.heo, opt);
  ASSERT_TRUE(p.ok()) << p.message;
  EXPECT_LE(p.solution.summary.max_constraint, 1e-10);  // the solver's stopping test
  // Three phases (ballistic, sail, turn) ending pi / Omega_S after spacecraft 1's arrival.
  ASSERT_EQ(p.solution.phases.size(), 3u);
  EXPECT_NEAR(p.solution.phases[2].t.back() - r1.heo->phases[1].t.back(),
              std::numbers::pi / Target().model.omega_s, 1e-12);
  // Same launch epoch and departure time; spacecraft 1's perigee, inclination and argument
  // of perigee to the solver tolerance (1e-10 DU ~ 4e-5 km, 1e-10 rad).
  EXPECT_EQ(p.solution.phi20_deg, r1.heo->phi20_deg);
  EXPECT_EQ(p.solution.phases[0].t.front(), r1.heo->phases[0].t.front());
  EXPECT_NEAR(p.sc2_departure.PerigeeRadiusKm(), p.sc1_departure.PerigeeRadiusKm(), 1e-3);
  EXPECT_NEAR(p.sc2_departure.i, p.sc1_departure.i, 1e-8);
  EXPECT_NEAR(p.sc2_departure.argp, p.sc1_departure.argp, 1e-8);
  const Vec3d r0 = p.solution.phases[0].x.front().head<3>();
  EXPECT_NEAR(EarthDistance<double>(p.solution.model.mu, r0) * kLengthUnitKm, kGeoRadiusKm, 1e-3);
  // The sail normal is continuous into the turn phase (the link's control rows).
  EXPECT_LT((p.solution.phases[1].u.back() - p.solution.phases[2].u.front()).norm(), 1e-10);
  // Independent check against the orbit half a period ahead of spacecraft 1.
  VerifyOptions v;
  v.rate_limit = false;
  v.target_time_offset = 0.5 * Target().period;
  const VerificationReport report = VerifyTransfer(p.solution, Target(), v);
  for (const auto& c : report.checks) EXPECT_TRUE(c.pass) << c.name << " = " << c.value;
  EXPECT_TRUE(report.ok());
}

// Spacecraft 2's departure continuation with the secant predictor (D94): the pair still
// departs from spacecraft 1's HEO and passes the independent re-propagation check.
TEST(Spacecraft2, SecantPredictorPairPassesIndependentVerification) {
  const TransferResult& r1 = ReferenceTransfer();
  ASSERT_TRUE(r1.heo.has_value()) << r1.message;
  PairOptions opt;
  opt.transfer.rate_limit = false;
  opt.transfer.secant_predictor = true;
  const PairResult p = DesignPair(Target(), *r1.heo, opt);
  ASSERT_TRUE(p.ok()) << p.message;
  int pair_steps = 0;
  for (const TransferStepRecord& s : p.steps) pair_steps += s.stage == StepStage::kPair;
  EXPECT_GE(pair_steps, 3);  // at least one step was predicted
  EXPECT_NEAR(p.sc2_departure.PerigeeRadiusKm(), p.sc1_departure.PerigeeRadiusKm(), 1e-3);
  EXPECT_NEAR(p.sc2_departure.i, p.sc1_departure.i, 1e-8);
  EXPECT_NEAR(p.sc2_departure.argp, p.sc1_departure.argp, 1e-8);
  VerifyOptions v;
  v.rate_limit = false;
  v.target_time_offset = 0.5 * Target().period;
  const VerificationReport report = VerifyTransfer(p.solution, Target(), v);
  for (const auto& c : report.checks) EXPECT_TRUE(c.pass) << c.name << " = " << c.value;
}

// The cheap failure paths (these also run under the sanitizers, where the full designs above
// are too slow): spacecraft 2 from the committed reference HEO solution with a starved solver,
// and a caller's stop, each end with a reason and no solution.
const Solution& ReferenceHeoFile() {
  static const Solution s =
      ReadSolutionFile(std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_heo_0125_w1.json");
  return s;
}
const OrbitTable& ReferenceOrbitFile() {
  static const OrbitTable o =
      ReadOrbitFile(std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_sso_theta0.json");
  return o;
}

TEST(Spacecraft2, AStarvedSolverEndsWithAReasonAndNoSolution) {
  PairOptions opt;
  opt.transfer.rate_limit = false;
  opt.transfer.refine_mesh = false;
  opt.transfer.max_step_halvings = 0;
  opt.transfer.solver.max_iterations = 1;
  opt.departure_steps = 1;
  const PairResult p = DesignPair(ReferenceOrbitFile(), ReferenceHeoFile(), opt);
  EXPECT_FALSE(p.ok());
  EXPECT_EQ(p.status, Status::kNotConverged);
  EXPECT_NE(p.message.find("did not converge"), std::string::npos) << p.message;
  EXPECT_TRUE(p.solution.phases.empty());  // never a point returned as a solution
  ASSERT_FALSE(p.steps.empty());
  EXPECT_FALSE(p.steps.back().converged);
  EXPECT_EQ(p.steps.back().iterations, 1);
}

TEST(Spacecraft2, ACallersStopEndsThePairAtOnce) {
  PairOptions opt;
  opt.transfer.rate_limit = false;
  int polls = 0;
  opt.transfer.solver.should_abort = [&polls] { return ++polls > 2; };
  const PairResult p = DesignPair(ReferenceOrbitFile(), ReferenceHeoFile(), opt);
  EXPECT_FALSE(p.ok());
  EXPECT_EQ(p.status, Status::kAborted);
  EXPECT_NE(p.message.find("stopped by the caller"), std::string::npos) << p.message;
  EXPECT_EQ(polls, 3);  // no retries after the stop
}

TEST(TransferPipeline, ACallersStopEndsTheDesignAtOnceWithItsStage) {
  TransferOptions opt;
  int polls = 0;
  opt.solver.should_abort = [&polls] { return ++polls > 3; };
  const TransferResult r = DesignTransfer(ReferenceOrbitFile(), 0.125, 1, opt);
  EXPECT_EQ(r.stage, TransferStage::kGuess);
  EXPECT_EQ(r.status, Status::kAborted);
  EXPECT_NE(r.message.find("stopped by the caller"), std::string::npos) << r.message;
  EXPECT_FALSE(r.geo || r.perigee || r.heo);
  EXPECT_EQ(polls, 4);
}

TEST(TransferPipeline, AStopAfterAConvergedStepKeepsThatStepsSolution) {
  TransferOptions opt;
  bool stop = false;
  int first_step = 0;
  StepStage first_stage = StepStage::kTrim;
  opt.solver.should_abort = [&stop] { return stop; };
  const TransferProgress progress = [&](const TransferStepRecord& s) {
    if (stop || !s.solved() || !s.converged) return;
    stop = true;  // the next poll stops the design, after this step
    first_step = s.step;
    first_stage = s.stage;
  };
  const TransferResult r = DesignTransfer(ReferenceOrbitFile(), 0.125, 1, opt, progress);
  EXPECT_EQ(r.status, Status::kAborted);
  ASSERT_TRUE(r.partial.has_value()) << r.message;
  EXPECT_EQ(r.partial_stage, first_stage);
  EXPECT_EQ(r.last(), &*r.partial);
  EXPECT_TRUE(r.partial->summary.ok());
  EXPECT_EQ(r.message, ToString(first_stage) + ": stopped by the caller after step " +
                           std::to_string(first_step) + " converged (its solution kept, partial)");
  EXPECT_DOUBLE_EQ(r.transfer_days, TransferDays(*r.partial));
}

TEST(Spacecraft2, MirrorIsAnInvolutionAndFlipsTheOutOfPlaneParts) {
  State6d x;
  x << 0.9, 0.1, 0.2, 0.3, -0.4, 0.5;
  const State6d m = MirrorInEarthMoonPlane(x);
  EXPECT_EQ(m(2), -0.2);
  EXPECT_EQ(m(5), -0.5);
  EXPECT_EQ(MirrorInEarthMoonPlane(m), x);
  EXPECT_EQ(MirrorControlInEarthMoonPlane(Vec3d(0.8, 0.1, -0.6)), Vec3d(0.8, 0.1, 0.6));
}

}  // namespace
}  // namespace sailtraj
