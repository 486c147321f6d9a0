#include "sailtraj/scenarios/study/guess_task.h"

#include <atomic>
#include <chrono>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/constants.h"
#include "sailtraj/scenarios/formats/design_record.h"
#include "sailtraj/scenarios/formats/elements_json.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/transfer_outcome.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"
#include "sailtraj/scenarios/transfer/verify.h"

namespace sailtraj {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

const char* kStageOrder[] = {"none", "guess", "geo", "perigee", "heo", "pair"};

int StageRank(const std::string& s) {
  for (int k = 0; k < 6; ++k)
    if (s == kStageOrder[k]) return k;
  return -1;
}

// The progress line: the stage a guess reached and how, or the stage it failed at and how
// close it got.
std::string GuessOutcome(const TransferResult& r, const nlohmann::json& rec,
                         const TransferOptions& o) {
  const std::string stage = rec.value("stage", std::string("none"));
  std::ostringstream os;
  os << std::fixed << std::setprecision(2);
  if (stage == "timeout") return rec["reason"].get<std::string>();
  const std::string failed = FailedStage(r);
  if (!failed.empty()) {
    os << "failed at " << failed << " stage (" << HowClose(r, o) << ")";
    // What stopped it, when its continuation got all the way (a trim of the start, a solve
    // after the last step): the design's own words.
    if (HowCloseReachedTarget(r, o)) os << ": " << r.message;
    if (StageRank(stage) >= 3) os << "; " << stage << " stage, " << r.transfer_days << " days";
    return os.str();
  }
  os << stage << " stage";
  if (StageRank(stage) >= 3) os << ", " << r.transfer_days << " days";
  if (rec.value("reason", std::string()) != r.message)
    os << " (" << rec["reason"].get<std::string>() << ")";
  if (rec.contains("sc2_transfer_days"))
    os << ", spacecraft 2 " << rec["sc2_transfer_days"].get<double>() << " days"
       << (rec.value("sc2_verified", false) ? "" : " (failed verification)");
  else if (rec.contains("pair_reason"))
    os << "; spacecraft 2 failed: " << rec["pair_reason"].get<std::string>();
  return os.str();
}

}  // namespace

