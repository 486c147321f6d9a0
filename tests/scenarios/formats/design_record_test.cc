// The design block of solution files (scenarios/formats/design_record.h): written only when
// present (older files read and write as before), read back field for field, and wrong types
// named.
#include "sailtraj/scenarios/formats/design_record.h"

#include <gtest/gtest.h>

namespace sailtraj {
namespace {

const Solution& Reference() {
  static const Solution s =
      ReadSolutionFile(std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_heo_0125_w1.json");
  return s;
}

TEST(DesignRecord, AFileWithoutABlockWritesAsBefore) {
  const Solution& s = Reference();
  EXPECT_TRUE(s.design.empty());
  EXPECT_FALSE(DesignRecordOf(s).has_value());
  EXPECT_EQ(SolutionToJson(s).count("design"), 0u);
}

TEST(DesignRecord, TheBlockRoundTripsThroughTheFile) {
  DesignRecord d;
  d.command = "pair";
  d.stage = "pair";
  d.reason = "completed";
  d.guess = 52;
  d.arrival_phase = 0.3;
  d.window = 1;
  d.window_tu = 4 * 3.141592653589793;
  d.target_orbit_file = "out/sso.json";
  d.target_time_offset = 6.791164404647196;
  d.sc1_solution = "out/transfer_52.json";
  d.departure.a_km = 200000;
  d.departure.e = 0.96;
  d.transfer_days = 67.54;
  d.iterations = 412;
  d.wall_s = 23.5;
  Mission m;
  m.transfer.inclination_deg = 28.5;
  d.mission = m;
  Solution s = Reference();
  s.design = DesignRecordToJson(d);
  const Solution back = SolutionFromText(SolutionToText(s), "test");
  const auto r = DesignRecordOf(back);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->command, "pair");
  EXPECT_EQ(r->guess, 52);
  EXPECT_EQ(r->window, 1);
  EXPECT_EQ(r->target_orbit_file, "out/sso.json");
  EXPECT_EQ(r->target_time_offset, d.target_time_offset);  // bit for bit through the text
  EXPECT_EQ(r->sc1_solution, "out/transfer_52.json");
  EXPECT_EQ(r->iterations, 412);
  ASSERT_TRUE(r->mission.has_value());
  EXPECT_EQ(r->mission->transfer.inclination_deg, 28.5);
  EXPECT_EQ(r->mission->VerifyOptionsOf().inclination_deg, 28.5);
  // The rest of the file is untouched by the block.
  EXPECT_EQ(back.phases[1].x, Reference().phases[1].x);
}

TEST(DesignRecord, WrongTypesAreNamed) {
  Solution s = Reference();
  s.design = {{"stage", 3}};
  try {
    DesignRecordOf(s);
    FAIL() << "accepted a numeric stage";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("design.stage"), std::string::npos) << e.what();
  }
  const std::string text = SolutionToText(Reference());
  const std::string bad = text.substr(0, text.rfind('}')) + ", \"design\": [1]}";
  EXPECT_THROW(SolutionFromText(bad, "bad"), SolutionFormatError);
}

}  // namespace
}  // namespace sailtraj
