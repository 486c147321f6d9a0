// Tests of scenarios/orbits/orbit_continuation.h's conventions: the result has the shared
// shape (lib/outcome.h) and the options validate by bool Validate(std::string*).
#include "sailtraj/scenarios/orbits/orbit_continuation.h"

#include <gtest/gtest.h>

#include <string>

#include "sailtraj/lib/outcome.h"

namespace sailtraj {
namespace {

TEST(OrbitContinuation, ResultHasTheSharedShape) {
  static_assert(ResultShape<ContinuationResult>);
  const ContinuationResult r;
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.wall_s, 0.0);
}

TEST(OrbitContinuation, OptionsNameTheFieldAndValue) {
  ContinuationOptions o;
  std::string why;
  EXPECT_TRUE(o.Validate(&why)) << why;
  EXPECT_TRUE(why.empty());
  o.shrink = 1.5;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "shrink = 1.5 must lie in (0, 1)");
  EXPECT_EQ(o.Validate(), why);
}

TEST(OrbitContinuation, InvalidInputIsAStatusWithAMessage) {
  PeriodicOrbit start;
  ContinuationOptions o;
  o.max_attempts = 0;
  const ContinuationResult r =
      ContinueOrbit(start, ContinuationParameter::kA0, 0.1, o, ShootingOptions());
  EXPECT_EQ(r.status, ContinuationStatus::kInvalidInput);
  EXPECT_EQ(r.message, "max_attempts = 0 must be >= 1");
  EXPECT_GE(r.wall_s, 0.0);
}

}  // namespace
}  // namespace sailtraj
