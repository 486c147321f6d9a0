#include "sailtraj/lib/check.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "sailtraj/lib/constants.h"

namespace sailtraj {

Check MakeCheck(std::string name, double value, std::string relation, double bound,
                double tolerance, std::string unit, std::string detail, bool angle) {
  Check c;
  c.name = std::move(name);
  c.value = value;
  c.bound = bound;
  c.tolerance = tolerance;
  c.relation = std::move(relation);
  c.unit = std::move(unit);
  c.detail = std::move(detail);
  if (c.relation == "info") {
    c.pass = true;
  } else if (!std::isfinite(value)) {
    c.pass = false;
  } else if (c.relation == "<=") {
    c.pass = value <= bound + tolerance;
  } else if (c.relation == ">=") {
    c.pass = value >= bound - tolerance;
  } else {  // "="
    const double diff =
        angle ? std::abs(std::remainder((value - bound) * kDegToRad, 2.0 * std::numbers::pi)) *
                    kRadToDeg
              : std::abs(value - bound);
    c.pass = diff <= tolerance;
  }
  return c;
}

bool AllPass(const std::vector<Check>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.pass; });
}

const Check* FindCheck(const std::vector<Check>& checks, std::string_view name) {
  for (const Check& c : checks)
    if (c.name == name) return &c;
  return nullptr;
}

std::string FailedCheckNames(const std::vector<Check>& checks) {
  std::string failed;
  for (const Check& c : checks)
    if (!c.pass) failed += (failed.empty() ? "" : ", ") + c.name;
  return failed;
}

}  // namespace sailtraj
