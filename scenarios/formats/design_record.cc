#include "sailtraj/scenarios/formats/design_record.h"

#include <bit>
#include <cstdint>
#include <filesystem>
#include <numbers>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/text_file.h"
#include "sailtraj/scenarios/formats/elements_json.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

using nlohmann::json;

template <typename T>
void Read(const json& d, const char* key, T* out) {
  const auto it = d.find(key);
  if (it == d.end() || it->is_null()) return;
  try {
    *out = it->get<T>();
  } catch (const json::exception&) {
    throw MissionFormatError(std::string("design.") + key + ": wrong type (" + it->type_name() +
                             ")");
  }
}

[[noreturn]] void BadField(const std::string& field, const std::string& what) {
  throw MissionFormatError("design.target_orbit." + field + ": " + what);
}

json SsoToJson(const SsoOptions& o) {
  return {{"a0", o.a0},
          {"pitch_deg", ConvertedThatRoundTrips(o.pitch, kRadToDeg, kDegToRad)},
          {"synodic_periods", o.synodic_periods},
          {"revolutions", o.revolutions},
          {"theta_s0", o.theta_s0 == 0.0 ? json(0) : json("pi")},
          {"samples", o.samples},
          {"arcs_per_revolution", o.shooting.arcs_per_revolution}};
}

SsoOptions SsoFromJson(const json& j) {
  if (!j.is_object()) BadField("sso", "expected an object, got " + std::string(j.type_name()));
  SsoOptions o;
  auto number = [&](const char* key, double* v) {
    const auto it = j.find(key);
    if (it == j.end()) BadField(std::string("sso.") + key, "missing");
    if (!it->is_number()) BadField(std::string("sso.") + key, "expected a number");
    *v = it->get<double>();
  };
  auto integer = [&](const char* key, int* v) {
    const auto it = j.find(key);
    if (it == j.end()) BadField(std::string("sso.") + key, "missing");
    if (!it->is_number_integer()) BadField(std::string("sso.") + key, "expected an integer");
    *v = it->get<int>();
  };
  number("a0", &o.a0);
  double pitch_deg = 0;
  number("pitch_deg", &pitch_deg);
  o.pitch = pitch_deg * kDegToRad;
  integer("synodic_periods", &o.synodic_periods);
  integer("revolutions", &o.revolutions);
  integer("samples", &o.samples);
  integer("arcs_per_revolution", &o.shooting.arcs_per_revolution);
  const auto th = j.find("theta_s0");
  if (th == j.end()) BadField("sso.theta_s0", "missing");
  if (*th == "pi")
    o.theta_s0 = std::numbers::pi;
  else if (th->is_number() && th->get<double>() == 0.0)
    o.theta_s0 = 0.0;
  else
    BadField("sso.theta_s0", "value " + th->dump() + " must be 0 or \"pi\"");
  if (std::string e; !o.Validate(&e)) BadField("sso", e);
  return o;
}

json TargetOrbitToJson(const TargetOrbitRecord& t) {
  json j = json::object();
  if (!t.file.empty()) j["file"] = t.file;
  if (t.sso) j["sso"] = SsoToJson(*t.sso);
  if (t.table) j["table"] = json::parse(OrbitToJson(*t.table));
  if (!t.fingerprint.empty()) j["fingerprint"] = t.fingerprint;
  return j;
}

TargetOrbitRecord TargetOrbitFromJson(const json& j) {
  if (!j.is_object())
    throw MissionFormatError("design.target_orbit: expected an object, got " +
                             std::string(j.type_name()));
  TargetOrbitRecord t;
  if (const auto f = j.find("file"); f != j.end()) {
    if (!f->is_string()) BadField("file", "expected a string");
    t.file = f->get<std::string>();
  }
  if (const auto s = j.find("sso"); s != j.end()) t.sso = SsoFromJson(*s);
  if (const auto tab = j.find("table"); tab != j.end()) {
    try {
      t.table = OrbitFromJson(tab->dump(), "design.target_orbit.table");
    } catch (const OrbitFormatError& e) {
      throw MissionFormatError(e.what());
    }
  }
  if (const auto f = j.find("fingerprint"); f != j.end()) {
    if (!f->is_string()) BadField("fingerprint", "expected a string");
    t.fingerprint = f->get<std::string>();
  }
  return t;
}

// Checks `orbit` against the recorded fingerprint (none recorded: accepted).
void CheckFingerprint(const OrbitTable& orbit, const TargetOrbitRecord& t,
                      const std::string& from) {
  if (t.fingerprint.empty()) return;
  const std::string got = OrbitFingerprint(orbit);
  if (got != t.fingerprint)
    throw DesignRecordIncomplete("the target orbit " + from + " is not the one the design used " +
                                 "(fingerprint " + got + ", design.target_orbit.fingerprint " +
                                 t.fingerprint + "); give the target orbit file");
}

