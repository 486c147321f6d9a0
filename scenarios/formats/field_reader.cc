#include "sailtraj/scenarios/formats/field_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "sailtraj/lib/constants.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

using nlohmann::json;

FieldSpec Num(std::string name, double lo, double hi, std::string unit = "") {
  FieldSpec f;
  f.name = std::move(name);
  f.kind = FieldKind::kNumber;
  f.lo = lo;
  f.hi = hi;
  f.unit = std::move(unit);
  return f;
}
FieldSpec Int(std::string name, int lo, int hi, std::string unit = "") {
  FieldSpec f = Num(std::move(name), lo, hi, std::move(unit));
  f.kind = FieldKind::kInteger;
  return f;
}
FieldSpec Bool(std::string name) {
  FieldSpec f;
  f.name = std::move(name);
  f.kind = FieldKind::kBool;
  return f;
}
FieldSpec Choice(std::string name, std::vector<std::string> choices) {
  FieldSpec f;
  f.name = std::move(name);
  f.kind = FieldKind::kChoice;
  f.choices = std::move(choices);
  return f;
}
FieldSpec Text(std::string name) {
  FieldSpec f;
  f.name = std::move(name);
  f.kind = FieldKind::kText;
  return f;
}
FieldSpec NotInMission(FieldSpec f) {
  f.in_mission = false;
  return f;
}
// A keyword other than the path's last part (one that would name another field too).
FieldSpec WithKeyword(FieldSpec f, std::string keyword) {
  f.keyword = std::move(keyword);
  return f;
}
FieldSpec LoOpen(FieldSpec f) {
  f.lo_open = true;
  return f;
}
FieldSpec HiOpen(FieldSpec f) {
  f.hi_open = true;
  return f;
}

