// The `design` block of a solution file (docs/solution-format.md): what made the solution (the
// command, the guess, the stage reached, the mission, the target orbit, the target-time
// offset, the departure, iterations and wall time summed over the whole design), so that
// `verify`, `pair` and `mass` can take their defaults from the file.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj {

// How the target orbit the design used can be had again (design.target_orbit): an orbit file,
// the SSO's generation parameters (GenerateSso regenerates the table bit for bit), or the
// table itself (an orbit of unknown origin). The fingerprint, when known, is that of the
// table the design used (OrbitFingerprint), so a regenerated or re-read orbit is checked.
struct TargetOrbitRecord {
  std::string file;                 // a sailtraj.orbit.v1 file
  std::optional<SsoOptions> sso;    // the generation parameters (the rest are SsoOptions's)
  std::optional<OrbitTable> table;  // the table itself
  std::string fingerprint;          // "" = unknown
};

// A thumbprint of what verification uses of an orbit (model, steering, period, revolutions,
// every t and x, to the bit): 16 hex digits of FNV-1a 64.
std::string OrbitFingerprint(const OrbitTable& orbit);

// The solution's design block lacks something verification needs; the message names it.
class DesignRecordIncomplete : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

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
  // How to have the target orbit again when no file names it (absent in files written before
  // the field existed).
  std::optional<TargetOrbitRecord> target_orbit;
};

// The target-orbit part of a record: the file when one is named (target_orbit_file, else the
// mission's), else the mission's SSO parameters; with `target`'s fingerprint when given.
TargetOrbitRecord TargetOrbitRecordOf(const std::string& target_orbit_file, const Mission& mission,
                                      const OrbitTable* target = nullptr);
// The record of an orbit given as a table (no file, no known parameters): the table itself.
TargetOrbitRecord EmbeddedTargetOrbit(const OrbitTable& target);

// The record of one spacecraft-1 design for the solution of `stage`. With stage_solution
// (that stage's file, when it is not the design's last), departure and transfer time are
// that solution's, not the last stage's. partial: `stage` is where the design stopped and
// it is not the mission's last stage. target_orbit is TargetOrbitRecordOf(target_orbit_file,
// mission, target): with target_orbit_file empty, the caller's orbit must be the mission's.
DesignRecord MakeTransferRecord(const TransferResult& result, const Mission& mission,
                                const std::string& stage, int guess,
                                const std::string& target_orbit_file,
                                const Solution* stage_solution = nullptr,
                                const OrbitTable* target = nullptr);

// The record of a spacecraft-2 design: `mission` with the pair options used, the arrival
// `target_time_offset` [TU] after spacecraft 1's on the target orbit, and spacecraft 1's file;
// guess, arrival phase and window are spacecraft 1's (from sc1 when given).
DesignRecord MakePairRecord(const PairResult& result, const Mission& mission,
                            const std::string& target_orbit_file, double target_time_offset,
                            const std::string& sc1_solution, const DesignRecord* sc1 = nullptr,
                            const OrbitTable* target = nullptr);

nlohmann::json DesignRecordToJson(const DesignRecord& record);
// The record of a solution file; nullopt when it has none. MissionFormatError (a ValueError)
// naming "design.<field>" when a field has the wrong type.
std::optional<DesignRecord> DesignRecordOf(const Solution& solution);

// What verification takes from a record. The target orbit: design.target_orbit_file (as
// given, else relative to `solution_dir`), else design.target_orbit (the named file, the SSO
// regenerated from its parameters, or the embedded table), checked against the recorded
// fingerprint. *from (when given) says where it came from, for messages.
// DesignRecordIncomplete when the record names no orbit, or when the orbit it names cannot be
// had (unreadable file, failed regeneration, fingerprint mismatch).
OrbitTable RecordedTargetOrbit(const DesignRecord& record, const std::string& solution_dir = "",
                               std::string* from = nullptr);
// The mission's constraints (rate-limit mode, altitudes, parking orbit, Earth GM), the HEO
// checks only for heo- and pair-stage files, and the target-time offset.
// DesignRecordIncomplete when the record has no mission.
VerifyOptions RecordedVerifyOptions(const DesignRecord& record);
// The options `verify` (CLI and Python) uses: the given mission's (the caller's choice, e.g.
// --mission) with the record's stage (HEO checks) and target-time offset when there is a
// record; with no mission, the record's (RecordedVerifyOptions, DesignRecordIncomplete when it
// has none); with neither, VerifyOptions' defaults.
VerifyOptions VerifyOptionsFor(const DesignRecord* record, const Mission* mission);

}  // namespace sailtraj
