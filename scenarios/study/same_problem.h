// Guesses of a study that pose the same collocation problem. The design process depends on a
// guess's window only through its initial guess: the backward LOSL arc is cut at the flyby
// closest to GEO within the window, so two windows of one arrival phase whose arcs are cut at
// the same flyby start from the same problem and compute the same transfer, to the bit. In
// the paper's 160-guess grid 33 guesses repeat an earlier one (D96); a study designs each
// problem once and records the repeats from it (RunGuessTask's same_problem).
#pragma once

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/study/guess_task.h"

namespace sailtraj {

// The initial guess of guess `id` (BuildTransferGuess) as bytes: its node times, cut-off
// distance, arrival phase and every entry of X. Equal keys mean the same problem. "" when the
// guess has none (the arc or the cut-off failed: such a guess costs nothing to repeat).
// std::invalid_argument when id is outside the mission's grid.
std::string GuessProblemKey(const OrbitTable& target, const Mission& mission, int id);

// For each id of `ids`, the first id of `ids` (in their order) with the same problem key: the
// id itself when no earlier one has it or its key is "". Keys are built on `threads` threads.
std::vector<int> SameProblemRepresentatives(const OrbitTable& target, const Mission& mission,
                                            const std::vector<int>& ids, int threads = 1);

// The designs of a study's first guesses, handed to their repeats by the threads that run
// them. Run the guesses in Order(): every first guess before any repeat, so a repeat never
// waits for a guess no thread has started.
class SharedDesigns {
 public:
  // ids and their representatives (SameProblemRepresentatives).
  SharedDesigns(const std::vector<int>& ids, const std::vector<int>& representatives);

  std::vector<int> Order() const;
  int NumRepeats() const { return static_cast<int>(first_of_.size()); }

  // For a repeat: waits until its first guess is Published and returns that design (null
  // when it has none: the repeat then designs itself). For any other guess: null at once.
  std::shared_ptr<const GuessDesign> Take(int id);
  // Guess `id` finished: its design (null when it threw or stopped at a time limit) goes to
  // its repeats. Call it for every guess, also when the task threw.
  void Publish(int id, std::shared_ptr<const GuessDesign> design);

 private:
  std::vector<int> firsts_, repeats_;  // in the order of ids
  std::map<int, int> first_of_;        // repeat -> its first guess
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<int, int> waiting_;  // first guess -> repeats that have not taken its design yet
  std::set<int> published_;
  std::map<int, std::shared_ptr<const GuessDesign>> designs_;
};

}  // namespace sailtraj