// The other commands' one-number flags and their Python keywords (issue 33): not mission
// fields, each keeping the range its command enforced before.
std::vector<FieldSpec> CommandFields() {
  return {
      NotInMission(Num("dgeo.objective_tolerance", 1e-12, 1e-1)),
      NotInMission(Num("dgeo.switch_resolution", 1e-7, 0.5)),
      // Times and the arrival's offset on the target orbit (sailtraj propagate, collocate,
      // elements, verify, optimize; Python alike): any finite time is a time, so the range
      // only bounds them to +-11,900 years.
      NotInMission(Num("t0", -1e6, 1e6, "TU")),
      NotInMission(Num("tf", -1e6, 1e6, "TU")),
      NotInMission(Num("target_time_offset", -1e6, 1e6, "TU")),
      NotInMission(Num("sc2_time_offset", -1e6, 1e6, "TU")),  // sailtraj.optimize_pair's
      // The vertical Lyapunov family (sailtraj family, sailtraj.family). a0_max, steps, max_step
      // and
      // min_step are > 0 as the command line always had them (0 was the Python default's
      // stand-in: omit the keyword); z0 and the steps are bounded by 10 DU, far beyond it.
      NotInMission(Int("family.steps", 1, 100000)),
      NotInMission(LoOpen(Num("family.a0_max", 0.0, 10.0, "DU/TU^2"))),
      WithKeyword(NotInMission(Num("family.alpha_deg", -90.0, 90.0, "deg")), "family.alpha_deg"),
      NotInMission(LoOpen(Num("family.z0_min", 0.0, 10.0, "DU"))),
      NotInMission(LoOpen(Num("family.z0_max", 0.0, 10.0, "DU"))),
      NotInMission(LoOpen(Num("family.max_step", 0.0, 10.0))),
      NotInMission(LoOpen(Num("family.min_step", 0.0, 10.0))),
      NotInMission(Int("family.member", 0, 100000)),
      WithKeyword(NotInMission(Int("family.samples", kMinOrbitSamples, 100000)), "family.samples"),
      // sailtraj sso's own (its a0, pitch, periods and samples are target_orbit.sso's): 0
      // revolutions = the fewest that fit; arcs per revolution of the shooting.
      WithKeyword(NotInMission(Int("sso.revolutions", 0, 12)), "sso.revolutions"),
      NotInMission(Int("sso.arcs_per_rev", 2, 1000)),
      // The pole-sitter's process (sailtraj pole-sitter; refine: each mesh of the list).
      WithKeyword(NotInMission(Int("pole_sitter.refine", 2, 2000)), "pole_sitter.refine"),
      WithKeyword(NotInMission(Int("pole_sitter.max_iterations", 1, 1000000)),
                  "pole_sitter.max_iterations"),
      NotInMission(Int("pole_sitter.warm_max_iterations", 1, 1000000)),
      NotInMission(Int("pole_sitter.refine_max_iterations", 1, 1000000)),
      NotInMission(Num("pole_sitter.step_time_limit", 1.0, 1e6, "s")),
      NotInMission(Num("pole_sitter.d_step", 1e-5, 0.05, "AU")),
      NotInMission(Num("pole_sitter.warm_barrier", 1e-12, 1.0)),
      NotInMission(Num("pole_sitter.max_infeasibility", 1e-8, 1e8)),
      NotInMission(Num("pole_sitter.warm_max_infeasibility", 1e-8, 1e8)),
      NotInMission(Num("pole_sitter.refine_barrier", 1e-12, 1.0)),
      NotInMission(Num("pole_sitter.direct_max_infeasibility", 1e-8, 1e8)),
      NotInMission(Num("pole_sitter.d_start", 0.002, 0.05, "AU")),
      // The NLP (sailtraj optimize, sailtraj.optimize / optimize_pair): 0 = the continuation
      // only.
      WithKeyword(NotInMission(Int("optimize.max_iterations", 0, 1000000)),
                  "optimize.max_iterations"),
      // How many meshes the NLP's refinement may solve (D134).
      WithKeyword(NotInMission(Int("optimize.max_meshes", 1, 100)), "optimize.max_meshes"),
      // verify's re-propagation tolerance (Python's verify keyword).
      NotInMission(LoOpen(Num("verify.propagation_tolerance", 0.0, 1.0, "DU"))),
      // sailtraj export / Solution.export: the sampling step (100 years at most).
      NotInMission(LoOpen(Num("export.step_days", 0.0, 36525.0, "days"))),
      // sailtraj propagate / sailtraj.propagate: DOP853's tolerances (rtol = atol on the
      // command line), its step budget and the stop events (Python: negative or 0 = off).
      NotInMission(HiOpen(LoOpen(Num("propagate.rtol", 0.0, 1.0)))),
      NotInMission(HiOpen(LoOpen(Num("propagate.atol", 0.0, 1.0)))),
      NotInMission(Int("propagate.max_steps", 1, 2000000000)),
      WithKeyword(NotInMission(Num("propagate.stop_earth_altitude_km", 0.0, 1e6, "km")),
                  "propagate.stop_earth_altitude_km"),
      NotInMission(Num("propagate.stop_moon_altitude_km", 0.0, 1e6, "km")),
      NotInMission(LoOpen(Num("propagate.max_earth_distance", 0.0, 1000.0, "DU"))),
      // sailtraj collocate: the mesh, its refinements and the solver's tolerance.
      WithKeyword(NotInMission(Int("collocate.segments", 1, 100000)), "collocate.segments"),
      WithKeyword(NotInMission(Int("collocate.refine", 0, 100)), "collocate.refine"),
      WithKeyword(NotInMission(HiOpen(LoOpen(Num("collocate.tolerance", 0.0, 1.0)))),
                  "collocate.tolerance"),
      // The LOSL map's extras: the transfer's a0 (default: the orbit's) and DOP853's tolerance.
      NotInMission(Num("losl_map.transfer_a0", 0.0, 10.0, "DU/TU^2")),
      WithKeyword(NotInMission(HiOpen(LoOpen(Num("losl_map.tolerance", 0.0, 1e-3)))),
                  "losl_map.tolerance"),
      // --from-orbit FILE --phase F (propagate, elements): the start's fraction of the period.
      NotInMission(HiOpen(Num("orbit_start.phase", 0.0, 1.0))),
      // sailtraj elements / sailtraj.elements: the time of the state and the Moon's longitude.
      NotInMission(Num("elements.t", -1e6, 1e6, "TU")),
      NotInMission(Num("elements.phi20_deg", -360.0, 360.0, "deg")),
      // sailtraj mass: the budget's loadings, the CubeSat column, the launcher's apogee and
      // count (the upper stage's Isp is isp_s); all > 0 as before, bounded far beyond use.
      NotInMission(LoOpen(Num("mass.sigma_star", 0.0, 1e6, "g/m^2"))),
      NotInMission(LoOpen(Num("mass.sail_loading", 0.0, 1e6, "g/m^2"))),
      NotInMission(LoOpen(Num("mass.cubesat_kg", 0.0, 1e9, "kg"))),
      NotInMission(LoOpen(Num("mass.apogee_km", 0.0, 1e7, "km"))),
      NotInMission(Num("mass.apogee_tolerance_km", 0.0, 1e7, "km")),
      NotInMission(Int("mass.spacecraft_per_launch", 1, 100000)),
      NotInMission(Num("mass.upper_stage_dry_kg", 0.0, 1e9, "kg")),
      // sailtraj ephemeris / sailtraj.ephemeris (issue 36): the first epoch (a UTC date, read by
      // lib/ephemeris.h's ParseIsoEpoch), the span (100 years at most; its end must lie in the
      // ephemeris range, scenarios/analysis/ephemeris_table.h) and the step (a leap year at most).
      WithKeyword(NotInMission(Text("ephemeris.epoch")), "ephemeris.epoch"),
      WithKeyword(NotInMission(LoOpen(Num("ephemeris.days", 0.0, 36525.0, "days"))),
                  "ephemeris.days"),
      WithKeyword(NotInMission(LoOpen(Num("ephemeris.step_hours", 0.0, 8784.0, "h"))),
                  "ephemeris.step_hours"),
      // sailtraj ephemeris-orbit / sailtraj.ephemeris_orbit (issue 36): the SSO's counterpart in
      // the ephemeris model (scenarios/orbits/ephemeris_sso.h): the date searched from, the
      // synodic periods spanned, the patch points per period and the sampling of the output.
      WithKeyword(NotInMission(Text("ephemeris_orbit.epoch")), "ephemeris_orbit.epoch"),
      WithKeyword(NotInMission(Int("ephemeris_orbit.periods", 4, 36)), "ephemeris_orbit.periods"),
      WithKeyword(NotInMission(Int("ephemeris_orbit.patches", 4, 64)), "ephemeris_orbit.patches"),
      WithKeyword(NotInMission(LoOpen(Num("ephemeris_orbit.step_hours", 0.0, 24.0, "h"))),
                  "ephemeris_orbit.step_hours"),
      WithKeyword(NotInMission(Choice("ephemeris_orbit.patch_epochs", {"sun-angle", "time"})),
                  "ephemeris_orbit.patch_epochs"),
      WithKeyword(NotInMission(Choice("ephemeris_orbit.member", {"min-norm", "nearest"})),
                  "ephemeris_orbit.member"),
      // The choices of the commands (D132): each maps to its enum by the library's FromString
      // once the table has checked it. IPOPT's Hessian (optimize, optimize_pair, pole-sitter).
      NotInMission(Choice("hessian", {"exact", "differences", "limited-memory"})),
      NotInMission(Choice("optimize.objective", {"min-time", "min-apogee"})),
      NotInMission(Choice("pole_sitter.refine_start", {"duals", "primal"})),
      NotInMission(Choice("pole_sitter.recertify", {"on", "off"})),
      NotInMission(Choice("export.frame", {"synodic", "eci"})),
      NotInMission(Choice("family.point", {"L1", "L2"})),
      WithKeyword(NotInMission(Choice("family.kind", {"vertical-lyapunov"})), "family.kind"),
      NotInMission(Choice("dgeo.kind",
                          {"geo-to-dgeo", "north-to-south", "parking-to-dgeo", "dgeo-to-parking"})),
      // The north-south pole-sitter transfers (sailtraj pole-sitter-transfer,
      // sailtraj.pole_sitter_transfer; thesis Ch. 7): the window of Eq. 7.7, the weight of
      // Eq. 7.14 and the thrust limit (beta0 and segments are the pole-sitter's fields).
      WithKeyword(NotInMission(Choice("pole_sitter_transfer.window", {"short", "long"})),
                  "pole_sitter_transfer.window"),
      NotInMission(Num("pole_sitter_transfer.weight", 0.0, 100.0)),
      NotInMission(Num("pole_sitter_transfer.min_earth_distance_au", 0.0, 0.009, "AU")),
      WithKeyword(NotInMission(LoOpen(Num("pole_sitter_transfer.t_max_n", 0.0, 1000.0, "N"))),
                  "pole_sitter_transfer.t_max_n"),
      // collocate --linear-solver (in any case, as it always was; the mission's is lower case).
      WithKeyword(NotInMission(Choice("collocate.linear_solver",
                                      {"umfpack", "cholmod", "spqr", "envelope", "dense"})),
                  "collocate.linear_solver"),
  };
}

