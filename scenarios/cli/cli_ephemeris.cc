// sailtraj ephemeris: the geocentric Sun and Moon of ERFA (lib/ephemeris.h) over a span of
// epochs, as CSV on stdout or in --out (scenarios/analysis/ephemeris_table.h).
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "sailtraj/scenarios/analysis/ephemeris_table.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"

namespace sailtraj::cli {
namespace {

struct EphemerisArgs {
  std::string epoch, days = "1", step_hours = "6", out;
};

int RunEphemeris(const EphemerisArgs& a) {
  // Every value checked before anything is written (one path with sailtraj.ephemeris).
  const std::string epoch = FlagField(Field("ephemeris.epoch"), a.epoch).get<std::string>();
  const double days = FlagField(Field("ephemeris.days"), a.days).get<double>();
  const double step = FlagField(Field("ephemeris.step_hours"), a.step_hours).get<double>();
  std::unique_ptr<AtomicOutputFile> file;
  if (!a.out.empty()) file = std::make_unique<AtomicOutputFile>("--out", a.out);
  std::vector<EphemerisRow> rows;
  try {
    rows = TabulateEphemeris(epoch, days, step);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (!file) {
    WriteEphemerisCsv(rows, std::cout);
    return kExitOk;
  }
  WriteEphemerisCsv(rows, file->stream());
  file->Commit();
  std::cout << "ephemeris: " << rows.size() << " rows from " << rows.front().utc << " to "
            << rows.back().utc << " UTC -> " << a.out << "\n";
  return kExitOk;
}

}  // namespace

void RegisterEphemerisCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EphemerisArgs>();
  auto* sub = app.add_subcommand(
      "ephemeris",
      "Geocentric Sun and Moon positions and velocities from ERFA (eraEpv00 for the Earth about "
      "the Sun, eraMoon98 for the Moon; docs/ephemeris.md), every --step-hours from --epoch for "
      "--days, as CSV: utc, tt_jd (TT Julian date), sun_{x,y,z}_km, sun_v{x,y,z}_km_s, "
      "moon_{x,y,z}_km, moon_v{x,y,z}_km_s, earth_moon_km, sun_distance_au. Frame: "
      "Earth-centred, GCRS axes (the J2000 mean equator and equinox to 23 mas); km, km/s. Epochs "
      "from 1960-01-01T00:00:00 to before 2100-01-01T00:00:00 UTC. Accuracy (ERFA): the Sun "
      "within 11.2 km, the Moon within 31.7 km.");
  sub->add_option("--epoch", args->epoch,
                  "first epoch, a UTC date YYYY-MM-DDThh:mm:ss[.fff] (converted to TT: "
                  "UTC -> TAI -> TT)")
      ->type_name("UTC")
      ->required();
  sub->add_option("--days", args->days, "span of the table [days] (default 1)")->type_name("DAYS");
  sub->add_option("--step-hours", args->step_hours, "step between rows [hours] (default 6)")
      ->type_name("HOURS");
  sub->add_option("--out", args->out, "write the CSV here instead of stdout")
      ->type_name("FILE.csv");
  sub->callback([args, exit_code] { *exit_code = RunEphemeris(*args); });
}

}  // namespace sailtraj::cli
