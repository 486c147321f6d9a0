// Tests of scenarios/optimize/'s conventions: the optimiser's results have the shared shape
// (lib/outcome.h), its options validate by bool Validate(std::string*) with the messages of
// before, and unusable input is Status::kInvalidInput with the message (never a throw). The
// optimisations themselves run in the CLI's and the Python tests.
#include "sailtraj/scenarios/optimize/transfer_optimizer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/optimize/pair_optimizer.h"

namespace sailtraj {
namespace {

TEST(TransferOptimizer, ResultsHaveTheSharedShape) {
  static_assert(ResultShape<OptimizeResult>);
  static_assert(ResultShape<PairOptimizeResult>);
  const OptimizeResult r;
  EXPECT_EQ(r.status, Status::kNotRun);
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.bad_input());
}

TEST(TransferOptimizer, OptionsNameTheFieldAndValue) {
  OptimizeOptions o;
  std::string why = "untouched";
  EXPECT_TRUE(o.Validate(&why)) << why;
  EXPECT_TRUE(why.empty());
  o.min_sail_days = -2;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "min_sail_days: value -2 must be > 0");
  o.min_sail_days = 1;
  o.objective = TransferObjective::kMinApogee;
  o.latest_departure_tu = 3.0;
  EXPECT_FALSE(o.Validate(nullptr));
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "latest_departure_tu: a departure bound needs objective min-time");
}

TEST(TransferOptimizer, UnusableInputIsInvalidInputWithTheMessage) {
  OptimizeOptions o;
  o.feasibility_tolerance = 0;
  const OptimizeResult bad_options = OptimizeTransfer(Solution(), nullptr, 0.0, o);
  EXPECT_EQ(bad_options.status, Status::kInvalidInput);
  EXPECT_TRUE(bad_options.bad_input());
  EXPECT_EQ(bad_options.message, "feasibility_tolerance: value 0 must be > 0");
  const OptimizeResult no_transfer = OptimizeTransfer(Solution(), nullptr, 0.0, OptimizeOptions());
  EXPECT_TRUE(no_transfer.bad_input());
  EXPECT_EQ(no_transfer.message.rfind("the solution is not a transfer", 0), 0u)
      << no_transfer.message;
  EXPECT_FALSE(no_transfer.solution.has_value());
}

}  // namespace
}  // namespace sailtraj