std::vector<FieldSpec> MakeTable() {
  std::vector<FieldSpec> t = {
      // The sail (and the generated target orbit).
      Num("a0", 0.0, 10.0, "DU/TU^2"),
      Num("target_orbit.sso.a0", 0.0, 10.0, "DU/TU^2"),
      Num("target_orbit.sso.pitch_deg", -90.0, 90.0, "deg"),
      Int("target_orbit.sso.synodic_periods", 1, 12),
      Int("target_orbit.sso.revolutions", 1, 12),
      Int("target_orbit.sso.samples", kMinOrbitSamples, 100000),
      // The departure orbit.
      Num("parking_orbit.perigee_altitude_km", 100.0, 1e6, "km"),
      Num("parking_orbit.inclination_deg", 0.0, 180.0, "deg"),
      Num("parking_orbit.argp_deg", -360.0, 360.0, "deg"),
      // Path constraints (Eqs. 43-45).
      Num("path_constraints.min_earth_altitude_km", 0.0, 1e6, "km"),
      Num("path_constraints.min_moon_altitude_km", 0.0, 1e6, "km"),
      Bool("path_constraints.rate_limit"),
      Num("path_constraints.max_rotation_rate_deg_per_day", 1e-3, 1e6, "deg/day"),
      Num("ballistic_days", 1e-3, 100.0, "days"),
      // The continuation.
      Int("continuation.rate_steps", 0, 1000),
      Int("continuation.geo_steps", 1, 1000),
      Int("continuation.perigee_steps", 1, 1000),
      Int("continuation.heo_steps", 1, 1000),
      Int("continuation.max_step_halvings", 0, 50),
      Int("continuation.fast_step_iterations", 0, 100000),
      Int("continuation.slow_step_iterations", 0, 100000),
      Bool("continuation.secant_predictor"),
      Num("continuation.fold_lengthen_days", 0.0, 30.0, "days"),
      Int("continuation.max_fold_lengthenings", 0, 10000),
      Int("continuation.phi20_candidates", 1, 100),
      Int("continuation.max_segments", 10, 100000),
      Bool("continuation.refine_mesh"),
      // The guess grid; windows_pi is a list, each of its numbers in this range.
      Int("guess_grid.arrival_phases", 1, 100000),
      LoOpen(Num("guess_grid.windows_pi", 0.0, 300.0, "pi TU")),
      // The Gauss-Newton solver.
      Int("solver.max_iterations", 1, 100000),
      Num("solver.constraint_tolerance", 1e-15, 1e-3),
      Int("solver.progress_window", 0, 100000),
      Num("solver.progress_min_reduction", 1.000001, 1e12),
      Int("solver.watchdog_steps", 0, 100),
      Num("solver.watchdog_max_increase", 1.0, 1e12),
      Num("solver.reuse_factorization_ratio", 0.0, 0.99),
      Num("solver.refinement_tolerance", 0.0, 0.99),
      Choice("solver.linear_solver", {"spqr", "envelope", "cholmod", "umfpack", "dense"}),
      Choice("solver.globalization", {"line-search", "dogleg"}),
      Choice("solver.spqr_step", {"semi-normal", "apply-q"}),
      Choice("earth_gm", {"cr3bp", "standard"}),
      // Spacecraft 2.
      Choice("spacecraft2.departure", {"same-heo", "same-state"}),
      Int("spacecraft2.turn_nodes", 3, 10000),
      Int("spacecraft2.departure_steps", 1, 1000),
      // Design arguments, not mission fields: the guess of the grid (its upper end is the
      // mission's grid, set by the caller) or an arrival phase and a window.
      NotInMission(Int("guess", 0, 159)),
      NotInMission(HiOpen(Num("arrival_phase", 0.0, 1.0))),
      NotInMission(Int("window", 0, 3)),
      NotInMission(Bool("stop_after_perigee")),
      // The mass budget's spacecraft mass (its a0 is the sail's, above).
      NotInMission(LoOpen(Num("mass_kg", 0.0, 1e9, "kg"))),
      // The pole-sitter's problem (sailtraj pole-sitter, sailtraj.pole_sitter); d_max above
      // d_min is checked between the fields.
      NotInMission(Num("beta0", 0.0, 1.0)),
      NotInMission(Num("d_max", 1e-4, 0.1, "AU")),
      NotInMission(Num("d_min", 1e-4, 0.1, "AU")),
      NotInMission(Num("isp_s", 1.0, 1e6, "s")),
      NotInMission(Num("m0_kg", 1e-3, 1e9, "kg")),
      NotInMission(Int("segments", 2, 2000)),
      // The LOSL map (sailtraj losl-map, sailtraj.losl_map). Its samples keyword is the SSO's
      // too (target_orbit.sso.samples): the table keys it by its path.
      WithKeyword(NotInMission(Int("losl_map.samples", 1, 1000000)), "losl_map.samples"),
      NotInMission(LoOpen(Num("losl_map.max_days", 0.0, 10000.0, "days"))),
      NotInMission(Int("losl_map.jobs", 1, 1024)),
      NotInMission(LoOpen(Num("losl_map.stop_earth_altitude_km", -kEarthRadiusKm, 1e6, "km"))),
      NotInMission(LoOpen(Num("losl_map.max_earth_distance_du", 0.0, 100.0, "DU"))),
      // The displaced GEO (sailtraj dgeo, sailtraj.dgeo_steady / dgeo_budget); beta0, m0_kg and
      // isp_s are the pole-sitter's fields above. h is a height, positive; the side is a flag.
      NotInMission(LoOpen(Num("dgeo.h_km", 0.0, 10000.0, "km"))),
      NotInMission(LoOpen(Num("dgeo.days", 0.0, 36525.0, "days"))),
      NotInMission(LoOpen(Num("dgeo.dt_days", 0.0, 1.0, "days"))),
      NotInMission(Num("dgeo.start_day", -36525.0, 36525.0, "days")),
      NotInMission(Num("dgeo.keep_out_km", 0.0, 10000.0, "km")),
      NotInMission(Bool("dgeo.seasonal_switch")),
      NotInMission(Bool("dgeo.south")),
      NotInMission(HiOpen(LoOpen(Num("dgeo.mass_fraction", 0.0, 1.0)))),
      NotInMission(LoOpen(Num("dgeo.lifetime_years", 0.0, 100.0, "years"))),
      NotInMission(LoOpen(Num("dgeo.t_max_n", 0.0, 1000.0, "N"))),
      NotInMission(Num("dgeo.f_other", 0.0, 1.0)),
      NotInMission(Num("dgeo.eps_old", 1.0, 10.0)),
      NotInMission(Num("dgeo.eps_new", 1.0, 10.0)),
      NotInMission(Num("dgeo.sun_elevation_deg", -90.0, 90.0, "deg")),
      NotInMission(LoOpen(Num("dgeo.beta0_step", 0.0, 1.0))),
  };
  const std::vector<FieldSpec> commands = CommandFields();
  t.insert(t.end(), commands.begin(), commands.end());
  for (FieldSpec& f : t)
    if (f.keyword.empty()) f.keyword = f.name.substr(f.name.rfind('.') + 1);
  return t;
}

