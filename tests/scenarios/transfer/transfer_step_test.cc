// The texts of the step records' stages and terminations and of the design's stages (one table
// each, ToString/FromString), and the result shape (lib/outcome.h) of the transfer's results.
#include "sailtraj/scenarios/transfer/transfer_step.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/transfer_guess.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"
#include "sailtraj/scenarios/transfer/verify.h"

namespace sailtraj {
namespace {

static_assert(ResultShape<TransferResult>);
static_assert(ResultShape<TransferGuess>);
static_assert(ResultShape<PairResult>);
static_assert(ResultShape<VerificationReport>);

TEST(StepStage, EveryValueRoundTripsThroughItsText) {
  std::set<std::string> texts;
  for (StepStage stage : AllStepStages()) {
    const std::string text = ToString(stage);
    EXPECT_NE(text, "unknown");
    EXPECT_TRUE(texts.insert(text).second) << text << " twice";
    StepStage back = StepStage::kRestore;
    ASSERT_TRUE(FromString(text, &back)) << text;
    EXPECT_EQ(back, stage) << text;
  }
  EXPECT_EQ(texts.size(), 11u);
  StepStage unchanged = StepStage::kGeo;
  EXPECT_FALSE(FromString("GEO", &unchanged));
  EXPECT_FALSE(FromString("", &unchanged));
  EXPECT_EQ(unchanged, StepStage::kGeo);
  EXPECT_FALSE(FromString("timeout", &unchanged));
}

TEST(StepStage, TheTextsAreTheRecordsOfBefore) {
  // The texts records, progress lines and Python dicts printed when the stage was a string.
  // In the order StepStage declares them.
  const std::vector<std::string> expected = {"rate", "geo",          "perigee", "heo",
                                             "trim", "lengthen",     "refine",  "altitude",
                                             "pair", "continuation", "restore"};
  ASSERT_EQ(AllStepStages().size(), expected.size());
  for (StepStage stage : AllStepStages())
    EXPECT_EQ(ToString(stage), expected.at(static_cast<size_t>(stage)));
}

TEST(TransferStage, EveryValueRoundTripsThroughItsText) {
  for (TransferStage stage : {TransferStage::kNone, TransferStage::kGuess, TransferStage::kGeo,
                              TransferStage::kPerigee, TransferStage::kHeo, TransferStage::kPair}) {
    TransferStage back = TransferStage::kNone;
    ASSERT_TRUE(FromString(ToString(stage), &back)) << ToString(stage);
    EXPECT_EQ(back, stage);
  }
  TransferStage s = TransferStage::kGeo;
  EXPECT_FALSE(FromString("rate", &s));
  EXPECT_EQ(ToString(TransferStage::kPerigee), "perigee");
}

TEST(TransferStepRecord, TheTerminationTextIsEmptyForAMoveOfTheStart) {
  // Every termination, kNotRun to kAborted in the order GaussNewtonTermination declares them.
  for (int k = 0; k <= static_cast<int>(GaussNewtonTermination::kAborted); ++k) {
    const auto t = static_cast<GaussNewtonTermination>(k);
    TransferStepRecord rec;
    rec.stage = StepStage::kPerigee;
    rec.termination = t;
    EXPECT_EQ(rec.termination_text(), ToString(t));
    GaussNewtonTermination back = GaussNewtonTermination::kNotRun;
    ASSERT_TRUE(FromString(rec.termination_text(), &back));
    EXPECT_EQ(back, t);
    rec.stage = StepStage::kTrim;
    EXPECT_EQ(rec.termination_text(), "");
    rec.stage = StepStage::kLengthen;
    EXPECT_EQ(rec.termination_text(), "");
    EXPECT_FALSE(rec.solved());
  }
}

TEST(TransferOptions, ValidateSaysWhetherValidAndNamesTheField) {
  TransferOptions o;
  std::string why = "untouched";
  EXPECT_TRUE(o.Validate(&why));
  EXPECT_EQ(why, "untouched");
  EXPECT_TRUE(o.Validate(nullptr));
  o.geo_steps = 0;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "geo_steps: invalid value 0");
  EXPECT_FALSE(o.Validate(nullptr));
  o = TransferOptions();
  o.windows_tu = {};
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "windows_tu: empty list");
}

TEST(TransferResult, ADefaultResultHasNotRun) {
  const TransferResult r;
  EXPECT_EQ(r.status, Status::kNotRun);
  EXPECT_FALSE(r.ok());
  const TransferGuess g;
  EXPECT_FALSE(g.ok());
  const PairResult p;
  EXPECT_FALSE(p.ok());
}

}  // namespace
}  // namespace sailtraj
