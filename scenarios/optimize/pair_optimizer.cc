#include "sailtraj/scenarios/optimize/pair_optimizer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/text_file.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj {
namespace {

using Clock = std::chrono::steady_clock;

// Two departure epochs are the same launch to this [TU] (about 4e-4 s).
constexpr double kSameEpochTu = 1e-9;
// Rounds of bounding one spacecraft by the other before giving up.
constexpr int kMaxBoundedRuns = 4;

double DepartureTu(const Solution& s) { return s.phases.front().t.front(); }

// Days for a message, to 1e-6 day (0.09 s).
std::string Days(double days) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", days);
  return text;
}

// A single run without a verified optimum ends the pair (both files or neither; D130): the hint
// to the continuation-only pair.
std::string NoPairHint(const OptimizeResult& r) {
  return r.status == Status::kNotConverged
             ? "; no pair is written (max_iterations 0 gives the continuation-only pair)"
             : "";
}

}  // namespace

PairOptimizeResult OptimizePair(const Solution& sc1, const Solution& sc2, const OrbitTable& target,
                                double sc2_time_offset, const OptimizeOptions& options,
                                const OptimizeProgress& progress) {
  const auto t_start = Clock::now();
  PairOptimizeResult r;
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  auto done = [&](bool ok, const std::string& why, Status failure = Status::kFailed) {
    r.status = ok ? Status::kOk : failure;
    r.message = why;
    r.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
    if (!ok) {
      r.sc1.solution.reset();
      r.sc2.solution.reset();
    }
    return r;
  };
  auto bad = [&](const std::string& why) { return done(false, why, Status::kInvalidInput); };
  if (options.objective != TransferObjective::kMinTime)
    return bad("objective: '" + ToString(options.objective) +
               "' has no pair form (spacecraft 2's apogee is free in the one-launch departure "
               "set); use min-time");
  if (options.latest_departure_tu != HUGE_VAL)
    return bad("latest_departure_tu: the pair sets it itself; leave it at +inf");
  if (sc1.phases.empty() || sc2.phases.empty()) return bad("a solution has no phases");
  if (std::abs(DepartureTu(sc1) - DepartureTu(sc2)) > kSameEpochTu)
    return bad("the two files are not one launch: spacecraft 1 departs at " +
               RoundTripText(DepartureTu(sc1)) + " TU, spacecraft 2 at " +
               RoundTripText(DepartureTu(sc2)) + " TU");
  if (sc1.phi20_deg != sc2.phi20_deg)
    return bad("the two files are not one launch: phi_2,0 " + RoundTripText(sc1.phi20_deg) +
               " deg against " + RoundTripText(sc2.phi20_deg) + " deg");

  // Each spacecraft alone: the latest departure from which it still reaches its arrival.
  const Solution* starts[2] = {&sc1, &sc2};
  const double offsets[2] = {0.0, sc2_time_offset};
  const char* names[2] = {"spacecraft 1", "spacecraft 2"};
  OptimizeResult* results[2] = {&r.sc1, &r.sc2};
  auto run = [&](int k, double latest) {
    OptimizeOptions o = options;
    o.latest_departure_tu = latest;
    *results[k] = OptimizeTransfer(*starts[k], &target, offsets[k], o, [&](const std::string& s) {
      say(std::string(names[k]) + ": " + s);
    });
    return results[k]->ok();
  };
  for (int k = 0; k < 2; ++k) {
    say(std::string(names[k]) + ": min-time alone");
    if (!run(k, HUGE_VAL)) {
      if (results[k]->bad_input()) return bad(std::string(names[k]) + ": " + results[k]->message);
      return done(
          false, std::string(names[k]) + " alone: " + results[k]->message + NoPairHint(*results[k]),
          results[k]->status == Status::kNotConverged ? Status::kNotConverged : Status::kFailed);
    }
  }
  r.sc1_alone_days = r.sc1.days_after;
  r.sc2_alone_days = r.sc2.days_after;
  r.sc1_alone_shift_days = TuToDays(DepartureTu(*r.sc1.solution) - DepartureTu(sc1));
  r.sc2_alone_shift_days = TuToDays(DepartureTu(*r.sc2.solution) - DepartureTu(sc2));
  // The pair departs at the earlier of the two: the later one is re-solved bounded there.
  for (;;) {
    const double d1 = DepartureTu(*r.sc1.solution), d2 = DepartureTu(*r.sc2.solution);
    if (std::abs(d1 - d2) <= kSameEpochTu) break;
    if (r.bounded_runs == kMaxBoundedRuns)
      return done(false, "the two departures did not meet after " +
                             std::to_string(kMaxBoundedRuns) + " bounded runs (" +
                             RoundTripText(d1) + " and " + RoundTripText(d2) + " TU)");
    const int later = d1 > d2 ? 0 : 1;
    const double bound = std::min(d1, d2);
    ++r.bounded_runs;
    say(std::string(names[later]) + ": min-time with the departure at most " +
        Days(TuToDays(bound - DepartureTu(sc1))) + " days after the start's (the other's optimum)");
    if (!run(later, bound)) {
      if (results[later]->bad_input())
        return bad(std::string(names[later]) + ": " + results[later]->message);
      return done(false,
                  std::string(names[later]) + " at the shared departure: " +
                      results[later]->message + NoPairHint(*results[later]),
                  results[later]->status == Status::kNotConverged ? Status::kNotConverged
                                                                  : Status::kFailed);
    }
  }
  r.departure_shift_days = TuToDays(DepartureTu(*r.sc1.solution) - DepartureTu(sc1));
  // Both files say they are one launch, and with whom.
  for (int k = 0; k < 2; ++k) {
    Solution& s = *results[k]->solution;
    if (s.design.is_object() && s.design.contains("optimization"))
      s.design["optimization"]["pair"] = {{"role", k == 0 ? "spacecraft 1" : "spacecraft 2"},
                                          {"sc1_days_after", r.sc1.days_after},
                                          {"sc2_days_after", r.sc2.days_after},
                                          {"departure_shift_days", r.departure_shift_days},
                                          {"bounded_runs", r.bounded_runs}};
  }
  return done(true, "one launch: both depart " + Days(r.departure_shift_days) +
                        " days later than the start's epoch");
}

}  // namespace sailtraj
