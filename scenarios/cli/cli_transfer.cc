// sailtraj transfer / pair: one guess of the design process (paper Secs. 7.1-7.3) and the
// second spacecraft for it (Sec. 7.4).
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>
#include <tuple>

#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/formats/design_record.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj::cli {
namespace {

// The unit of a step record's target, by stage (TransferStepRecord::target).
const char* TargetUnit(StepStage stage) {
  switch (stage) {
    case StepStage::kRate:
      return "deg/day";  // the bound of Eq. 45
    case StepStage::kGeo:
    case StepStage::kPerigee:
    case StepStage::kAltitude:
      return "km";  // altitudes
    case StepStage::kTrim:
    case StepStage::kLengthen:
      return "days";  // shift of the departure time
    default:
      return "-";  // heo, pair: fraction of the way (0..1); refine: none
  }
}

// One line per continuation step on stderr, under the header PrintStepHeader prints; a trim
// (the start moved along the ballistic arc) or a lengthening (the start moved earlier past a
// fold, D104), neither a solve, has its shift as the target.
void PrintStepHeader() {
  std::ostringstream os;
  os << "  " << std::left << std::setw(9) << "stage" << std::right << std::setw(4) << "step"
     << std::setw(13) << "target"
     << "  " << std::left << std::setw(8) << "unit" << std::setw(22) << "termination" << std::right
     << std::setw(10) << "iterations" << std::setw(11) << "max|F|" << std::setw(9) << "segments"
     << std::setw(10) << "time [s]"
     << "\n";
  std::cerr << os.str();
}

void PrintStep(const TransferStepRecord& s) {
  const bool moved = !s.solved();  // a trim or a lengthening: no solve
  std::ostringstream os;
  os.precision(6);
  os << "  " << std::left << std::setw(9) << ToString(s.stage) << std::right << std::setw(4)
     << s.step << std::setw(13) << s.target << "  " << std::left << std::setw(8)
     << TargetUnit(s.stage) << std::setw(22) << (moved ? "(start moved)" : s.termination_text())
     << std::right << std::setw(10);
  if (moved)
    os << "-" << std::setw(11) << "-";
  else
    os << s.iterations << std::setw(11) << std::setprecision(3) << s.max_constraint;
  os << std::setw(9) << s.segments << std::setw(10) << std::fixed << std::setprecision(2)
     << s.wall_s << "\n";
  std::cerr << os.str();
}

}  // namespace

