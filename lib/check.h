// One verification check, the row every report of sailtraj prints (`sailtraj verify`, the
// transfer's and the pole-sitter's re-propagation checks): a value held against a bound by a
// relation, within a tolerance, with its unit and where it was found.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace sailtraj {

struct Check {
  std::string name;
  double value = 0;
  double bound = 0;
  double tolerance = 0;  // "<=": value <= bound + tolerance; ">=": value >= bound - tolerance;
                         // "=": |value - bound| <= tolerance
  std::string relation;  // "<=", ">=", "=" or "info" (reports only; always passes)
  std::string unit;
  bool pass = false;
  std::string detail;  // where (phase / segment) or what; may be empty
};

// A check with `pass` set: "info" always passes, a value that is not finite never passes
// otherwise, and `angle` compares "=" on the difference wrapped to (-180, 180] [deg].
Check MakeCheck(std::string name, double value, std::string relation, double bound,
                double tolerance, std::string unit, std::string detail = {}, bool angle = false);

bool AllPass(const std::vector<Check>& checks);  // true for no checks too
// The first check of that name, or nullptr.
const Check* FindCheck(const std::vector<Check>& checks, std::string_view name);
// The names of the checks that failed, comma-separated ("" when none).
std::string FailedCheckNames(const std::vector<Check>& checks);

}  // namespace sailtraj
