// The design process: solutions, design_transfer / design_pair, verify, the LOSL map and the
// mass budget. Long calls release the GIL; Ctrl-C and a progress callback can stop them.
#include <cmath>
#include <map>
#include <mutex>
#include <sstream>

#include "bindings.h"
#include "sailtraj/lib/constants.h"
#include "sailtraj/mesh/solution_export.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/analysis/losl_map.h"
#include "sailtraj/scenarios/analysis/mass_budget.h"
#include "sailtraj/scenarios/formats/design_record.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"
#include "sailtraj/scenarios/transfer/verify.h"

namespace sailtraj::python {
namespace {

py::dict PhaseDict(const PhaseValues& p) {
  py::dict d;
  d["name"] = p.name;
  d["control"] = ToString(p.control);
  d["sail_on"] = p.sail_on();
  // Copies of the solution's values: read-only, so that a write is not silently lost.
  d["t"] = ReadOnly(VectorToArray(p.t));
  d["x"] = ReadOnly(RowsToArray(p.x, 6));
  d["u"] = ReadOnly(RowsToArray(p.u, 3));
  d["udot"] = ReadOnly(RowsToArray(p.udot, 3));
  return d;
}

// Solution.export: the rows of SampleSolution (docs/solution-format.md, "Export") as arrays.
py::dict ExportPy(const Solution& s, const py::object& frame, const py::object& step_days) {
  ExportOptions o;
  // The field table's choices, range and messages (scenarios/formats/field_reader.h), as the
  // CLI's.
  FromString(CheckPyField(Field("export.frame"), frame).get<std::string>(), &o.frame);
  if (!step_days.is_none())
    o.step_tu = DaysToTu(CheckPyField(Field("export.step_days"), step_days).get<double>());
  std::vector<ExportRow> rows;
  try {
    rows = SampleSolution(s, o);
  } catch (const std::invalid_argument& e) {
    throw py::value_error(std::string(step_days.is_none() ? "solution: " : "step_days: ") +
                          e.what());
  }
  const size_t n = rows.size();
  std::vector<double> t(n), t_days(n), from_departure(n), re(n), rm(n), cone(n), clock(n);
  std::vector<Vec3d> r(n), v(n), normal(n);
  std::vector<State6d> x(n);
  py::array_t<int> phase(static_cast<py::ssize_t>(n));
  py::array_t<bool> sail_on(static_cast<py::ssize_t>(n));
  auto ph = phase.mutable_unchecked<1>();
  auto on = sail_on.mutable_unchecked<1>();
  for (size_t k = 0; k < n; ++k) {
    const ExportRow& w = rows[k];
    t[k] = w.t;
    t_days[k] = TuToDays(w.t);
    from_departure[k] = TuToDays(w.t - rows.front().t);
    re[k] = w.earth_altitude_km;
    rm[k] = w.moon_altitude_km;
    cone[k] = w.cone_deg;
    clock[k] = w.clock_deg;
    r[k] = w.r_km;
    v[k] = w.v_kms;
    normal[k] = w.normal;
    x[k] = w.x_syn;
    ph(k) = w.phase;
    on(k) = w.sail_on;
  }
  py::dict d;
  d["frame"] = ToString(o.frame);
  d["t"] = VectorToArray(t);
  d["t_days"] = VectorToArray(t_days);
  d["days_from_departure"] = VectorToArray(from_departure);  // 0 at the first row
  d["phase"] = phase;
  d["sail_on"] = sail_on;
  d["r_km"] = RowsToArray(r, 3);
  d["v_kms"] = RowsToArray(v, 3);
  d["x_syn"] = RowsToArray(x, 6);
  d["earth_altitude_km"] = VectorToArray(re);
  d["moon_altitude_km"] = VectorToArray(rm);
  d["cone_deg"] = VectorToArray(cone);
  d["clock_deg"] = VectorToArray(clock);
  d["normal"] = RowsToArray(normal, 3);
  return d;
}

py::dict StepDict(const TransferStepRecord& s);
py::list StepList(const std::vector<TransferStepRecord>& steps) {
  py::list l;
  for (const auto& s : steps) l.append(StepDict(s));
  return l;
}

py::dict StepDict(const TransferStepRecord& s) {
  py::dict d;
  d["stage"] = ToString(s.stage);
  d["step"] = s.step;
  d["target"] = s.target;
  d["converged"] = s.converged;
  d["termination"] = s.termination_text();
  d["iterations"] = s.iterations;
  d["max_constraint"] = s.max_constraint;
  d["segments"] = s.segments;
  d["wall_s"] = s.wall_s;
  d["jacobian_s"] = s.jacobian_s;
  d["factorization_s"] = s.factorization_s;
  d["solve_s"] = s.solve_s;
  d["line_search_s"] = s.line_search_s;
  return d;
}

// The mission's options (the paper's when none) with the keyword arguments applied: each
// keyword names a field of the one table (field_reader.h) and is checked there
// (docs/design-process.md names every one).
Mission MissionWithKeywords(Kwargs& k, const Mission* mission) {
  Mission m = mission ? *mission : Mission();
  for (const char* key : {"rate_limit",
                          "max_rotation_rate_deg_per_day",
                          "min_earth_altitude_km",
                          "min_moon_altitude_km",
                          "rate_steps",
                          "geo_steps",
                          "perigee_steps",
                          "heo_steps",
                          "perigee_altitude_km",
                          "inclination_deg",
                          "argp_deg",
                          "ballistic_days",
                          "refine_mesh",
                          "max_segments",
                          "stop_after_perigee",
                          "max_step_halvings",
                          "max_iterations",
                          "progress_window",
                          "progress_min_reduction",
                          "watchdog_steps",
                          "watchdog_max_increase",
                          "reuse_factorization_ratio",
                          "refinement_tolerance",
                          "fast_step_iterations",
                          "slow_step_iterations",
                          "secant_predictor",
                          "fold_lengthen_days",
                          "max_fold_lengthenings",
                          "globalization",
                          "linear_solver",
                          "spqr_step"})
    k.Field(key, &m);
  try {
    CheckMissionFields(m);
  } catch (const FieldError& e) {
    throw py::value_error(e.what());
  }
  return m;
}

// Guess K of the options' grid or (arrival_phase, window), each checked by the field table
// with the grid's own ranges.
std::pair<double, int> GuessOf(const TransferOptions& o, const py::object& guess,
                               const py::object& phase, const py::object& window) {
  if (!guess.is_none()) {
    if (!phase.is_none() || !window.is_none())
      throw py::value_error("give either guess or arrival_phase and window, not both");
    FieldSpec g = Field("guess");
    g.hi = o.NumGuesses() - 1;
    return o.Guess(CheckPyField(g, guess).get<int>());
  }
  if (phase.is_none() || window.is_none())
    throw py::value_error("give guess, or arrival_phase and window");
  const double p = CheckPyField(Field("arrival_phase"), phase).get<double>();
  FieldSpec wf = Field("window");
  wf.hi = static_cast<double>(o.windows_tu.size()) - 1;
  const int w = CheckPyField(wf, window).get<int>();
  return {p, w};
}

// Runs `run` without the GIL; the options' solver polls Ctrl-C and the progress callback.
template <typename Result, typename Run>
Result RunInterruptibly(TransferOptions* o, const py::object& progress, Run run,
                        bool* stopped_by_callback) {
  InterruptibleCall call;
  o->solver.should_abort = [&call] { return call.ShouldAbort(); };
  const TransferProgress report = [&call, &progress](const TransferStepRecord& s) {
    py::gil_scoped_acquire gil;
    call.Report(progress, StepDict(s));
  };
  Result r;
  {
    py::gil_scoped_release release;
    r = run(report);
  }
  o->solver.should_abort = nullptr;
  call.Rethrow();
  *stopped_by_callback = call.stopped_by_callback();
  return r;
}

// The target-orbit part of a design block for the orbit a caller handed over: the mission's
// own (its file or its SSO parameters, to the bit) when it is that orbit, else the table
// itself. Whether it is the mission's SSO is measured once per SSO setting and process
// (generating it takes about 0.6 s, a design several seconds).
TargetOrbitRecord TargetOrbitRecordFor(const OrbitTable& target, bool given, const Mission& used) {
  const TargetOrbitRecord own = TargetOrbitRecordOf("", used, &target);
  if (!given) return own;
  if (!own.file.empty()) {
    try {
      if (OrbitFingerprint(ReadOrbitFile(own.file)) == own.fingerprint) return own;
    } catch (const std::exception&) {
    }
    return EmbeddedTargetOrbit(target);
  }
  const SsoOptions& o = *own.sso;
  const bool alike = target.model.a0 == o.a0 && target.model.theta_s0 == o.theta_s0 &&
                     target.revolutions == o.revolutions &&
                     static_cast<int>(target.t.size()) == o.samples + 1;
  if (!alike) return EmbeddedTargetOrbit(target);
  static std::mutex mu;
  static std::map<std::string, std::string> fingerprints;  // SSO parameters -> fingerprint
  std::ostringstream key;
  key.precision(17);
  key << o.a0 << " " << o.pitch << " " << o.synodic_periods << " " << o.revolutions << " "
      << o.theta_s0 << " " << o.samples << " " << o.shooting.arcs_per_revolution;
  std::string fingerprint;
  {
    std::lock_guard<std::mutex> lock(mu);
    if (const auto it = fingerprints.find(key.str()); it != fingerprints.end())
      fingerprint = it->second;
  }
  if (fingerprint.empty()) {
    const SsoResult r = GenerateSso(o);
    fingerprint = r.ok() ? OrbitFingerprint(r.table) : "-";
    std::lock_guard<std::mutex> lock(mu);
    fingerprints[key.str()] = fingerprint;
  }
  return fingerprint == own.fingerprint ? own : EmbeddedTargetOrbit(target);
}

// Each stage's solution carries its design block, as the batch's files do, with what verify
// needs to have the target orbit again (TargetOrbitRecordFor): that stage's departure and
// transfer time; partial only on the stage where the design stopped short of its last.
void AttachDesignRecords(TransferResult* r, const Mission& used, int guess,
                         const TargetOrbitRecord& target) {
  for (auto [sol, stage] :
       {std::pair{&r->geo, "geo"}, std::pair{&r->perigee, "perigee"}, std::pair{&r->heo, "heo"}})
    if (*sol) {
      DesignRecord d = MakeTransferRecord(*r, used, stage, guess, "", &**sol);
      d.target_orbit = target;
      (*sol)->design = DesignRecordToJson(d);
    }
  // The converged step of a design stopped by the caller: its stage, always partial.
  if (r->partial) {
    DesignRecord rec =
        MakeTransferRecord(*r, used, ToString(r->partial_stage), guess, "", &*r->partial);
    rec.target_orbit = target;
    rec.partial = true;
    r->partial->design = DesignRecordToJson(rec);
  }
}

py::dict TransferDict(TransferResult r, bool stopped) {
  py::dict d;
  // The last converged stage: a stopped design's partial step's stage (rate, ...) when it has one.
  d["stage"] = r.partial ? ToString(r.partial_stage) : ToString(r.stage);
  d["reason"] = r.message;
  d["completed"] = r.stage == TransferStage::kHeo || (r.message == "completed");
  d["stopped_by_callback"] = stopped;
  d["arrival_phase"] = r.arrival_phase;
  d["window"] = r.window;
  d["transfer_days"] = r.transfer_days;
  d["apogee_altitude_km"] = r.apogee_altitude_km;
  d["departure"] = ElementsDict(r.departure);
  d["steps"] = StepList(r.steps);
  d["wall_s"] = r.wall_s;
  d["geo"] = r.geo ? py::cast(*r.geo) : py::none();
  d["perigee"] = r.perigee ? py::cast(*r.perigee) : py::none();
  d["heo"] = r.heo ? py::cast(*r.heo) : py::none();
  d["solution"] = r.last() ? py::cast(*r.last()) : py::none();
  // The design stopped short of its end and `solution` is its last converged work.
  d["partial"] = !r.ok() && r.last() != nullptr;
  return d;
}

py::dict DesignTransferPy(const py::object& sso_arg, const py::object& mission_arg,
                          const py::object& guess, const py::object& arrival_phase,
                          const py::object& window, const py::object& progress,
                          const py::kwargs& kwargs) {
  std::optional<Mission> storage;
  const Mission* mission = MissionOf(mission_arg, &storage);
  Kwargs k(kwargs, "design_transfer");
  Mission used = MissionWithKeywords(k, mission);
  TransferOptions o = used.transfer;
  k.RejectUnknown();
  if (std::string e; !o.Validate(&e)) throw py::value_error("design_transfer: " + e);
  const auto [phase, w] = GuessOf(o, guess, arrival_phase, window);
  const OrbitTable sso = TargetOf(sso_arg, mission);
  bool stopped = false;
  TransferResult r = RunInterruptibly<TransferResult>(
      &o, progress,
      [&, phase = phase, w = w](const TransferProgress& report) {
        return DesignTransfer(sso, phase, w, o, report);
      },
      &stopped);
  used.transfer = o;
  used.transfer.solver.should_abort = nullptr;
  const TargetOrbitRecord target = [&] {
    py::gil_scoped_release release;
    return TargetOrbitRecordFor(sso, !sso_arg.is_none(), used);
  }();
  AttachDesignRecords(&r, used, guess.is_none() ? -1 : guess.cast<int>(), target);
  return TransferDict(std::move(r), stopped);
}

py::dict DesignPairPy(const py::object& sso_arg, const Solution& sc1, const py::object& mission_arg,
                      const py::object& departure, const py::object& progress,
                      const py::kwargs& kwargs) {
  std::optional<Mission> storage;
  const Mission* mission = MissionOf(mission_arg, &storage);
  Kwargs k(kwargs, "design_pair");
  Mission used = MissionWithKeywords(k, mission);
  k.Field("turn_nodes", &used);
  k.Field("departure_steps", &used);
  k.RejectUnknown();
  // "" (the default): the mission's choice.
  if (!(py::isinstance<py::str>(departure) && departure.cast<std::string>().empty()))
    SetMissionFieldPy(&used, Field("spacecraft2.departure"), departure);
  PairOptions po = used.PairOptionsOf();
  if (std::string e; !po.transfer.Validate(&e)) throw py::value_error("design_pair: " + e);
  ValidateSolution(sc1, "sc1");
  const OrbitTable sso = TargetOf(sso_arg, mission);
  bool stopped = false;
  PairResult r = RunInterruptibly<PairResult>(
      &po.transfer, progress,
      [&](const TransferProgress& report) { return DesignPair(sso, sc1, po, report); }, &stopped);
  if (r.ok()) {
    // The design block of spacecraft 2: half a period after spacecraft 1 on the same orbit.
    Mission used = mission ? *mission : Mission();
    used.transfer = po.transfer;
    used.transfer.solver.should_abort = nullptr;
    used.pair = po;
    used.pair.transfer = used.transfer;
    std::optional<DesignRecord> sc1_record;
    try {
      sc1_record = DesignRecordOf(sc1);
    } catch (const std::exception&) {
    }
    DesignRecord d =
        MakePairRecord(r, used, "", 0.5 * sso.period, "", sc1_record ? &*sc1_record : nullptr);
    {
      py::gil_scoped_release release;
      d.target_orbit = TargetOrbitRecordFor(sso, !sso_arg.is_none(), used);
    }
    r.solution.design = DesignRecordToJson(d);
  }
  py::dict d;
  d["converged"] = r.ok();
  d["reason"] = r.message;
  d["stopped_by_callback"] = stopped;
  d["transfer_days"] = r.transfer_days;
  d["sc1_departure"] = ElementsDict(r.sc1_departure);
  d["sc2_departure"] = ElementsDict(r.sc2_departure);
  d["steps"] = StepList(r.steps);
  d["wall_s"] = r.wall_s;
  d["solution"] = r.ok() || r.partial ? py::cast(r.solution) : py::none();
  d["partial"] = r.partial;  // stopped by the caller: solution is its last converged step's
  d["target_time_offset"] = 0.5 * sso.period;
  return d;
}

// verify(solution, target=None, *, mission=None, **options): the solution's design block
// gives the defaults (its target orbit, mission, HEO checks and target-time offset), as for
// `sailtraj verify FILE`; target, mission and the keywords override them.
py::dict VerifyPy(const Solution& s, const py::object& target_arg, const py::object& mission_arg,
                  const py::kwargs& kwargs) {
  std::optional<DesignRecord> rec;
  try {
    rec = DesignRecordOf(s);
  } catch (const std::exception& e) {
    throw py::value_error(std::string("verify: solution: ") + e.what());
  }
  OrbitTable target;
  if (!target_arg.is_none()) {
    target = target_arg.cast<OrbitTable>();
  } else if (!rec) {
    throw py::value_error(
        "verify: the solution has no design block: give the target orbit (target=)");
  } else {
    try {
      py::gil_scoped_release release;
      target = RecordedTargetOrbit(*rec);
    } catch (const DesignRecordIncomplete& e) {
      throw py::value_error(std::string("verify: ") + e.what() +
                            "; give the target orbit (target=)");
    }
  }
  std::optional<Mission> storage;
  const Mission* mission = MissionOf(mission_arg, &storage);
  VerifyOptions o;
  try {
    o = VerifyOptionsFor(rec ? &*rec : nullptr, mission);
  } catch (const DesignRecordIncomplete& e) {
    throw py::value_error(std::string("verify: ") + e.what() + "; give mission=");
  }
  Kwargs k(kwargs, "verify");
  // The field table's ranges and messages (scenarios/formats/field_reader.h): the mission's
  // fields of the same name, the arrival's offset as `sailtraj verify --target-offset`.
  auto number = [&k](const char* keyword, const char* field, double* value) {
    if (const auto v = k.Checked(keyword, Field(field))) *value = v->get<double>();
  };
  auto flag = [&k](const char* keyword, const char* field, bool* value) {
    if (const auto v = k.Checked(keyword, Field(field))) *value = v->get<bool>();
  };
  number("target_time_offset", "target_time_offset", &o.target_time_offset);
  k.Set("expect_heo", &o.expect_heo);
  flag("rate_limit", "path_constraints.rate_limit", &o.rate_limit);
  number("propagation_tolerance", "verify.propagation_tolerance", &o.propagation_tolerance);
  number("min_earth_altitude_km", "path_constraints.min_earth_altitude_km",
         &o.min_earth_altitude_km);
  number("min_moon_altitude_km", "path_constraints.min_moon_altitude_km", &o.min_moon_altitude_km);
  number("max_rotation_rate_deg_per_day", "path_constraints.max_rotation_rate_deg_per_day",
         &o.max_rotation_rate_deg_per_day);
  number("perigee_altitude_km", "parking_orbit.perigee_altitude_km", &o.perigee_altitude_km);
  number("inclination_deg", "parking_orbit.inclination_deg", &o.inclination_deg);
  number("argp_deg", "parking_orbit.argp_deg", &o.argp_deg);
  k.RejectUnknown();
  if (std::string e; !o.Validate(&e)) throw py::value_error("verify: " + e);
  VerificationReport r;
  {
    py::gil_scoped_release release;
    r = VerifyTransfer(s, target, o);
  }
  py::dict d;
  d["passed"] = r.ok();
  py::list checks;
  for (const VerifyCheck& c : r.checks) {
    py::dict cd;
    cd["name"] = c.name;
    cd["value"] = c.value;
    cd["bound"] = c.bound;
    cd["tolerance"] = c.tolerance;
    cd["relation"] = c.relation;
    cd["unit"] = c.unit;
    cd["pass"] = c.pass;
    cd["detail"] = c.detail;
    checks.append(cd);
  }
  d["checks"] = checks;
  d["transfer_days"] = r.transfer_days;
  d["max_mismatch_du"] = r.max_mismatch_du;
  d["max_position_mismatch_km"] = r.max_position_mismatch_km;
  d["min_earth_altitude_km"] = r.min_earth_altitude_km;
  d["min_moon_altitude_km"] = r.min_moon_altitude_km;
  d["max_rate_deg_per_day"] = r.max_rate_deg_per_day;
  d["perigee_altitude_km"] = r.perigee_altitude_km;
  d["apogee_altitude_km"] = r.apogee_altitude_km;
  d["departure"] = ElementsDict(r.departure);
  d["failure"] = r.failure;
  return d;
}

py::dict LoslMapPy(const OrbitTable& orbit, const py::kwargs& kwargs) {
  LoslMapOptions o;
  Kwargs k(kwargs, "losl_map");
  // The field table's ranges and messages (scenarios/formats/field_reader.h), as the CLI's.
  if (const auto v = k.Checked("samples", Field("losl_map.samples"))) o.samples = v->get<int>();
  if (const auto v = k.Checked("max_days", Field("losl_map.max_days")))
    o.max_days = v->get<double>();
  if (const auto v = k.Checked("jobs", Field("losl_map.jobs"))) o.jobs = v->get<int>();
  if (const auto v = k.Checked("stop_earth_altitude_km", Field("losl_map.stop_earth_altitude_km")))
    o.stop_earth_altitude_km = v->get<double>();
  if (const auto v = k.Checked("max_earth_distance_du", Field("losl_map.max_earth_distance_du")))
    o.max_earth_distance_du = v->get<double>();
  if (const auto v = k.Checked("transfer_a0", Field("losl_map.transfer_a0")))
    o.transfer_a0 = v->get<double>();
  if (const auto v = k.Checked("tolerance", Field("losl_map.tolerance")))
    o.propagator.rtol = o.propagator.atol = v->get<double>();
  k.RejectUnknown();
  if (const std::string e = o.Validate(); !e.empty()) throw py::value_error("losl_map: " + e);
  // Polled from this (the calling) thread while the samples run: Ctrl-C stops the map.
  InterruptibleCall call;
  o.should_abort = [&call] { return call.ShouldAbort(); };
  LoslMapResult r;
  {
    py::gil_scoped_release release;
    r = ComputeLoslMap(orbit, o);
  }
  o.should_abort = nullptr;
  call.Rethrow();
  const LoslMapSummary s = SummarizeLoslMap(r);
  const size_t n = r.samples.size();
  std::vector<double> phase(n), stop_days(n), min_alt(n);
  py::list stop;
  for (size_t i = 0; i < n; ++i) {
    phase[i] = r.samples[i].arrival_phase;
    stop_days[i] = r.samples[i].stop_days;
    min_alt[i] = r.samples[i].min_earth_altitude_km;
    stop.append(ToString(r.samples[i].stop));
  }
  py::dict d;
  d["arrival_phase"] = VectorToArray(phase);
  d["stop_days"] = VectorToArray(stop_days);
  d["min_earth_altitude_km"] = VectorToArray(min_alt);
  d["stop"] = stop;
  d["quickest_phase"] =
      s.quickest_altitude_index >= 0 ? py::cast(s.quickest_altitude_phase) : py::none();
  d["quickest_days"] =
      s.quickest_altitude_index >= 0 ? py::cast(s.quickest_altitude_days) : py::none();
  d["wall_s"] = r.wall_s;
  return d;
}

py::dict MassBudgetPy(const py::object& a0_arg, const py::object& mass_arg) {
  const double a0 = CheckPyField(Field("a0"), a0_arg).get<double>();
  const double mass_kg = CheckPyField(Field("mass_kg"), mass_arg).get<double>();
  const MassBudget b = ComputeMassBudget(a0, mass_kg);
  py::dict d;
  d["a0"] = b.a0;
  d["a0_mm_s2"] = b.a0_mm_s2;
  d["beta0"] = b.beta0;
  d["spacecraft_mass_kg"] = b.spacecraft_mass_kg;
  d["sail_area_m2"] = b.sail_area_m2;
  d["sail_side_m"] = b.sail_side_m;
  d["sail_mass_kg"] = b.sail_mass_kg;
  py::dict rows;
  for (const SubsystemMass& r : b.rows) rows[py::str(r.name)] = r.mass_kg;
  d["rows_kg"] = rows;
  d["feasible"] = b.feasible;
  d["message"] = b.message;
  return d;
}

}  // namespace

// A Mission, a mission file path (str or os.PathLike), or None; TypeError naming `mission`
// for anything else, FileNotFoundError for a missing file.
const Mission* MissionOf(const py::object& mission, std::optional<Mission>* storage) {
  if (mission.is_none()) return nullptr;
  if (py::isinstance<Mission>(mission)) return &mission.cast<const Mission&>();
  if (py::isinstance<py::str>(mission) ||
      py::isinstance(mission, py::module_::import("os").attr("PathLike"))) {
    RequireFile("mission", mission);
    storage->emplace(ReadMissionFile(PathOf("mission", mission)));
    return &**storage;
  }
  throw py::type_error("mission: expected a sailtraj.Mission or a mission file path, got " +
                       std::string(py::repr(mission)));
}

// The target orbit: `sso` when given, else the mission's (read or generated).
OrbitTable TargetOf(const py::object& sso, const Mission* mission, const char* name) {
  if (!sso.is_none()) {
    if (!py::isinstance<OrbitTable>(sso))
      throw py::type_error(
          std::string(name) + ": expected a sailtraj.Orbit, got " + std::string(py::repr(sso)) +
          (py::isinstance<py::str>(sso) ? " (read a file with sailtraj.Orbit.load)" : ""));
    return sso.cast<OrbitTable>();
  }
  if (!mission) throw py::value_error("give the target orbit (sso) or a mission");
  py::gil_scoped_release release;
  return LoadTargetOrbit(*mission);
}

void BindDesign(py::module_& m) {
  using namespace py::literals;
  py::class_<Solution>(m, "Solution",
                       "A collocated trajectory (sailtraj.solution.v1, docs/solution-format.md):\n"
                       "phases of node times t [TU], states x [DU, DU/TU], SSF sail normals u and\n"
                       "rates udot [1/TU], with the model and the solver summary.")
      .def_property_readonly("phases",
                             [](const Solution& s) {
                               py::list l;
                               for (const auto& p : s.phases) l.append(PhaseDict(p));
                               return l;
                             })
      .def_property_readonly("phi20_deg", [](const Solution& s) { return s.phi20_deg; })
      .def_property_readonly("a0", [](const Solution& s) { return s.model.a0; })
      .def_property_readonly("theta_s0", [](const Solution& s) { return s.model.theta_s0; })
      .def_property_readonly("transfer_days", [](const Solution& s) { return TransferDays(s); })
      .def_property_readonly("departure",
                             [](const Solution& s) { return ElementsDict(DepartureElements(s)); })
      .def_property_readonly("converged", [](const Solution& s) { return s.summary.ok(); })
      .def_property_readonly(
          "design",
          [](const Solution& s) {
            return py::module_::import("json").attr("loads")(s.design.dump());
          },
          "The file's design block as a dict (docs/solution-format.md); {} when it has none.")
      .def(
          "export", &ExportPy,
          "The solution sampled on its collocation polynomials, as `sailtraj export` writes it\n"
          "(docs/solution-format.md, \"Export\"): a dict of arrays t [TU], t_days, phase,\n"
          "sail_on, r_km (n, 3), v_kms (n, 3) in the frame ('synodic': barycentric rotating\n"
          "axes; 'eci': Earth-centred equatorial inertial), x_syn (n, 6) [DU, DU/TU],\n"
          "earth_altitude_km, moon_altitude_km, cone_deg, clock_deg and the unit normal (n, 3)\n"
          "in the frame (NaN on sail-off rows). step_days None: one row per node (a boundary node\n"
          "once); else every step_days days plus every phase's end points.",
          "frame"_a = "synodic", "step_days"_a = py::none())
      .def("save", &WriteSolutionFile, "Writes a sailtraj.solution.v1 file (atomically).", "path"_a)
      .def_static(
          "load",
          [](const py::object& path) {
            RequireFile("path", path);
            return ReadSolutionFile(PathOf("path", path));
          },
          "Reads a sailtraj.solution.v1 file; ValueError naming the field when malformed,\n"
          "FileNotFoundError when there is no such file.",
          "path"_a)
      .def("to_json", &SolutionToText)
      .def(py::pickle([](const Solution& s) { return SolutionToText(s); },
                      [](const std::string& text) { return SolutionFromText(text, "<pickle>"); }))
      .def_static(
          "from_json", [](const std::string& text) { return SolutionFromText(text, "<string>"); },
          "text"_a)
      .def("__repr__", [](const Solution& s) {
        return "<sailtraj.Solution " + std::to_string(s.phases.size()) + " phases, " +
               std::to_string(TransferDays(s)) + " days>";
      });

  py::class_<Mission>(m, "Mission",
                      "A mission (sailtraj.mission.v1, docs/mission-format.md): every choice the\n"
                      "paper fixes, with the paper's values as defaults.")
      .def(py::init<>(), "The paper's mission.")
      .def(py::init([](const py::kwargs& fields) {
             // The keyword form is sailtraj.mission (python/sailtraj/api.py): one reader.
             return py::module_::import("sailtraj.api").attr("mission")(**fields).cast<Mission>();
           }),
           "Mission(**fields): the paper's mission with the given fields, as\n"
           "sailtraj.mission(**fields) (keywords or dotted paths; ValueError naming the field).")
      .def_static(
          "load",
          [](const py::object& path) {
            RequireFile("path", path);
            return ReadMissionFile(PathOf("path", path));
          },
          "Reads a mission file; ValueError naming the field when it is invalid,\n"
          "FileNotFoundError when there is no such file.",
          "path"_a)
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& base_dir) {
            return MissionFromJson(text, "<string>", base_dir);
          },
          "Parses a mission's JSON text; a relative target_orbit.file is resolved against\n"
          "base_dir (\"\": as given). ValueError naming the field when it is invalid.",
          "text"_a, "base_dir"_a = "")
      .def("to_json", &MissionToJson, "Every field, defaults included.")
      .def(py::pickle([](const Mission& x) { return MissionToJson(x); },
                      [](const std::string& text) { return MissionFromJson(text, "<pickle>"); }))
      .def_property_readonly("name", [](const Mission& x) { return x.name; })
      .def_property_readonly("num_guesses",
                             [](const Mission& x) { return x.transfer.NumGuesses(); })
      .def_property_readonly("rate_limit", [](const Mission& x) { return x.transfer.rate_limit; })
      .def(
          "target_orbit",
          [](const Mission& x) {
            py::gil_scoped_release release;
            return LoadTargetOrbit(x);
          },
          "The mission's target orbit: read from its file or generated (a few seconds).")
      .def("__repr__", [](const Mission& x) { return "<sailtraj.Mission '" + x.name + "'>"; });

  m.def("design_transfer", &DesignTransferPy,
        "Designs one transfer (paper Secs. 7.1-7.3): the LOSL guess for `guess` K (0..159:\n"
        "arrival phase (K mod 40)/40, window K div 40) or for arrival_phase in [0, 1) and\n"
        "window 0..3, then the rate, GEO, perigee and HEO stages. Keyword options are the\n"
        "TransferOptions fields (rate_limit, max_rotation_rate_deg_per_day, perigee_altitude_km,\n"
        "inclination_deg, argp_deg, min_earth_altitude_km, min_moon_altitude_km, *_steps,\n"
        "max_iterations, globalization = 'dogleg' (default) or 'line-search' (Eq. 55),\n"
        "progress_window (20) and progress_min_reduction (5: a solve whose ||F|| falls less\n"
        "than that in that many iterations stalls; 0 = off), watchdog_steps (0 = off) and\n"
        "watchdog_max_increase (100): full steps that may raise ||F|| that many times in a row\n"
        "(GaussNewtonOptions; D103), reuse_factorization_ratio (chord steps after a full step\n"
        "that contracted ||F|| by that ratio; 0 = off) and refinement_tolerance (the step's\n"
        "refinement skipped when its first solve leaves ||J DX + F|| below that x ||F||; D105),\n"
        "linear_solver =\n"
        "'envelope' (default), 'spqr', 'cholmod', 'umfpack' or 'dense', spqr_step =\n"
        "'semi-normal' (default) or 'apply-q', fast/slow_step_iterations,\n"
        "fold_lengthen_days (0 = off, the default; 0.5 in data/lengthen-mission.json) and\n"
        "max_fold_lengthenings (8): a stage stopped at a fold moves the departure that much\n"
        "earlier and goes on (D104), secant_predictor\n"
        "(default True; False with globalization='line-search' and progress_window=0 is the\n"
        "paper's method, data/paper-mission.json),\n"
        "...). Each step dict has "
        "the solve's time split (jacobian_s, ...) [s].\n"
        "progress(step: dict) is called after every continuation step; returning False stops\n"
        "the design. Ctrl-C stops it and raises KeyboardInterrupt. A design that fails is a\n"
        "result: dict with stage (last completed), reason, the solutions of the stages reached\n"
        "(geo, perigee, heo, solution = the last one), transfer_days, departure, steps, and\n"
        "partial (True when the design stopped short of its end with a solution). A design\n"
        "stopped by progress keeps its last converged work: after a converged step of the stage\n"
        "it was in, stage is that stage (rate, geo, perigee, heo) and solution that step's.\n"
        "mission (a Mission or a mission file path) sets every option and the guess grid\n"
        "first; sso may then be None (the mission's target orbit is used).",
        "sso"_a = py::none(), py::kw_only(), "mission"_a = py::none(), "guess"_a = py::none(),
        "arrival_phase"_a = py::none(), "window"_a = py::none(), "progress"_a = py::none());
  m.def("design_pair", &DesignPairPy,
        "Designs spacecraft 2 for spacecraft 1's solution `sc1` (paper Sec. 7.4): the same\n"
        "launch ('same-heo': spacecraft 1's HEO constraints; 'same-state': its six states),\n"
        "arriving half an orbit period later. Same options, progress and Ctrl-C as\n"
        "design_transfer, plus turn_nodes and departure_steps. Returns a dict with converged,\n"
        "reason, solution, transfer_days, both departures, target_time_offset (P/2 [TU]) and\n"
        "partial (stopped by progress after a converged departure step: solution is that\n"
        "step's).",
        "sso"_a, "sc1"_a, py::kw_only(), "mission"_a = py::none(), "departure"_a = py::str(""),
        "progress"_a = py::none());
  m.def("verify", &VerifyPy,
        "Verifies a solution by re-propagation against the target orbit: dynamics, path\n"
        "constraints, arrival (at t_f + target_time_offset [TU]) and departure. The solution's\n"
        "design block gives the defaults, as for `sailtraj verify FILE`: the target orbit (its\n"
        "file, regenerated from its SSO parameters or embedded), the mission's constraints and\n"
        "parking orbit, the HEO checks (heo and pair stages) and the target-time offset;\n"
        "target, mission and the keywords override them. Keywords: target_time_offset,\n"
        "expect_heo, rate_limit, propagation_tolerance [DU], min_earth_altitude_km,\n"
        "min_moon_altitude_km, max_rotation_rate_deg_per_day, perigee_altitude_km,\n"
        "inclination_deg, argp_deg. ValueError naming what is missing when target is None and\n"
        "the design block cannot give it. Returns the report as a dict: passed, checks (name,\n"
        "value, bound, tolerance, relation, unit, pass).",
        "solution"_a, "target"_a = py::none(), py::kw_only(), "mission"_a = py::none());
  m.def("losl_map", &LoslMapPy,
        "The LOSL map (paper Fig. 11): backward LOSL arcs from `samples` arrival phases of the\n"
        "orbit, up to max_days. Keywords: samples = 2000, max_days = 365, jobs = 2,\n"
        "stop_earth_altitude_km = 250, max_earth_distance_du = 2, transfer_a0 [DU/TU^2] (default\n"
        "the orbit's a0), tolerance = 1e-12 (DOP853's rtol = atol). Returns arrays per sample\n"
        "and the quickest transfer reaching the altitude (quickest_phase [P], quickest_days).",
        "orbit"_a);
  m.def(
      "_field_table",
      [] {
        py::list l;
        for (const FieldSpec& f : FieldTable()) {
          py::dict d;
          d["name"] = f.name;
          d["keyword"] = f.keyword;
          d["allowed"] = f.AllowedText();
          d["in_mission"] = f.in_mission;
          l.append(d);
        }
        return l;
      },
      "The field table (field_reader.h): name, keyword, allowed (as messages print it) and\n"
      "in_mission of every field the readers check.");
  m.def(
      "_check_field",
      [](const std::string& name, const py::object& value) {
        const FieldSpec* f = FindField(name);
        if (!f) return false;
        CheckPyField(*f, value);
        return true;
      },
      "Checks a value of the mission field `name` (its dotted path) against the field table\n"
      "that the mission reader, the keywords and the command line share: False when the table\n"
      "has no such field, True when the value is valid, else ValueError (TypeError for a wrong\n"
      "type) with the reader's message.",
      "name"_a, "value"_a);
  m.def("mass_budget", &MassBudgetPy,
        "The mass budget of paper Tables 4-5 for a spacecraft of mass_kg [kg] with\n"
        "characteristic acceleration a0 [DU/TU^2]: beta0, sail area [m^2] and side [m], sail\n"
        "mass and the subsystem masses [kg].",
        "a0"_a = kDefaultA0, "mass_kg"_a = 1160.0);
}

}  // namespace sailtraj::python
