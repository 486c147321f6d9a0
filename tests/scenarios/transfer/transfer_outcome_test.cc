// The words of a stopped design (transfer_outcome.h) on hand-made step records: the stage it
// stopped in, how far that stage's last converged step got, and whether that was the stage's
// final target (the design then stopped for another reason, which the progress line adds).
#include "sailtraj/scenarios/transfer/transfer_outcome.h"

#include <gtest/gtest.h>

#include "sailtraj/lib/constants.h"

namespace sailtraj {
namespace {

TransferStepRecord Step(StepStage stage, double target, bool converged) {
  TransferStepRecord s;
  s.stage = stage;
  s.target = target;
  s.converged = converged;
  return s;
}

TEST(TransferOutcome, AGeoStageThatReachedGeoAltitudeAndStoppedAfterSaysSo) {
  const TransferOptions o;
  TransferResult r;
  r.stage = TransferStage::kGuess;  // the GEO stage did not complete
  r.steps = {Step(StepStage::kGeo, 20000.0, true), Step(StepStage::kGeo, kGeoAltitudeKm, true)};
  r.message = "trim: no outbound GEO crossing within the ballistic phase";
  EXPECT_EQ(FailedStage(r), "geo");
  EXPECT_EQ(HowClose(r, o), "departure altitude reached 35786 km of 35786 km");
  EXPECT_TRUE(HowCloseReachedTarget(r, o));
}

TEST(TransferOutcome, AStageThatFailedOnTheWayGivesItsLastConvergedTarget) {
  const TransferOptions o;
  TransferResult r;
  r.stage = TransferStage::kGeo;  // the perigee stage did not complete
  r.steps = {Step(StepStage::kGeo, kGeoAltitudeKm, true), Step(StepStage::kPerigee, 1804.0, true),
             Step(StepStage::kPerigee, 900.0, false)};
  EXPECT_EQ(FailedStage(r), "perigee");
  EXPECT_EQ(HowClose(r, o), "perigee altitude reached 1804 km of 250 km");
  EXPECT_FALSE(HowCloseReachedTarget(r, o));
  r.steps = {Step(StepStage::kGeo, kGeoAltitudeKm, true), Step(StepStage::kPerigee, 900.0, false)};
  EXPECT_EQ(HowClose(r, o), "no step of the perigee stage converged");
  EXPECT_FALSE(HowCloseReachedTarget(r, o));
  // With the rate limit the rate stage comes first and also ends a failing guess at kGuess.
  r.stage = TransferStage::kGuess;
  r.steps = {Step(StepStage::kRate, 40.0, true), Step(StepStage::kRate, 30.0, false)};
  EXPECT_EQ(FailedStage(r), "rate");
  EXPECT_EQ(HowClose(r, o), "rotation-rate bound reached 40 deg/day of 20 deg/day");
}

}  // namespace
}  // namespace sailtraj
