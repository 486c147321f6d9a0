// The result structs of scenarios/orbits have the shape of lib/outcome.h (status, message,
// wall_s, ok()); the shared-Status ones start not run.
#include <gtest/gtest.h>

#include <cmath>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/orbits/orbit_family.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/orbits/periodic_orbit.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj {
namespace {

static_assert(ResultShape<CorrectionSummary>);
static_assert(ResultShape<OrbitAnalysis>);
static_assert(ResultShape<FamilyResult>);
static_assert(ResultShape<OrbitStateResult>);
static_assert(ResultShape<SsoResult>);

TEST(ResultShape, OrbitResultsStartNotOk) {
  EXPECT_FALSE(CorrectionSummary().ok());
  EXPECT_FALSE(OrbitStateResult().ok());
  EXPECT_EQ(OrbitAnalysis().status, Status::kNotRun);
  EXPECT_EQ(FamilyResult().status, Status::kNotRun);
  EXPECT_EQ(SsoResult().status, Status::kNotRun);
  CorrectionSummary c;
  c.status = CorrectionStatus::kConverged;
  EXPECT_TRUE(c.ok());
  EXPECT_EQ(c.converged(), c.ok());
}

TEST(ResultShape, OrbitStateAtSaysWhyNot) {
  const OrbitStateResult r = OrbitStateAt(OrbitTable(), std::nan(""));
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.status, PropagationStatus::kNonFinite);
  EXPECT_FALSE(r.message.empty());
  EXPECT_GE(r.wall_s, 0.0);
}

TEST(ResultShape, InvalidCorrectionInputIsAStatusWithAMessage) {
  PeriodicOrbit orbit;  // period 0: invalid
  const CorrectionSummary s = CorrectSymmetricOrbit(ShootingOptions(), &orbit);
  EXPECT_EQ(s.status, CorrectionStatus::kInvalidInput);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("period = 0"), std::string::npos) << s.message;
  EXPECT_GE(s.wall_s, 0.0);
}

}  // namespace
}  // namespace sailtraj
