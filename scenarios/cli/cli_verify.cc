// sailtraj verify: independent verification of a transfer solution (scenarios/verify.h):
// re-propagates every segment under the solution's own control and re-checks the path,
// arrival and departure constraints. Exit 0 when every check passes, 1 when one fails,
// 2 on bad input.
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "sailtraj/lib/text_file.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/dgeo/dgeo_io.h"
#include "sailtraj/scenarios/dgeo/dgeo_transfer_checks.h"
#include "sailtraj/scenarios/formats/design_record.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_checks.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_solution_io.h"
#include "sailtraj/scenarios/transfer/verify.h"

namespace sailtraj::cli {
namespace {

struct VerifyArgs {
  std::string sol, sso, target_offset, mission;
  bool no_rate_limit = false, no_heo = false, json = false;
};

nlohmann::json Num(double v) {  // JSON has no inf/NaN
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string Short(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}

// A sailtraj.polesitter.v1 file: the re-propagation of VerifyPoleSitter and its checks.
int RunVerifyPoleSitter(const VerifyArgs& a) {
  if (!a.sso.empty() || !a.mission.empty() || !a.target_offset.empty() || a.no_rate_limit ||
      a.no_heo)
    throw InputError("SOL '" + a.sol +
                     "' is a pole-sitter solution: --sso, --mission, --target-offset, "
                     "--no-rate-limit and --no-heo do not apply");
  PoleSitterSolution sol;
  try {
    sol = ReadPoleSitterFile(a.sol);
  } catch (const std::exception& e) {
    throw InputError("SOL '" + a.sol + "': " + e.what());
  }
  const PoleSitterVerifyReport r = CheckPoleSitter(sol);
  if (a.json) {
    nlohmann::json j;
    j["format"] = "sailtraj.verify.v1";
    j["solution"] = a.sol;
    j["kind"] = "pole-sitter";
    j["passed"] = r.ok();
    j["segments"] = sol.problem.segments;
    nlohmann::json checks = nlohmann::json::array();
    for (const PoleSitterCheck& c : r.checks)
      checks.push_back({{"name", c.name},
                        {"value", Num(c.value)},
                        {"relation", c.relation},
                        {"bound", Num(c.bound)},
                        {"unit", c.unit},
                        {"pass", c.pass}});
    j["checks"] = checks;
    std::cout << j.dump(1) << "\n";
  } else {
    std::cout << "Verification of pole-sitter " << a.sol << " (" << sol.problem.segments
              << " segments re-propagated from every node and over the year from x(0), DOP853 "
                 "rtol 1e-12)\n";
    std::cout << std::left << std::setw(22) << "check" << std::right << std::setw(15) << "value"
              << std::setw(4) << "" << std::left << std::setw(18) << "bound" << std::setw(8)
              << "unit"
              << "pass\n";
    for (const PoleSitterCheck& c : r.checks)
      std::cout << std::left << std::setw(22) << c.name << std::right << std::setw(15)
                << Short(c.value) << std::setw(4) << "" << std::left << std::setw(18)
                << (c.relation == "info" ? std::string("-") : c.relation + " " + Short(c.bound))
                << std::setw(8) << c.unit
                << (c.relation == "info" ? ""
                    : c.pass             ? "ok"
                                         : "FAIL")
                << "\n";
    std::cout << (r.ok() ? "PASSED" : "FAILED") << "\n";
  }
  return r.ok() ? kExitOk : kExitFailure;
}

// The file's "format" ("" when it is not a JSON object with one; ReadSolutionArg reports it).
std::string FileFormat(const std::string& path) {
  std::string text;
  try {
    text = ReadTextFile(path);
  } catch (const std::exception&) {
    return "";
  }
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string()) return "";
  return j["format"].get<std::string>();
}

void PrintChecks(const std::vector<Check>& checks) {
  std::cout << std::left << std::setw(32) << "check" << std::right << std::setw(15) << "value"
            << std::setw(4) << "" << std::left << std::setw(18) << "bound" << std::setw(8) << "unit"
            << "pass\n";
  for (const Check& c : checks)
    std::cout << std::left << std::setw(32) << c.name << std::right << std::setw(15)
              << Short(c.value) << std::setw(4) << "" << std::left << std::setw(18)
              << (c.relation == "info" ? std::string("-")
                  : c.relation == "="  ? "= " + Short(c.bound) + " +- " + Short(c.tolerance)
                                       : c.relation + " " + Short(c.bound))
              << std::setw(8) << c.unit
              << (c.relation == "info" ? ""
                  : c.pass             ? "ok"
                                       : "FAIL")
              << "\n";
}

// A sailtraj.dgeo_transfer.v1 file with its solution block (hybrid transfers): the checks of
// CheckDgeoTransfer (scenarios/dgeo/dgeo_transfer_checks.h).
int RunVerifyDgeoTransfer(const VerifyArgs& a) {
  if (!a.sso.empty() || !a.mission.empty() || !a.target_offset.empty() || a.no_rate_limit ||
      a.no_heo)
    throw InputError("SOL '" + a.sol +
                     "' is a displaced-GEO transfer: --sso, --mission, --target-offset, "
                     "--no-rate-limit and --no-heo do not apply");
  DgeoTransferSolution sol;
  try {
    sol = ReadDgeoTransferJson(nlohmann::json::parse(ReadTextFile(a.sol)));
  } catch (const std::exception& e) {
    throw InputError("SOL '" + a.sol + "': " + e.what());
  }
  const DgeoTransferVerifyReport r = CheckDgeoTransfer(sol);
  if (r.status == Status::kInvalidInput) throw InputError("SOL '" + a.sol + "': " + r.message);
  if (a.json) {
    nlohmann::json j;
    j["format"] = "sailtraj.verify.v1";
    j["solution"] = a.sol;
    j["kind"] = "dgeo-transfer";
    j["passed"] = r.ok();
    j["segments"] = r.segments;
    nlohmann::json checks = nlohmann::json::array();
    for (const Check& c : r.checks)
      checks.push_back({{"name", c.name},
                        {"value", Num(c.value)},
                        {"relation", c.relation},
                        {"bound", Num(c.bound)},
                        {"tolerance", c.tolerance},
                        {"unit", c.unit},
                        {"pass", c.pass}});
    j["checks"] = checks;
    std::cout << j.dump(1) << "\n";
  } else {
    std::cout << "Verification of displaced-GEO transfer " << a.sol << " (beta0 "
              << sol.options.beta0 << ", " << r.segments
              << " segments re-propagated from every node and over the transfer from x(0), DOP853 "
                 "rtol 1e-12)\n";
    PrintChecks(r.checks);
    std::cout << (r.ok() ? "PASSED" : "FAILED") << "\n";
  }
  return r.ok() ? kExitOk : kExitFailure;
}

int RunVerify(const VerifyArgs& a) {
  const std::string format = FileFormat(a.sol);
  if (format == kPoleSitterFormatV1) return RunVerifyPoleSitter(a);
  if (format == kDgeoTransferFormatV1) return RunVerifyDgeoTransfer(a);
  // Defaults from the file's design block (what made it); flags override them.
  std::optional<DesignRecord> rec;
  const Solution sol = ReadSolutionArg("SOL", a.sol, &rec);
  std::string sso_path = a.sso;
  OrbitTable sso;
  if (!sso_path.empty()) {
    try {
      sso = ReadOrbitFile(sso_path);
    } catch (const std::exception& e) {
      throw InputError("--sso '" + sso_path + "': " + e.what());
    }
  } else if (!rec) {
    throw InputError("--sso: the target orbit file is required (the solution has no design block)");
  } else {
    const TargetOrbitRecord* t = rec->target_orbit ? &*rec->target_orbit : nullptr;
    if (rec->target_orbit_file.empty() && t && t->file.empty() && !t->table && t->sso)
      std::cerr << "regenerating the target orbit from the design block's SSO parameters\n";
    try {
      sso =
          RecordedTargetOrbit(*rec, std::filesystem::path(a.sol).parent_path().string(), &sso_path);
    } catch (const DesignRecordIncomplete& e) {
      throw InputError(std::string("--sso: ") + e.what() + "; give --sso FILE");
    }
  }
  // --mission (the paper's when neither it nor a record is there), else the record's.
  std::optional<Mission> given;
  if (!a.mission.empty() || !rec) given = ReadMissionFlag("--mission", a.mission);
  VerifyOptions o;
  try {
    o = VerifyOptionsFor(rec ? &*rec : nullptr, given ? &*given : nullptr);
  } catch (const DesignRecordIncomplete& e) {
    throw InputError(std::string("--mission: ") + e.what() + "; give --mission FILE");
  }
  if (a.no_rate_limit) o.rate_limit = false;
  if (a.no_heo) o.expect_heo = false;
  if (!a.target_offset.empty())
    o.target_time_offset =
        a.target_offset == "P/2"
            ? 0.5 * sso.period
            : FlagField(Field("target_time_offset"), a.target_offset).get<double>();
  if (rec)
    std::cerr << "from the solution's design block: " << rec->command << " " << rec->stage
              << (rec->partial ? " (partial)" : "") << ", target orbit " << sso_path
              << ", target offset " << o.target_time_offset << " TU"
              << (o.rate_limit ? "" : ", no rate limit") << (o.expect_heo ? "" : ", no HEO checks")
              << "\n";
  const VerificationReport r = VerifyTransfer(sol, sso, o);

  if (a.json) {
    nlohmann::json j;
    j["format"] = "sailtraj.verify.v1";
    j["solution"] = a.sol;
    j["sso"] = sso_path;
    j["passed"] = r.ok();
    j["segments"] = r.segments;
    j["failure"] = r.failure;
    nlohmann::json checks = nlohmann::json::array();
    for (const VerifyCheck& c : r.checks)
      checks.push_back({{"name", c.name},
                        {"value", Num(c.value)},
                        {"relation", c.relation},
                        {"bound", Num(c.bound)},
                        {"tolerance", Num(c.tolerance)},
                        {"unit", c.unit},
                        {"pass", c.pass},
                        {"detail", c.detail}});
    j["checks"] = checks;
    j["figures"] = {{"transfer_days", Num(r.transfer_days)},
                    {"max_mismatch", Num(r.max_mismatch_du)},
                    {"max_position_mismatch_km", Num(r.max_position_mismatch_km)},
                    {"max_velocity_mismatch_m_s", Num(r.max_velocity_mismatch_m_s)},
                    {"min_earth_altitude_km", Num(r.min_earth_altitude_km)},
                    {"min_moon_altitude_km", Num(r.min_moon_altitude_km)},
                    {"max_rate_deg_per_day", Num(r.max_rate_deg_per_day)},
                    {"max_cone_deg", Num(r.max_cone_deg)},
                    {"arrival_state_error", Num(r.arrival_state_error)},
                    {"arrival_control_error", Num(r.arrival_control_error)},
                    {"departure_altitude_km", Num(r.departure_altitude_km)},
                    {"perigee_altitude_km", Num(r.perigee_altitude_km)},
                    {"apogee_altitude_km", Num(r.apogee_altitude_km)},
                    {"inclination_deg", Num(r.departure.i * kRadToDeg)},
                    {"argp_deg", Num(r.departure.argp * kRadToDeg)},
                    {"raan_deg", Num(r.departure.raan * kRadToDeg)},
                    {"phi20_deg", Num(sol.phi20_deg)}};
    std::cout << j.dump(1) << "\n";
  } else {
    std::cout << "Verification of " << a.sol << " against " << sso_path << " (" << r.segments
              << " segments re-propagated, DOP853 rtol 1e-12)\n";
    std::cout << std::left << std::setw(22) << "check" << std::right << std::setw(15) << "value"
              << std::setw(4) << "" << std::left << std::setw(24) << "bound" << std::setw(12)
              << "unit" << std::setw(6) << "pass"
              << "detail\n";
    for (const VerifyCheck& c : r.checks) {
      std::string bound = "-";
      if (c.relation == "=")
        bound = "= " + Short(c.bound) + " +- " + Short(c.tolerance);
      else if (c.relation != "info")
        bound = c.relation + " " + Short(c.bound) +
                (c.tolerance > 0 ? (c.relation == "<=" ? " + " : " - ") + Short(c.tolerance) : "");
      std::cout << std::left << std::setw(22) << c.name << std::right << std::setw(15)
                << Short(c.value) << std::setw(4) << "" << std::left << std::setw(24) << bound
                << std::setw(12) << c.unit << std::setw(6)
                << (c.relation == "info" ? ""
                    : c.pass             ? "ok"
                                         : "FAIL")
                << c.detail << "\n";
    }
    if (!r.failure.empty()) std::cout << "propagation failure: " << r.failure << "\n";
    std::cout << (r.ok() ? "PASSED" : "FAILED") << "\n";
  }
  return r.ok() ? kExitOk : kExitFailure;
}

}  // namespace

void RegisterVerifyCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<VerifyArgs>();
  auto* sub = app.add_subcommand(
      "verify",
      "Verify a transfer solution independently: re-propagate every segment (DOP853, rtol "
      "1e-12) under its own semilinear control (Eq. 31), check the node mismatch, the minimum "
      "Earth/Moon altitudes along the arcs (Eqs. 43-44), the sail rotation rate (Eq. 45), the "
      "cone angle (Eq. 38), arrival on the target orbit (Eq. 46) and the departure HEO "
      "(Eq. 47, Sec. 7.3). A pole-sitter solution (sailtraj.polesitter.v1, sailtraj "
      "pole-sitter) is re-propagated under its own controls and checked for the dynamics, the "
      "polar axis, d_max / d_min, the cone limit 0..90 deg and the final mass. A hybrid "
      "displaced-GEO transfer (sailtraj.dgeo_transfer.v1 with beta0 > 0, sailtraj dgeo "
      "transfer) is re-propagated segment by segment and from its start, and checked for its "
      "ends, |d| = 1, the thrust limit, |n| = 1, n.r_s >= 0, tf and the propellant. Exit 0 all "
      "checks pass, 1 a check fails, 2 bad input.");
  sub->add_option("SOL", args->sol,
                  "solution file (sailtraj.solution.v1, sailtraj.polesitter.v1 or a hybrid "
                  "sailtraj.dgeo_transfer.v1)")
      ->required()
      ->type_name("FILE");
  sub->add_option("--sso", args->sso,
                  "target orbit file (sailtraj.orbit.v1); default: the one the solution's "
                  "design block names, regenerates or embeds")
      ->type_name("FILE");
  sub->add_flag("--no-rate-limit", args->no_rate_limit,
                "report the rotation rate without checking it against 20 deg/day");
  sub->add_flag("--no-heo", args->no_heo,
                "skip the HEO checks (perigee 250 km, i 6 deg, argp 178 deg): GEO/perigee-stage "
                "solutions");
  sub->add_option("--target-offset", args->target_offset,
                  "compare the arrival with the orbit at t_f + this [TU], or P/2 (half the "
                  "orbit period: spacecraft 2); default 0")
      ->type_name("TU|P/2");
  sub->add_option("--mission", args->mission,
                  "mission file (sailtraj.mission.v1): its altitude limits, rate limit, parking "
                  "orbit and Earth GM are checked (default: the one the solution's design block "
                  "records; the paper's for a file without one)")
      ->type_name("FILE");
  sub->add_flag("--json", args->json, "print one JSON object instead of the table");
  sub->callback([args, exit_code] { *exit_code = RunVerify(*args); });
}

}  // namespace sailtraj::cli
