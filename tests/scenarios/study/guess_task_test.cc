// RunGuessTask, the one guess that `sailtraj batch` and `sailtraj.study` both run: its record
// names the files it returns (with the study's folder prefix), every solution carries its
// design block and verifies, a time limit stops the task as a "timeout", and a guess outside
// the grid is bad input.
#include "sailtraj/scenarios/study/guess_task.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "sailtraj/scenarios/transfer/verify.h"
#include "support/paper_sso.h"

namespace sailtraj {
namespace {

using testing::PaperSso;

// Guess 52 of the paper's mission (phase 0.3, window 1) reaches the HEO in about 1 s.
TEST(GuessTask, TheRecordNamesItsVerifiedFilesUnderThePrefix) {
  GuessTaskOptions o;
  o.pair = false;
  o.file_prefix = "a0=0.1/";
  o.orbit_file = "sso.json";
  const GuessTaskResult r = RunGuessTask(PaperSso(), Mission(), 52, o);
  const nlohmann::json& rec = r.record;
  ASSERT_EQ(rec["stage"], "heo") << rec.dump();
  EXPECT_DOUBLE_EQ(rec["arrival_phase"].get<double>(), 0.3);
  EXPECT_EQ(rec["window"], 1);
  EXPECT_TRUE(rec["heo_verified"].get<bool>());
  EXPECT_FALSE(rec.contains("pair_reason"));  // pair = false
  EXPECT_NEAR(rec["transfer_days"].get<double>(), 52.69, 0.01);
  ASSERT_EQ(r.files.size(), 2u);
  EXPECT_EQ(r.files[0].first, "a0=0.1/guess_52_perigee.json");
  EXPECT_EQ(r.files[1].first, "a0=0.1/guess_52_heo.json");
  EXPECT_EQ(rec["heo_solution"], r.files[1].first);
  const Solution& heo = r.files[1].second;
  EXPECT_EQ(heo.design["stage"], "heo");
  EXPECT_EQ(heo.design["guess"], 52);
  EXPECT_EQ(heo.design["target_orbit_file"], "sso.json");
  VerifyOptions v = Mission().VerifyOptionsOf();
  EXPECT_TRUE(VerifyTransfer(heo, PaperSso(), v).ok());
  EXPECT_NE(r.outcome.find("heo stage, 52.69 days"), std::string::npos) << r.outcome;
  // The time split of a record sums within the design's wall time.
  EXPECT_GT(rec["time_s"]["jacobian"].get<double>(), 0.0);
  EXPECT_LE(rec["time_s"]["converged_solves"].get<double>(), rec["time_s"]["design"].get<double>());
}

TEST(GuessTask, ATimeLimitStopsTheTaskAtTheNextSolverIteration) {
  GuessTaskOptions o;
  // Unhindered the design reaches the HEO in about 0.5 s on this project's 2-core machine
  // (258 Gauss-Newton iterations since D105): a limit of a tenth of that stops it well before.
  o.time_limit_s = 0.05;
  const GuessTaskResult r = RunGuessTask(PaperSso(), Mission(), 52, o);
  EXPECT_EQ(r.record["stage"], "timeout") << r.record.dump();
  EXPECT_EQ(r.record["reason"].get<std::string>().rfind("time limit of 0.05 s reached", 0), 0u)
      << r.record["reason"];
  EXPECT_EQ(r.outcome, r.record["reason"].get<std::string>());
  // Stopped after 0.05 s it has not got to the HEO, and no pair was attempted.
  const std::string reached = r.record["stage_reached"].get<std::string>();
  EXPECT_TRUE(reached == "none" || reached == "guess" || reached == "geo" || reached == "perigee")
      << reached;
  EXPECT_FALSE(r.record.contains("heo_solution"));
  EXPECT_FALSE(r.record.contains("pair_reason"));
}

TEST(GuessTask, AGuessOutsideTheGridIsBadInput) {
  EXPECT_THROW(RunGuessTask(PaperSso(), Mission(), 160), std::invalid_argument);
  EXPECT_THROW(RunGuessTask(PaperSso(), Mission(), -1), std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
