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

// Iterations and failed solves per stage, and where the time went [s] (bench/
// study_throughput.py sums these over a study). A guess of a shared problem spent no time
// designing: its times stay 0 (a study's sums count each solve once), its iterations are the
// design's.
struct GuessAccounts {
  explicit GuessAccounts(bool shared) : shared(shared) {}

  void CountSteps(const std::vector<TransferStepRecord>& steps, const char* as) {
    for (const auto& s : steps) {
      const std::string stage = as ? as : ToString(s.stage);
      iterations[stage] += s.iterations;
      if (!s.converged && s.solved()) ++failed_solves[stage];
    }
  }

  // The solver components of the steps' solves; returns their wall time.
  double AddSolves(const std::vector<TransferStepRecord>& steps) {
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
  }

  bool shared;
  std::map<std::string, int> iterations;
  std::map<std::string, int> failed_solves;  // per stage: solves that did not converge
  std::map<std::string, double> times;
  std::map<std::string, double> stage_s;
};

// One run of RunGuessTask.
class GuessTask {
 public:
  GuessTask(const OrbitTable& target, const Mission& mission, int id,
            const GuessTaskOptions& options)
      : target_(target),
        mission_(mission),
        id_(id),
        options_(options),
        t0_(Clock::now()),
        topt_(mission.transfer),
        shared_(options.same_problem.get()),
        accounts_(shared_ != nullptr) {}

  GuessTaskResult Run() {
    const auto [phase, window] = topt_.Guess(id_);  // std::invalid_argument outside the grid
    SetTimeLimit();
    Design(phase, window);
    StartRecord(phase, window);
    const auto verify_t0 = Clock::now();
    stage_ = ToString(r().stage);
    // Every file carries its design block (docs/solution-format.md), so `verify FILE`,
    // `pair FILE` and `mass --sol FILE` take their defaults from it as for `transfer`.
    used_ = mission_;
    used_.transfer = topt_;
    used_.transfer.solver.should_abort = nullptr;
    SaveSpacecraft1();
    // Only verified transfers count as feasible: the perigee-stage solution without the HEO
    // elements (not enforced yet), the HEO-stage one with them.
    VerifyOptions vopt = mission_.VerifyOptionsOf();
    vopt.rate_limit = topt_.rate_limit;
    VerifySpacecraft1(vopt);
    accounts_.times["verify"] = SecondsSince(verify_t0);
    if (stage_ == "heo" && options_.pair && !*timed_out_) DesignSpacecraft2(vopt);
    if (*timed_out_) RecordTimeout();
    return Finish();
  }

 private:
  const TransferResult& r() const { return design_->transfer; }

  // The time limit, polled by every Gauss-Newton iteration of every stage.
  void SetTimeLimit() {
    if (options_.time_limit_s > 0 || options_.should_abort) {
      const double limit = options_.time_limit_s;
      const auto external = options_.should_abort;
      topt_.solver.should_abort = [timed_out = timed_out_, limit, task_t0 = t0_, external] {
        if (limit > 0 && SecondsSince(task_t0) > limit) *timed_out = true;
        return timed_out->load() || (external && external());
      };
    }
  }

  // The transfer design process, or the shared problem's design under this guess's labels.
  void Design(double phase, int window) {
    design_->id = shared_ ? shared_->id : id_;
    if (shared_) {
      if (shared_->transfer.arrival_phase != phase)
        throw std::invalid_argument("same_problem: guess " + std::to_string(shared_->id) +
                                    " has another arrival phase than guess " + std::to_string(id_));
      design_->transfer = shared_->transfer;
      design_->transfer.window = window;  // the labels of this guess (its files' design blocks)
    } else {
      design_->transfer = DesignTransfer(target_, phase, window, topt_);
    }
  }

  void StartRecord(double phase, int window) {
    rec() = {{"arrival_phase", phase},
             {"window", window},
             {"window_tu", topt_.WindowTu(window)},
             {"reason", r().message},
             {"fold_lengthenings", r().fold_lengthenings},
             {"cutoff_distance_km", r().cutoff_distance_km}};
    accounts_.CountSteps(r().steps, nullptr);
    const double own = shared_ ? 0.0 : 1.0;
    accounts_.times = {{"guess", own * r().timings.guess_s},
                       {"refine", own * r().timings.refine_s},
                       {"trim", own * r().timings.trim_s},
                       {"altitude_check", own * r().timings.altitude_check_s},
                       {"design", own * r().wall_s}};
    accounts_.AddSolves(r().steps);
  }

  nlohmann::json& rec() { return out_.record; }

  std::string FileOf(const std::string& name) const {
    return options_.file_prefix + "guess_" + std::to_string(id_) + "_" + name + ".json";
  }

  void Save(const std::optional<Solution>& s, const std::string& name, const DesignRecord& d) {
    if (!s) return;
    Solution written = *s;
    written.design = DesignRecordToJson(d);
    out_.files.emplace_back(FileOf(name), std::move(written));
    rec()[name + "_solution"] = FileOf(name);
  }

