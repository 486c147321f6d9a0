// The moving trust box (solver/nlp_trust_box.h) on Hock & Schittkowski problem 71 (published
// optimum f* = 17.0140173 at x* = (1, 4.7429994, 3.8211503, 1.3794082)), started 2.74 away from
// it in x2: a box of radius 0.5 must move at least six times and end at the published optimum
// with no box side active; one box only leaves the optimum on the box.
#include "sailtraj/solver/nlp_trust_box.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "support/hs71.h"
#include "support/test_systems.h"

namespace sailtraj {
namespace {

using testing::Hs71Bounds;
using testing::Hs71Constraints;
using testing::Hs71Objective;

const Eigen::Vector4d kOptimum(1.0, 4.7429994, 3.8211503, 1.3794082);
// A feasible start (x1 x2 x3 x4 = 31.6 >= 25, |x|^2 = 40) 2.74 from the optimum in x2.
Eigen::VectorXd Start() { return Eigen::Vector4d(1.0, 2.0, 5.0, std::sqrt(10.0)); }

TEST(NlpTrustBox, MovesToThePublishedOptimumAndEndsWithNoSideActive) {
  Eigen::VectorXd x = Start();
  TrustBoxOptions o;
  o.radius = 0.5;
  std::vector<std::string> lines;
  const TrustBoxSummary s =
      SolveNlpInTrustBox(Hs71Constraints(), Hs71Objective(), Hs71Bounds(), NlpOptions(), o, &x,
                         [&](const std::string& line) { lines.push_back(line); });
  ASSERT_TRUE(s.converged()) << s.last.termination;
  EXPECT_EQ(s.active_sides, 0);
  // x2 moves 2.74 from the start: at least ceil(2.74 / 0.5) = 6 boxes.
  EXPECT_GE(s.boxes, 6);
  EXPECT_EQ(static_cast<int>(lines.size()), s.boxes);
  EXPECT_NEAR(s.last.objective, 17.0140173, 1e-6);
  // IPOPT's tolerance 1e-8 on a well-conditioned problem; the published digits are 1e-7.
  EXPECT_LT((x - kOptimum).cwiseAbs().maxCoeff(), 1e-6) << x.transpose();
  EXPECT_GE(s.iterations, s.last.iterations);
}

TEST(NlpTrustBox, OneBoxOnlyLeavesTheOptimumOnTheBox) {
  Eigen::VectorXd x = Start();
  TrustBoxOptions o;
  o.radius = 0.5;
  o.max_boxes = 1;
  const TrustBoxSummary s =
      SolveNlpInTrustBox(Hs71Constraints(), Hs71Objective(), Hs71Bounds(), NlpOptions(), o, &x);
  EXPECT_TRUE(s.last.converged) << s.last.termination;
  EXPECT_FALSE(s.converged());
  EXPECT_GT(s.active_sides, 0);
  EXPECT_EQ(s.boxes, 1);
  EXPECT_LE((x - Start()).cwiseAbs().maxCoeff(), 0.5 + 1e-9);
  EXPECT_GT(s.last.objective, 17.0140173 + 1e-3);
}

// The boxes share the caller's iteration budget: a budget the first box spends ends the search.
TEST(NlpTrustBox, TheBoxesShareTheIterationBudget) {
  Eigen::VectorXd x = Start();
  TrustBoxOptions o;
  o.radius = 0.5;
  NlpOptions nlp;
  nlp.max_iterations = 3;
  const TrustBoxSummary s =
      SolveNlpInTrustBox(Hs71Constraints(), Hs71Objective(), Hs71Bounds(), nlp, o, &x);
  EXPECT_FALSE(s.converged());
  EXPECT_LE(s.iterations, 3);
  EXPECT_GE(s.boxes, 1);
}

TEST(NlpTrustBox, ABoxWiderThanTheWayIsOneSolve) {
  Eigen::VectorXd x = Start();
  TrustBoxOptions o;
  o.radius = 10.0;
  const TrustBoxSummary s =
      SolveNlpInTrustBox(Hs71Constraints(), Hs71Objective(), Hs71Bounds(), NlpOptions(), o, &x);
  ASSERT_TRUE(s.converged()) << s.last.termination;
  EXPECT_EQ(s.boxes, 1);
  EXPECT_NEAR(s.last.objective, 17.0140173, 1e-6);
}

TEST(NlpTrustBox, InvalidOptionsNameTheFieldAndLeaveXUntouched) {
  Eigen::VectorXd x = Start();
  TrustBoxOptions o;
  o.radius = 0;
  const TrustBoxSummary s =
      SolveNlpInTrustBox(Hs71Constraints(), Hs71Objective(), Hs71Bounds(), NlpOptions(), o, &x);
  EXPECT_FALSE(s.converged());
  EXPECT_NE(s.last.termination.find("radius: value 0"), std::string::npos) << s.last.termination;
  EXPECT_EQ(s.boxes, 0);
  EXPECT_EQ(x, Start());
  o.radius = 0.5;
  o.max_boxes = 0;
  std::string why;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "max_boxes: value 0 must be >= 1");
}

}  // namespace
}  // namespace sailtraj