std::string Quoted(const json& value, const std::string& shown) {
  if (!shown.empty()) return shown;
  std::string s = value.dump();
  return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

[[noreturn]] void WrongType(const FieldSpec& f, const char* expected, const json& value,
                            const std::string& shown) {
  throw FieldError(f.name + ": expected " + expected + ", got " + Quoted(value, shown), true);
}

[[noreturn]] void Outside(const FieldSpec& f, const json& value, const std::string& shown) {
  throw FieldError(f.name + ": value " + Quoted(value, shown) + " is outside " + f.AllowedText(),
                   false);
}

bool InRange(const FieldSpec& f, double x) {
  if (!std::isfinite(x)) return false;
  if (f.lo_open ? !(x > f.lo) : !(x >= f.lo)) return false;
  if (f.hi_open ? !(x < f.hi) : !(x <= f.hi)) return false;
  return true;
}

using Setter = std::function<void(Mission&, const json&)>;

const std::map<std::string, Setter, std::less<>>& Setters() {
  static const auto* setters = [] {
    auto* s = new std::map<std::string, Setter, std::less<>>;
    auto& m = *s;
    auto num = [&m](const char* name, auto get) {
      m[name] = [get](Mission& x, const json& v) { *get(x) = v.get<double>(); };
    };
    auto integer = [&m](const char* name, auto get) {
      m[name] = [get](Mission& x, const json& v) { *get(x) = v.get<int>(); };
    };
    auto flag = [&m](const char* name, auto get) {
      m[name] = [get](Mission& x, const json& v) { *get(x) = v.get<bool>(); };
    };
    m["a0"] = [](Mission& x, const json& v) {
      x.a0 = x.sso.a0 = v.get<double>();
      x.a0_given = true;
    };
    m["target_orbit.sso.a0"] = [](Mission& x, const json& v) { x.a0 = x.sso.a0 = v.get<double>(); };
    m["target_orbit.sso.pitch_deg"] = [](Mission& x, const json& v) {
      x.sso.pitch = v.get<double>() * kDegToRad;
    };
    integer("target_orbit.sso.synodic_periods", [](Mission& x) { return &x.sso.synodic_periods; });
    integer("target_orbit.sso.revolutions", [](Mission& x) { return &x.sso.revolutions; });
    integer("target_orbit.sso.samples", [](Mission& x) { return &x.sso.samples; });
    num("parking_orbit.perigee_altitude_km",
        [](Mission& x) { return &x.transfer.perigee_altitude_km; });
    num("parking_orbit.inclination_deg", [](Mission& x) { return &x.transfer.inclination_deg; });
    num("parking_orbit.argp_deg", [](Mission& x) { return &x.transfer.argp_deg; });
    num("path_constraints.min_earth_altitude_km",
        [](Mission& x) { return &x.transfer.min_earth_altitude_km; });
    num("path_constraints.min_moon_altitude_km",
        [](Mission& x) { return &x.transfer.min_moon_altitude_km; });
    flag("path_constraints.rate_limit", [](Mission& x) { return &x.transfer.rate_limit; });
    num("path_constraints.max_rotation_rate_deg_per_day",
        [](Mission& x) { return &x.transfer.max_rotation_rate_deg_per_day; });
    num("ballistic_days", [](Mission& x) { return &x.transfer.ballistic_days; });
    integer("continuation.rate_steps", [](Mission& x) { return &x.transfer.rate_steps; });
    integer("continuation.geo_steps", [](Mission& x) { return &x.transfer.geo_steps; });
    integer("continuation.perigee_steps", [](Mission& x) { return &x.transfer.perigee_steps; });
    integer("continuation.heo_steps", [](Mission& x) { return &x.transfer.heo_steps; });
    integer("continuation.max_step_halvings",
            [](Mission& x) { return &x.transfer.max_step_halvings; });
    integer("continuation.fast_step_iterations",
            [](Mission& x) { return &x.transfer.fast_step_iterations; });
    integer("continuation.slow_step_iterations",
            [](Mission& x) { return &x.transfer.slow_step_iterations; });
    flag("continuation.secant_predictor", [](Mission& x) { return &x.transfer.secant_predictor; });
    num("continuation.fold_lengthen_days",
        [](Mission& x) { return &x.transfer.fold_lengthen_days; });
    integer("continuation.max_fold_lengthenings",
            [](Mission& x) { return &x.transfer.max_fold_lengthenings; });
    integer("continuation.phi20_candidates",
            [](Mission& x) { return &x.transfer.phi20_candidates; });
    integer("continuation.max_segments", [](Mission& x) { return &x.transfer.max_segments; });
    flag("continuation.refine_mesh", [](Mission& x) { return &x.transfer.refine_mesh; });
    integer("guess_grid.arrival_phases", [](Mission& x) { return &x.transfer.arrival_phases; });
    integer("solver.max_iterations", [](Mission& x) { return &x.transfer.solver.max_iterations; });
    num("solver.constraint_tolerance",
        [](Mission& x) { return &x.transfer.solver.constraint_tolerance; });
    integer("solver.progress_window",
            [](Mission& x) { return &x.transfer.solver.progress_window; });
    num("solver.progress_min_reduction",
        [](Mission& x) { return &x.transfer.solver.progress_min_reduction; });
    integer("solver.watchdog_steps", [](Mission& x) { return &x.transfer.solver.watchdog_steps; });
    num("solver.watchdog_max_increase",
        [](Mission& x) { return &x.transfer.solver.watchdog_max_increase; });
    num("solver.reuse_factorization_ratio",
        [](Mission& x) { return &x.transfer.solver.reuse_factorization_ratio; });
    num("solver.refinement_tolerance",
        [](Mission& x) { return &x.transfer.solver.linear_solver_options.refinement_tolerance; });
    m["solver.linear_solver"] = [](Mission& x, const json& v) {
      FromString(v.get<std::string>(), &x.transfer.solver.linear_solver_type);
    };
    m["solver.globalization"] = [](Mission& x, const json& v) {
      FromString(v.get<std::string>(), &x.transfer.solver.globalization);
    };
    m["solver.spqr_step"] = [](Mission& x, const json& v) {
      x.transfer.solver.linear_solver_options.spqr_semi_normal =
          v.get<std::string>() == "semi-normal";
    };
    m["earth_gm"] = [](Mission& x, const json& v) {
      x.earth_gm = v.get<std::string>();
      x.transfer.earth_gm_km3_s2 =
          x.earth_gm == "standard" ? kMuEarthStandardKm3S2 : kMuEarthCr3bpKm3S2;
    };
    m["spacecraft2.departure"] = [](Mission& x, const json& v) {
      x.pair.departure = v.get<std::string>() == "same-state" ? PairDeparture::kSameState
                                                              : PairDeparture::kSameHeo;
    };
    integer("spacecraft2.turn_nodes", [](Mission& x) { return &x.pair.turn_nodes; });
    integer("spacecraft2.departure_steps", [](Mission& x) { return &x.pair.departure_steps; });
    flag("stop_after_perigee", [](Mission& x) { return &x.transfer.stop_after_perigee; });
    return s;
  }();
  return *setters;
}

}  // namespace

