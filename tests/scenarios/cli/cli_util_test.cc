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

// A flag of the table: the field's message, the value as typed.
TEST(CliUtil, FlagFieldGivesTheTablesMessage) {
  EXPECT_EQ(FlagField(Field("family.steps"), "1").get<int>(), 1);
  EXPECT_EQ(FlagField(Field("sso.revolutions"), "0").get<int>(), 0);
  EXPECT_EQ(FlagField(Field("family.alpha_deg"), "-35.26").get<double>(), -35.26);
  EXPECT_EQ(FlagField(Field("family.alpha_deg"), "90").get<double>(), 90.0);
  EXPECT_EQ(InputErrorText([] { FlagField(Field("family.alpha_deg"), "91"); }),
            "family.alpha_deg: value 91 is outside [-90, 90] deg");
  EXPECT_EQ(InputErrorText([] { FlagField(Field("family.steps"), "1e7"); }),
            "family.steps: expected an integer, got 1e7");
  EXPECT_EQ(InputErrorText([] { FlagField(Field("family.steps"), "two"); }),
            "family.steps: expected an integer, got \"two\"");
}

}  // namespace
}  // namespace sailtraj::cli
