// What a design block records of its target orbit and what verification takes from it
// (scenarios/formats/design_record.h): the orbit file, the SSO parameters that regenerate the
// table to the bit, or the table itself, each checked against the recorded fingerprint; the
// mission's constraints; and errors naming what a record lacks.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "sailtraj/scenarios/formats/design_record.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

const std::string kData = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/";

const OrbitTable& Theta0() {
  static const OrbitTable o = ReadOrbitFile(kData + "verify_sso_theta0.json");
  return o;
}

// The record as a file holds it and reads it back.
DesignRecord RoundTrip(const DesignRecord& d) {
  static const Solution reference = ReadSolutionFile(kData + "verify_heo_0125_w1.json");
  Solution s = reference;
  s.design = DesignRecordToJson(d);
  return *DesignRecordOf(SolutionFromText(SolutionToText(s), "<test>"));
}

TEST(DesignRecordTarget, TheFingerprintSeesOneUlp) {
  OrbitTable o = Theta0();
  const std::string f = OrbitFingerprint(o);
  EXPECT_EQ(f.size(), 16u);
  EXPECT_EQ(OrbitFingerprint(OrbitFromJson(OrbitToJson(o))), f);  // the file keeps the bits
  o.x[200](2) = std::nextafter(o.x[200](2), 1.0);
  EXPECT_NE(OrbitFingerprint(o), f);
}

TEST(DesignRecordTarget, EachFormRoundTripsAndResolves) {
  Mission m;
  m.transfer.rate_limit = false;
  m.transfer.inclination_deg = 28.5;
  // A generated orbit: the mission's SSO parameters, regenerated to the recorded bits.
  const SsoResult g = GenerateSso(m.sso);
  ASSERT_TRUE(g.ok()) << g.message;
  DesignRecord d;
  d.stage = "heo";
  d.mission = m;
  d.target_orbit = TargetOrbitRecordOf("", m, &g.table);
  ASSERT_TRUE(d.target_orbit->sso.has_value());
  const DesignRecord back = RoundTrip(d);
  ASSERT_TRUE(back.target_orbit && back.target_orbit->sso);
  EXPECT_EQ(back.target_orbit->fingerprint, OrbitFingerprint(g.table));
  std::string from;
  const OrbitTable regenerated = RecordedTargetOrbit(back, "", &from);
  EXPECT_EQ(OrbitToJson(regenerated), OrbitToJson(g.table));
  EXPECT_NE(from.find("regenerated"), std::string::npos) << from;
  // The mission's constraints, its rate-limit mode and parking orbit, and the HEO checks.
  const VerifyOptions v = RecordedVerifyOptions(back);
  EXPECT_FALSE(v.rate_limit);
  EXPECT_EQ(v.inclination_deg, 28.5);
  EXPECT_TRUE(v.expect_heo);

  // A table of unknown origin: embedded, given back to the bit.
  DesignRecord e = d;
  e.target_orbit = EmbeddedTargetOrbit(Theta0());
  EXPECT_EQ(OrbitToJson(RecordedTargetOrbit(RoundTrip(e))), OrbitToJson(Theta0()));

  // A file, relative to the solution's folder when it is not found as given.
  const auto dir = std::filesystem::temp_directory_path() / "sailtraj_design_record_target";
  std::filesystem::create_directories(dir);
  WriteOrbitFile(Theta0(), (dir / "orbit.json").string());
  DesignRecord f = d;
  f.target_orbit_file = "orbit.json";
  f.target_orbit = TargetOrbitRecordOf("orbit.json", m, &Theta0());
  EXPECT_EQ(OrbitFingerprint(RecordedTargetOrbit(RoundTrip(f), dir.string())),
            OrbitFingerprint(Theta0()));
}

TEST(DesignRecordTarget, WhatIsMissingOrWrongIsNamed) {
  DesignRecord d;  // an older block: no target_orbit, no file, no mission
  d.stage = "heo";
  try {
    RecordedTargetOrbit(RoundTrip(d));
    FAIL() << "no error";
  } catch (const DesignRecordIncomplete& e) {
    EXPECT_NE(std::string(e.what()).find("names no target orbit"), std::string::npos) << e.what();
  }
  try {
    RecordedVerifyOptions(d);
    FAIL() << "no error";
  } catch (const DesignRecordIncomplete& e) {
    EXPECT_NE(std::string(e.what()).find("design.mission"), std::string::npos) << e.what();
  }
  // Parameters that do not regenerate the recorded orbit (here: another Sun phase).
  d.mission = Mission();
  d.target_orbit = TargetOrbitRecordOf("", *d.mission, &Theta0());
  try {
    RecordedTargetOrbit(RoundTrip(d));
    FAIL() << "no error";
  } catch (const DesignRecordIncomplete& e) {
    EXPECT_NE(std::string(e.what()).find("is not the one the design used"), std::string::npos)
        << e.what();
  }
  DesignRecord u = d;
  u.target_orbit_file = "/nonexistent/sso.json";
  u.target_orbit = TargetOrbitRecordOf(u.target_orbit_file, *d.mission);
  EXPECT_THROW(RecordedTargetOrbit(u), DesignRecordIncomplete);
  // A malformed block names its field.
  Solution s = ReadSolutionFile(kData + "verify_heo_0125_w1.json");
  s.design = DesignRecordToJson(d);
  s.design["target_orbit"]["sso"]["theta_s0"] = 1.0;
  try {
    DesignRecordOf(s);
    FAIL() << "no error";
  } catch (const MissionFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("design.target_orbit.sso.theta_s0"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sailtraj
