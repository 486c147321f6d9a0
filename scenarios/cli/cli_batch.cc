// sailtraj batch: the 160-guess study of paper Sec. 9 (40 arrival phases x 4 windows), with
// spacecraft 2 for every verified HEO-feasible transfer. One JSON record per guess is
// appended to DIR/results.jsonl as it finishes; --resume skips the guesses already recorded.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>

#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/study/batch_runner.h"
#include "sailtraj/scenarios/study/guess_task.h"
#include "sailtraj/scenarios/study/same_problem.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj::cli {
namespace {

const char* kStageOrder[] = {"none", "guess", "geo", "perigee", "heo", "pair"};

int StageRank(const std::string& s) {
  for (int k = 0; k < 6; ++k)
    if (s == kStageOrder[k]) return k;
  return -1;
}

// "0-3,10,20-22" -> ids within 0..count-1. Each number is the field table's "guess" (the
// message `transfer --guess` and Python's guess= give: "guess: value 200 is outside [0, 159]");
// a range that is not one, or one that runs backwards, is an InputError naming --guesses.
std::vector<int> ParseGuessList(const std::string& text, int count) {
  FieldSpec guess = Field("guess");
  guess.hi = count - 1;
  std::vector<int> ids;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto dash = item.find('-', 1);  // "-3" is a (bad) number, not a range
    const int a = FlagField(guess, item.substr(0, dash)).get<int>();
    const int b =
        dash == std::string::npos ? a : FlagField(guess, item.substr(dash + 1)).get<int>();
    if (b < a)
      throw InputError("--guesses: '" + item + "' runs backwards (give it as " +
                       item.substr(dash + 1) + "-" + item.substr(0, dash) + ")");
    for (int k = a; k <= b; ++k) ids.push_back(k);
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (ids.empty()) throw InputError("--guesses: '" + text + "' selects no guess");
  return ids;
}

void WriteSolution(const Solution& s, const std::filesystem::path& path) {
  const std::string tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << SolutionToText(s);
    if (!out) throw std::runtime_error("cannot write " + path.string());
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

void RegisterBatchCommand(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand(
      "batch",
      "Run the paper's 160-guess study (Sec. 9): guess K = window * 40 + phase index, arrival "
      "phase (K mod 40)/40, maximum transfer time (3 + K div 40) pi TU; each through the "
      "transfer design process, verified by re-propagation, then spacecraft 2 for every "
      "verified HEO-feasible transfer. Writes DIR/results.jsonl (one JSON record per guess: id, "
      "arrival_phase, window, stage, reason, transfer_days, apogee_km, departure, "
      "max_constraint, iterations and failed_solves per stage, wall_s, time_s (guess, jacobian, "
      "factorization, "
      "linear_solve, line_search, refine, trim, altitude_check, converged_solves, failed_solves, "
      "verify, pair, design [s]), stage_s (solve time per stage [s]), solution file names, "
      "perigee_verified, heo_verified; for spacecraft 2 pair_reason, sc2_verified, "
      "sc2_transfer_days, sc2_departure, "
      "sc2_apogee_km), the solutions "
      "DIR/guess_K_<stage>.json, and prints the counts per stage next to the paper's 36/24/8. "
      "Each problem is designed once: a guess whose initial guess is that of an earlier guess "
      "(another window of its arrival phase, cut at the same flyby) takes that guess's design "
      "and records it as its own, with same_problem_as naming it. "
      "Progress on stderr: one line per guess with the stage it reached and its transfer time "
      "[days], or the stage it failed at and how close it got.");
  auto sso = std::make_shared<std::string>();
  auto mission = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>();
  auto jobs = std::make_shared<int>(2);
  auto no_rate = std::make_shared<bool>(false);
  auto resume = std::make_shared<bool>(false);
  auto no_pair = std::make_shared<bool>(false);
  auto guesses = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  sub->add_option("--sso", *sso, "target orbit file (sailtraj.orbit.v1); default: the mission's")
      ->type_name("FILE");
  sub->add_option("--mission", *mission,
                  "mission file (sailtraj.mission.v1): constraints, parking orbit, guess grid, "
                  "solver; default: the paper's mission")
      ->type_name("FILE");
  sub->add_option("--jobs", *jobs, "worker threads (default 2)")->type_name("N");
  sub->add_flag("--no-rate-limit", *no_rate, "drop the 20 deg/day rotation-rate constraint");
  sub->add_flag("--resume", *resume, "keep DIR/results.jsonl and skip the guesses it records");
  sub->add_flag("--no-pair", *no_pair, "skip spacecraft 2");
  sub->add_option("--set", *sets, kSetFlagHelp)->type_name("KEY=VALUE");
  sub->add_option("--guesses", *guesses,
                  "guesses to run, e.g. '5,45-47' (default: all of the mission's grid, 0-159)")
      ->type_name("LIST");
  sub->add_option("--out", *dir, "output folder (created)")->required()->type_name("DIR");
  sub->callback([=] {
    if (*jobs < 1) throw InputError("--jobs: value " + std::to_string(*jobs) + " must be >= 1");
    if (sso->empty() && mission->empty())
      throw InputError("--sso or --mission: give the target orbit file or a mission file");
    Mission m = ReadMissionFlag("--mission", *mission);
    ApplySetFlags(*sets, &m);
    TransferOptions topt = m.transfer;
    if (*no_rate) topt.rate_limit = false;
    const std::vector<int> ids =
        ParseGuessList(guesses->empty() ? "0-" + std::to_string(topt.NumGuesses() - 1) : *guesses,
                       topt.NumGuesses());
    // Every input is checked (the target orbit read or generated) before the folder appears.
    const OrbitTable target = DesignTarget(m, *sso);
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(*dir, ec);
    if (!fs::is_directory(*dir)) throw InputError("--out: cannot create folder '" + *dir + "'");
    const fs::path root(*dir);
    const std::string results = (root / "results.jsonl").string();
    std::mutex log_mu;
    std::map<int, std::string> outcomes;  // id -> how far the guess got, for the progress line

    GuessTaskOptions task;
    task.pair = !*no_pair;
    task.orbit_file = sso->empty() ? m.target_orbit_file : *sso;
    Mission used = m;
    used.transfer = topt;

    // Each problem is designed once (D96): the guesses that repeat an earlier one's problem
    // run after every first one, and take its design. Only guesses this run designs count
    // as first ones (with --resume the rest are recorded already).
    std::vector<int> todo, recorded_ids;
    {
      const std::set<int> recorded = *resume ? RecordedIds(results) : std::set<int>();
      for (int id : ids) (recorded.count(id) ? recorded_ids : todo).push_back(id);
    }
    SharedDesigns shared(todo, SameProblemRepresentatives(target, used, todo, *jobs));
    std::vector<int> order = shared.Order();
    order.insert(order.end(), recorded_ids.begin(), recorded_ids.end());  // RunBatch skips them
    auto job = [&](int id) -> nlohmann::json {
      GuessTaskOptions o = task;
      o.same_problem = shared.Take(id);
      GuessTaskResult t;
      try {
        t = RunGuessTask(target, used, id, o);
      } catch (...) {
        shared.Publish(id, nullptr);
        throw;
      }
      shared.Publish(id, t.design);
      for (const auto& [name, solution] : t.files) WriteSolution(solution, root / name);
      {
        std::lock_guard<std::mutex> lock(log_mu);
        outcomes[id] = t.outcome;
      }
      return std::move(t.record);
    };

    BatchOptions bopt;
    bopt.jobs = *jobs;
    bopt.resume = *resume;
    auto progress = [&](const BatchProgress& p) {
      std::lock_guard<std::mutex> lock(log_mu);
      const auto it = outcomes.find(p.id);
      std::cerr << "[" << p.done << "/" << p.total << "] guess " << p.id << ": "
                << (it != outcomes.end() ? it->second : "error (see results.jsonl)") << " ("
                << std::fixed << std::setprecision(1) << p.elapsed_s << std::defaultfloat
                << " s elapsed, " << p.skipped << " skipped)\n";
    };
    std::cerr << "sailtraj batch: " << ids.size() << " guesses on " << *jobs << " jobs (";
    if (*resume) std::cerr << recorded_ids.size() << " recorded already, ";
    std::cerr << todo.size() - shared.NumRepeats() << " to design, " << shared.NumRepeats()
              << " repeating the problem of one of them) -> " << results << "\n";
    const BatchSummary summary = RunBatch(order, job, results, bopt, progress);

    // Summary over every record in the file (this run and resumed ones).
    std::ifstream in(results);
    std::string line;
    int n = 0, perigee = 0, heo = 0, pair = 0, errors = 0;
    int same[3] = {0, 0, 0};  // of perigee, heo, pair: guesses repeating a problem
    double quickest = 1e300, best_sc1 = 1e300, best_sc2 = 1e300;
    int quickest_id = -1, best_id = -1;
    while (std::getline(in, line)) {
      const auto rec = nlohmann::json::parse(line, nullptr, false);
      if (!rec.is_object()) continue;
      ++n;
      const int rank = StageRank(rec.value("stage", std::string("none")));
      if (rec.value("stage", std::string()) == "error") ++errors;
      if (rec.contains("same_problem_as"))
        for (int k = 0; k < 3; ++k) same[k] += rank >= 3 + k;
      if (rank >= 3) {
        ++perigee;
        const double d = rec.value("transfer_days", 1e300);
        if (d < quickest) quickest = d, quickest_id = rec.value("id", -1);
      }
      if (rank >= 4) ++heo;
      if (rank >= 5) {
        ++pair;
        const double d1 = rec.value("transfer_days", 1e300);
        if (d1 < best_sc1)
          best_sc1 = d1, best_sc2 = rec.value("sc2_transfer_days", 0.0),
          best_id = rec.value("id", -1);
      }
    }
    std::cout << "batch: " << summary.ran << " run, " << summary.skipped << " skipped, "
              << summary.wall_s << " s wall on " << *jobs << " jobs, rate limit "
              << (topt.rate_limit ? "on" : "off") << "\n";
    // The paper's counts are its study without the rate limit (Fig. 13, Sec. 9.1); Fig. 16
    // (rate limit on) gives none. They are printed only beside the study they belong to.
    const bool paper_study = !topt.rate_limit && topt.NumGuesses() == 160;
    auto paper = [&](const char* v) { return paper_study ? std::string("       ") + v : ""; };
    std::cout << "stage reached        count" << (paper_study ? "   paper (Fig. 13)" : "") << "\n"
              << "  perigee-feasible   " << perigee << paper("36") << "\n"
              << "  HEO-feasible       " << heo << paper("24")
              << "   (verified by re-propagation)\n";
    if (!*no_pair) std::cout << "  with spacecraft 2  " << pair << paper(" 8") << "\n";
    std::cout << "  (of " << n << " guesses recorded; " << errors << " raised errors)\n";
    if (same[0] > 0)
      std::cout << "  (the counts include " << same[0] << " / " << same[1] << " / " << same[2]
                << " guesses that pose the problem of an earlier guess: same_problem_as)\n";
    if (!paper_study && topt.NumGuesses() == 160)
      std::cout << "  (the paper gives counts only without the rate limit: --no-rate-limit)\n";
    if (quickest_id >= 0)
      std::cout << "quickest perigee-feasible transfer: guess " << quickest_id << ", " << quickest
                << " days (paper: 39.6 days)\n";
    if (best_id >= 0)
      std::cout << "quickest pair: guess " << best_id << ", spacecraft 1 " << best_sc1
                << " days, spacecraft 2 " << best_sc2
                << " days (paper: " << (topt.rate_limit ? "53.1 / 67.9" : "53.0 / 67.8")
                << " days)\n";
    *exit_code = kExitOk;
  });
}

}  // namespace sailtraj::cli
