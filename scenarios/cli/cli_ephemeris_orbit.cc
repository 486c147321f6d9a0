// sailtraj ephemeris-orbit: the SSO's counterpart in the Sun-Earth-Moon ephemeris model
// (scenarios/orbits/ephemeris_sso.h): a summary on stdout, the sampled orbit as CSV in --out.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/orbits/ephemeris_sso.h"

namespace sailtraj::cli {
namespace {

struct EphemerisOrbitArgs {
  std::string sso, epoch = "2027-03-01T00:00:00", periods = "4", patches = "8", step_hours = "1",
                   patch_epochs = "sun-angle", member = "min-norm", out;
};

void PrintSummary(const EphemerisSsoResult& r) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  std::printf("epoch %s UTC (%.3f days after the searched-from date), true Sun angle %.2f deg\n",
              r.epoch_utc.c_str(), r.search_days, r.theta_s0 * kDeg);
  std::printf(
      "steering: cone %.2f deg, clock %.2f deg in the true Sun-sail frame; a0 %.4g km/s^2 "
      "at 1 AU\n",
      r.cone * kDeg, r.clock * kDeg, r.a0_kms2);
  std::printf(
      "the sail normal in the frame of the date is within %.2f deg of the CR3BP orbit's at "
      "the same Sun angle (the Sun up to %.2f deg out of the Moon's plane)\n",
      r.max_normal_offset * kDeg, r.max_sun_latitude * kDeg);
  std::printf("shooting: %zu patch points, %s\n", r.patches.size(), r.solve.BriefReport().c_str());
  if (r.projection_iterations >= 0)
    std::printf(
        "nearest member: %d projection iterations, distance to the CR3BP points %.6g -> "
        "%.6g (scaled)\n",
        r.projection_iterations, r.distance_solved, r.distance);
  std::printf("defects (re-propagated): %.3g km, %.3g km/s; largest patch correction %.1f km\n",
              r.max_position_defect_km, r.max_velocity_defect_kms, r.max_patch_correction_km);
  std::printf(
      "synodic period, deviation from the CR3BP orbit at the same Sun angle [km]: max, rms\n");
  for (size_t p = 0; p < r.per_period.size(); ++p)
    std::printf("  %zu  %.1f  %.1f\n", p + 1, r.per_period[p].max_deviation_km,
                r.per_period[p].rms_deviation_km);
  std::printf("Moon distance %.0f to %.0f km; in the Earth's shadow %.1f h, the Moon's %.1f h\n",
              r.min_moon_distance_km, r.max_moon_distance_km, r.earth_shadow_hours,
              r.moon_shadow_hours);
}

int RunEphemerisOrbit(const EphemerisOrbitArgs& a) {
  // Every value checked before anything is written (one path with sailtraj.ephemeris_orbit).
  EphemerisSsoOptions opt;
  opt.epoch = FlagField(Field("ephemeris_orbit.epoch"), a.epoch).get<std::string>();
  opt.periods = FlagField(Field("ephemeris_orbit.periods"), a.periods).get<int>();
  opt.patches = FlagField(Field("ephemeris_orbit.patches"), a.patches).get<int>();
  opt.step_hours = FlagField(Field("ephemeris_orbit.step_hours"), a.step_hours).get<double>();
  opt.patches_at_cr3bp_times =
      FlagField(Field("ephemeris_orbit.patch_epochs"), a.patch_epochs).get<std::string>() == "time";
  opt.nearest_member =
      FlagField(Field("ephemeris_orbit.member"), a.member).get<std::string>() == "nearest";
  const OrbitTable orbit = ReadOrbitFlag("--sso", a.sso);
  std::unique_ptr<AtomicOutputFile> file;
  if (!a.out.empty()) file = std::make_unique<AtomicOutputFile>("--out", a.out);
  EphemerisSsoResult r;
  try {
    r = BuildEphemerisSso(orbit, opt);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (!r.ok()) {
    std::cerr << "sailtraj: ephemeris-orbit: " << r.message << "\n";
    return kExitFailure;
  }
  PrintSummary(r);
  if (file) {
    WriteEphemerisSsoCsv(r, file->stream());
    file->Commit();
    std::cout << "ephemeris-orbit: " << r.samples.size() << " samples -> " << a.out << "\n";
  }
  return kExitOk;
}

}  // namespace

void RegisterEphemerisOrbitCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<EphemerisOrbitArgs>();
  auto* sub = app.add_subcommand(
      "ephemeris-orbit",
      "The target orbit's counterpart in the Sun-Earth-Moon ephemeris model (ERFA; "
      "docs/ephemeris.md): the CR3BP orbit of --sso (its period a whole number of synodic "
      "periods) continued by multiple shooting over --periods synodic periods with its own fixed "
      "cone/clock steering in the true Sun-sail frame. The epoch is the first date on or after "
      "--epoch whose true synodic Sun angle equals the orbit's theta_s0; the patch points sit "
      "where the true Sun angle has advanced by 2 pi / --patches. Prints the epoch, the defects "
      "(km, km/s), the deviation from the CR3BP orbit at the same Sun angle per synodic period "
      "(km), the Moon distance (km) and the time in shadow (h). --out: CSV of the orbit every "
      "--step-hours (utc, t_s [s of TT since the epoch], patch, GCRS x..vz [km, km/s], syn_x.."
      "syn_vz [Earth-Moon distance of the date, and per TU], sun_advance_deg, cr3bp_t [TU], "
      "cr3bp_x..z [DU], deviation_km, earth_moon_km, moon_distance_km, earth_lit, moon_lit, "
      "nx_syn..nz_syn the sail normal in the frame of the date, normal_offset_deg from the CR3BP "
      "orbit's normal, sun_latitude_deg above the Moon's plane).");
  sub->add_option("--sso", args->sso, "the CR3BP target orbit file (sailtraj.orbit.v1)")
      ->type_name("ORBIT.json")
      ->required();
  sub->add_option("--epoch", args->epoch,
                  "search the orbit's epoch from this UTC date YYYY-MM-DDThh:mm:ss[.fff] "
                  "(default 2027-03-01T00:00:00)")
      ->type_name("UTC");
  sub->add_option("--periods", args->periods, "synodic periods spanned, 4 to 36 (default 4)")
      ->type_name("N");
  sub->add_option("--patches", args->patches,
                  "patch points per synodic period, 4 to 64 (default 8)")
      ->type_name("K");
  sub->add_option("--step-hours", args->step_hours,
                  "sampling of the CSV [hours], (0, 24] (default 1)")
      ->type_name("HOURS");
  sub->add_option("--patch-epochs", args->patch_epochs,
                  "sun-angle (default): the patch points at equal steps of the true Sun angle; "
                  "time: at the CR3BP's times, every P_syn / --patches")
      ->type_name("sun-angle|time");
  sub->add_option("--member", args->member,
                  "min-norm (default): the solution where the minimum-norm Gauss-Newton steps "
                  "end; nearest: then projected to the one nearest to the CR3BP patch points "
                  "(scaled norm)")
      ->type_name("min-norm|nearest");
  sub->add_option("--out", args->out, "write the sampled orbit as CSV")->type_name("FILE.csv");
  sub->callback([args, exit_code] { *exit_code = RunEphemerisOrbit(*args); });
}

}  // namespace sailtraj::cli