void RegisterTransferCommand(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand(
      "transfer",
      "Design one transfer from a Soyuz HEO to the target orbit (paper Secs. 7.1-7.3): backward "
      "LOSL initial guess, departure radius to GEO (10 steps), perigee to 250 km (20 steps), then "
      "inclination 6 deg and argument of perigee 178 deg with phi_2,0 from a grid search. Each "
      "step is a Gauss-Newton solve followed by mesh refinement; progress goes to stderr, one "
      "line per step under a header (the target's unit per line: deg/day, km, days, - for a "
      "fraction). Writes the HEO-stage solution (sailtraj.solution.v1); exit 1 (no file) when "
      "the design stops earlier.");
  auto sso = std::make_shared<std::string>();
  auto mission = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto guess = std::make_shared<std::string>();
  auto phase = std::make_shared<std::string>();
  auto window = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto no_rate = std::make_shared<bool>(false);
  auto stop_perigee = std::make_shared<bool>(false);
  sub->add_option("--sso", *sso,
                  "target orbit file (sailtraj.orbit.v1, from 'sailtraj sso'); default: the "
                  "mission's")
      ->type_name("FILE");
  sub->add_option("--mission", *mission,
                  "mission file (sailtraj.mission.v1, docs/mission-format.md); default: the "
                  "paper's mission")
      ->type_name("FILE");
  auto* g = sub->add_option("--guess", *guess,
                            "initial guess K of the mission's grid (paper: 0..159): arrival phase "
                            "(K mod 40)/40 of the orbit period, maximum transfer time "
                            "(3 + K div 40) pi TU")
                ->type_name("N");
  auto* p = sub->add_option("--arrival-phase", *phase,
                            "arrival phase on the target orbit [fraction of its period, 0..1), "
                            "instead of --guess (with --window)")
                ->type_name("FRACTION");
  auto* w = sub->add_option("--window", *window,
                            "transfer window index of the mission's grid (paper: 0..3 -> 3..6 pi "
                            "TU), with --arrival-phase")
                ->type_name("N");
  g->excludes(p)->excludes(w);
  p->needs(w);
  w->needs(p);
  sub->add_flag("--no-rate-limit", *no_rate, "drop the 20 deg/day sail rotation-rate constraint");
  sub->add_option("--set", *sets, kSetFlagHelp)->type_name("KEY=VALUE");
  sub->add_flag("--stop-after-perigee", *stop_perigee,
                "stop after the perigee stage and write that solution");
  sub->add_option("--out", *out, "solution file to write (JSON)")->required()->type_name("FILE");
  sub->callback([=] {
    if (sso->empty() && mission->empty())
      throw InputError("--sso or --mission: give the target orbit file or a mission file");
    Mission m = ReadMissionFlag("--mission", *mission);
    ApplySetFlags(*sets, &m);
    TransferOptions opt = m.transfer;
    if (*no_rate) opt.rate_limit = false;
    opt.stop_after_perigee = *stop_perigee;
    // The guess, or the arrival phase and window: fields of the table, with the mission grid's
    // ranges.
    double arrival = 0;
    int win = 0;
    int guess_id = -1;
    if (!guess->empty() || phase->empty()) {
      if (guess->empty()) throw InputError("--guess or --arrival-phase/--window: give the guess");
      FieldSpec g = Field("guess");
      g.hi = opt.NumGuesses() - 1;
      guess_id = FlagField(g, *guess).get<int>();
      std::tie(arrival, win) = opt.Guess(guess_id);
    } else {
      arrival = FlagField(Field("arrival_phase"), *phase).get<double>();
      FieldSpec w = Field("window");
      w.hi = static_cast<double>(opt.windows_tu.size()) - 1;
      win = FlagField(w, *window).get<int>();
    }
    AtomicOutputFile file("--out", *out);
    const OrbitTable target = DesignTarget(m, *sso);
    std::cerr << "sailtraj transfer: arrival phase " << arrival << ", window " << win << " ("
              << opt.WindowTu(win) / std::numbers::pi << " pi TU), rate limit "
              << (opt.rate_limit ? "on" : "off") << ", mission '" << m.name << "'\n";
    PrintStepHeader();
    InstallInterruptHandler();  // Ctrl-C: the design stops at its next solver iteration
    TransferOptions run = opt;
    run.solver.should_abort = [outer = opt.solver.should_abort] {
      return InterruptRequested() || (outer && outer());
    };
    const TransferResult r = DesignTransfer(target, arrival, win, run, PrintStep);
    const Solution* best =
        *stop_perigee ? (r.perigee ? &*r.perigee : nullptr) : (r.heo ? &*r.heo : nullptr);
    std::cout << "stage reached: " << ToString(r.stage) << " (" << r.message << ")\n";
    const std::string orbit_file = sso->empty() ? m.target_orbit_file : *sso;
    Mission used = m;  // what the design used, flags included, for the file's design block
    used.transfer = opt;
    if (r.status == Status::kAborted && InterruptRequested()) {
      // Ctrl-C: the last converged step's solution (any stage, the rate stage's too) in
      // OUT.partial.json, marked partial; OUT itself is not written.
      if (const Solution* last = r.last()) {
        Solution partial = *last;
        DesignRecord rec =
            MakeTransferRecord(r, used, r.partial ? ToString(r.partial_stage) : ToString(r.stage),
                               guess_id, orbit_file, last, &target);
        rec.partial = true;
        partial.design = DesignRecordToJson(rec);
        const std::string path = PartialPath(*out);
        WriteSolutionFile(partial, path);
        std::cout << "interrupted: the last converged step's solution written to " << path
                  << " (not " << *out << ")\n";
      } else {
        std::cout << "interrupted: no solution written (no step had converged)\n";
      }
      *exit_code = kExitInterrupted;
      return;
    }
    if (!best) {
      std::cout << "the design did not reach the " << (*stop_perigee ? "perigee" : "HEO")
                << " stage: " << HowClose(r, opt)
                << (HowCloseReachedTarget(r, opt) ? " (then: " + r.message + ")" : "") << "\n";
      if (const Solution* last = r.best()) {
        // The last converged stage, in a file of its own marked partial (design.partial).
        Solution partial = *last;
        partial.design = DesignRecordToJson(
            MakeTransferRecord(r, used, ToString(r.stage), guess_id, orbit_file, nullptr, &target));
        const std::string path = PartialPath(*out);
        WriteSolutionFile(partial, path);
        std::cout << "partial result: the " << ToString(r.stage) << "-stage solution written to "
                  << path << " (not " << *out << ")\n";
      } else {
        std::cout << "no solution written: no stage converged\n";
      }
      *exit_code = kExitFailure;
      return;
    }
    std::cout.precision(6);
    std::cout << "transfer time " << r.transfer_days << " days, departure perigee "
              << r.departure.PerigeeRadiusKm() - kEarthRadiusKm << " km, apogee "
              << r.apogee_altitude_km << " km, i " << r.departure.i * kRadToDeg << " deg, argp "
              << r.departure.argp * kRadToDeg << " deg, phi20 " << best->phi20_deg
              << " deg, max|F| " << best->summary.max_constraint << ", " << r.wall_s << " s\n";
    Solution written = *best;
    written.design = DesignRecordToJson(MakeTransferRecord(
        r, used, *stop_perigee ? "perigee" : "heo", guess_id, orbit_file, nullptr, &target));
    file.stream() << SolutionToText(written);
    file.Commit();
    std::cout << "wrote " << *out << "\n";
  });
}

