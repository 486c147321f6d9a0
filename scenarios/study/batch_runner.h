// Runs many independent jobs (the 160-guess study, LOSL maps) on a pool of threads and
// records each job's JSON result as one line of a JSON-lines file the moment it finishes, so
// that an interrupted batch loses at most the jobs in flight. On resume, jobs whose id is
// already recorded are skipped; a torn last line (the process died mid-write) is discarded.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "sailtraj/lib/outcome.h"

namespace sailtraj {

struct BatchOptions {
  int jobs = 2;         // worker threads (>= 1)
  bool resume = false;  // keep and skip the ids already in the results file
};

struct BatchProgress {
  int id = -1;           // the job that just finished
  int done = 0;          // jobs finished in this run
  int total = 0;         // jobs to run in this run (excluding skipped)
  int skipped = 0;       // jobs found finished in the results file
  double elapsed_s = 0;  // since the batch started
};

// One job: returns its record; the runner adds "id" and "wall_s". A job that throws is
// recorded with "stage": "error" and the message in "reason", so the batch goes on.
using BatchJob = std::function<nlohmann::json(int id)>;

// The shared result shape (lib/outcome.h): status kOk when every job ran without throwing,
// kFailed when some threw (message says how many; their records say why); wall_s: the batch.
struct BatchSummary : Outcome {
  int ran = 0, skipped = 0, failed = 0;  // failed = jobs that threw
};

// Ids already recorded in a JSON-lines file (complete lines with an integer "id").
// Rewrites the file without a torn final line. Missing file = none.
std::set<int> RecordedIds(const std::string& path);

// Runs job(id) for every id in `ids`, in parallel, appending each record to results_path.
// Throws std::invalid_argument for invalid options; never leaves a partial line.
BatchSummary RunBatch(const std::vector<int>& ids, const BatchJob& job,
                      const std::string& results_path, const BatchOptions& options,
                      const std::function<void(const BatchProgress&)>& progress = {});

// Runs job(id) for id in [0, count), in parallel, appending each record to results_path.
// Throws std::invalid_argument for invalid options; never leaves a partial line.
BatchSummary RunBatch(int count, const BatchJob& job, const std::string& results_path,
                      const BatchOptions& options,
                      const std::function<void(const BatchProgress&)>& progress = {});

}  // namespace sailtraj