std::string ShortestText(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string FieldSpec::AllowedText() const {
  switch (kind) {
    case FieldKind::kBool:
      return "true or false";
    case FieldKind::kChoice: {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      return "one of " + list;
    }
    case FieldKind::kText:
      return "a string";
    default: {
      // An integer's range as integers ("[1, 100000]"), a number's shortest ("[100, 1e+06]").
      auto text = [this](double v) {
        return kind == FieldKind::kInteger ? std::to_string(static_cast<long long>(v))
                                           : ShortestText(v);
      };
      std::string s =
          std::string(lo_open ? "(" : "[") + text(lo) + ", " + text(hi) + (hi_open ? ")" : "]");
      return unit.empty() ? s : s + " " + unit;
    }
  }
}

const std::vector<FieldSpec>& FieldTable() {
  static const std::vector<FieldSpec> table = MakeTable();
  return table;
}

const FieldSpec* FindField(std::string_view name) {
  for (const FieldSpec& f : FieldTable())
    if (f.name == name) return &f;
  return nullptr;
}

const FieldSpec* FindKeyword(std::string_view keyword) {
  std::string k(keyword);
  std::replace(k.begin(), k.end(), '-', '_');
  if (const FieldSpec* f = FindField(k)) return f;
  for (const FieldSpec& f : FieldTable())
    if (f.keyword == k && f.name != "target_orbit.sso.a0") return &f;
  return nullptr;
}

const FieldSpec& Field(std::string_view name) {
  if (const FieldSpec* f = FindField(name)) return *f;
  throw std::logic_error("no field '" + std::string(name) + "' in the field table");
}

json CheckField(const FieldSpec& f, const json& value, const std::string& shown) {
  switch (f.kind) {
    case FieldKind::kNumber: {
      if (!value.is_number()) WrongType(f, "a number", value, shown);
      const double x = value.get<double>();
      if (!InRange(f, x)) Outside(f, value, shown);
      return x;
    }
    case FieldKind::kInteger: {
      if (!value.is_number_integer()) WrongType(f, "an integer", value, shown);
      const double x = value.is_number_unsigned()
                           ? static_cast<double>(value.get<unsigned long long>())
                           : static_cast<double>(value.get<long long>());
      if (!InRange(f, x)) Outside(f, value, shown);
      return value.get<long long>();
    }
    case FieldKind::kBool:
      if (!value.is_boolean()) WrongType(f, "true or false", value, shown);
      return value;
    case FieldKind::kChoice: {
      if (!value.is_string() || std::find(f.choices.begin(), f.choices.end(),
                                          value.get<std::string>()) == f.choices.end())
        throw FieldError(f.name + ": value " + Quoted(value, shown) + " is not " + f.AllowedText(),
                         !value.is_string());
      return value;
    }
    case FieldKind::kText:
      if (!value.is_string()) WrongType(f, "a string", value, shown);
      return value;
  }
  return value;
}

double ReadNumberField(const FieldSpec& f, const json& v, const std::string& shown) {
  return CheckField(f, v, shown).get<double>();
}
int ReadIntegerField(const FieldSpec& f, const json& v, const std::string& shown) {
  return static_cast<int>(CheckField(f, v, shown).get<long long>());
}
bool ReadBoolField(const FieldSpec& f, const json& v, const std::string& shown) {
  return CheckField(f, v, shown).get<bool>();
}
std::string ReadTextField(const FieldSpec& f, const json& v, const std::string& shown) {
  return CheckField(f, v, shown).get<std::string>();
}

json FieldValueFromText(const FieldSpec& f, const std::string& text) {
  if (f.kind == FieldKind::kNumber || f.kind == FieldKind::kInteger) {
    // A number as JSON writes it (also "+5", ".5", "1e3"), read whole; else the text.
    const char* b = text.data();
    const char* e = b + text.size();
    if (b != e && *b == '+') ++b;
    long long i = 0;
    if (auto r = std::from_chars(b, e, i); r.ec == std::errc() && r.ptr == e && b != e) return i;
    double d = 0;
    if (auto r = std::from_chars(b, e, d); r.ec == std::errc() && r.ptr == e && b != e) return d;
    return text;
  }
  if (f.kind == FieldKind::kBool) {
    if (text == "true") return true;
    if (text == "false") return false;
  }
  return text;
}

void CheckMissionFields(const Mission& m) {
  const TransferOptions& t = m.transfer;
  if (t.slow_step_iterations > 0 && t.slow_step_iterations <= t.fast_step_iterations)
    throw FieldError("continuation.slow_step_iterations: value " +
                         std::to_string(t.slow_step_iterations) +
                         " must exceed continuation.fast_step_iterations " +
                         std::to_string(t.fast_step_iterations) + " (or be 0: off)",
                     false);
}

void SetMissionField(Mission* mission, const FieldSpec& f, const json& value,
                     const std::string& shown) {
  const json checked = CheckField(f, value, shown);
  const auto it = Setters().find(f.name);
  if (it == Setters().end())
    throw std::logic_error("field '" + f.name + "' is not a mission's own");
  it->second(*mission, checked);
}

}  // namespace sailtraj
