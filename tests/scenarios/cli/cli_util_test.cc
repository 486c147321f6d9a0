// Tests of the shared flag parsers in scenarios/cli_util.h used by `sailtraj sso` and
// `sailtraj family`: whole counts, bounded numbers and the symmetric Sun phase "0|pi".
#include "sailtraj/scenarios/cli/cli_util.h"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

namespace sailtraj::cli {
namespace {

// The InputError text, or "" when `f` does not throw it.
template <typename F>
std::string InputErrorText(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Has(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

TEST(CliUtil, SunPhaseAcceptsPiAsTextAndSnaps) {
  // Exact results: the parser snaps to the two representable values 0 and pi.
  EXPECT_EQ(ParseSymmetricSunPhase("--theta-s0", "pi"), std::numbers::pi);
  EXPECT_EQ(ParseSymmetricSunPhase("--theta-s0", "3.14159265"), std::numbers::pi);
  EXPECT_EQ(ParseSymmetricSunPhase("--theta-s0", "-3.141592653589793"), std::numbers::pi);
  EXPECT_EQ(ParseSymmetricSunPhase("--theta-s0", "0"), 0.0);
  EXPECT_EQ(ParseSymmetricSunPhase("--theta-s0", "6.283185307179586"), 0.0);
  for (const char* bad : {"1.0", "3.1415", "PI", "pi/2", "", "nan"}) {
    const std::string msg = InputErrorText([&] { ParseSymmetricSunPhase("--theta-s0", bad); });
    EXPECT_TRUE(Has(msg, "--theta-s0")) << bad << ": " << msg;
    EXPECT_TRUE(Has(msg, std::string("'") + bad + "'")) << bad << ": " << msg;
  }
}

TEST(CliUtil, CountIsAWholeNumberInRange) {
  EXPECT_EQ(ParseCount("--steps", "1", 1), 1);
  EXPECT_EQ(ParseCount("--steps", "1e6", 1), 1000000);
  EXPECT_EQ(ParseCount("--revolutions", "0", 0), 0);
  for (const char* bad : {"0", "2.5", "1e7", "-3", "two"}) {
    const std::string msg = InputErrorText([&] { ParseCount("--steps", bad, 1); });
    EXPECT_TRUE(Has(msg, "--steps")) << bad << ": " << msg;
    EXPECT_TRUE(Has(msg, bad)) << bad << ": " << msg;
  }
}

TEST(CliUtil, NumberInRangeNamesTheBounds) {
  EXPECT_EQ(ParseNumberIn("--alpha-deg", "-35.26", -90.0, 90.0), -35.26);
  EXPECT_EQ(ParseNumberIn("--alpha-deg", "90", -90.0, 90.0), 90.0);
  const std::string msg = InputErrorText([] { ParseNumberIn("--alpha-deg", "91", -90.0, 90.0); });
  EXPECT_EQ(msg, "--alpha-deg: '91' must lie in [-90, 90]");
}

}  // namespace
}  // namespace sailtraj::cli
