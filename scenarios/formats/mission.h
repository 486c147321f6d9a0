// Mission files: every choice the paper fixes, as a JSON document "sailtraj.mission.v1"
// (docs/mission-format.md). A field left out takes the paper's value, so `{"format":
// "sailtraj.mission.v1"}` is the paper's mission and data/paper-mission.json spells it out.
// The reader is strict: an unknown field, a wrong type or an out-of-range value is a
// MissionFormatError that names the field ("parking_orbit.inclination_deg") and the value.
#pragma once

#include <stdexcept>
#include <string>

#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/orbits/sso.h"
#include "sailtraj/scenarios/transfer/spacecraft2.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"
#include "sailtraj/scenarios/transfer/verify.h"

namespace sailtraj {

inline constexpr char kMissionFormatV1[] = "sailtraj.mission.v1";

class MissionFormatError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Mission {
  std::string name = "paper";  // free text, for records and plots
  // Target orbit: a sailtraj.orbit.v1 file (path as given, resolved against the mission
  // file's folder), or, when empty, the SSO generated with `sso` (paper Sec. 3.1).
  std::string target_orbit_file;
  SsoOptions sso;
  // The sail's characteristic acceleration [DU/TU^2], when the file names it: it sets the
  // generated orbit's a0 and must equal a target orbit file's (one sail flies both).
  double a0 = kDefaultA0;
  bool a0_given = false;
  // The design process: path constraints, parking orbit, continuation, guess grid, solver,
  // Earth GM (TransferOptions's defaults are the paper's).
  TransferOptions transfer;
  // Spacecraft 2 (paper Sec. 7.4); its `transfer` is taken from `transfer` by PairOptionsOf.
  PairOptions pair;
  std::string earth_gm = "cr3bp";  // "cr3bp" (default, D3) or "standard" (398,600.4418)

  // Spacecraft 2's options: `pair` with this mission's transfer options.
  PairOptions PairOptionsOf() const;
  // Verification against this mission's constraints (altitudes, rate limit, parking orbit,
  // Earth GM); the tolerances stay VerifyOptions's.
  VerifyOptions VerifyOptionsOf() const;
};

// Parses and validates. `source` names the input in messages; `base_dir` resolves a relative
// target orbit file ("" = as given).
Mission MissionFromJson(const std::string& text, const std::string& source = "<mission>",
                        const std::string& base_dir = "");
// Reads a file (std::runtime_error when it cannot be read; MissionFormatError when invalid).
Mission ReadMissionFile(const std::string& path);
// Every field, defaults included (indented JSON): what a design used, for its records.
std::string MissionToJson(const Mission& mission);

// The mission's target orbit: read from its file (MissionFormatError naming
// target_orbit.file when it cannot be read or its a0 differs from the mission's) or generated
// (std::runtime_error when the continuation fails).
OrbitTable LoadTargetOrbit(const Mission& mission);

}  // namespace sailtraj
