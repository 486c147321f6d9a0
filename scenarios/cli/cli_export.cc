// sailtraj export: a solution file sampled on its own collocation polynomials
// (mesh/solution_export.h) as a CSV for plotting: time in days, position and velocity in km
// and km/s in the synodic or the ECI frame, Earth and Moon altitudes, cone, clock and sail
// normal, phase and sail-on marks. Exit 0 written, 2 bad input (nothing written).
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/mesh/solution_export.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"

namespace sailtraj::cli {
namespace {

struct ExportArgs {
  std::string sol, out, frame = "synodic", step_days;
};

// Sail-off rows leave cone, clock and normal empty (NaN in the library rows).
void WriteOptional(std::ostream& csv, double v) {
  csv << ',';
  if (std::isfinite(v)) csv << v;
}

int RunExport(const ExportArgs& a) {
  ExportOptions o;
  // The field table's choices and messages (scenarios/formats/field_reader.h), as Python's.
  FromString(FlagField(Field("export.frame"), a.frame).get<std::string>(), &o.frame);
  if (!a.step_days.empty()) {
    // The field table's range and message (scenarios/formats/field_reader.h), as Python's.
    o.step_tu = DaysToTu(FlagField(Field("export.step_days"), a.step_days).get<double>());
  }
  const Solution sol = ReadSolutionArg("SOL", a.sol);
  AtomicOutputFile out("--out", a.out);
  std::vector<ExportRow> rows;
  try {
    rows = SampleSolution(sol, o);
  } catch (const std::invalid_argument& e) {  // too many rows for the step, or a bad file
    throw InputError(
        (a.step_days.empty() ? "SOL '" + a.sol + "'" : "--step-days '" + a.step_days + "'") + ": " +
        e.what());
  }

  const std::string f = o.frame == ExportFrame::kEci ? "eci" : "syn";
  std::ostream& csv = out.stream();
  csv << "t_days,phase,sail_on,x_" << f << "_km,y_" << f << "_km,z_" << f << "_km,vx_" << f
      << "_kms,vy_" << f << "_kms,vz_" << f << "_kms,earth_altitude_km,moon_altitude_km,cone_deg,"
      << "clock_deg,nx_" << f << ",ny_" << f << ",nz_" << f << "\n";
  int sail_off = 0;
  for (const ExportRow& r : rows) {
    csv << TuToDays(r.t) << ',' << r.phase << ',' << (r.sail_on ? 1 : 0);
    for (int i = 0; i < 3; ++i) csv << ',' << r.r_km(i);
    for (int i = 0; i < 3; ++i) csv << ',' << r.v_kms(i);
    csv << ',' << r.earth_altitude_km << ',' << r.moon_altitude_km;
    WriteOptional(csv, r.cone_deg);
    WriteOptional(csv, r.clock_deg);
    for (int i = 0; i < 3; ++i) WriteOptional(csv, r.normal(i));
    csv << '\n';
    if (!r.sail_on) ++sail_off;
  }
  out.Commit();
  std::cout << "wrote " << a.out << ": " << rows.size() << " rows ("
            << (o.step_tu > 0 ? "every " + a.step_days + " days plus the phase ends"
                              : std::string("the nodes"))
            << ", " << sol.phases.size() << " phases, " << sail_off << " sail-off rows), frame "
            << (o.frame == ExportFrame::kEci
                    ? "ECI (Earth-centred equatorial inertial, phi20 " +
                          std::to_string(sol.phi20_deg) + " deg)"
                    : std::string("synodic (origin the Earth-Moon barycentre, rotating axes)"))
            << ", t from " << TuToDays(rows.front().t) << " to " << TuToDays(rows.back().t)
            << " days\n";
  return kExitOk;
}

}  // namespace

void RegisterExportCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ExportArgs>();
  auto* sub = app.add_subcommand(
      "export",
      "Sample a solution on its own collocation polynomials (Eq. 28 state, Eq. 31 control) and "
      "write a CSV for plotting, header t_days,phase,sail_on,x_F_km,y_F_km,z_F_km,vx_F_kms,"
      "vy_F_kms,vz_F_kms,earth_altitude_km,moon_altitude_km,cone_deg,clock_deg,nx_F,ny_F,nz_F "
      "(F = syn or eci): time on the solution's clock [days], position [km] and velocity "
      "[km/s] in the frame, altitudes above the Earth (6378.137 km) and the Moon (1738 km), "
      "cone and clock angles of the sail normal in the Sun-sail frame [deg] and the unit "
      "normal in the frame; sail-off rows (sail_on 0) leave the last five fields empty. A "
      "phase-boundary node is written once, in the phase that starts there. Exit 0 written, 2 "
      "bad input (nothing written). docs/solution-format.md, \"Export\".");
  sub->add_option("SOL", args->sol, "solution file (sailtraj.solution.v1)")
      ->type_name("FILE")
      ->required();
  sub->add_option("--out", args->out, "output CSV file")->type_name("FILE")->required();
  sub->add_option("--frame", args->frame,
                  "synodic (origin the Earth-Moon barycentre, x towards the Moon, z along the "
                  "angular momentum; velocity relative to the rotating frame) or eci (Earth-"
                  "centred equatorial inertial, with the solution's phi20); default synodic")
      ->type_name("synodic|eci")
      ->capture_default_str();
  sub->add_option("--step-days", args->step_days,
                  "sample every D days from the first time (> 0), plus every phase's first and "
                  "last time; default: one row per node")
      ->type_name("DAYS");
  sub->callback([args, exit_code] { *exit_code = RunExport(*args); });
}

}  // namespace sailtraj::cli
