// One guess of a study, start to end: the transfer design process, verification by
// re-propagation of every stage's solution, spacecraft 2 for a verified HEO-feasible transfer,
// and the JSON record `sailtraj batch` writes for it (docs/design-process.md, "Batch
// records"). `sailtraj batch` (threads) and `sailtraj.study` (Dask tasks) both run this, so
// their records and counts are the same by construction. Both design a problem that two
// guesses pose once (same_problem.h): its repeats record same_problem_as and no solve time.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj {

// What a guess's task computed: the transfer design process and, when it ran, spacecraft 2.
// Shared with the guesses of the same problem (same_problem.h).
struct GuessDesign {
  int id = -1;  // the guess that computed it
  TransferResult transfer;
  std::optional<PairResult> pair;
};

struct GuessTaskOptions {
  bool pair = true;  // spacecraft 2 for a verified HEO-feasible transfer
  // The target orbit's file as the design blocks name it ("" when generated).
  std::string orbit_file;
  // Prepended to the solution file names (a folder of the study, "" for the batch's layout).
  std::string file_prefix;
  // Wall-time limit of the task [s] (0: none). Checked by every Gauss-Newton iteration: a task
  // past it stops at once and is recorded with stage "timeout".
  double time_limit_s = 0;
  // Polled with the time limit (a caller's Ctrl-C); may be empty.
  std::function<bool()> should_abort;
  // The design of an earlier guess with the same problem (SameProblemRepresentatives), or
  // null. The task then takes its transfer and spacecraft 2 from it instead of solving them
  // again, and verifies and records them as its own (its id, window and files), with
  // "same_problem_as" naming that guess and no solve time.
  std::shared_ptr<const GuessDesign> same_problem;
};

struct GuessTaskResult {
  // The record: arrival_phase, window, window_tu, stage, reason, transfer_days, apogee_km,
  // departure, ..., iterations, time_s, stage_s and the solution file names (without "id" and
  // "wall_s", which the runner adds).
  nlohmann::json record;
  // The solutions the record names, each with its design block: (file name, solution).
  std::vector<std::pair<std::string, Solution>> files;
  // One line for progress output: "heo stage, 52.70 days, spacecraft 2 67.81 days" or
  // "failed at perigee stage (perigee altitude reached 1804 km of 250 km)".
  std::string outcome;
  // What the task computed, for a later guess of the same problem (null after a time limit).
  std::shared_ptr<const GuessDesign> design;
};

// Runs guess `id` of the mission's grid (std::invalid_argument when outside it) against
// `target`. The mission's transfer options are used as they are (rate limit included).
GuessTaskResult RunGuessTask(const OrbitTable& target, const Mission& mission, int id,
                             const GuessTaskOptions& options = {});

}  // namespace sailtraj
