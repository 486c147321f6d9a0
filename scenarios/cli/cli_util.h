// Helpers shared by the sailtraj subcommands: strict parsing of numeric flags, and output
// files that appear only when complete (written to a temporary beside the target and
// renamed on Commit; removed otherwise).
#pragma once

#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/formats/design_record.h"
#include "sailtraj/scenarios/formats/field_reader.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/transfer/transfer_outcome.h"

namespace sailtraj::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;  // stopped by Ctrl-C (128 + SIGINT, as shells do)

// Ctrl-C for the long commands: after InstallInterruptHandler, the first SIGINT only sets the
// flag that InterruptRequested reads (the running solve stops at its next iteration, and the
// command writes what it has and exits kExitInterrupted); a second one ends the process at
// once with kExitInterrupted.
void InstallInterruptHandler();
bool InterruptRequested();
// OUT.json -> OUT.partial.json (OUT -> OUT.partial.json): where a command that stopped early
// leaves its last converged work.
std::string PartialPath(const std::string& out);

// Bad user input. The message names the flag and the offending value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "1,2,3" -> {1, 2, 3}; exactly `count` finite numbers or InputError naming `flag`.
std::vector<double> ParseNumberList(const std::string& flag, const std::string& text, int count);
// One finite number or InputError naming `flag`.
double ParseNumber(const std::string& flag, const std::string& text);
// Throws InputError unless value is finite (and > 0 when positive is set).
void RequireFinite(const std::string& flag, double value, bool positive = false);
// A flag's text checked against a field of the one table (field_reader.h); InputError with
// the field's message ("guess: value 200 is outside [0, 159]") otherwise. Every flag that takes
// one number goes through it (ParseNumber is left for lists and texts like "pi" and "P/2").
nlohmann::json FlagField(const FieldSpec& field, const std::string& text);
// A choice flag that takes its words in any case ("SPQR", "l1"), as its parser always did: the
// text checked as the choice it names (a bad one quoted as typed).
nlohmann::json FlagFieldAnyCase(const FieldSpec& field, const std::string& text);
// `--set KEY=VALUE` items applied to *mission in order: KEY is a mission field's dotted path
// (docs/mission-format.md) or its keyword ("perigee_altitude_km"), VALUE as for a flag.
// InputError naming the item or the field otherwise.
void ApplySetFlags(const std::vector<std::string>& items, Mission* mission);
// The help text of --set.
inline constexpr const char* kSetFlagHelp =
    "override a mission field, KEY=VALUE (repeatable): KEY is its dotted path in "
    "docs/mission-format.md or its last part (parking_orbit.perigee_altitude_km=300 or "
    "perigee_altitude_km=300), checked against the same ranges as a mission file";

// The default of every --theta-s0 flag (the Sun angle at t = 0 [rad]): pi, the phase of the
// paper's SSO (docs/DECISIONS.md D15, D19), so a state of an SSO file propagates along the orbit.
inline constexpr const char* kDefaultSunPhase = "pi";
// A Sun phase theta_S0 [rad]: "pi" (the text) or any finite number; InputError naming `flag`.
double ParseSunPhase(const std::string& flag, const std::string& text);
// A Sun phase theta_S0 that the symmetric orbit formulation allows: "pi" (the text) or a
// number within 1e-6 of a multiple of pi [rad]; returned snapped to exactly 0 or pi.
// InputError naming `flag` and the text otherwise.
double ParseSymmetricSunPhase(const std::string& flag, const std::string& text);

// An output file written atomically: Open() checks at once that the target's folder is
// writable (InputError naming `flag` otherwise) so that bad paths fail before any work;
// Commit() renames the temporary onto the target; the destructor removes an uncommitted
// temporary, so a failed run leaves nothing behind.
class AtomicOutputFile {
 public:
  AtomicOutputFile(std::string flag, std::string path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;
  std::ofstream& stream() { return out_; }
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string flag_, path_, tmp_path_;
  std::ofstream out_;
  bool committed_ = false;
};

// Reads an orbit file named by `flag`; InputError naming the flag and the problem otherwise.
OrbitTable ReadOrbitFlag(const std::string& flag, const std::string& path);

// A solution file named by `what` (e.g. "SOL") and its design block (nullopt when it has
// none); InputError "WHAT 'path': why" when the file or its block is malformed.
Solution ReadSolutionArg(const std::string& what, const std::string& path,
                         std::optional<DesignRecord>* record = nullptr);

// A mission file named by `flag` (InputError naming the flag and the field otherwise); the
// paper's mission when `path` is empty.
Mission ReadMissionFlag(const std::string& flag, const std::string& path);
// The target orbit of a design command: the --sso file when given, else the mission's (read,
// or generated when the mission names no file, with a line on stderr). InputError when
// the file cannot be read.
OrbitTable DesignTarget(const Mission& mission, const std::string& sso_path);

}  // namespace sailtraj::cli
