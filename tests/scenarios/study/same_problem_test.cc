// Guesses that pose the same problem (D96): over the paper's grid, a repeat's first guess has
// the same arrival phase, an earlier window and the same cut-off, and its initial guess is the
// same to the bit; the guesses of distinct cut-offs never share. A repeat that takes its first
// guess's design records what designing it from scratch records.
#include "sailtraj/scenarios/study/same_problem.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <thread>

#include "sailtraj/scenarios/study/guess_task.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"
#include "support/paper_sso.h"

namespace sailtraj {
namespace {

using testing::PaperSso;

TEST(SameProblem, RepeatsOfThePaperGridShareArrivalPhaseCutoffAndInitialGuess) {
  const Mission m;
  std::vector<int> ids(m.transfer.NumGuesses());
  for (int k = 0; k < m.transfer.NumGuesses(); ++k) ids[k] = k;
  const std::vector<int> reps = SameProblemRepresentatives(PaperSso(), m, ids, 2);
  ASSERT_EQ(reps.size(), ids.size());
  std::vector<TransferGuess> guesses;
  for (int id : ids) {
    const auto [phase, window] = m.transfer.Guess(id);
    guesses.push_back(BuildTransferGuess(PaperSso(), phase, window, m.transfer));
  }
  int repeats = 0;
  for (int id : ids) {
    const int rep = reps[id];
    if (rep == id) continue;
    ++repeats;
    ASSERT_LT(rep, id);
    EXPECT_EQ(reps[rep], rep) << "the first guess of " << id << " is a repeat itself";
    EXPECT_EQ(rep % 40, id % 40) << id;  // the same arrival phase, an earlier window
    const TransferGuess& a = guesses[rep];
    const TransferGuess& b = guesses[id];
    ASSERT_TRUE(a.ok() && b.ok()) << id;
    EXPECT_EQ(a.cutoff_distance_km, b.cutoff_distance_km) << id;
    ASSERT_EQ(a.X.size(), b.X.size()) << id;
    EXPECT_TRUE(a.X == b.X) << id;
  }
  // Distinct problems never share: a guess with the same phase and cut-off as a first guess
  // is its repeat (the arcs of one phase are the same, so the cut-off fixes the problem).
  for (int id : ids) {
    if (!guesses[id].ok()) continue;
    for (int first = 0; first < id; ++first) {
      if (reps[first] != first || !guesses[first].ok() || first % 40 != id % 40) continue;
      if (guesses[first].cutoff_distance_km == guesses[id].cutoff_distance_km)
        EXPECT_EQ(reps[id], first) << id;
      else
        EXPECT_NE(reps[id], first) << id;
    }
  }
  // 33 of the 160: the count of guesses whose records in the studies before D96 repeated an
  // earlier guess's, iteration for iteration, in both modes.
  EXPECT_EQ(repeats, 33);
}

TEST(SameProblem, AGuessOutsideTheGridIsBadInput) {
  EXPECT_THROW(GuessProblemKey(PaperSso(), Mission(), 160), std::invalid_argument);
  EXPECT_THROW(SameProblemRepresentatives(PaperSso(), Mission(), {3, -1}, 2),
               std::invalid_argument);
}

TEST(SameProblem, SharedDesignsRunFirstGuessesFirstAndHandTheirDesignToTheRepeats) {
  // 4 and 5 are first guesses; 44 and 84 repeat 4, 45 repeats 5.
  SharedDesigns shared({4, 5, 44, 45, 84}, {4, 5, 4, 5, 4});
  EXPECT_EQ(shared.Order(), (std::vector<int>{4, 5, 44, 45, 84}));
  EXPECT_EQ(shared.NumRepeats(), 3);
  EXPECT_EQ(shared.Take(4), nullptr);  // not a repeat: at once
  auto design = std::make_shared<GuessDesign>();
  design->id = 4;
  std::shared_ptr<const GuessDesign> got44, got84;
  std::thread t44([&] { got44 = shared.Take(44); });  // waits for 4's Publish
  std::thread t84([&] { got84 = shared.Take(84); });
  shared.Publish(4, design);
  t44.join();
  t84.join();
  EXPECT_EQ(got44.get(), design.get());
  EXPECT_EQ(got84.get(), design.get());
  shared.Publish(5, nullptr);  // 5 threw: its repeat designs itself
  EXPECT_EQ(shared.Take(45), nullptr);
  EXPECT_THROW(SharedDesigns({1, 2}, {1}), std::invalid_argument);
}

// Everything of a record but its times and same_problem_as; of a file, everything but its
// wall times.
nlohmann::json WithoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* k : {"time_s", "stage_s", "wall_s", "same_problem_as"}) j.erase(k);
    for (auto& [k, v] : j.items()) v = WithoutTimes(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = WithoutTimes(v);
  }
  return j;
}

// Guesses 81 and 121 of the study without the rate limit (phase 0.025, windows 2 and 3) pose
// one problem, which reaches spacecraft 2 in about 2.5 s.
TEST(SameProblem, ARepeatRecordsWhatDesigningItFromScratchRecords) {
  Mission m;
  m.transfer.rate_limit = false;
  const std::vector<int> reps = SameProblemRepresentatives(PaperSso(), m, {81, 121});
  ASSERT_EQ(reps, (std::vector<int>{81, 81}));
  const GuessTaskResult first = RunGuessTask(PaperSso(), m, 81);
  ASSERT_EQ(first.record["stage"], "pair") << first.record.dump();
  ASSERT_TRUE(first.design);
  EXPECT_EQ(first.design->id, 81);
  GuessTaskOptions o;
  o.same_problem = first.design;
  const GuessTaskResult repeat = RunGuessTask(PaperSso(), m, 121, o);
  const GuessTaskResult scratch = RunGuessTask(PaperSso(), m, 121);
  EXPECT_EQ(repeat.record["same_problem_as"], 81);
  EXPECT_FALSE(scratch.record.contains("same_problem_as"));
  EXPECT_EQ(repeat.record["window"], 3);
  EXPECT_EQ(repeat.record["time_s"]["design"], 0.0);  // no solve of its own
  EXPECT_GT(scratch.record["time_s"]["design"].get<double>(), 0.0);
  EXPECT_EQ(WithoutTimes(repeat.record), WithoutTimes(scratch.record))
      << repeat.record.dump() << "\n"
      << scratch.record.dump();
  ASSERT_EQ(repeat.files.size(), 3u);  // perigee, heo, sc2
  ASSERT_EQ(scratch.files.size(), repeat.files.size());
  for (size_t k = 0; k < repeat.files.size(); ++k) {
    EXPECT_EQ(repeat.files[k].first, scratch.files[k].first);
    const nlohmann::json a = SolutionToJson(repeat.files[k].second);
    const nlohmann::json b = SolutionToJson(scratch.files[k].second);
    EXPECT_EQ(a["design"]["guess"], 121);
    EXPECT_EQ(WithoutTimes(a), WithoutTimes(b)) << repeat.files[k].first;
  }
  // An arrival phase of its own is refused: the design would be another problem's.
  EXPECT_THROW(RunGuessTask(PaperSso(), m, 122, o), std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
