// The one check type (lib/check.h): each relation against its closed-form verdict, the
// tolerance on either side, non-finite values, the wrapped angle difference and the helpers.
#include "sailtraj/lib/check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace sailtraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Check, RelationsWithTheirTolerance) {
  EXPECT_TRUE(MakeCheck("a", 1.0, "<=", 1.0, 0.0, "-").pass);
  EXPECT_FALSE(MakeCheck("a", 1.5, "<=", 1.0, 0.4, "-").pass);
  EXPECT_TRUE(MakeCheck("a", 1.5, "<=", 1.0, 0.5, "-").pass);
  EXPECT_TRUE(MakeCheck("a", 0.5, ">=", 1.0, 0.5, "-").pass);
  EXPECT_FALSE(MakeCheck("a", 0.4, ">=", 1.0, 0.5, "-").pass);
  EXPECT_TRUE(MakeCheck("a", 2.05, "=", 2.0, 0.1, "-").pass);
  EXPECT_FALSE(MakeCheck("a", 1.85, "=", 2.0, 0.1, "-").pass);
}

TEST(Check, InfoAlwaysPassesAndNonFiniteNeverOtherwise) {
  EXPECT_TRUE(MakeCheck("i", kNaN, "info", 0, 0, "kg").pass);
  for (const char* rel : {"<=", ">=", "="}) {
    EXPECT_FALSE(MakeCheck("n", kNaN, rel, 0, 1e300, "-").pass) << rel;
    EXPECT_FALSE(MakeCheck("n", kInf, rel, 0, 1e300, "-").pass) << rel;
    EXPECT_FALSE(MakeCheck("n", -kInf, rel, 0, 1e300, "-").pass) << rel;
  }
}

TEST(Check, AnglesCompareOnTheWrappedDifference) {
  // 359.5 deg against 0.5 deg: 1 deg apart across the wrap, 359 deg apart without it.
  EXPECT_TRUE(MakeCheck("argp", 359.5, "=", 0.5, 1.0 + 1e-12, "deg", "", true).pass);
  EXPECT_FALSE(MakeCheck("argp", 359.5, "=", 0.5, 1.0 + 1e-12, "deg").pass);
  EXPECT_FALSE(MakeCheck("argp", 178.0, "=", 0.0, 1.0, "deg", "", true).pass);
}

TEST(Check, HelpersFindAndName) {
  std::vector<Check> checks = {MakeCheck("x", 1, "<=", 2, 0, "-", "phase 0"),
                               MakeCheck("y", 3, "<=", 2, 0, "-"),
                               MakeCheck("z", 0, ">=", 1, 0, "-")};
  EXPECT_FALSE(AllPass(checks));
  EXPECT_EQ(FailedCheckNames(checks), "y, z");
  ASSERT_NE(FindCheck(checks, "x"), nullptr);
  EXPECT_EQ(FindCheck(checks, "x")->detail, "phase 0");
  EXPECT_EQ(FindCheck(checks, "w"), nullptr);
  checks.resize(1);
  EXPECT_TRUE(AllPass(checks));
  EXPECT_EQ(FailedCheckNames(checks), "");
  EXPECT_TRUE(AllPass({}));
}

}  // namespace
}  // namespace sailtraj