void RegisterPairCommand(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand(
      "pair",
      "Design spacecraft 2 for a spacecraft-1 transfer (paper Sec. 7.4): mirror it in the "
      "Earth-Moon plane, append a pi/Omega_S phase (50 nodes) in which the sail turns to the "
      "orbit's attitude, and solve for a transfer with the same departure that arrives half an "
      "orbit period away from spacecraft 1. 'Same departure' is spacecraft 1's HEO constraint "
      "set by default (GEO radius, perigee altitude, inclination, argument of perigee at its "
      "phi_2,0; apogee and RAAN free and reported), or its six departure states with "
      "--departure same-state. Exit 1 (no file) when it does not converge.");
  auto sso = std::make_shared<std::string>();
  auto mission = std::make_shared<std::string>();
  auto sc1 = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto no_rate = std::make_shared<bool>(false);
  auto departure = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  sub->add_option("--sso", *sso, "target orbit file (sailtraj.orbit.v1); default: the mission's")
      ->type_name("FILE");
  sub->add_option("--mission", *mission,
                  "mission file (sailtraj.mission.v1); default: the paper's mission")
      ->type_name("FILE");
  sub->add_option("--departure", *departure,
                  "same-heo (spacecraft 1's HEO constraints) or same-state (its six states); "
                  "default: the mission's (paper: same-heo)")
      ->type_name("same-heo|same-state");
  sub->add_option("--sc1", *sc1, "spacecraft-1 solution (from 'sailtraj transfer')")
      ->required()
      ->type_name("FILE");
  sub->add_flag("--no-rate-limit", *no_rate, "drop the 20 deg/day rotation-rate constraint");
  sub->add_option("--set", *sets, kSetFlagHelp)->type_name("KEY=VALUE");
  sub->add_option("--out", *out, "spacecraft-2 solution file to write (JSON)")
      ->required()
      ->type_name("FILE");
  sub->callback([=] {
    if (sso->empty() && mission->empty())
      throw InputError("--sso or --mission: give the target orbit file or a mission file");
    Mission m = ReadMissionFlag("--mission", *mission);
    ApplySetFlags(*sets, &m);
    if (!departure->empty())  // else the mission's choice
      ApplySetFlags({"spacecraft2.departure=" + *departure}, &m);
    PairOptions opt = m.PairOptionsOf();
    Solution first;
    try {
      first = ReadSolutionFile(*sc1);
    } catch (const std::exception& e) {
      throw InputError(std::string("--sc1: ") + e.what());
    }
    AtomicOutputFile file("--out", *out);
    if (*no_rate) opt.transfer.rate_limit = false;
    const OrbitTable target = DesignTarget(m, *sso);
    PrintStepHeader();
    InstallInterruptHandler();  // Ctrl-C: the design stops at its next solver iteration
    opt.transfer.solver.should_abort = [outer = opt.transfer.solver.should_abort] {
      return InterruptRequested() || (outer && outer());
    };
    const PairResult r = DesignPair(target, first, opt, PrintStep);
    std::cout << "spacecraft 2: " << r.message << " (" << r.wall_s << " s)\n";
    Mission used = m;
    used.transfer = opt.transfer;
    used.pair = opt;
    const std::optional<DesignRecord> sc1_rec = DesignRecordOf(first);
    auto record = [&](bool partial) {
      // Spacecraft 2 arrives half a period after spacecraft 1.
      DesignRecord rec =
          MakePairRecord(r, used, sso->empty() ? m.target_orbit_file : *sso, 0.5 * target.period,
                         *sc1, sc1_rec ? &*sc1_rec : nullptr, &target);
      rec.partial = partial;
      return DesignRecordToJson(rec);
    };
    if (r.status == Status::kAborted && InterruptRequested()) {
      // The last converged departure step in OUT.partial.json, marked partial; OUT is not
      // written.
      if (r.partial) {
        Solution partial = r.solution;
        partial.design = record(true);
        const std::string path = PartialPath(*out);
        WriteSolutionFile(partial, path);
        std::cout << "interrupted: the last converged step's solution written to " << path
                  << " (partial); " << *out << " not written\n";
      } else {
        std::cout << "interrupted: no step had converged; no solution written\n";
      }
      *exit_code = kExitInterrupted;
      return;
    }
    if (!r.ok()) {
      *exit_code = kExitFailure;
      return;
    }
    std::cout.precision(6);
    std::cout << "spacecraft 1 " << TransferDays(first) << " days, spacecraft 2 " << r.transfer_days
              << " days (departure: " << ToString(opt.departure) << ")\n";
    auto line = [](const char* who, const KeplerElements& e) {
      std::cout << "  " << who << " departure: perigee " << e.PerigeeRadiusKm() - kEarthRadiusKm
                << " km, apogee " << e.ApogeeRadiusKm() - kEarthRadiusKm << " km, i "
                << e.i * kRadToDeg << " deg, argp " << e.argp * kRadToDeg << " deg, RAAN "
                << e.raan * kRadToDeg << " deg\n";
    };
    line("spacecraft 1", r.sc1_departure);
    line("spacecraft 2", r.sc2_departure);
    Solution written = r.solution;
    written.design = record(false);
    file.stream() << SolutionToText(written);
    file.Commit();
    std::cout << "wrote " << *out << "\n";
  });
}

}  // namespace sailtraj::cli
