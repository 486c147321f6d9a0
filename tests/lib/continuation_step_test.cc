// Tests of lib/continuation_step.h: the paper's schedule (nominal steps, halving
// on failure within a budget), the step growing back after two successes, and the adaptive
// rules (a quick step doubles the next, a slow one halves it), walked against a brute-force
// replay of the targets a continuation would visit.
#include "sailtraj/lib/continuation_step.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

namespace sailtraj {
namespace {

// Runs a continuation from `from` to `to` where step k converges in iterations[k] iterations
// (negative: fails); returns the targets tried and whether it reached `to`.
struct Walk {
  std::vector<double> targets;
  bool reached = false;
};
Walk Replay(ContinuationStep control, double to, const std::vector<int>& iterations,
            double from = 0.0) {
  Walk w;
  double done = from;
  for (int it : iterations) {
    const double next = control.Next(done, to);
    w.targets.push_back(next);
    if (it < 0) {
      if (!control.OnFailure()) return w;
      continue;
    }
    done = next;
    control.OnSuccess(it);
    if (done == to) {
      w.reached = true;
      return w;
    }
  }
  return w;
}

TEST(ContinuationStep, NominalStepsReachTheTargetExactly) {
  const Walk w = Replay(ContinuationStep(0.1, 6), 1.0, std::vector<int>(20, 5));
  ASSERT_TRUE(w.reached);
  ASSERT_EQ(w.targets.size(), 10u);
  EXPECT_EQ(w.targets.back(), 1.0);  // the last step lands on the target, not 0.9999...
  EXPECT_NEAR(w.targets[4], 0.5, 1e-15);
}

TEST(ContinuationStep, AFailureHalvesAndTwoSuccessesGrowBackToNominal) {
  // 0.25 fails -> 0.125 ok, 0.25 ok (two successes: back to 0.25), 0.5 ok ...
  const Walk w = Replay(ContinuationStep(0.25, 6), 1.0, {3, -1, 3, 3, 3, 3, 3});
  ASSERT_TRUE(w.reached);
  const std::vector<double> expected = {0.25, 0.5, 0.375, 0.5, 0.75, 1.0};
  ASSERT_EQ(w.targets.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_DOUBLE_EQ(w.targets[k], expected[k]) << k;
}

TEST(ContinuationStep, TheHalvingBudgetEndsTheContinuation) {
  ContinuationStep control(0.5, 2);
  EXPECT_TRUE(control.OnFailure());
  EXPECT_TRUE(control.OnFailure());
  EXPECT_FALSE(control.OnFailure());  // the third failure is over the budget of 2
  EXPECT_EQ(control.halvings(), 3);
  EXPECT_DOUBLE_EQ(control.step(), 0.125);
}

TEST(ContinuationStep, NegativeStepsWalkDownwards) {
  // Perigee altitude from 35786 km down to 250 km in 20 steps.
  const Walk w =
      Replay(ContinuationStep((250.0 - 35786.0) / 20, 6), 250.0, std::vector<int>(30, 7), 35786.0);
  ASSERT_TRUE(w.reached);
  EXPECT_EQ(w.targets.size(), 20u);
  EXPECT_EQ(w.targets.back(), 250.0);
}

TEST(ContinuationStep, QuickStepsDoubleAndSlowStepsHalve) {
  // fast <= 4 iterations, slow > 20: 0.1 (3 it: double) -> 0.3 (3: double) -> 0.7 (30: halve)
  // -> 0.9 (10: neither; first of a streak) -> 1.0.
  const Walk w = Replay(ContinuationStep(0.1, 6, 4, 20), 1.0, {3, 3, 30, 10, 10});
  ASSERT_TRUE(w.reached);
  const std::vector<double> expected = {0.1, 0.3, 0.7, 0.9, 1.0};
  ASSERT_EQ(w.targets.size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) EXPECT_NEAR(w.targets[k], expected[k], 1e-15) << k;
  // Without the rules the same iterations give the paper's ten steps.
  EXPECT_EQ(Replay(ContinuationStep(0.1, 6), 1.0, std::vector<int>(10, 3)).targets.size(), 10u);
}

// A predicted step that fails is retried once, with the same step and unpredicted, before it
// counts as a failure: only the unpredicted failure halves the step and spends the budget,
// and the next step may be predicted again.
TEST(ContinuationStep, APredictedFailureIsRetriedUnpredictedBeforeHalving) {
  ContinuationStep control(0.25, 1);
  EXPECT_TRUE(control.MayPredict());
  EXPECT_TRUE(control.OnFailure(/*predicted=*/true));
  EXPECT_FALSE(control.MayPredict());
  EXPECT_DOUBLE_EQ(control.step(), 0.25);
  EXPECT_EQ(control.halvings(), 0);
  EXPECT_TRUE(control.OnFailure(/*predicted=*/false));  // the retry failed too: halve
  EXPECT_TRUE(control.MayPredict());
  EXPECT_DOUBLE_EQ(control.step(), 0.125);
  EXPECT_EQ(control.halvings(), 1);
  EXPECT_TRUE(control.OnFailure(true));  // predicted again, retried again
  control.OnSuccess(5);                  // the unpredicted retry converged
  EXPECT_TRUE(control.MayPredict());
  EXPECT_DOUBLE_EQ(control.step(), 0.125);
  EXPECT_TRUE(control.OnFailure(true));
  EXPECT_FALSE(control.OnFailure(false));  // the second halving is over the budget of 1
}

TEST(ContinuationStep, WithoutRegrowAHalvedStepStaysHalved) {
  // The optimiser's and the pole-sitter's rule: a failure halves, successes never double back.
  ContinuationStep::Options o;
  o.max_halvings = 3;
  o.regrow = false;
  ContinuationStep control(0.25, o);
  ASSERT_TRUE(control.OnFailure());
  for (int k = 0; k < 5; ++k) control.OnSuccess(3);
  EXPECT_EQ(control.step(), 0.125);
  ASSERT_TRUE(control.OnFailure(/*retry=*/true));  // a retry first: no halving
  EXPECT_TRUE(control.Retrying());
  EXPECT_EQ(control.step(), 0.125);
  ASSERT_TRUE(control.OnFailure());
  ASSERT_TRUE(control.OnFailure());
  EXPECT_FALSE(control.OnFailure());  // the fourth halving is over the budget of three
  EXPECT_EQ(control.halvings(), 4);
}

TEST(ContinuationStep, TheOrbitRuleShrinksAndGrowsTheTakenStepWithinItsBounds) {
  ContinuationStep::Options o;
  o.from_taken_step = true;
  o.shrink = 0.5;
  o.grow = 1.5;
  o.fast_iterations = 3;
  o.min_step = 1e-3;
  o.max_step = 0.01;
  ContinuationStep control(0.004, o);
  control.OnSuccessOfTaken(0.004, 2);  // fast: 0.004 * 1.5
  EXPECT_DOUBLE_EQ(control.step(), 0.006);
  control.OnSuccessOfTaken(0.006, 2);  // 0.009
  control.OnSuccessOfTaken(0.009, 2);  // capped at max_step
  EXPECT_EQ(control.step(), 0.01);
  control.OnSuccessOfTaken(0.002, 7);  // slow: keeps the larger of the step and the taken one
  EXPECT_EQ(control.step(), 0.01);
  ASSERT_TRUE(control.OnFailureOfTaken(-0.004));  // a magnitude: 0.002
  EXPECT_EQ(control.step(), 0.002);
  EXPECT_FALSE(control.OnFailureOfTaken(0.0015));  // 7.5e-4 < min_step
}

TEST(ContinuationStep, TheSecantThroughTwoPointsIsExactOnALine) {
  EXPECT_DOUBLE_EQ(SecantExtrapolate(1.0, 0.0, 3.0, 1.0, 2.5), 6.0);  // 1 + 2 t at t = 2.5
  const Eigen::Vector2d a(1.0, -1.0), b(2.0, 1.0);
  const Eigen::Vector2d p = SecantExtrapolate(a, 10.0, b, 11.0, 10.5);
  EXPECT_DOUBLE_EQ(p(0), 1.5);
  EXPECT_DOUBLE_EQ(p(1), 0.0);
}

}  // namespace
}  // namespace sailtraj
