// sailtraj dgeo: displaced geostationary orbits (Heiligers 2012 thesis, Ch. 3;
// scenarios/dgeo/). `dgeo steady` marches the SEP or hybrid-sail control of an out-of-plane
// displaced GEO (Table 3.1's orbit, the propellant over the mission, the lifetime, the maximum
// initial mass) and writes the history as JSON or CSV; `dgeo budget` gives a column of the mass
// budget of Table 3.2, or with no flags the whole table beside the thesis's values.
// Exit 0 done, 2 bad input (nothing written).
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "sailtraj/lib/displaced_geo.h"
#include "sailtraj/lib/text_file.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/dgeo/dgeo_io.h"
#include "sailtraj/scenarios/dgeo/dgeo_mass_budget.h"
#include "sailtraj/scenarios/dgeo/dgeo_steady.h"

namespace sailtraj::cli {
namespace {

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::string Scientific(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", v);
  return text;
}

// The flags both subcommands share, as text until checked against the field table.
struct SteadyFlags {
  std::string h_km = "35", beta0 = "0.05", m0 = "1500", isp = "3200", days = "365.25",
              dt_days = "0.005", start_day = "0";
  bool south = false, seasonal_switch = false;
};

DgeoSteadyOptions SteadyOptionsOf(const SteadyFlags& f) {
  DgeoSteadyOptions o;
  o.h_km = FlagField(Field("dgeo.h_km"), f.h_km).get<double>();
  o.beta0 = FlagField(Field("beta0"), f.beta0).get<double>();
  o.m0_kg = FlagField(Field("m0_kg"), f.m0).get<double>();
  o.isp_s = FlagField(Field("isp_s"), f.isp).get<double>();
  o.days = FlagField(Field("dgeo.days"), f.days).get<double>();
  o.dt_days = FlagField(Field("dgeo.dt_days"), f.dt_days).get<double>();
  o.start_day = FlagField(Field("dgeo.start_day"), f.start_day).get<double>();
  o.south = f.south;
  o.seasonal_switch = f.seasonal_switch;
  if (o.south && o.seasonal_switch)
    throw InputError(
        "--south: the seasonal switch (--seasonal-switch) sets the side itself; "
        "give one of them");
  if (std::string why; !o.Validate(&why)) throw InputError(why);
  return o;
}

void AddSteadyFlags(CLI::App* sub, SteadyFlags* f, bool with_mass_and_days) {
  sub->add_option("--h-km", f->h_km, "displacement from the equatorial plane, > 0 [km] (35)")
      ->type_name("KM");
  sub->add_option("--beta0", f->beta0,
                  "sail lightness number at m0, 0 for SEP alone (default 0.05)")
      ->type_name("BETA");
  sub->add_option("--isp-s", f->isp, "SEP specific impulse [s] (default 3200)")->type_name("S");
  sub->add_option("--dt-days", f->dt_days, "time step of the mass march, Eq. 3.29 [days] (0.005)")
      ->type_name("DAYS");
  if (with_mass_and_days) {
    sub->add_option("--m0-kg", f->m0, "initial mass [kg] (default 1500)")->type_name("KG");
    sub->add_option("--days", f->days, "mission duration [days] (default 365.25)")
        ->type_name("DAYS");
    sub->add_option("--start-day", f->start_day,
                    "start, days after the northern winter solstice (default 0)")
        ->type_name("DAYS");
    sub->add_flag("--south", f->south, "the orbit below the equatorial plane (at -h)");
    sub->add_flag("--seasonal-switch", f->seasonal_switch,
                  "switch instantaneously to the orbit below the equator while the Sun is north "
                  "of it (psi < 0) and back (thesis Fig. 3.11, dashed)");
  }
}

struct SteadyArgs {
  SteadyFlags f;
  std::string out, mass_fraction = "0.5", t_max = "0.2";
  bool quiet = false;
};

int RunSteady(const SteadyArgs& a) {
  const DgeoSteadyOptions o = SteadyOptionsOf(a.f);
  const double fraction = FlagField(Field("dgeo.mass_fraction"), a.mass_fraction).get<double>();
  const double t_max = FlagField(Field("dgeo.t_max_n"), a.t_max).get<double>();
  const bool csv = a.out.size() > 4 && a.out.substr(a.out.size() - 4) == ".csv";
  std::unique_ptr<AtomicOutputFile> out;
  if (!a.out.empty()) out = std::make_unique<AtomicOutputFile>("--out", a.out);
  if (!a.quiet)
    std::cerr << "dgeo steady: marching " << o.days << " days by " << o.dt_days
              << " days, then the lifetime to m/m0 = " << fraction << " (up to 50 years; ~1 s)\n";
  const DgeoSteadyReport r = ReportDisplacedGeo(o, fraction, t_max);
  if (!r.march.ok()) throw InputError(r.march.message);
  const DgeoSteadyResult& m = r.march;
  const char* side = o.seasonal_switch ? "north in winter, south in summer (seasonal switch)"
                     : o.south         ? "south (below the equator)"
                                       : "north (above the equator)";
  std::cout << "Displaced GEO, h = " << o.h_km << " km, " << side << "\n"
            << "  minimum-acceleration orbit (Table 3.1): rho " << Fixed(r.orbit.rho_km, 3)
            << " km, thrust pitch " << Fixed(r.orbit.pitch_deg, 4) << " deg, a "
            << Fixed(r.orbit.acceleration_mm_s2, 4) << " mm/s^2\n"
            << "  Type I orbit (Eq. 3.2, used below): a "
            << Fixed(r.orbit.type_i_acceleration_mm_s2, 4) << " mm/s^2, "
            << Scientific(r.orbit.type_i_excess_percent) << " % above the minimum\n"
            << "  m0 " << o.m0_kg << " kg, Isp " << o.isp_s << " s, beta0 " << o.beta0 << ", "
            << o.days << " days from " << o.start_day << " days after the winter solstice, dt "
            << o.dt_days << " days (" << m.nodes << " nodes)\n\n"
            << "  propellant            " << Fixed(m.propellant_kg, 3) << " kg (final mass "
            << Fixed(m.final_mass_kg, 3) << " kg)\n"
            << "  SEP alone             " << Fixed(r.sep.propellant_kg, 3) << " kg: saved "
            << Fixed(r.sep.propellant_kg - m.propellant_kg, 3) << " kg\n"
            << "  peak SEP thrust       " << Fixed(m.max_thrust_n, 4) << " N on day "
            << Fixed(m.max_thrust_day, 3) << " (sail cone angle "
            << Fixed(m.cone_at_max_thrust_deg, 2) << " deg)\n"
            << "  sail pitch change     " << Fixed(m.max_pitch_change_per_half_year_deg, 2)
            << " deg at most within a half year\n"
            << "  lifetime to m/m0 = " << fraction << ": SEP " << Fixed(r.sep_lifetime_years, 3)
            << " years (Eq. 3.11), this steering "
            << (r.lifetime_years >= 0 ? Fixed(r.lifetime_years, 3) + " years"
                                      : "more than " + Fixed(r.max_lifetime_years, 0) + " years")
            << "\n"
            << "  maximum m0 for T_max = " << t_max << " N: " << Fixed(r.max_m0_kg, 1)
            << " kg (SEP alone " << Fixed(r.sep_max_m0_kg, 1) << " kg)\n";
  if (out) {
    out->stream() << (csv ? DgeoHistoryCsv(m) : DgeoSteadyJson(r).dump(1) + "\n");
    out->Commit();
    std::cout << "  wrote " << a.out << (csv ? " (history CSV)" : " (sailtraj.dgeo_steady.v1)")
              << "\n";
  }
  return kExitOk;
}

struct BudgetArgs {
  SteadyFlags f;
  std::string lifetime, t_max = "0.2", f_other = "0", eps_old = "1", eps_new = "1", json_out;
  bool no_switch = false;
};

// Table 3.2's six columns and the thesis's values of each row.
struct PublishedColumn {
  double h_km, beta0, lifetime_years;
  double m0, m_prop, m_tank, m_sep, m_p, m_gimbal, m_s, m_pay, l_s, a_tf;
};
constexpr PublishedColumn kTable32[] = {
    {35, 0.0, 5, 1075, 654.1, 65.4, 89.7, 99.7, 0, 0, 166.1, 0, 0},
    {35, 0.05, 5, 1729, 570.8, 57.1, 89.7, 3.9, 26.9, 282.7, 697.9, 237.8, 39.2},
    {35, 0.05, 15, 1729, 1064.1, 106.4, 89.7, 3.9, 26.9, 282.7, 155.3, 237.8, 39.2},
    {150, 0.0, 0.2, 251, 37.7, 3.8, 89.8, 99.7, 0, 0, 20.0, 0, 0},
    {150, 0.05, 0.2, 316, 38.8, 3.9, 89.6, 5.7, 26.9, 51.9, 99.2, 101.9, 56.9},
    {150, 0.05, 0.5, 316, 86.8, 8.7, 89.6, 5.7, 26.9, 51.9, 46.4, 101.9, 56.9},
};

int RunBudget(const BudgetArgs& a, bool table) {
  DgeoBudgetOptions base;
  base.t_max_n = FlagField(Field("dgeo.t_max_n"), a.t_max).get<double>();
  base.f_other = FlagField(Field("dgeo.f_other"), a.f_other).get<double>();
  base.eps_old = FlagField(Field("dgeo.eps_old"), a.eps_old).get<double>();
  base.eps_new = FlagField(Field("dgeo.eps_new"), a.eps_new).get<double>();
  SteadyFlags f = a.f;
  f.seasonal_switch = !a.no_switch;
  base.steady = SteadyOptionsOf(f);
  std::vector<DgeoBudgetOptions> columns;
  if (table) {
    for (const PublishedColumn& c : kTable32) {
      DgeoBudgetOptions o = base;
      o.steady.h_km = c.h_km, o.steady.beta0 = c.beta0, o.lifetime_years = c.lifetime_years;
      columns.push_back(o);
    }
  } else {
    DgeoBudgetOptions o = base;
    o.lifetime_years =
        FlagField(Field("dgeo.lifetime_years"), a.lifetime.empty() ? "5" : a.lifetime)
            .get<double>();
    columns.push_back(o);
  }
  std::unique_ptr<AtomicOutputFile> out;
  if (!a.json_out.empty()) out = std::make_unique<AtomicOutputFile>("--json", a.json_out);
  std::vector<DgeoBudget> budgets;
  for (const DgeoBudgetOptions& o : columns) {
    budgets.push_back(ComputeDgeoBudget(o));
    if (!budgets.back().ok()) throw InputError(budgets.back().message);
  }
  std::cout << "Displaced-GEO mass budget (thesis Sec. 3.5, Eqs. 3.31-3.36"
            << (table ? ", Table 3.2; thesis values in brackets" : "") << ")\n"
            << "  T_max " << base.t_max_n << " N, Isp " << columns[0].steady.isp_s
            << " s, seasonal switch " << (columns[0].steady.seasonal_switch ? "on" : "off")
            << ", solar flux " << columns[0].solar_flux_w_m2 << " W/m^2, f_other " << base.f_other
            << ", margins " << base.eps_old << " / " << base.eps_new << "\n\n";
  struct Row {
    const char* name;
    double DgeoBudget::*value;
    double PublishedColumn::*published;
    int digits;
  };
  const Row rows[] = {
      {"m0 [kg]", &DgeoBudget::m0_kg, &PublishedColumn::m0, 1},
      {"m_prop [kg]", &DgeoBudget::m_prop_kg, &PublishedColumn::m_prop, 1},
      {"m_tank [kg]", &DgeoBudget::m_tank_kg, &PublishedColumn::m_tank, 1},
      {"m_SEP [kg]", &DgeoBudget::m_sep_kg, &PublishedColumn::m_sep, 1},
      {"m_P [kg]", &DgeoBudget::m_p_kg, &PublishedColumn::m_p, 1},
      {"m_gimbal [kg]", &DgeoBudget::m_gimbal_kg, &PublishedColumn::m_gimbal, 1},
      {"m_s [kg]", &DgeoBudget::m_s_kg, &PublishedColumn::m_s, 1},
      {"m_pay [kg]", &DgeoBudget::m_pay_kg, &PublishedColumn::m_pay, 1},
      {"l_s [m]", &DgeoBudget::sail_side_m, &PublishedColumn::l_s, 1},
      {"A_TF [m^2]", &DgeoBudget::a_tf_m2, &PublishedColumn::a_tf, 1},
  };
  const int w = table ? 19 : 12;
  std::cout << std::left << std::setw(16) << "" << std::right;
  for (size_t c = 0; c < columns.size(); ++c) {
    std::ostringstream head;
    head << "h" << columns[c].steady.h_km << (budgets[c].hybrid ? " b" : " SEP");
    if (budgets[c].hybrid) head << columns[c].steady.beta0;
    head << " L" << columns[c].lifetime_years;
    std::cout << std::setw(w) << head.str();
  }
  std::cout << "\n";
  for (const Row& row : rows) {
    std::cout << std::left << std::setw(16) << row.name << std::right;
    for (size_t c = 0; c < columns.size(); ++c) {
      std::string cell = Fixed(budgets[c].*row.value, row.digits);
      if (table) cell += " [" + Fixed(kTable32[c].*row.published, row.digits) + "]";
      std::cout << std::setw(w) << cell;
    }
    std::cout << "\n";
  }
  nlohmann::json j = nlohmann::json::array();
  bool all_feasible = true;
  for (size_t c = 0; c < columns.size(); ++c) {
    j.push_back(DgeoBudgetJson(columns[c], budgets[c]));
    if (!budgets[c].feasible) {
      all_feasible = false;
      std::cout << "  column " << c + 1 << ": infeasible: " << budgets[c].message << "\n";
    }
  }
  if (out) {
    out->stream() << j.dump(1) << "\n";
    out->Commit();
    std::cout << "  wrote " << a.json_out << "\n";
  }
  return all_feasible ? kExitOk : kExitFailure;
}

struct TransferArgs {
  std::string kind = "geo-to-dgeo", keep_out = "0";
  std::string h_km = "150", m0 = "0", t_max = "0.2", isp = "3200", max_days = "0", guess_days = "1",
              segments = "40", objective_tolerance = "1e-7", switch_fraction = "1e-4", out;
  std::string beta0 = "0", sun_elevation, beta0_step = "0.01";
  bool quiet = false;
};

int RunTransfer(const TransferArgs& a) {
  DgeoTransferOptions o;
  // The field table's choices and messages (scenarios/formats/field_reader.h), as Python's.
  FromString(FlagField(Field("dgeo.kind"), a.kind).get<std::string>(), &o.kind);
  o.h_km = FlagField(Field("dgeo.h_km"), a.h_km).get<double>();
  o.keep_out_km = FlagField(Field("dgeo.keep_out_km"), a.keep_out).get<double>();
  if (a.m0 != "0") o.m0_kg = FlagField(Field("m0_kg"), a.m0).get<double>();
  o.t_max_n = FlagField(Field("dgeo.t_max_n"), a.t_max).get<double>();
  o.isp_s = FlagField(Field("isp_s"), a.isp).get<double>();
  if (a.max_days != "0") o.max_days = FlagField(Field("dgeo.days"), a.max_days).get<double>();
  o.guess_days = FlagField(Field("dgeo.days"), a.guess_days).get<double>();
  o.segments = FlagField(Field("segments"), a.segments).get<int>();
  o.refine.objective_tolerance =
      FlagField(Field("dgeo.objective_tolerance"), a.objective_tolerance).get<double>();
  o.refine.min_switch_fraction =
      FlagField(Field("dgeo.switch_resolution"), a.switch_fraction).get<double>();
  o.beta0 = FlagField(Field("beta0"), a.beta0).get<double>();
  if (!a.sun_elevation.empty())
    o.sun_elevation_deg = FlagField(Field("dgeo.sun_elevation_deg"), a.sun_elevation).get<double>();
  o.beta0_step = FlagField(Field("dgeo.beta0_step"), a.beta0_step).get<double>();
  if (std::string why; !o.Validate(&why)) throw InputError(why);
  std::unique_ptr<AtomicOutputFile> out;
  if (!a.out.empty()) out = std::make_unique<AtomicOutputFile>("--out", a.out);
  if (!a.quiet && o.beta0 > 0)
    std::cerr << "dgeo transfer: hybrid, beta0 " << o.beta0 << " by steps of " << o.beta0_step
              << " from the SEP optimum, Sun line fixed at " << o.SunElevationDeg()
              << " deg elevation (each step a refined solve; minutes)\n";
  if (!a.quiet)
    std::cerr << "dgeo transfer: " << ToString(o.kind) << ", h " << o.h_km << " km, keep-out "
              << o.keep_out_km
              << " km, minimum SEP propellant (a minimum-energy solve, then the "
                 "thrust-limited one refined until it re-propagates and settles; 10-100 s)\n";
  o.refine.nlp.progress = [](const NlpIterate&) { return !InterruptRequested(); };
  InstallInterruptHandler();
  const DgeoTransferResult r = DesignDgeoTransfer(o);
  if (r.status == Status::kInvalidInput) throw InputError(r.message);
  std::cout << "Displaced-GEO transfer " << ToString(o.kind)
            << " (thesis Secs. 4.2-4.4), h = " << o.h_km << " km, keep-out " << o.keep_out_km
            << " km, m0 " << Fixed(r.options.m0_kg, 1) << " kg, T_max " << o.t_max_n << " N, Isp "
            << o.isp_s << " s\n  " << ToString(r.status) << ": " << r.message << "\n";
  for (const OdeMeshRecord& m : r.meshes)
    std::cout << "  mesh " << m.segments << " segments: " << (m.converged ? "converged" : "FAILED")
              << ", " << m.iterations << " iterations, thrust-on time "
              << Fixed(m.objective / GeoAngularVelocity() / 3600.0, 6) << " h, worst segment "
              << Scientific(m.max_error) << ", " << Fixed(m.seconds, 2) << " s\n";
  if (!r.continuation.empty()) {
    std::cout << "  hybrid continuation (Fig. 4.10): beta0, SEP propellant [g], tf [days], "
                 "segments, meshes, IPOPT iterations, certified, worst segment, time [s]\n";
    for (const DgeoHybridStep& h : r.continuation)
      std::cout << "    " << Fixed(h.beta0, 4) << "  " << (h.converged ? "" : "NOT CONVERGED ")
                << Scientific(h.propellant_g) << "  " << Fixed(h.tf_days, 4) << "  " << h.segments
                << "  " << h.meshes << "  " << h.iterations << "  "
                << (h.second_order_certified ? "yes" : "no") << "  "
                << Scientific(h.max_segment_error) << "  " << Fixed(h.seconds, 1) << "\n";
  }
  if (r.segments > 0) {
    std::cout << "  propellant " << Fixed(r.propellant_g, 2) << " g"
              << (std::isfinite(r.impulsive_bound_g)
                      ? " (one impulsive plane change " + Fixed(r.impulsive_bound_g, 2) + " g)"
                      : std::string())
              << ", tf " << Fixed(r.tf_days, 4) << " days, theta_f " << Fixed(r.thetaf_deg, 2)
              << " deg, " << r.segments << " segments, " << r.iterations << " IPOPT iterations, "
              << Fixed(r.wall_s, 1) << " s\n  KKT error " << Scientific(r.kkt_error)
              << ", second-order certified " << (r.second_order_certified ? "yes" : "no")
              << "; re-propagation: worst segment " << Scientific(r.max_segment_error)
              << ", whole transfer ends " << Scientific(r.end_position_error_km * 1e3) << " m and "
              << Scientific(r.end_velocity_error_m_s) << " m/s from the displaced GEO\n"
              << "  peak thrust " << Fixed(r.max_thrust_n, 4) << " N; switches [days]:";
    for (size_t i = 0; i < r.switch_days.size(); ++i)
      std::cout << " " << Fixed(r.switch_days[i], 5) << " (segment "
                << Scientific(r.switch_segment_days[i] * 86400) << " s)";
    std::cout << "\n";
  }
  if (InterruptRequested()) return kExitInterrupted;
  if (!r.ok()) {  // never a point as a solution
    std::cout << "  no transfer found: " << r.message
              << (r.meshes.empty() || !r.meshes.front().converged
                      ? " (the thesis marks such cases infeasible)"
                      : "")
              << "\n";
    return kExitFailure;
  }
  if (out) {
    out->stream() << DgeoTransferJson(r).dump(1) << "\n";
    out->Commit();
    std::cout << "  wrote " << a.out << " (sailtraj.dgeo_transfer.v1)\n";
  }
  return kExitOk;
}

}  // namespace

void RegisterDgeoCommand(CLI::App& app, int* exit_code) {
  auto* dgeo = app.add_subcommand(
      "dgeo",
      "Displaced geostationary orbits (Heiligers 2012 thesis, Ch. 3): `steady` for the SEP or "
      "hybrid-sail control of an out-of-plane displaced GEO over a mission, `budget` for the "
      "mass budget of Table 3.2. Two-body Earth (GM 398600.4418 km^3/s^2, r_GEO 42164.1696 km), "
      "ideal sail at 1 AU, obliquity 23.5 deg, g0 9.80665 m/s^2.");
  dgeo->require_subcommand(1);

  auto steady = std::make_shared<SteadyArgs>();
  auto* s = dgeo->add_subcommand(
      "steady",
      "March the optimal hybrid steering (Eqs. 3.13-3.29: sail yaw 0, pitch minimising the "
      "SEP acceleration, n.r_s >= 0) over the mission from the northern winter solstice; print "
      "Table 3.1's orbit, the propellant against SEP alone, the peak thrust, the lifetime to a "
      "mass fraction and the largest m0 a thrust limit allows; --out FILE.json "
      "(sailtraj.dgeo_steady.v1) or FILE.csv (the history: tools/plot_dgeo.py draws it).");
  AddSteadyFlags(s, &steady->f, true);
  s->add_option("--mass-fraction", steady->mass_fraction,
                "m_f / m0 at the end of the lifetime (default 0.5)")
      ->type_name("FRACTION");
  s->add_option("--t-max-n", steady->t_max, "SEP thrust limit for the maximum m0 [N] (0.2)")
      ->type_name("N");
  s->add_option("--out", steady->out, "history: FILE.json or FILE.csv")->type_name("FILE");
  s->add_flag("--quiet", steady->quiet, "no progress line on stderr");
  s->callback([steady, exit_code] { *exit_code = RunSteady(*steady); });

  auto budget = std::make_shared<BudgetArgs>();
  budget->f.beta0 = "";
  auto* b = dgeo->add_subcommand(
      "budget",
      "Mass budget of Eqs. 3.31-3.36: m0 from the thrust limit (over the first year, seasonal "
      "switch on), propellant over the lifetime, SEP thruster, arrays or thin films, gimbal, "
      "sail and payload. With no --h-km/--beta0/--lifetime-years it prints Table 3.2's six "
      "columns beside the thesis's values. Exit 1 when a payload comes out negative.");
  AddSteadyFlags(b, &budget->f, false);
  b->add_option("--lifetime-years", budget->lifetime, "mission lifetime L [years] (default 5)")
      ->type_name("YEARS");
  b->add_option("--t-max-n", budget->t_max, "maximum SEP thrust [N] (default 0.2)")->type_name("N");
  b->add_flag("--no-seasonal-switch", budget->no_switch,
              "stay above the equator all year (the thesis's budget switches)");
  b->add_option("--f-other", budget->f_other,
                "other subsystems as a fraction of the dry mass, Eq. 3.36 (default 0)")
      ->type_name("F");
  b->add_option("--eps-old", budget->eps_old, "margin on proven technology (default 1)")
      ->type_name("EPS");
  b->add_option("--eps-new", budget->eps_new, "margin on the sail and thin films (default 1)")
      ->type_name("EPS");
  b->add_option("--json", budget->json_out, "write the column(s) as JSON")->type_name("FILE");
  auto transfer = std::make_shared<TransferArgs>();
  auto* t = dgeo->add_subcommand(
      "transfer",
      "Minimum-propellant SEP transfer from GEO to the displaced GEO (thesis Sec. 4.2, Table "
      "4.1): spherical two-body dynamics, thrust <= T_max as magnitude and direction, t0 = 0, "
      "tf <= --max-days, theta within [0, 4 pi]; the straight-line guess of Sec. 4.2.1, a "
      "minimum-energy solve, then the thrust-limited solve with exact Hessians, refined until "
      "every segment re-propagates to 1e-9, the bang-off-bang switches sit in short segments and "
      "the propellant changes by less than --objective-tolerance between meshes. Exit 1 when "
      "that fails (no file); --out FILE.json (sailtraj.dgeo_transfer.v1).");
  t->add_option("--kind", transfer->kind,
                "geo-to-dgeo (Sec. 4.2, default), north-to-south (Sec. 4.3: the seasonal "
                "transfer, longitude kept), parking-to-dgeo or dgeo-to-parking (Sec. 4.4: the "
                "equatorial parking orbit of radius r_GEO - h)")
      ->type_name("KIND");
  t->add_option("--h-km", transfer->h_km, "displacement of the displaced GEO, > 0 [km] (150)")
      ->type_name("KM");
  t->add_option("--keep-out-km", transfer->keep_out,
                "minimum distance from GEO along the transfer, Eq. 4.23 [km] (default 0)")
      ->type_name("KM");
  t->add_option("--m0-kg", transfer->m0,
                "initial mass [kg] (default: Fig. 3.15b's maximum for beta0 = 0.2, as the thesis)")
      ->type_name("KG");
  t->add_option("--t-max-n", transfer->t_max, "maximum SEP thrust [N] (default 0.2)")
      ->type_name("N");
  t->add_option("--isp-s", transfer->isp, "SEP specific impulse [s] (default 3200)")
      ->type_name("S");
  t->add_option("--max-days", transfer->max_days,
                "upper bound on tf [days] (default: 1 north-to-south, else 10)")
      ->type_name("DAYS");
  t->add_option("--guess-days", transfer->guess_days,
                "tf of the straight-line guess [days] (default 1)")
      ->type_name("DAYS");
  t->add_option("--segments", transfer->segments, "segments of the first mesh (default 40)")
      ->type_name("N");
  t->add_option("--objective-tolerance", transfer->objective_tolerance,
                "relative change of the propellant between two meshes that ends the refinement "
                "(default 1e-7)")
      ->type_name("REL");
  t->add_option("--switch-resolution", transfer->switch_fraction,
                "segments holding a thrust switch are bisected down to this fraction of tf "
                "(default 1e-4)")
      ->type_name("FRACTION");
  t->add_option("--beta0", transfer->beta0,
                "hybrid sail + SEP (Sec. 4.5, Fig. 4.10): the ideal sail's lightness number at "
                "m0, in [0, 1] (default 0: SEP alone); solved by a continuation in beta0 from the "
                "SEP optimum; the file then records its solution for `sailtraj verify`")
      ->type_name("B");
  t->add_option("--sun-elevation-deg", transfer->sun_elevation,
                "hybrid: the Sun line's elevation above the equator, fixed during the transfer "
                "[deg] (default: the thesis's season, 23.5 winter for geo-to-dgeo, 0 for the "
                "parking-orbit kinds)")
      ->type_name("DEG");
  t->add_option("--beta0-step", transfer->beta0_step,
                "hybrid: the continuation's step in beta0 (default 0.01)")
      ->type_name("B");
  t->add_option("--out", transfer->out, "the optimum: FILE.json")->type_name("FILE");
  t->add_flag("--quiet", transfer->quiet, "no progress line on stderr");
  t->callback([transfer, exit_code] { *exit_code = RunTransfer(*transfer); });

  b->callback([budget, b, exit_code] {
    const bool table =
        b->count("--h-km") == 0 && b->count("--beta0") == 0 && b->count("--lifetime-years") == 0;
    BudgetArgs a = *budget;
    if (a.f.beta0.empty()) a.f.beta0 = "0.05";
    *exit_code = RunBudget(a, table);
  });
}

}  // namespace sailtraj::cli
