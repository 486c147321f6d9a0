// The one convention of options validation in sailtraj: an options struct has
//   bool Validate(std::string* message) const;
// true when the options are valid; else false and *message (when message is not null) names
// the field and its value. ValidIfEmpty ends such a function from the text of the first
// problem found (empty when there is none).
#pragma once

#include <string>

namespace sailtraj {

inline bool ValidIfEmpty(const std::string& problem, std::string* message) {
  if (problem.empty()) return true;
  if (message) *message = problem;
  return false;
}

}  // namespace sailtraj
