// The message of an options struct's Validate(&message), for tests of option checks.
#pragma once

#include <gtest/gtest.h>

#include <string>

namespace sailtraj::testing {

// The message of Validate(&message), empty when valid (checking that the two agree).
template <typename Options>
std::string ValidationMessage(const Options& o) {
  std::string message;
  const bool valid = o.Validate(&message);
  EXPECT_EQ(valid, message.empty()) << message;
  return message;
}

}  // namespace sailtraj::testing
