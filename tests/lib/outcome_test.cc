// The shared result shape (lib/outcome.h): every Status round-trips through its text, and the
// shape's members mean what they say.
#include "sailtraj/lib/outcome.h"

#include <gtest/gtest.h>

#include <set>

namespace sailtraj {
namespace {

TEST(Outcome, EveryStatusRoundTripsThroughItsText) {
  std::set<std::string> seen;
  for (Status s : {Status::kNotRun, Status::kOk, Status::kNotConverged, Status::kInvalidInput,
                   Status::kAborted, Status::kFailed}) {
    const std::string text = ToString(s);
    EXPECT_NE(text, "unknown");
    EXPECT_TRUE(seen.insert(text).second) << "two statuses print as " << text;
    Status back = Status::kNotRun;
    ASSERT_TRUE(FromString(text, &back)) << text;
    EXPECT_EQ(back, s);
  }
  Status untouched = Status::kAborted;
  EXPECT_FALSE(FromString("converged", &untouched));
  EXPECT_EQ(untouched, Status::kAborted);
}

TEST(Outcome, StartsNotRunAndIsOkOnlyWhenOk) {
  static_assert(ResultShape<Outcome>);
  Outcome o;
  EXPECT_EQ(o.status, Status::kNotRun);
  EXPECT_FALSE(o.ok());
  EXPECT_EQ(o.wall_s, 0.0);
  for (Status s :
       {Status::kNotConverged, Status::kInvalidInput, Status::kAborted, Status::kFailed}) {
    o.status = s;
    EXPECT_FALSE(o.ok()) << ToString(s);
  }
  o.status = Status::kOk;
  EXPECT_TRUE(o.ok());
}

}  // namespace
}  // namespace sailtraj
