#include "sailtraj/scenarios/cli/cli_util.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>

#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj::cli {

double ParseNumber(const std::string& flag, const std::string& text) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw InputError(flag + ": '" + text + "' is not a number");
  }
  if (used != text.size()) throw InputError(flag + ": '" + text + "' is not a number");
  if (!std::isfinite(v)) throw InputError(flag + ": '" + text + "' is not finite");
  return v;
}

std::vector<double> ParseNumberList(const std::string& flag, const std::string& text, int count) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(ParseNumber(flag, item));
  if (!text.empty() && text.back() == ',') out.push_back(ParseNumber(flag, ""));
  if (static_cast<int>(out.size()) != count)
    throw InputError(flag + ": expected " + std::to_string(count) +
                     " comma-separated numbers, got " + std::to_string(out.size()) + " in '" +
                     text + "'");
  return out;
}

void RequireFinite(const std::string& flag, double value, bool positive) {
  if (!std::isfinite(value))
    throw InputError(flag + ": value " + std::to_string(value) + " is not finite");
  if (positive && !(value > 0)) {
    std::ostringstream os;
    os << flag << ": value " << value << " must be positive";
    throw InputError(os.str());
  }
}

double ParseSunPhase(const std::string& flag, const std::string& text) {
  if (text == "pi") return std::numbers::pi;
  try {
    return ParseNumber(flag, text);
  } catch (const InputError&) {
    throw InputError(flag + ": '" + text + "' is not an angle in rad (a number, or pi)");
  }
}

double ParseSymmetricSunPhase(const std::string& flag, const std::string& text) {
  const double theta = text == "pi" ? std::numbers::pi : ParseNumber(flag, text);
  if (std::abs(std::remainder(theta, std::numbers::pi)) > 1e-6)
    throw InputError(flag + ": '" + text +
                     "' must be 0 or pi (3.141592653589793) rad: the symmetric formulation "
                     "needs the Sun on the x-axis at the northern tip");
  // Snap to exactly 0 or pi so that the model is exactly symmetric.
  return std::abs(std::remainder(theta, 2.0 * std::numbers::pi)) < 1.0 ? 0.0 : std::numbers::pi;
}

nlohmann::json FlagField(const FieldSpec& field, const std::string& text) {
  try {
    const nlohmann::json v = FieldValueFromText(field, text);
    return CheckField(field, v, v.is_string() ? "" : text);  // a word quoted as JSON quotes it
  } catch (const FieldError& e) {
    throw InputError(e.what());
  }
}

nlohmann::json FlagFieldAnyCase(const FieldSpec& field, const std::string& text) {
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
  };
  for (const std::string& choice : field.choices)
    if (lower(choice) == lower(text)) return FlagField(field, choice);
  return FlagField(field, text);
}

void ApplySetFlags(const std::vector<std::string>& items, Mission* mission) {
  for (const std::string& item : items) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError("--set: '" + item + "' is not KEY=VALUE");
    const std::string key = item.substr(0, eq);
    const FieldSpec* f = FindKeyword(key);
    if (!f || !f->in_mission || f->name == "guess_grid.windows_pi")
      throw InputError("--set: '" + key +
                       "' is not a mission field that takes one value (docs/mission-format.md; "
                       "lists and files are given in a mission file)");
    try {
      const std::string text = item.substr(eq + 1);
      const nlohmann::json v = FieldValueFromText(*f, text);
      SetMissionField(mission, *f, v, v.is_string() ? "" : text);
    } catch (const FieldError& e) {
      throw InputError(e.what());
    }
  }
  try {
    CheckMissionFields(*mission);
  } catch (const FieldError& e) {
    throw InputError(e.what());
  }
  if (std::string e; !mission->transfer.Validate(&e)) throw InputError("--set: " + e);
}

OrbitTable ReadOrbitFlag(const std::string& flag, const std::string& path) {
  try {
    return ReadOrbitFile(path);
  } catch (const std::exception& e) {
    throw InputError(flag + ": " + e.what());
  }
}

Solution ReadSolutionArg(const std::string& what, const std::string& path,
                         std::optional<DesignRecord>* record) {
  try {
    Solution sol = ReadSolutionFile(path);
    if (record) *record = DesignRecordOf(sol);
    return sol;
  } catch (const std::exception& e) {
    throw InputError(what + " '" + path + "': " + e.what());
  }
}

Mission ReadMissionFlag(const std::string& flag, const std::string& path) {
  if (path.empty()) return Mission();
  try {
    return ReadMissionFile(path);
  } catch (const std::exception& e) {
    throw InputError(flag + ": " + e.what());
  }
}

OrbitTable DesignTarget(const Mission& mission, const std::string& sso_path) {
  if (!sso_path.empty()) {
    const OrbitTable o = ReadOrbitFlag("--sso", sso_path);
    if (mission.a0_given && o.model.a0 != mission.a0)
      throw InputError("--sso: the orbit's a0 " + ShortestText(o.model.a0) +
                       " differs from the mission's a0 " + ShortestText(mission.a0));
    return o;
  }
  if (mission.target_orbit_file.empty())
    std::cerr << "sailtraj: generating the mission's target orbit (a0 = " << mission.sso.a0
              << "; give --sso FILE to reuse one)\n";
  try {
    return LoadTargetOrbit(mission);
  } catch (const MissionFormatError& e) {
    throw InputError(std::string("--mission: ") + e.what());
  }
}

AtomicOutputFile::AtomicOutputFile(std::string flag, std::string path)
    : flag_(std::move(flag)), path_(std::move(path)) {
  if (path_.empty()) throw InputError(flag_ + ": empty output path");
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path_, ec)) throw InputError(flag_ + ": '" + path_ + "' is a directory");
  tmp_path_ = path_ + ".tmp." + std::to_string(::getpid());
  out_.open(tmp_path_, std::ios::out | std::ios::trunc);
  if (!out_) throw InputError(flag_ + ": cannot write '" + path_ + "'");
  out_.precision(17);
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_path_.c_str());
  }
}

void AtomicOutputFile::Commit() {
  out_.flush();
  if (!out_) throw std::runtime_error("writing '" + path_ + "' failed");
  out_.close();
  std::error_code ec;
  std::filesystem::rename(tmp_path_, path_, ec);
  if (ec) throw std::runtime_error("cannot rename onto '" + path_ + "': " + ec.message());
  committed_ = true;
}

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void OnInterrupt(int) {
  if (g_interrupted) std::_Exit(kExitInterrupted);  // the second Ctrl-C: at once
  g_interrupted = 1;
}

}  // namespace

void InstallInterruptHandler() { std::signal(SIGINT, OnInterrupt); }

bool InterruptRequested() { return g_interrupted != 0; }

std::string PartialPath(const std::string& out) {
  const std::string ext = ".json";
  const bool json =
      out.size() > ext.size() && out.compare(out.size() - ext.size(), ext.size(), ext) == 0;
  return (json ? out.substr(0, out.size() - ext.size()) : out) + ".partial.json";
}

}  // namespace sailtraj::cli
