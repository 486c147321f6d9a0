// The `design` block of a solution file (docs/solution-format.md): what made the solution (the
// command, the guess, the stage reached, the mission, the target orbit, the target-time
// offset, the departure, iterations and wall time summed over the whole design), so that
// `verify`, `pair` and `mass` can take their defaults from the file.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj {

struct DesignRecord {
  std::string command;       // "transfer" or "pair"
  std::string stage;         // the stage this solution is from: "geo", "perigee", "heo", "pair"
  bool partial = false;      // the design stopped before its last stage (this is the last
                             // converged one)
  std::string reason;        // the design's own words: "completed" or why it stopped
  int guess = -1;            // guess id of the mission's grid (-1: an arrival phase given)
  double arrival_phase = 0;  // [fraction of the target orbit's period]
  int window = 0;            // index into the mission's windows
  double window_tu = 0;      // the window [TU]
  std::string target_orbit_file;  // the orbit file used (empty: generated from the mission)
  double target_time_offset = 0;  // the arrival is on the orbit at t_f + this [TU]
  std::string sc1_solution;       // spacecraft 2: spacecraft 1's file
  KeplerElements departure;       // ECI osculating elements of the first node (mission's GM)
  double transfer_days = 0;
  int iterations = 0;              // Gauss-Newton iterations of every solve of the design
  double wall_s = 0;               // the whole design [s]
  std::optional<Mission> mission;  // every option the design used
};

// The record of one spacecraft-1 design for the solution of `stage`. With stage_solution
// (that stage's file, when it is not the design's last), departure and transfer time are
// that solution's, not the last stage's. partial: `stage` is where the design stopped and
// it is not the mission's last stage.
DesignRecord MakeTransferRecord(const TransferResult& result, const Mission& mission,
                                const std::string& stage, int guess,
                                const std::string& target_orbit_file,
                                const Solution* stage_solution = nullptr);

// The record of a spacecraft-2 design: `mission` with the pair options used, the arrival
// `target_time_offset` [TU] after spacecraft 1's on the target orbit, and spacecraft 1's file;
// guess, arrival phase and window are spacecraft 1's (from sc1 when given).
DesignRecord MakePairRecord(const PairResult& result, const Mission& mission,
                            const std::string& target_orbit_file, double target_time_offset,
                            const std::string& sc1_solution, const DesignRecord* sc1 = nullptr);

nlohmann::json DesignRecordToJson(const DesignRecord& record);
// The record of a solution file; nullopt when it has none. MissionFormatError (a ValueError)
// naming "design.<field>" when a field has the wrong type.
std::optional<DesignRecord> DesignRecordOf(const Solution& solution);

}  // namespace sailtraj
