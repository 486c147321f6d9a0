// sailtraj mass: the preliminary mass budget of paper Sec. 7.5 / Table 5 (scenarios/
// mass_budget.h) for a CubeSat and for the spacecraft mass a launcher delivers to the HEO
// of the transfer (scenarios/launcher_performance.h).
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/analysis/launcher_performance.h"
#include "sailtraj/scenarios/analysis/mass_budget.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/formats/design_record.h"

namespace sailtraj::cli {
namespace {

struct MassArgs {
  std::string sol, a0, apogee_km, launcher, per_launch = "2", mass_kg, cubesat_kg = "10",
                                            tolerance_km = "1000", sigma_star, sail_loading;
  std::string upper_stage;  // "ISP_S,DRY_KG": extrapolate beyond the table
};

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

// a0 and the departure orbit's apogee altitude of a solution file: the osculating Earth
// orbit (two-body, the CR3BP's own mu_Earth) of the first node of the first phase.
// When the file has a design block (scenarios/formats/design_record.h), its departure elements
// are used: they are read with the mission's Earth GM, which may be the standard one.
struct SolutionDeparture {
  double a0 = 0, apogee_km = 0, perigee_km = 0, t = 0;
  std::string elements_source;  // where the elements came from, for the printout
};
SolutionDeparture ReadDeparture(const std::string& path) {
  Solution sol;
  try {
    sol = ReadSolutionFile(path);
  } catch (const std::exception& e) {
    throw InputError(std::string("--sol: ") + e.what());
  }
  if (sol.phases.empty() || sol.phases[0].x.empty())
    throw InputError("--sol: '" + path + "' has no trajectory nodes");
  SolutionDeparture d;
  d.a0 = sol.model.a0;
  d.t = sol.phases[0].t[0];
  std::optional<DesignRecord> record;
  try {
    record = DesignRecordOf(sol);
  } catch (const std::exception& e) {
    throw InputError(std::string("--sol: ") + e.what());
  }
  if (record && record->departure.e < 1 && record->departure.a_km > 0) {
    d.apogee_km = record->departure.ApogeeRadiusKm() - kEarthRadiusKm;
    d.perigee_km = record->departure.PerigeeRadiusKm() - kEarthRadiusKm;
    d.elements_source = "the file's design block";
    return d;
  }
  d.elements_source = "two-body elements of the first node, CR3BP Earth GM";
  const CartesianKm ecl =
      SynodicToEcliptic(sol.model.mu, d.t, sol.phi20_deg * kDegToRad, sol.phases[0].x[0]);
  const KeplerElements k = CartesianToElements(ecl);
  if (!(k.e < 1))
    throw InputError("--sol: the departure orbit of '" + path +
                     "' is not elliptic (e = " + std::to_string(k.e) + "): no apogee");
  d.apogee_km = k.ApogeeRadiusKm() - kEarthRadiusKm;
  d.perigee_km = k.PerigeeRadiusKm() - kEarthRadiusKm;
  return d;
}

int RunMass(const MassArgs& a) {
  MassBudgetOptions opt;
  if (!a.sigma_star.empty()) {
    opt.critical_loading_g_m2 = FlagField(Field("mass.sigma_star"), a.sigma_star).get<double>();
  }
  if (!a.sail_loading.empty()) {
    opt.sail_loading_g_m2 = FlagField(Field("mass.sail_loading"), a.sail_loading).get<double>();
  }
  SolutionDeparture dep;
  const bool from_sol = !a.sol.empty();
  if (from_sol) {
    if (!a.a0.empty() || !a.apogee_km.empty())
      throw InputError(std::string("--sol: the solution gives a0 and the departure apogee; ") +
                       "drop " + (!a.a0.empty() ? "--a0" : "--apogee-km") +
                       " (--mass-kg or --launcher may be given with --sol)");
    dep = ReadDeparture(a.sol);
  }
  const double a0 = from_sol       ? dep.a0
                    : a.a0.empty() ? kDefaultA0
                                   : FlagField(Field("a0"), a.a0).get<double>();
  const double cubesat = FlagField(Field("mass.cubesat_kg"), a.cubesat_kg).get<double>();

  // Spacecraft mass: given directly, or from the launcher table at the apogee.
  std::ostringstream source;
  double mass = 0;
  if (!a.mass_kg.empty()) {
    if (!a.launcher.empty() || (!from_sol && !a.apogee_km.empty()))
      throw InputError("--mass-kg: give either --mass-kg or --apogee-km/--launcher, not both");
    mass = FlagField(Field("mass_kg"), a.mass_kg).get<double>();
    if (from_sol)
      source << "solution " << a.sol << ": a0 = " << a0 << " (departure perigee altitude "
             << Fixed(dep.perigee_km, 1) << " km, apogee altitude " << Fixed(dep.apogee_km, 1)
             << " km)\n  ";
    source << "spacecraft mass " << Fixed(mass, 2) << " kg given by --mass-kg";
  } else {
    const double apogee = from_sol ? dep.apogee_km
                          : a.apogee_km.empty()
                              ? 335200.0
                              : FlagField(Field("mass.apogee_km"), a.apogee_km).get<double>();
    RequireFinite("--apogee-km", apogee, true);  // the solution's apogee
    const double tol = FlagField(Field("mass.apogee_tolerance_km"), a.tolerance_km).get<double>();
    const int per = FlagField(Field("mass.spacecraft_per_launch"), a.per_launch).get<int>();
    std::unique_ptr<LauncherPerformance> table;
    try {
      table = std::make_unique<LauncherPerformance>(
          a.launcher.empty() ? LauncherPerformance::SoyuzPaperPoint()
                             : LauncherPerformance::FromCsvFile(a.launcher));
    } catch (const std::exception& e) {
      throw InputError(std::string("--launcher: ") + e.what());
    }
    std::optional<UpperStageModel> stage;
    if (!a.upper_stage.empty()) {
      const size_t comma = a.upper_stage.find(',');
      if (comma == std::string::npos)
        throw InputError("--upper-stage: '" + a.upper_stage + "' must be ISP_S,DRY_KG");
      stage.emplace();
      stage->isp_s = FlagField(Field("isp_s"), a.upper_stage.substr(0, comma)).get<double>();
      stage->dry_mass_kg =
          FlagField(Field("mass.upper_stage_dry_kg"), a.upper_stage.substr(comma + 1))
              .get<double>();
      if (std::string why; !stage->Validate(&why))
        throw InputError("--upper-stage: '" + a.upper_stage + "': " + why);
    }
    double per_launch_kg = 0;
    try {
      per_launch_kg =
          stage ? table->MassPerLaunchKg(apogee, *stage) : table->MassPerLaunchKg(apogee, tol);
    } catch (const std::invalid_argument& e) {
      if (stage) throw InputError(std::string("--upper-stage: ") + e.what());
      if (!from_sol) throw InputError(std::string("--apogee-km: ") + e.what());
      // The launcher table cannot give this departure's mass: say what is missing.
      throw InputError(
          "--sol: the departure orbit of '" + a.sol + "' has apogee altitude " +
          Fixed(dep.apogee_km, 1) + " km (" + dep.elements_source + "), outside the " +
          (a.launcher.empty() ? "built-in launcher table, which holds only the paper's point "
                                "(335,200 km -> 2 x 1160 kg)"
                              : "launcher table " + a.launcher) +
          " by more than --apogee-tolerance-km " + Fixed(tol, 1) +
          " km. Give the spacecraft mass with --mass-kg KG, a launcher curve covering this "
          "apogee with --launcher CSV, or extrapolate with --upper-stage ISP_S,DRY_KG (" +
          e.what() + ")");
    }
    if (from_sol)
      source << "solution " << a.sol << ": a0 = " << a0 << ", departure at t = " << dep.t
             << " TU on an osculating orbit of perigee altitude " << Fixed(dep.perigee_km, 1)
             << " km, apogee altitude " << Fixed(dep.apogee_km, 1) << " km (" << dep.elements_source
             << ")\n  ";
    mass = per_launch_kg / per;
    source << "launcher table " << table->source() << " (" << table->apogee_km().size()
           << (table->apogee_km().size() == 1 ? " point" : " points") << ")\n  HEO apogee altitude "
           << Fixed(apogee, 1) << " km"
           << (a.apogee_km.empty() && !from_sol ? " (paper, Sec. 9.3)" : "") << " -> "
           << Fixed(per_launch_kg, 2) << " kg per launch / " << per
           << " spacecraft = " << Fixed(mass, 2) << " kg each";
    const bool outside = apogee < table->apogee_km().front() || apogee > table->apogee_km().back();
    if (outside && stage) {
      const double ref = apogee < table->apogee_km().front() ? table->apogee_km().front()
                                                             : table->apogee_km().back();
      source << "\n  note: extrapolated from the table's point at " << Fixed(ref, 1)
             << " km by the upper stage's rocket equation (Isp " << Fixed(stage->isp_s, 1)
             << " s, dry mass " << Fixed(stage->dry_mass_kg, 1) << " kg, perigee speed change "
             << Fixed(1e3 * (stage->PerigeeSpeedKmS(apogee) - stage->PerigeeSpeedKmS(ref)), 2)
             << " m/s at a " << Fixed(stage->perigee_altitude_km, 1)
             << " km perigee): an estimate, not launcher data";
    } else if (outside) {
      source << "\n  note: apogee outside the table by less than --apogee-tolerance-km "
             << Fixed(tol, 1) << " km: the nearest tabulated point was used";
    }
    if (a.launcher.empty())
      source << "\n  note: the paper gives only this point (335,200 km -> 2 x 1160 kg); its"
                " Fig. 6 curve is not tabulated. Pass --launcher CSV to interpolate a curve.";
  }

  const MassBudget small = ComputeMassBudget(a0, cubesat, opt);
  const MassBudget big = ComputeMassBudget(a0, mass, opt);

  std::cout << "Spacecraft mass budget (paper Sec. 7.5, Eqs. 63-64, Tables 4-5)\n"
            << "  a0 = " << a0 << " (" << Fixed(big.a0_mm_s2, 4) << " mm/s^2)"
            << (a.a0.empty() && !from_sol ? " (default)" : "")
            << ", lightness number beta0 = " << Fixed(big.beta0, 6) << "\n"
            << "  sigma* = " << opt.critical_loading_g_m2 << " g/m^2, sail loading "
            << opt.sail_loading_g_m2 << " g/m^2\n"
            << "  " << source.str() << "\n\n";
  const int w = 16;
  std::cout << std::left << std::setw(22) << "[kg]" << std::right << std::setw(w) << "CubeSat"
            << std::setw(w) << "Spacecraft"
            << "\n";
  for (size_t i = 0; i < big.rows.size(); ++i)
    std::cout << std::left << std::setw(22) << big.rows[i].name << std::right << std::setw(w)
              << Fixed(small.rows[i].mass_kg, 2) << std::setw(w) << Fixed(big.rows[i].mass_kg, 2)
              << "\n";
  std::cout << std::left << std::setw(22) << "Total" << std::right << std::setw(w)
            << Fixed(small.total_kg, 2) << std::setw(w) << Fixed(big.total_kg, 2) << "\n\n"
            << std::left << std::setw(22) << "Sail area [m^2]" << std::right << std::setw(w)
            << Fixed(small.sail_area_m2, 2) << std::setw(w) << Fixed(big.sail_area_m2, 2) << "\n"
            << std::left << std::setw(22) << "Square sail side [m]" << std::right << std::setw(w)
            << Fixed(small.sail_side_m, 2) << std::setw(w) << Fixed(big.sail_side_m, 2) << "\n";
  for (const MassBudget* b : {&small, &big})
    if (!b->feasible) {
      std::cerr << "sailtraj mass: infeasible: " << b->message << "\n";
      return kExitFailure;
    }
  return kExitOk;
}

}  // namespace

void RegisterMassCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<MassArgs>();
  auto* sub = app.add_subcommand(
      "mass",
      "Preliminary spacecraft mass budget (paper Sec. 7.5, Table 5): lightness number from "
      "a0, sail area from the critical loading sigma* = 1.53 g/m^2, sail mass at 10 g/m^2, "
      "other subsystems from the normalised fractions of Table 4. Prints a CubeSat column "
      "(--cubesat-kg) and a column for the spacecraft mass a launcher delivers to the HEO "
      "with the given apogee altitude, or a0 and apogee from a solution file (--sol) (table: "
      "data/soyuz_heo_performance.csv format, "
      "'apogee_altitude_km,mass_per_launch_kg'; the built-in default is the paper's single "
      "point 335,200 km -> 2 x 1160 kg). With no flags it reproduces the paper's Table 5.");
  sub->add_option("--sol", args->sol,
                  "solution file (sailtraj.solution.v1): a0 from model.a0, the departure "
                  "apogee from its design block (else the osculating orbit of the first "
                  "node); combine with --mass-kg or --launcher when the built-in table "
                  "does not cover that apogee")
      ->type_name("FILE");
  sub->add_option("--a0", args->a0,
                  "characteristic acceleration, dimensionless [DU/TU^2] (default 0.1)")
      ->type_name("DU/TU^2");
  sub->add_option("--apogee-km", args->apogee_km,
                  "HEO apogee altitude of the departure orbit [km] (default 335200)")
      ->type_name("KM");
  sub->add_option("--launcher", args->launcher,
                  "launcher performance CSV: apogee_altitude_km,mass_per_launch_kg "
                  "(default: the built-in paper point)")
      ->type_name("FILE");
  sub->add_option("--upper-stage", args->upper_stage,
                  "beyond the table, extrapolate by the upper stage's rocket equation from the "
                  "table's nearest end: specific impulse [s] and dry mass [kg] of the stage "
                  "that injects into the HEO at its perigee (Soyuz's Fregat: 333.2,930, its public "
                  "figures; an estimate, not launcher data)")
      ->type_name("ISP_S,DRY_KG");
  sub->add_option("--apogee-tolerance-km", args->tolerance_km,
                  "apogees this far outside the table use its nearest end [km] (default 1000)")
      ->type_name("KM");
  sub->add_option("--spacecraft-per-launch", args->per_launch,
                  "spacecraft sharing one launch (default 2)")
      ->type_name("N");
  sub->add_option("--mass-kg", args->mass_kg, "spacecraft mass [kg] instead of the launcher table")
      ->type_name("KG");
  sub->add_option("--cubesat-kg", args->cubesat_kg, "CubeSat column mass [kg] (default 10)")
      ->type_name("KG");
  sub->add_option("--sigma-star", args->sigma_star,
                  "critical sail loading sigma* [g/m^2] (default 1.53)")
      ->type_name("G/M^2");
  sub->add_option("--sail-loading", args->sail_loading,
                  "sail areal density sigma_s [g/m^2] (default 10)")
      ->type_name("G/M^2");
  sub->callback([args, exit_code] { *exit_code = RunMass(*args); });
}

}  // namespace sailtraj::cli
