// Orbit families (scenarios/orbits/orbit_family.h): the natural family member whose period is
// two thirds of two synodic periods (REFERENCE.md's tabulated tip state), the sail family's
// members, member orbit tables, and option checks.
#include "sailtraj/scenarios/orbits/orbit_family.h"

#include <gtest/gtest.h>

#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "support/validation_message.h"

namespace sailtraj {
namespace {

using testing::ValidationMessage;

TEST(OrbitFamily, NaturalMemberAtTheTabulatedTipHeightHasTheTabulatedPeriod) {
  // REFERENCE.md: tip [0.9784508971820044, 0, 0.2658305477407798, 0, 0.1427754126775297, 0],
  // single-revolution period 2 P_syn / 3 = 4.527442936431464 (closes to 4e-13).
  FamilyOptions o;
  o.z0_min = 0.2658305477407798;
  o.z0_max = 0.28;
  o.steps = 1;
  int seen = 0;
  const FamilyResult r = ContinueFamily(o, [&](const FamilyMember&) { ++seen; });
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.members.size(), 2u);
  EXPECT_EQ(seen, 2);
  const PeriodicOrbit& m = r.members[0].orbit;
  // The corrector's tolerance (~1e-12 on the defects) bounds the period to ~1e-9.
  EXPECT_NEAR(m.problem.period, 4.527442936431464, 1e-8);
  EXPECT_NEAR(m.tip()(0), 0.9784508971820044, 1e-8);
  EXPECT_NEAR(m.tip()(4), 0.1427754126775297, 1e-8);
  // Taller members have longer periods on this branch (REFERENCE.md: rising to ~6.26).
  EXPECT_GT(r.members[1].orbit.problem.period, m.problem.period);
}

TEST(OrbitFamily, SailFamilyMembersBecomeValidOrbitFiles) {
  FamilyOptions o;
  o.a0_max = 0.02;
  o.steps = 2;
  const FamilyResult r = ContinueFamily(o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.members.size(), 3u);
  EXPECT_EQ(r.members[0].parameter, 0.0);
  EXPECT_EQ(r.members[2].parameter, 0.02);
  EXPECT_EQ(r.members[2].orbit.problem.model.a0, 0.02);
  const OrbitTable t = FamilyMemberTable(r.members[2], 200);
  EXPECT_NO_THROW(ValidateOrbitTable(t, "member"));
  EXPECT_EQ(t.t.size(), 201u);
  EXPECT_NEAR(t.period, 2.0 * kSynodicPeriodTu, 1e-12);  // the sail family's fixed period
  // Periodic: the table ends where it starts.
  EXPECT_LT((t.x.back() - t.x.front()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(OrbitFromJson(OrbitToJson(t)).x, t.x);
  EXPECT_THROW(FamilyMemberTable(r.members[0], 10), std::invalid_argument);
}

TEST(OrbitFamily, InvalidOptionsNameTheField) {
  auto message = [](const FamilyOptions& o) { return ValidationMessage(o); };
  FamilyOptions o;
  o.z0_max = 0.01;
  EXPECT_NE(message(o).find("z0_max"), std::string::npos);
  o = FamilyOptions();
  o.a0_max = 0.1;
  o.point = CollinearPoint::kL1;
  EXPECT_NE(message(o).find("L2 only"), std::string::npos);
  o = FamilyOptions();
  o.a0_max = 0.1;
  o.theta_s0 = 1.0;
  EXPECT_NE(message(o).find("theta_s0"), std::string::npos);
  EXPECT_THROW(ContinueFamily(o), std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