OrbitTable ReadNamedOrbit(const std::string& file, const std::string& solution_dir,
                          const std::string& field, std::string* from) {
  namespace fs = std::filesystem;
  std::string path = file;
  std::error_code ec;
  if (!fs::exists(path, ec) && !solution_dir.empty() && fs::path(file).is_relative() &&
      fs::exists(fs::path(solution_dir) / file, ec))
    path = (fs::path(solution_dir) / file).string();
  try {
    OrbitTable o = ReadOrbitFile(path);
    if (from) *from = path;
    return o;
  } catch (const std::exception& e) {
    throw DesignRecordIncomplete(field + " '" + file + "' cannot be read (" + e.what() + ")");
  }
}

}  // namespace

std::string OrbitFingerprint(const OrbitTable& o) {
  std::uint64_t h = 14695981039346656037ull;
  auto bytes = [&h](std::uint64_t v) {
    for (int k = 0; k < 8; ++k) {
      h ^= (v >> (8 * k)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  auto number = [&bytes](double v) { bytes(std::bit_cast<std::uint64_t>(v)); };
  for (double v :
       {o.model.mu, o.model.a0, o.model.omega_s, o.model.theta_s0, o.cone, o.clock, o.period})
    number(v);
  bytes(static_cast<std::uint64_t>(o.revolutions));
  bytes(o.t.size());
  for (double v : o.t) number(v);
  for (const State6d& x : o.x)
    for (int k = 0; k < 6; ++k) number(x(k));
  static const char kHex[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int k = 0; k < 16; ++k) s[15 - k] = kHex[(h >> (4 * k)) & 0xfu];
  return s;
}

TargetOrbitRecord TargetOrbitRecordOf(const std::string& target_orbit_file, const Mission& mission,
                                      const OrbitTable* target) {
  TargetOrbitRecord t;
  if (!target_orbit_file.empty())
    t.file = target_orbit_file;
  else if (!mission.target_orbit_file.empty())
    t.file = mission.target_orbit_file;
  else
    t.sso = mission.sso;
  if (target) t.fingerprint = OrbitFingerprint(*target);
  return t;
}

TargetOrbitRecord EmbeddedTargetOrbit(const OrbitTable& target) {
  TargetOrbitRecord t;
  t.table = target;
  t.fingerprint = OrbitFingerprint(target);
  return t;
}

DesignRecord MakeTransferRecord(const TransferResult& r, const Mission& mission,
                                const std::string& stage, int guess,
                                const std::string& target_orbit_file,
                                const Solution* stage_solution, const OrbitTable* target) {
  DesignRecord d;
  d.command = "transfer";
  d.stage = stage;
  d.partial = stage == ToString(r.stage) &&
              stage != ToString(mission.transfer.stop_after_perigee ? TransferStage::kPerigee
                                                                    : TransferStage::kHeo);
  d.reason = r.message;
  d.guess = guess;
  d.arrival_phase = r.arrival_phase;
  d.window = r.window;
  d.window_tu = mission.transfer.WindowTu(r.window);
  d.target_orbit_file = target_orbit_file;
  d.departure = r.departure;
  d.transfer_days = r.transfer_days;
  if (stage_solution != nullptr) {
    d.departure = DepartureElements(*stage_solution, mission.transfer.earth_gm_km3_s2);
    d.transfer_days = TransferDays(*stage_solution);
  }
  for (const TransferStepRecord& s : r.steps) d.iterations += s.iterations;
  d.wall_s = r.wall_s;
  d.mission = mission;
  d.target_orbit = TargetOrbitRecordOf(target_orbit_file, mission, target);
  return d;
}

DesignRecord MakePairRecord(const PairResult& p, const Mission& mission,
                            const std::string& target_orbit_file, double target_time_offset,
                            const std::string& sc1_solution, const DesignRecord* sc1,
                            const OrbitTable* target) {
  DesignRecord d;
  d.command = "pair";
  d.stage = "pair";
  d.reason = p.message;
  if (sc1 != nullptr) {
    d.guess = sc1->guess;
    d.arrival_phase = sc1->arrival_phase;
    d.window = sc1->window;
    d.window_tu = sc1->window_tu;
  }
  d.target_orbit_file = target_orbit_file;
  d.target_time_offset = target_time_offset;
  d.sc1_solution = sc1_solution;
  d.departure = p.sc2_departure;
  d.transfer_days = p.transfer_days;
  for (const TransferStepRecord& s : p.steps) d.iterations += s.iterations;
  d.wall_s = p.wall_s;
  d.mission = mission;
  d.target_orbit = TargetOrbitRecordOf(target_orbit_file, mission, target);
  return d;
}

json DesignRecordToJson(const DesignRecord& d) {
  json j = {{"command", d.command},
            {"stage", d.stage},
            {"partial", d.partial},
            {"reason", d.reason},
            {"arrival_phase", d.arrival_phase},
            {"window", d.window},
            {"window_tu", d.window_tu},
            {"target_time_offset", d.target_time_offset},
            {"departure", ElementsToJson(d.departure)},
            {"transfer_days", d.transfer_days},
            {"iterations", d.iterations},
            {"wall_s", d.wall_s}};
  if (d.guess >= 0) j["guess"] = d.guess;
  if (!d.target_orbit_file.empty()) j["target_orbit_file"] = d.target_orbit_file;
  if (!d.sc1_solution.empty()) j["sc1_solution"] = d.sc1_solution;
  if (d.mission) j["mission"] = json::parse(MissionToJson(*d.mission));
  if (d.target_orbit) j["target_orbit"] = TargetOrbitToJson(*d.target_orbit);
  return j;
}

std::optional<DesignRecord> DesignRecordOf(const Solution& s) {
  if (s.design.empty()) return std::nullopt;
  const json& j = s.design;
  DesignRecord d;
  Read(j, "command", &d.command);
  Read(j, "stage", &d.stage);
  Read(j, "partial", &d.partial);
  Read(j, "reason", &d.reason);
  Read(j, "guess", &d.guess);
  Read(j, "arrival_phase", &d.arrival_phase);
  Read(j, "window", &d.window);
  Read(j, "window_tu", &d.window_tu);
  Read(j, "target_orbit_file", &d.target_orbit_file);
  Read(j, "target_time_offset", &d.target_time_offset);
  Read(j, "sc1_solution", &d.sc1_solution);
  if (const auto e = j.find("departure"); e != j.end() && !e->is_null())
    d.departure = ElementsFromJson(*e, "design.departure");
  Read(j, "transfer_days", &d.transfer_days);
  Read(j, "iterations", &d.iterations);
  Read(j, "wall_s", &d.wall_s);
  if (const auto m = j.find("mission"); m != j.end())
    d.mission = MissionFromJson(m->dump(), "design.mission");
  if (const auto t = j.find("target_orbit"); t != j.end() && !t->is_null())
    d.target_orbit = TargetOrbitFromJson(*t);
  return d;
}

OrbitTable RecordedTargetOrbit(const DesignRecord& d, const std::string& solution_dir,
                               std::string* from) {
  std::string where;
  OrbitTable o;
  if (!d.target_orbit_file.empty()) {
    o = ReadNamedOrbit(d.target_orbit_file, solution_dir, "design.target_orbit_file", &where);
    // A writer that changed the file (optimize --sso) may leave the old fingerprint: only a
    // design.target_orbit naming this same file vouches for it.
    if (d.target_orbit && d.target_orbit->file == d.target_orbit_file)
      CheckFingerprint(o, *d.target_orbit, "'" + where + "'");
  } else if (!d.target_orbit) {
    throw DesignRecordIncomplete(
        "the solution's design block names no target orbit (neither design.target_orbit_file "
        "nor design.target_orbit)");
  } else if (const TargetOrbitRecord& t = *d.target_orbit; !t.file.empty()) {
    o = ReadNamedOrbit(t.file, solution_dir, "design.target_orbit.file", &where);
    CheckFingerprint(o, t, "'" + where + "'");
  } else if (t.table) {
    o = *t.table;
    where = "embedded in the design block";
    CheckFingerprint(o, t, where);
  } else if (t.sso) {
    const SsoResult r = GenerateSso(*t.sso);
    if (!r.ok())
      throw DesignRecordIncomplete("design.target_orbit.sso: the SSO did not converge: " +
                                   r.message);
    o = r.table;
    where = "regenerated from design.target_orbit.sso";
    CheckFingerprint(o, t, where);
  } else {
    throw DesignRecordIncomplete(
        "design.target_orbit holds neither file, sso nor table: the solution names no target "
        "orbit");
  }
  if (from) *from = where;
  return o;
}

VerifyOptions VerifyOptionsFor(const DesignRecord* record, const Mission* mission) {
  if (record && !mission) return RecordedVerifyOptions(*record);
  VerifyOptions o = mission ? mission->VerifyOptionsOf() : VerifyOptions();
  if (record) {
    o.expect_heo = record->stage == "heo" || record->stage == "pair";
    o.target_time_offset = record->target_time_offset;
  }
  return o;
}

VerifyOptions RecordedVerifyOptions(const DesignRecord& d) {
  if (!d.mission)
    throw DesignRecordIncomplete(
        "the solution's design block records no mission (design.mission): its constraints "
        "and parking orbit are unknown");
  VerifyOptions o = d.mission->VerifyOptionsOf();
  o.expect_heo = d.stage == "heo" || d.stage == "pair";
  o.target_time_offset = d.target_time_offset;
  return o;
}

}  // namespace sailtraj
