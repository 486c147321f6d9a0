#include "sailtraj/scenarios/formats/design_record.h"

#include "sailtraj/lib/constants.h"
#include "sailtraj/scenarios/formats/elements_json.h"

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

}  // namespace

DesignRecord MakeTransferRecord(const TransferResult& r, const Mission& mission,
                                const std::string& stage, int guess,
                                const std::string& target_orbit_file,
                                const Solution* stage_solution) {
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
  return d;
}

DesignRecord MakePairRecord(const PairResult& p, const Mission& mission,
                            const std::string& target_orbit_file, double target_time_offset,
                            const std::string& sc1_solution, const DesignRecord* sc1) {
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
  return d;
}

}  // namespace sailtraj
