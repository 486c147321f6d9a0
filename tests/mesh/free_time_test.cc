// Free times of the transcription (mesh/free_time.cc): the affine node-time map, the time
// columns of the Jacobian against the solver's central-difference checker (which knows
// nothing of the map), packing with moved times, and the slack-free inequality form.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/mesh/transcription_objective.h"
#include "sailtraj/solver/jacobian_check.h"
#include "support/sail_transcription_problem.h"

namespace sailtraj {
namespace {

using testing::Linspace;
using testing::Make;
using testing::Problem;

TEST(FreeTime, TimeVariablesAreTheLastEntries) {
  const Problem fixed = Make(false, false, true);
  const Problem pb = Make(true, true, true);
  EXPECT_FALSE(fixed.tr->HasFreeTimes());
  EXPECT_EQ(fixed.tr->StartTimeIndex(), -1);
  EXPECT_EQ(pb.tr->NumVariables(), fixed.tr->NumVariables() + 2);
  EXPECT_EQ(pb.tr->StartTimeIndex(), fixed.tr->NumVariables());
  EXPECT_EQ(pb.tr->EndTimeIndex(), fixed.tr->NumVariables() + 1);
  EXPECT_EQ(pb.tr->NumConstraints(), fixed.tr->NumConstraints());
}

// Moving the start by d keeps the fixed-duration phase's length (it shifts by d) and scales
// the free phase's nodes in proportion, the end staying put.
TEST(FreeTime, NodeTimesFollowTheAffineMap) {
  Problem pb = Make(true, false, true);
  const std::vector<double> t1_ref = pb.tr->spec().phases[1].t;
  Eigen::VectorXd x = pb.x;
  const double d = 0.1;
  x[pb.tr->StartTimeIndex()] = -0.8 + d;  // (the fixture perturbed every entry)
  Eigen::VectorXd f;
  ASSERT_TRUE(pb.tr->EvaluateResidual(x, &f));
  const auto& t0 = pb.tr->spec().phases[0].t;
  EXPECT_NEAR(t0.front(), -0.7, 1e-15);
  EXPECT_NEAR(t0.back() - t0.front(), 0.2, 1e-15);
  const auto& t1 = pb.tr->spec().phases[1].t;
  const double scale = (0.0 - (-0.5)) / (0.0 - (-0.6));
  for (size_t i = 0; i < t1.size(); ++i)
    EXPECT_NEAR(t1[i], -0.5 + (t1_ref[i] + 0.6) * scale, 1e-15) << i;
  const auto s = pb.tr->TimeSensitivity(1, 2);
  EXPECT_NEAR(s[0], 1.0 - (t1_ref[2] + 0.6) / 0.6, 1e-15);
  EXPECT_EQ(s[1], 0.0);  // the end is fixed
  // A span shorter than the fixed phase is refused, and the times stay where they were.
  x[pb.tr->StartTimeIndex()] = -0.1;
  EXPECT_FALSE(pb.tr->EvaluateResidual(x, &f));
  EXPECT_NEAR(pb.tr->spec().phases[0].t.front(), -0.7, 1e-15);
}

// The time columns of defects, control continuity and the departure elements, taken by
// complex step in the times and chained through the map, against central differences of the
// whole residual in the time variables. The tolerance is the checker's accuracy near the
// Earth (transcription_test.cc: EveryBlockKindPassesTheJacobianChecker); a wrong sign or a
// missing chain factor would be O(1).
TEST(FreeTime, TimeColumnsPassTheJacobianChecker) {
  for (bool slack_form : {true, false})
    for (auto [s, e] : {std::pair{true, false}, std::pair{false, true}, std::pair{true, true}}) {
      Problem pb = Make(s, e, slack_form);
      JacobianCheckResult res;
      ASSERT_TRUE(CheckJacobian(*pb.tr, pb.x, JacobianCheckOptions(), &res)) << res.message;
      EXPECT_LT(res.worst_scaled_error, 2e-6)
          << "start " << s << " end " << e << " slacks " << slack_form << ": "
          << pb.tr->RowLabel(res.worst_row) << " col " << res.worst_col << ": " << res.analytic
          << " vs " << res.finite_difference;
      EXPECT_FALSE(res.worst_outside_pattern);
    }
}

// The time columns are not zero where time matters: the Sun direction moves the sail term, so
// the sail phase's defects depend on the start time even where Delta_t would not change.
TEST(FreeTime, TimeColumnsAreNonZero) {
  Problem pb = Make(true, true, true);
  SparseMatrixd J = pb.tr->JacobianPattern();
  Eigen::VectorXd f;
  ASSERT_TRUE(pb.tr->EvaluateJacobian(pb.x, &f, &J));
  const Eigen::MatrixXd D(J);
  EXPECT_GT(D.col(pb.tr->StartTimeIndex()).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT(D.col(pb.tr->EndTimeIndex()).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(FreeTime, PackUnpackKeepsMovedTimes) {
  Problem pb = Make(true, true, true);
  Eigen::VectorXd x = pb.x;
  x[pb.tr->StartTimeIndex()] = -0.75;
  x[pb.tr->EndTimeIndex()] = 0.05;
  const std::vector<PhaseValues> v = pb.tr->Unpack(x);
  EXPECT_NEAR(v[0].t.front(), -0.75, 1e-15);
  EXPECT_NEAR(v[1].t.back(), 0.05, 1e-15);
  Problem other = Make(true, true, true);
  const Eigen::VectorXd y = other.tr->Pack(v);
  EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(FreeTime, SlackFreeRowsAreOneSided) {
  Problem with = Make(false, false, true), without = Make(false, false, false);
  EXPECT_EQ(without.tr->NumSlacks(1), 0);
  EXPECT_EQ(with.tr->NumSlacks(1), 4);
  Eigen::VectorXd lo, hi;
  without.tr->ConstraintBounds(&lo, &hi);
  const double inf = std::numeric_limits<double>::infinity();
  int one_sided = 0;
  for (const BlockInfo& b : without.tr->blocks()) {
    const bool upper_open = b.kind == BlockKind::kCone || b.kind == BlockKind::kRotationRate;
    const bool lower_open =
        b.kind == BlockKind::kEarthAltitude || b.kind == BlockKind::kMoonAltitude;
    for (int r = b.row0; r < b.row0 + b.rows; ++r) {
      EXPECT_EQ(lo[r], lower_open ? -inf : 0.0) << without.tr->RowLabel(r);
      EXPECT_EQ(hi[r], upper_open ? inf : 0.0) << without.tr->RowLabel(r);
      one_sided += upper_open || lower_open;
    }
  }
  // 4 sail segments x (cone, Earth, Moon, rate) + 2 ballistic segments x Earth.
  EXPECT_EQ(one_sided, 4 * 4 + 2);
  with.tr->ConstraintBounds(&lo, &hi);
  EXPECT_EQ(lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff(), 0.0);
}

TEST(FreeTime, RejectsBadSpecs) {
  TranscriptionSpec spec;
  PhaseSpec p;
  p.t = Linspace(0, 1, 3);
  spec.phases = {p};
  spec.free_time.end = true;
  spec.free_time.fixed_duration = {0};
  EXPECT_THROW(Transcription{spec}, std::invalid_argument);  // nothing can scale
  spec.free_time.fixed_duration = {3};
  EXPECT_THROW(Transcription{spec}, std::invalid_argument);  // no such phase
}

// The apogee function against the osculating elements of lib/kepler_elements.h (a different
// route: the full element set from the ECI state).
TEST(FreeTime, ApogeeFunctionMatchesTheElements) {
  Problem pb = Make(true, false, true);
  const double phi20 = 0.7;
  const ApogeeAltitudeConstraint f(0.0, phi20);
  const double t = pb.tr->time(0, 0);
  const State6d x = pb.tr->state(pb.x, 0, 0);
  double c = 0;
  f.Evaluate(pb.tr->model(), t, x, Vec3d::Zero(), &c);
  const KeplerElements e = CartesianToElements(SynodicToEci(pb.tr->model().mu, t, phi20, x));
  EXPECT_NEAR(c * kLengthUnitKm, e.ApogeeRadiusKm() - kEarthRadiusKm, 1e-9 * e.ApogeeRadiusKm());
}

// The objective's gradient (time terms, the apogee at the first node by complex step through
// the time map, the control-rate regularisation) against central differences.
TEST(FreeTime, ObjectiveGradientMatchesDifferences) {
  Problem pb = Make(true, true, false);
  TranscriptionObjective f(*pb.tr);
  f.AddDuration(1.0);
  f.AddNodeFunction({0, 0}, std::make_shared<ApogeeAltitudeConstraint>(0.0, 0.7), 0.5);
  f.AddControlRateSquares(1e-2);
  f.AddControlRateIntegral(3e-2);
  double v = 0;
  Eigen::VectorXd g;
  ASSERT_TRUE(f.Evaluate(pb.x, &v, &g));
  ASSERT_EQ(g.size(), pb.x.size());
  double worst = 0;
  int worst_j = -1;
  for (int j = 0; j < pb.x.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(pb.x[j]));
    Eigen::VectorXd xp = pb.x, xm = pb.x;
    xp[j] += h;
    xm[j] -= h;
    double fp = 0, fm = 0;
    ASSERT_TRUE(f.Evaluate(xp, &fp, nullptr));
    ASSERT_TRUE(f.Evaluate(xm, &fm, nullptr));
    const double e = std::abs((fp - fm) / (xp[j] - xm[j]) - g[j]) / std::max(1.0, std::abs(g[j]));
    if (e > worst) worst = e, worst_j = j;
  }
  // Central differences of a smooth function at h = 1e-6: ~1e-8 relative (rounding
  // eps |f| / h plus truncation h^2 |f'''|).
  EXPECT_LT(worst, 1e-6) << "variable " << worst_j << ": " << g[worst_j];
  // The apogee is invariant under the rotation to ECI (energy and perigee are), so only the
  // duration depends on the times.
  EXPECT_NEAR(g[pb.tr->StartTimeIndex()], -1.0, 1e-12);
  EXPECT_EQ(g[pb.tr->EndTimeIndex()], 1.0);
  // The duration's value: end - start.
  TranscriptionObjective d(*pb.tr);
  d.AddDuration(1.0);
  ASSERT_TRUE(d.Evaluate(pb.x, &v, nullptr));
  EXPECT_DOUBLE_EQ(v, pb.x[pb.tr->EndTimeIndex()] - pb.x[pb.tr->StartTimeIndex()]);
}

}  // namespace
}  // namespace sailtraj

namespace sailtraj {
namespace {

// The rate integral (D133) is sum weight |udot_i|^2 dt_i at the times when it was added, summed
// here segment by segment from the transcription's own accessors; moving the free times later
// leaves it unchanged (the weights stay those of the reference times).
TEST(FreeTime, RateIntegralIsTheDurationWeightedSumAndIgnoresTheTimes) {
  Problem pb = Make(true, true, false);
  const Transcription& tr = *pb.tr;
  TranscriptionObjective f(tr);
  f.AddControlRateIntegral(0.25);
  double expected = 0;
  int segments = 0;
  for (int p = 0; p < tr.NumPhases(); ++p) {
    if (!tr.HasControlVariables(p)) continue;
    for (int i = 0; i < tr.NumSegments(p); ++i, ++segments)
      expected +=
          0.25 * (tr.time(p, i + 1) - tr.time(p, i)) * tr.control_rate(pb.x, p, i).squaredNorm();
  }
  ASSERT_GT(segments, 0);
  ASSERT_GT(expected, 0);
  double v = 0;
  ASSERT_TRUE(f.Evaluate(pb.x, &v, nullptr));
  EXPECT_NEAR(v, expected, 1e-14 * expected);
  Eigen::VectorXd moved = pb.x;
  moved[tr.StartTimeIndex()] += 0.01;
  double w = 0;
  ASSERT_TRUE(f.Evaluate(moved, &w, nullptr));
  EXPECT_EQ(w, v);
}

}  // namespace
}  // namespace sailtraj