  DesignRecord Spacecraft1Record(const std::optional<Solution>& s, const std::string& name) const {
    return MakeTransferRecord(r(), used_, name, id_, options_.orbit_file, s ? &*s : nullptr,
                              &target_);
  }

  void SaveSpacecraft1() {
    Save(r().perigee, "perigee", Spacecraft1Record(r().perigee, "perigee"));
    Save(r().heo, "heo", Spacecraft1Record(r().heo, "heo"));
    if (const Solution* best = r().best()) {
      rec()["transfer_days"] = r().transfer_days;
      rec()["apogee_km"] = r().apogee_altitude_km;
      rec()["departure"] = ElementsToJson(r().departure);
      rec()["phi20_deg"] = best->phi20_deg;
      rec()["max_constraint"] = best->summary.max_constraint;
    }
  }

  void VerifySpacecraft1(const VerifyOptions& vopt) {
    if (r().perigee) {
      VerifyOptions vp = vopt;
      vp.expect_heo = false;
      const VerificationReport v = VerifyTransfer(*r().perigee, target_, vp);
      rec()["perigee_verified"] = v.ok();
      if (!v.ok() && !r().heo) {
        stage_ = "geo";
        rec()["reason"] = "perigee-stage solution failed verification";
      }
    }
    if (r().heo) {
      const VerificationReport v = VerifyTransfer(*r().heo, target_, vopt);
      rec()["heo_verified"] = v.ok();
      if (!v.ok()) {
        stage_ = "perigee";
        rec()["reason"] = "HEO solution failed verification";
      }
    }
  }

  void DesignSpacecraft2(const VerifyOptions& vopt) {
    const auto pair_t0 = Clock::now();
    PairOptions popt = mission_.PairOptionsOf();
    popt.transfer = topt_;
    if (!shared_ || !shared_->pair)
      design_->pair = DesignPair(target_, *r().heo, popt);
    else
      design_->pair = shared_->pair;
    const PairResult& p = *design_->pair;
    accounts_.CountSteps(p.steps, "pair");
    rec()["pair_reason"] = p.message;
    if (p.ok()) {
      VerifyOptions v2 = vopt;
      v2.target_time_offset = 0.5 * target_.period;
      const VerificationReport v = VerifyTransfer(p.solution, target_, v2);
      rec()["sc2_verified"] = v.ok();
      used_.pair = popt;
      used_.pair.transfer.solver.should_abort = nullptr;
      const DesignRecord heo_record = Spacecraft1Record(r().heo, "heo");
      Save(std::optional<Solution>(p.solution), "sc2",
           MakePairRecord(p, used_, options_.orbit_file, v2.target_time_offset, FileOf("heo"),
                          &heo_record, &target_));
      rec()["sc2_transfer_days"] = p.transfer_days;
      rec()["sc2_departure"] = ElementsToJson(p.sc2_departure);
      rec()["sc2_apogee_km"] = p.sc2_departure.ApogeeRadiusKm() - kEarthRadiusKm;
      if (v.ok()) stage_ = "pair";
    }
    // "pair": spacecraft 2's time outside its solves (guess, refinement, verification);
    // its solves are in the solver components and under stage_s "pair".
    const double pair_solves = accounts_.AddSolves(p.steps);
    accounts_.times["pair"] = shared_ ? 0.0 : SecondsSince(pair_t0) - pair_solves;
  }

  // Whatever the design had reached, a stopped task is not a result of the method.
  void RecordTimeout() {
    std::ostringstream os;
    os << "time limit of " << options_.time_limit_s << " s reached (after the " << stage_
       << " stage, " << std::fixed << std::setprecision(1) << SecondsSince(t0_) << " s)";
    rec()["stage_reached"] = stage_;
    stage_ = "timeout";
    rec()["reason"] = os.str();
  }

  GuessTaskResult Finish() {
    rec()["stage"] = stage_;
    if (shared_) rec()["same_problem_as"] = shared_->id;
    rec()["iterations"] = accounts_.iterations;
    rec()["failed_solves"] = accounts_.failed_solves;
    rec()["time_s"] = accounts_.times;
    rec()["stage_s"] = accounts_.stage_s;
    out_.outcome = GuessOutcome(r(), rec(), topt_);
    if (shared_) out_.outcome += " (the problem of guess " + std::to_string(shared_->id) + ")";
    if (!*timed_out_) out_.design = std::move(design_);
    return std::move(out_);
  }

  const OrbitTable& target_;
  const Mission& mission_;
  const int id_;
  const GuessTaskOptions& options_;
  const Clock::time_point t0_;
  TransferOptions topt_;
  std::shared_ptr<std::atomic<bool>> timed_out_ = std::make_shared<std::atomic<bool>>(false);
  const GuessDesign* shared_;
  std::shared_ptr<GuessDesign> design_ = std::make_shared<GuessDesign>();
  GuessAccounts accounts_;
  Mission used_;
  std::string stage_;
  GuessTaskResult out_;
};

}  // namespace

GuessTaskResult RunGuessTask(const OrbitTable& target, const Mission& mission, int id,
                             const GuessTaskOptions& options) {
  return GuessTask(target, mission, id, options).Run();
}

}  // namespace sailtraj
