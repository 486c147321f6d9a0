#include "sailtraj/lib/outcome.h"

#include <array>
#include <utility>

namespace sailtraj {
namespace {

constexpr std::array<std::pair<Status, std::string_view>, 6> kStatusText = {{
    {Status::kNotRun, "not-run"},
    {Status::kOk, "ok"},
    {Status::kNotConverged, "not-converged"},
    {Status::kInvalidInput, "invalid-input"},
    {Status::kAborted, "aborted"},
    {Status::kFailed, "failed"},
}};

}  // namespace

std::string ToString(Status status) {
  for (const auto& [value, text] : kStatusText)
    if (value == status) return std::string(text);
  return "unknown";
}

bool FromString(std::string_view text, Status* status) {
  for (const auto& [value, name] : kStatusText)
    if (name == text) {
      *status = value;
      return true;
    }
  return false;
}

}  // namespace sailtraj
