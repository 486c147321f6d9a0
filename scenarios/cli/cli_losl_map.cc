// sailtraj losl-map: the map of backward LOSL transfers from a target orbit (paper Sec. 8,
// Fig. 11; scenarios/losl_map.h), written as two CSV files.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "sailtraj/scenarios/analysis/losl_map.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj::cli {
namespace {

struct LoslMapArgs {
  std::string sso, out, distance_out, samples = "2000", days = "365", jobs = "2", transfer_a0,
                                      tolerance = "1e-12";
  bool quiet = false;
};

std::string DefaultDistancePath(const std::string& out) {
  const std::string ext = ".csv";
  if (out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0)
    return out.substr(0, out.size() - ext.size()) + "_distance.csv";
  return out + "_distance.csv";
}

std::string Ranges(const std::vector<PhaseRange>& ranges) {
  if (ranges.empty()) return "none";
  std::ostringstream os;
  os << std::fixed << std::setprecision(4);
  for (size_t i = 0; i < ranges.size(); ++i)
    os << (i ? ", " : "") << ranges[i].first << "-" << ranges[i].last << " (" << ranges[i].count
       << ")";
  return os.str();
}

int RunLoslMap(const LoslMapArgs& a) {
  LoslMapOptions opt;
  // The field table's ranges and messages (scenarios/formats/field_reader.h), as Python's.
  opt.samples = FlagField(Field("losl_map.samples"), a.samples).get<int>();
  opt.max_days = FlagField(Field("losl_map.max_days"), a.days).get<double>();
  opt.jobs = FlagField(Field("losl_map.jobs"), a.jobs).get<int>();
  if (!a.transfer_a0.empty())
    opt.transfer_a0 = FlagField(Field("losl_map.transfer_a0"), a.transfer_a0).get<double>();
  const double tol = FlagField(Field("losl_map.tolerance"), a.tolerance).get<double>();
  opt.propagator.rtol = opt.propagator.atol = tol;

  OrbitTable orbit;
  try {
    orbit = ReadOrbitFile(a.sso);
  } catch (const std::exception& e) {
    throw InputError(std::string("--sso: ") + e.what());
  }
  // Fail on unwritable outputs before the long computation.
  AtomicOutputFile map_file("--out", a.out);
  const std::string dist_path =
      a.distance_out.empty() ? DefaultDistancePath(a.out) : a.distance_out;
  AtomicOutputFile dist_file("--distance-out", dist_path);

  if (!a.quiet)
    std::cerr << "losl-map: " << opt.samples << " arrival phases on " << a.sso << " (a0 "
              << orbit.model.a0 << ", period " << orbit.period << " TU), transfer a0 "
              << (opt.transfer_a0 >= 0 ? opt.transfer_a0 : orbit.model.a0) << ", " << opt.max_days
              << " days backward, " << opt.jobs << " jobs\n";
  const auto start = std::chrono::steady_clock::now();
  // A terminal gets one self-overwriting line per percent; a log gets a line per 10%.
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const int granularity = tty ? 1 : 10;
  int last_step = -1;
  const LoslMapProgress progress = [&](int done, int total) {
    if (a.quiet) return;
    const int percent = static_cast<int>(100.0 * done / total);
    if (percent / granularity == last_step && done != total) return;
    last_step = percent / granularity;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cerr << (tty ? "\r" : "") << "losl-map: " << done << "/" << total << " samples ("
              << percent << "%), " << std::fixed << std::setprecision(1) << s << " s"
              << std::defaultfloat << (tty && done != total ? "" : "\n") << std::flush;
  };
  // Ctrl-C: the samples not started are dropped; nothing is written (a partial map would
  // read as a complete one), exit 130.
  InstallInterruptHandler();
  opt.should_abort = [outer = opt.should_abort] {
    return InterruptRequested() || (outer && outer());
  };
  const LoslMapResult map = ComputeLoslMap(orbit, opt, progress);
  if (map.status == Status::kAborted && InterruptRequested()) {
    std::cerr << "\nlosl-map: interrupted (" << map.message << "); nothing written\n";
    return kExitInterrupted;
  }

  WriteLoslMapCsv(map, map_file.stream());
  WriteLoslDistanceCsv(map, dist_file.stream());
  map_file.Commit();
  dist_file.Commit();

  const LoslMapSummary s = SummarizeLoslMap(map);
  std::cout << "LOSL map: " << map.samples.size() << " arrival phases, " << opt.max_days
            << " days, " << std::fixed << std::setprecision(1) << map.wall_s << " s on " << opt.jobs
            << " jobs\n"
            << std::setprecision(4);
  for (LoslStop st : {LoslStop::kEarthAltitude, LoslStop::kEarthDistance, LoslStop::kMoonImpact,
                      LoslStop::kTimeLimit, LoslStop::kFailed})
    std::cout << "  " << std::left << std::setw(15) << ToString(st) << std::right
              << s.counts[static_cast<int>(st)] << "\n";
  if (s.quickest_altitude_index >= 0)
    std::cout << "  quickest 250-km transfer: arrival phase " << s.quickest_altitude_phase << " P, "
              << std::setprecision(2) << s.quickest_altitude_days << " days\n"
              << std::setprecision(4);
  std::cout << "  escape (2 DU) phases: " << Ranges(s.escape_ranges) << "\n"
            << "  Moon impact phases:   " << Ranges(s.moon_impact_ranges) << "\n"
            << "  wrote " << a.out << " and " << dist_path << "\n";
  const int failed = s.counts[static_cast<int>(LoslStop::kFailed)];
  if (failed > 0) {
    std::cerr << "losl-map: warning: " << failed << " samples failed (stop_reason 'failed'):";
    int shown = 0;
    for (const auto& x : map.samples)
      if (x.stop == LoslStop::kFailed && shown++ < 3)
        std::cerr << "\n  sample " << x.index << ": " << x.failure;
    std::cerr << "\n";
  }
  return kExitOk;
}

}  // namespace

void RegisterLoslMapCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<LoslMapArgs>();
  auto* sub = app.add_subcommand(
      "losl-map",
      "Map of backward LOSL transfers (paper Sec. 8, Fig. 11). For each arrival phase k/N "
      "(fraction of the orbit period; 0 = the orbit file's t = 0, the northern tip) the state "
      "on the target orbit is propagated backward under the locally optimal steering law "
      "until 250 km Earth altitude, 2 Earth-Moon distances from Earth, Moon impact or the "
      "time limit.\n"
      "Writes --out (one row per sample): sample, arrival_phase [-], t_arrival_tu [TU], "
      "stop_reason (earth-altitude | earth-distance | moon-impact | time-limit | failed), "
      "stop_days [days of transfer], min_earth_altitude_km, min_altitude_days, steps, then "
      "per cut-off window W = 3pi, 4pi, 5pi, 6pi TU: cutoff_<W>_days, "
      "cutoff_<W>_earth_distance_km, cutoff_<W>_flyby (1 = the Earth flyby closest to GEO "
      "altitude within the window, 0 = no flyby, nearest point; nan when none).\n"
      "Writes --distance-out (default: --out with _distance.csv), long format: sample, day, "
      "earth_distance_km, the Earth distance once a day from day 0 (arrival) to the stop.\n"
      "Progress on stderr; a summary on stdout. docs/losl-map.md has the details.");
  sub->add_option("--sso", args->sso, "target orbit file (sailtraj.orbit.v1)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--out", args->out, "map CSV, one row per arrival phase")
      ->required()
      ->type_name("FILE");
  sub->add_option("--distance-out", args->distance_out,
                  "daily Earth-distance CSV (default: MAP_distance.csv beside --out)")
      ->type_name("FILE");
  sub->add_option("--samples", args->samples, "number of arrival phases (default 2000)")
      ->type_name("N");
  sub->add_option("--days", args->days, "backward propagation limit [days] (default 365)")
      ->type_name("DAYS");
  sub->add_option("--jobs", args->jobs, "worker threads (default 2)")->type_name("N");
  sub->add_option("--transfer-a0", args->transfer_a0,
                  "a0 of the transfer [DU/TU^2] (default: the orbit's; set 0.1 to map "
                  "onto a natural a0 = 0 orbit)")
      ->type_name("DU/TU^2");
  sub->add_option("--tolerance", args->tolerance,
                  "DOP853 relative and absolute tolerance (default 1e-12)")
      ->type_name("TOL");
  sub->add_flag("--quiet", args->quiet, "no progress on stderr");
  sub->callback([args, exit_code] { *exit_code = RunLoslMap(*args); });
}

}  // namespace sailtraj::cli