GuessTaskResult RunGuessTask(const OrbitTable& target, const Mission& mission, int id,
                             const GuessTaskOptions& options) {
  const auto task_t0 = Clock::now();
  TransferOptions topt = mission.transfer;
  const auto [phase, window] = topt.Guess(id);  // std::invalid_argument outside the grid
  // The time limit, polled by every Gauss-Newton iteration of every stage.
  auto timed_out = std::make_shared<std::atomic<bool>>(false);
  if (options.time_limit_s > 0 || options.should_abort) {
    const double limit = options.time_limit_s;
    const auto external = options.should_abort;
    topt.solver.should_abort = [timed_out, limit, task_t0, external] {
      if (limit > 0 && SecondsSince(task_t0) > limit) *timed_out = true;
      return timed_out->load() || (external && external());
    };
  }
  GuessTaskResult out;
  nlohmann::json& rec = out.record;
  const GuessDesign* shared = options.same_problem.get();
  auto design = std::make_shared<GuessDesign>();
  design->id = shared ? shared->id : id;
  if (shared) {
    if (shared->transfer.arrival_phase != phase)
      throw std::invalid_argument("same_problem: guess " + std::to_string(shared->id) +
                                  " has another arrival phase than guess " + std::to_string(id));
    design->transfer = shared->transfer;
    design->transfer.window = window;  // the labels of this guess (its files' design blocks)
  } else {
    design->transfer = DesignTransfer(target, phase, window, topt);
  }
  const TransferResult& r = design->transfer;
  rec = {{"arrival_phase", phase},
         {"window", window},
         {"window_tu", topt.WindowTu(window)},
         {"reason", r.message},
         {"fold_lengthenings", r.fold_lengthenings},
         {"cutoff_distance_km", r.cutoff_distance_km}};
  std::map<std::string, int> iterations;
  std::map<std::string, int> failed_solves;  // per stage: solves that did not converge
  auto count_steps = [&](const std::vector<TransferStepRecord>& steps, const char* as) {
    for (const auto& s : steps) {
      const std::string stage = as ? as : ToString(s.stage);
      iterations[stage] += s.iterations;
      if (!s.converged && s.solved()) ++failed_solves[stage];
    }
  };
  count_steps(r.steps, nullptr);
  // Where the time went [s] (bench/study_throughput.py sums these over a study).
  // A guess of a shared problem spent no time designing: its times stay 0 (a study's sums
  // count each solve once), its iterations are the design's.
  const double own = shared ? 0.0 : 1.0;
  std::map<std::string, double> times = {{"guess", own * r.timings.guess_s},
                                         {"refine", own * r.timings.refine_s},
                                         {"trim", own * r.timings.trim_s},
                                         {"altitude_check", own * r.timings.altitude_check_s},
                                         {"design", own * r.wall_s}};
  std::map<std::string, double> stage_s;
  auto add_solves = [&](const std::vector<TransferStepRecord>& steps) {
    double wall = 0;
    if (shared) return wall;
    for (const auto& s : steps) {
      if (!s.solved()) continue;
      times["jacobian"] += s.jacobian_s;
      times["factorization"] += s.factorization_s;
      times["linear_solve"] += s.solve_s;
      times["line_search"] += s.line_search_s;
      times[s.converged ? "converged_solves" : "failed_solves"] += s.wall_s;
      stage_s[ToString(s.stage)] += s.wall_s;
      wall += s.wall_s;
    }
    return wall;
  };
  add_solves(r.steps);
  const auto verify_t0 = Clock::now();
  std::string stage = ToString(r.stage);
  // Every file carries its design block (docs/solution-format.md), so `verify FILE`,
  // `pair FILE` and `mass --sol FILE` take their defaults from it as for `transfer`.
  Mission used = mission;
  used.transfer = topt;
  used.transfer.solver.should_abort = nullptr;
  auto file_of = [&](const std::string& name) {
    return options.file_prefix + "guess_" + std::to_string(id) + "_" + name + ".json";
  };
  auto save = [&](const std::optional<Solution>& s, const std::string& name,
                  const DesignRecord& d) {
    if (!s) return;
    Solution written = *s;
    written.design = DesignRecordToJson(d);
    out.files.emplace_back(file_of(name), std::move(written));
    rec[name + "_solution"] = file_of(name);
  };
  auto sc1_record = [&](const std::optional<Solution>& s, const std::string& name) {
    return MakeTransferRecord(r, used, name, id, options.orbit_file, s ? &*s : nullptr, &target);
  };
  save(r.perigee, "perigee", sc1_record(r.perigee, "perigee"));
  save(r.heo, "heo", sc1_record(r.heo, "heo"));
  if (const Solution* best = r.best()) {
    rec["transfer_days"] = r.transfer_days;
    rec["apogee_km"] = r.apogee_altitude_km;
    rec["departure"] = ElementsToJson(r.departure);
    rec["phi20_deg"] = best->phi20_deg;
    rec["max_constraint"] = best->summary.max_constraint;
  }
  // Only verified transfers count as feasible: the perigee-stage solution without the HEO
  // elements (not enforced yet), the HEO-stage one with them.
  VerifyOptions vopt = mission.VerifyOptionsOf();
  vopt.rate_limit = topt.rate_limit;
  if (r.perigee) {
    VerifyOptions vp = vopt;
    vp.expect_heo = false;
    const VerificationReport v = VerifyTransfer(*r.perigee, target, vp);
    rec["perigee_verified"] = v.ok();
    if (!v.ok() && !r.heo) {
      stage = "geo";
      rec["reason"] = "perigee-stage solution failed verification";
    }
  }
  if (r.heo) {
    const VerificationReport v = VerifyTransfer(*r.heo, target, vopt);
    rec["heo_verified"] = v.ok();
    if (!v.ok()) {
      stage = "perigee";
      rec["reason"] = "HEO solution failed verification";
    }
  }
  times["verify"] = SecondsSince(verify_t0);
  if (stage == "heo" && options.pair && !*timed_out) {
    const auto pair_t0 = Clock::now();
    PairOptions popt = mission.PairOptionsOf();
    popt.transfer = topt;
    if (!shared || !shared->pair)
      design->pair = DesignPair(target, *r.heo, popt);
    else
      design->pair = shared->pair;
    const PairResult& p = *design->pair;
    count_steps(p.steps, "pair");
    rec["pair_reason"] = p.message;
    if (p.ok()) {
      VerifyOptions v2 = vopt;
      v2.target_time_offset = 0.5 * target.period;
      const VerificationReport v = VerifyTransfer(p.solution, target, v2);
      rec["sc2_verified"] = v.ok();
      used.pair = popt;
      used.pair.transfer.solver.should_abort = nullptr;
      const DesignRecord heo_record = sc1_record(r.heo, "heo");
      save(std::optional<Solution>(p.solution), "sc2",
           MakePairRecord(p, used, options.orbit_file, v2.target_time_offset, file_of("heo"),
                          &heo_record, &target));
      rec["sc2_transfer_days"] = p.transfer_days;
      rec["sc2_departure"] = ElementsToJson(p.sc2_departure);
      rec["sc2_apogee_km"] = p.sc2_departure.ApogeeRadiusKm() - kEarthRadiusKm;
      if (v.ok()) stage = "pair";
    }
    // "pair": spacecraft 2's time outside its solves (guess, refinement, verification);
    // its solves are in the solver components and under stage_s "pair".
    const double pair_solves = add_solves(p.steps);
    times["pair"] = shared ? 0.0 : SecondsSince(pair_t0) - pair_solves;
  }
  if (*timed_out) {
    // Whatever the design had reached, a stopped task is not a result of the method.
    std::ostringstream os;
    os << "time limit of " << options.time_limit_s << " s reached (after the " << stage
       << " stage, " << std::fixed << std::setprecision(1) << SecondsSince(task_t0) << " s)";
    rec["stage_reached"] = stage;
    stage = "timeout";
    rec["reason"] = os.str();
  }
  rec["stage"] = stage;
  if (shared) rec["same_problem_as"] = shared->id;
  rec["iterations"] = iterations;
  rec["failed_solves"] = failed_solves;
  rec["time_s"] = times;
  rec["stage_s"] = stage_s;
  out.outcome = GuessOutcome(r, rec, topt);
  if (shared) out.outcome += " (the problem of guess " + std::to_string(shared->id) + ")";
  if (!*timed_out) out.design = std::move(design);
  return out;
}

}  // namespace sailtraj
