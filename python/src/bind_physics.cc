// Propagation under a steering law and osculating elements.
#include <numbers>
#include <optional>

#include "bindings.h"
#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/scenarios/analysis/ephemeris_table.h"
#include "sailtraj/scenarios/orbits/ephemeris_sso.h"

namespace sailtraj::python {
namespace {

SailModel ModelFrom(const py::object& a0, double theta_s0, double mu) {
  SailModel m;
  m.a0 = CheckPyField(Field("a0"), a0).get<double>();  // the mission's a0 range and message
  if (!std::isfinite(theta_s0)) throw py::value_error("theta_s0 is not finite");
  m.theta_s0 = theta_s0;
  m.mu = mu;
  return m;
}

std::unique_ptr<SteeringLaw> SteeringFrom(const std::string& steering, const py::object& table) {
  if (steering == "table") {
    if (table.is_none()) throw py::value_error("steering 'table' needs table=(t, u, udot) arrays");
    const auto tup = table.cast<py::tuple>();
    if (tup.size() != 3) throw py::value_error("table: expected (t, u, udot)");
    const std::vector<double> t = ArrayToVector(tup[0].cast<Array>(), "table t");
    const Array u = tup[1].cast<Array>(), ud = tup[2].cast<Array>();
    if (u.ndim() != 2 || u.shape(1) != 3 || static_cast<size_t>(u.shape(0)) != t.size())
      throw py::value_error("table u: expected shape (len(t), 3)");
    if (ud.ndim() != 2 || ud.shape(1) != 3 || static_cast<size_t>(ud.shape(0)) != t.size())
      throw py::value_error("table udot: expected shape (len(t), 3)");
    std::vector<Vec3d> uu(t.size()), uud(t.size());
    for (size_t i = 0; i < t.size(); ++i)
      for (int j = 0; j < 3; ++j) uu[i](j) = u.at(i, j), uud[i](j) = ud.at(i, j);
    return std::make_unique<TabulatedSteering>(t, uu, uud);
  }
  return ParseSteeringLaw(steering);  // ValueError (std::invalid_argument) on a bad text
}

// A stop event's value checked against its field of the table; nullopt when it is off: a
// number below `off_below` (negative altitudes), or equal to it when `off_at` (a distance 0).
std::optional<double> StopValue(const char* field, const py::object& value, double off_below,
                                bool off_at) {
  const nlohmann::json j = JsonOf(value);
  if (j.is_number() && !PyBool_Check(value.ptr())) {
    const double x = j.get<double>();
    if (x < off_below || (off_at && x == off_below)) return std::nullopt;
  }
  return CheckPyField(Field(field), value).get<double>();
}

py::dict Propagate(const Array& state, const py::object& t0_arg, const py::object& tf_arg,
                   const py::object& a0, double theta_s0, const std::string& steering,
                   const py::object& table, const py::object& stop_earth_altitude_km,
                   const py::object& stop_moon_altitude_km, const py::object& max_earth_distance,
                   const py::object& rtol, const py::object& atol) {
  const State6d x0 = StateFromArray(state, "state");
  // The field table's ranges and messages (scenarios/formats/field_reader.h), as the CLI's.
  const double t0 = CheckPyField(Field("t0"), t0_arg).get<double>();
  const double tf = CheckPyField(Field("tf"), tf_arg).get<double>();
  const SailModel model = ModelFrom(a0, theta_s0, kMuEarthMoon);
  const std::unique_ptr<SteeringLaw> law = SteeringFrom(steering, table);
  std::vector<StopEvent> events;
  if (const auto v =
          StopValue("propagate.stop_earth_altitude_km", stop_earth_altitude_km, 0.0, false))
    events.push_back({StopEventKind::kEarthAltitudeBelow, *v});
  if (const auto v =
          StopValue("propagate.stop_moon_altitude_km", stop_moon_altitude_km, 0.0, false))
    events.push_back({StopEventKind::kMoonAltitudeBelow, *v});
  if (const auto v = StopValue("propagate.max_earth_distance", max_earth_distance, 0.0, true))
    events.push_back({StopEventKind::kEarthDistanceAbove, *v});
  PropagatorOptions po;
  po.rtol = CheckPyField(Field("propagate.rtol"), rtol).get<double>();
  po.atol = CheckPyField(Field("propagate.atol"), atol).get<double>();
  if (const std::string e = po.Validate(); !e.empty()) throw py::value_error(e);
  SailTrajectory r;
  {
    py::gil_scoped_release release;
    r = PropagateSail(model, *law, t0, x0, tf, events, po);
  }
  py::dict d;
  d["t"] = VectorToArray(r.t);
  d["x"] = RowsToArray(r.x, 6);
  d["n_syn"] = RowsToArray(r.n_syn, 3);
  d["status"] = ToString(r.status);
  d["stop"] = r.StopDescription();
  d["accepted_steps"] = r.accepted_steps;
  return d;
}

py::dict Elements(const Array& state, const py::object& t_arg, const py::object& phi20_arg,
                  bool standard_gm) {
  const State6d x = StateFromArray(state, "state");
  const double t = CheckPyField(Field("elements.t"), t_arg).get<double>();
  const double phi20_deg = CheckPyField(Field("elements.phi20_deg"), phi20_arg).get<double>();
  const CartesianKm eci = SynodicToEci(kMuEarthMoon, t, phi20_deg * kDegToRad, x);
  const double gm = standard_gm ? kMuEarthStandardKm3S2 : kMuEarthCr3bpKm3S2;
  py::dict d = ElementsDict(CartesianToElements(eci, gm));
  d["r_eci_km"] = VectorToArray({eci.r_km(0), eci.r_km(1), eci.r_km(2)});
  d["v_eci_km_s"] = VectorToArray({eci.v_kms(0), eci.v_kms(1), eci.v_kms(2)});
  d["mu_km3_s2"] = gm;
  return d;
}

// The geocentric Sun and Moon over a span (sailtraj ephemeris): the same checks and messages.
py::dict Ephemeris(const py::object& epoch_arg, const py::object& days_arg,
                   const py::object& step_arg) {
  const std::string epoch = CheckPyField(Field("ephemeris.epoch"), epoch_arg).get<std::string>();
  const double days = CheckPyField(Field("ephemeris.days"), days_arg).get<double>();
  const double step = CheckPyField(Field("ephemeris.step_hours"), step_arg).get<double>();
  std::vector<EphemerisRow> rows;
  try {
    rows = TabulateEphemeris(epoch, days, step);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  std::vector<double> tt(rows.size()), em(rows.size()), au(rows.size());
  std::vector<Vec3d> sr(rows.size()), sv(rows.size()), mr(rows.size()), mv(rows.size());
  py::list utc;
  for (size_t i = 0; i < rows.size(); ++i) {
    const SunMoonState& s = rows[i].state;
    tt[i] = rows[i].tt.Days();
    sr[i] = s.sun_r_km, sv[i] = s.sun_v_kms, mr[i] = s.moon_r_km, mv[i] = s.moon_v_kms;
    em[i] = s.moon_r_km.norm();
    au[i] = s.sun_r_km.norm() / kAuKm;
    utc.append(rows[i].utc);
  }
  py::dict d;
  d["utc"] = utc;
  d["tt_jd"] = VectorToArray(tt);
  d["sun_r_km"] = RowsToArray(sr, 3);
  d["sun_v_km_s"] = RowsToArray(sv, 3);
  d["moon_r_km"] = RowsToArray(mr, 3);
  d["moon_v_km_s"] = RowsToArray(mv, 3);
  d["earth_moon_km"] = VectorToArray(em);
  d["sun_distance_au"] = VectorToArray(au);
  return d;
}

// The SSO's counterpart in the ephemeris model (sailtraj ephemeris-orbit): the same checks.
py::dict EphemerisOrbit(const OrbitTable& orbit, const py::object& epoch_arg,
                        const py::object& periods_arg, const py::object& patches_arg,
                        const py::object& step_arg, const py::object& epochs_arg,
                        const py::object& member_arg) {
  EphemerisSsoOptions o;
  o.epoch = CheckPyField(Field("ephemeris_orbit.epoch"), epoch_arg).get<std::string>();
  o.periods = CheckPyField(Field("ephemeris_orbit.periods"), periods_arg).get<int>();
  o.patches = CheckPyField(Field("ephemeris_orbit.patches"), patches_arg).get<int>();
  o.step_hours = CheckPyField(Field("ephemeris_orbit.step_hours"), step_arg).get<double>();
  o.patches_at_cr3bp_times =
      CheckPyField(Field("ephemeris_orbit.patch_epochs"), epochs_arg).get<std::string>() == "time";
  o.nearest_member =
      CheckPyField(Field("ephemeris_orbit.member"), member_arg).get<std::string>() == "nearest";
  EphemerisSsoResult r;
  try {
    py::gil_scoped_release release;
    r = BuildEphemerisSso(orbit, o);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  const size_t n = r.samples.size();
  std::vector<double> t(n), patch(n), adv(n), ct(n), dev(n), em(n), md(n), el(n), ml(n);
  std::vector<State6d> x(n), rho(n);
  std::vector<Vec3d> cr(n), nsyn(n);
  std::vector<double> noff(n), slat(n);
  for (size_t i = 0; i < n; ++i) {
    const EphemerisSsoSample& q = r.samples[i];
    t[i] = q.t_s, patch[i] = q.patch, x[i] = q.x, rho[i] = q.rho;
    adv[i] = q.sun_advance * 180.0 / std::numbers::pi, ct[i] = q.cr3bp_t;
    cr[i] = q.cr3bp.head<3>(), dev[i] = q.deviation_km, em[i] = q.earth_moon_km;
    md[i] = q.moon_distance_km, el[i] = q.earth_lit, ml[i] = q.moon_lit;
    nsyn[i] = q.normal_syn, noff[i] = q.normal_offset * 180.0 / std::numbers::pi;
    slat[i] = q.sun_latitude * 180.0 / std::numbers::pi;
  }
  std::vector<double> pmax, prms;
  for (const EphemerisSsoPeriodStats& p : r.per_period)
    pmax.push_back(p.max_deviation_km), prms.push_back(p.rms_deviation_km);
  py::dict d;
  d["converged"] = r.ok();
  d["message"] = r.message;
  d["epoch_utc"] = r.epoch_utc;
  d["epoch_tt_jd"] = r.epoch.Days();
  d["search_days"] = r.search_days;
  d["cone_deg"] = r.cone * 180.0 / std::numbers::pi;
  d["clock_deg"] = r.clock * 180.0 / std::numbers::pi;
  d["iterations"] = r.solve.num_iterations;
  d["projection_iterations"] = r.projection_iterations;
  d["distance_solved"] = r.distance_solved;
  d["distance"] = r.distance;
  d["patch_t_s"] = VectorToArray(r.patch_t_s);
  d["patches_km_s"] = RowsToArray(r.patches, 6);
  d["initial_patches_km_s"] = RowsToArray(r.initial_patches, 6);
  d["max_position_defect_km"] = r.max_position_defect_km;
  d["max_velocity_defect_km_s"] = r.max_velocity_defect_kms;
  d["t_s"] = VectorToArray(t);
  d["patch"] = VectorToArray(patch);
  d["x_km_s"] = RowsToArray(x, 6);
  d["synodic"] = RowsToArray(rho, 6);
  d["sun_advance_deg"] = VectorToArray(adv);
  d["cr3bp_t"] = VectorToArray(ct);
  d["cr3bp_r"] = RowsToArray(cr, 3);
  d["deviation_km"] = VectorToArray(dev);
  d["earth_moon_km"] = VectorToArray(em);
  d["moon_distance_km"] = VectorToArray(md);
  d["earth_lit"] = VectorToArray(el);
  d["moon_lit"] = VectorToArray(ml);
  d["normal_syn"] = RowsToArray(nsyn, 3);
  d["normal_offset_deg"] = VectorToArray(noff);
  d["sun_latitude_deg"] = VectorToArray(slat);
  d["period_max_deviation_km"] = VectorToArray(pmax);
  d["period_rms_deviation_km"] = VectorToArray(prms);
  d["earth_shadow_hours"] = r.earth_shadow_hours;
  d["moon_shadow_hours"] = r.moon_shadow_hours;
  return d;
}

}  // namespace

void BindPhysics(py::module_& m) {
  using namespace py::literals;
  m.def("propagate", &Propagate,
        "Propagates a synodic state [DU, DU/TU] from t0 to tf [TU] (tf < t0: backward) with\n"
        "DOP853 under a steering law: 'off', 'losl', 'cone-clock:ALPHA_DEG,DELTA_DEG' or\n"
        "'table' (table=(t, u_ssf (n,3), udot (n,3)), Eq. 31). Optional stop events: Earth\n"
        "or Moon altitude below a value [km] (negative = off), Earth distance above a value\n"
        "[DU] (0 = off). a0 [DU/TU^2], theta_s0 [rad] (default pi, as every sailtraj command\n"
        "and the SSO). Returns a dict with t (n,), x (n,6),\n"
        "n_syn (n,3) the sail normal in the synodic frame, status and stop (a sentence).",
        "state"_a, "t0"_a, "tf"_a, py::kw_only(), "a0"_a = kDefaultA0,
        "theta_s0"_a = std::numbers::pi, "steering"_a = "losl", "table"_a = py::none(),
        "stop_earth_altitude_km"_a = -1.0, "stop_moon_altitude_km"_a = -1.0,
        "max_earth_distance"_a = 0.0, "rtol"_a = 1e-12, "atol"_a = 1e-12);
  m.def("elements", &Elements,
        "Osculating Earth-centred Keplerian elements (ECI, Earth-equatorial) of a synodic\n"
        "state at time t [TU], with the Moon at ecliptic longitude phi20_deg at t = 0 (Eq. 16).\n"
        "standard_gm=True uses 398,600.4418 km^3/s^2; the default is the CR3BP-consistent GM.\n"
        "Angles in degrees, distances in km.",
        "state"_a, py::kw_only(), "t"_a = 0.0, "phi20_deg"_a = 0.0, "standard_gm"_a = false);
  m.def("ephemeris", &Ephemeris,
        "The geocentric Sun and Moon from ERFA (eraEpv00, eraMoon98; docs/ephemeris.md) every\n"
        "step_hours [h] from epoch (a UTC date 'YYYY-MM-DDThh:mm:ss[.fff]', read as UTC and\n"
        "converted to TT) for `days` [days], as `sailtraj ephemeris` prints them. GCRS axes,\n"
        "km and km/s. Returns a dict: utc (list of str), tt_jd (n,), sun_r_km, sun_v_km_s,\n"
        "moon_r_km, moon_v_km_s (n,3), earth_moon_km (n,), sun_distance_au (n,). ValueError\n"
        "naming the field for a malformed date, an epoch outside 1960-2100, days <= 0 or\n"
        "step_hours <= 0.",
        "epoch"_a, py::kw_only(), "days"_a = 1.0, "step_hours"_a = 6.0);
  m.def(
      "ephemeris_orbit", &EphemerisOrbit,
      "The target orbit's counterpart in the Sun-Earth-Moon ephemeris model, as `sailtraj\n"
      "ephemeris-orbit` (docs/ephemeris.md): the Sun-locked CR3BP orbit continued by multiple\n"
      "shooting over `periods` synodic periods from the first date on or after `epoch` (UTC)\n"
      "whose true synodic Sun angle is the orbit's theta_s0, `patches` patch points per\n"
      "period (patch_epochs 'sun-angle': at equal steps of the true Sun angle; 'time': of the\n"
      "CR3BP's time), the same cone/clock in the true Sun-sail frame; member 'min-norm' where\n"
      "the minimum-norm Gauss-Newton steps end, 'nearest' the solution nearest to the CR3BP\n"
      "patch points (distance, scaled). Returns a dict: converged,\n"
      "epoch_utc, the patch points (patch_t_s [s since the epoch], patches_km_s (m,6) GCRS),\n"
      "the defects re-propagated [km, km/s], and every step_hours [h] the samples t_s, patch\n"
      "(index or -1), x_km_s (n,6) GCRS, synodic (n,6) [Earth-Moon distance of the date, /TU],\n"
      "cr3bp_r (n,3) the CR3BP orbit at the same Sun angle [DU], deviation_km, moon_distance_km,\n"
      "earth_lit, moon_lit, normal_syn (n,3) the sail normal in the frame of the date,\n"
      "normal_offset_deg from the CR3BP orbit's normal, sun_latitude_deg; per period the max\n"
      "and rms deviation [km]. ValueError naming the\n"
      "field for a malformed or out-of-range epoch or an option out of range.",
      "orbit"_a, py::kw_only(), "epoch"_a = "2027-03-01T00:00:00", "periods"_a = 4, "patches"_a = 8,
      "step_hours"_a = 1.0, "patch_epochs"_a = "sun-angle", "member"_a = "min-norm");
}

}  // namespace sailtraj::python
