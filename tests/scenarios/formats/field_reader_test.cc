// The field table (scenarios/formats/field_reader.h): every mission field in it reads back
// through the mission reader, keywords map to one field, and the messages quote the value as
// typed with the allowed range.
#include "sailtraj/scenarios/formats/field_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "sailtraj/mesh/solution_export.h"
#include "sailtraj/scenarios/dgeo/dgeo_transfer.h"
#include "sailtraj/scenarios/formats/mission.h"
#include "sailtraj/scenarios/optimize/transfer_optimizer.h"
#include "sailtraj/solver/nlp_solver.h"
#include "sailtraj/solver/sparse_linear_solver.h"

namespace sailtraj {
namespace {

using nlohmann::json;

std::string MessageOf(const FieldSpec& f, const json& v, const std::string& shown = "") {
  try {
    CheckField(f, v, shown);
  } catch (const FieldError& e) {
    return e.what();
  }
  return "";
}

TEST(FieldReader, KeywordsNameOneFieldEach) {
  std::map<std::string, int> count;
  for (const FieldSpec& f : FieldTable())
    if (f.name != "target_orbit.sso.a0") ++count[f.keyword];
  for (const auto& [k, n] : count) EXPECT_EQ(n, 1) << k;
  EXPECT_EQ(FindKeyword("perigee_altitude_km")->name, "parking_orbit.perigee_altitude_km");
  EXPECT_EQ(FindKeyword("perigee-altitude-km")->name, "parking_orbit.perigee_altitude_km");
  EXPECT_EQ(FindKeyword("solver.max_iterations")->name, "solver.max_iterations");
  EXPECT_EQ(FindKeyword("a0")->name, "a0");
  EXPECT_EQ(FindKeyword("nope"), nullptr);
}

// The commands' choices (D132): the table checks the word, the library's FromString maps it,
// so every choice of the table must name one of the enum's values.
template <typename E>
void ExpectChoicesParse(const char* field) {
  for (const std::string& c : Field(field).choices) {
    E e{};
    EXPECT_TRUE(FromString(c, &e)) << field << ": " << c;
  }
}

TEST(FieldReader, EveryCommandChoiceNamesItsEnum) {
  ExpectChoicesParse<NlpHessian>("hessian");
  ExpectChoicesParse<TransferObjective>("optimize.objective");
  ExpectChoicesParse<ExportFrame>("export.frame");
  ExpectChoicesParse<DgeoTransferKind>("dgeo.kind");
  ExpectChoicesParse<LinearSolverType>("collocate.linear_solver");
  EXPECT_EQ(MessageOf(Field("hessian"), "bfgs"),
            "hessian: value \"bfgs\" is not one of exact, differences, limited-memory");
  EXPECT_EQ(MessageOf(Field("optimize.objective"), 3),
            "optimize.objective: value 3 is not one of min-time, min-apogee");
}

TEST(FieldReader, MessagesGiveTheFieldTheValueAsTypedAndTheRange) {
  const FieldSpec& p = Field("parking_orbit.perigee_altitude_km");
  EXPECT_EQ(MessageOf(p, -300),
            "parking_orbit.perigee_altitude_km: value -300 is outside "
            "[100, 1e+06] km");
  EXPECT_EQ(MessageOf(p, -0.1),
            "parking_orbit.perigee_altitude_km: value -0.1 is outside "
            "[100, 1e+06] km");
  EXPECT_EQ(MessageOf(p, "6"), "parking_orbit.perigee_altitude_km: expected a number, got \"6\"");
  EXPECT_EQ(MessageOf(p, 250), "");
  EXPECT_EQ(MessageOf(Field("arrival_phase"), 1.0, "1"),
            "arrival_phase: value 1 is outside [0, 1)");
  EXPECT_EQ(MessageOf(Field("solver.progress_min_reduction"), 1),
            "solver.progress_min_reduction: value 1 is outside [1.000001, 1e+12]");
  EXPECT_EQ(MessageOf(Field("continuation.geo_steps"), 2.5),
            "continuation.geo_steps: expected an integer, got 2.5");
  EXPECT_EQ(MessageOf(Field("solver.globalization"), "newton"),
            "solver.globalization: value \"newton\" is not one of line-search, dogleg");
  try {
    CheckField(Field("path_constraints.rate_limit"), 1);
    ADD_FAILURE();
  } catch (const FieldError& e) {
    EXPECT_TRUE(e.wrong_type());
  }
}

// Every range of the table (the mission's and the commands' flags and keywords): its closed
// ends are taken, its open ends, what lies beyond and NaN are refused with the one message.
TEST(FieldReader, EveryRangeTakesItsEndsAndRefusesWhatLiesBeyond) {
  int ranges = 0;
  for (const FieldSpec& f : FieldTable()) {
    if (f.kind != FieldKind::kNumber && f.kind != FieldKind::kInteger) continue;
    ++ranges;
    const bool integer = f.kind == FieldKind::kInteger;
    const auto value = [integer](double x) {
      return integer ? json(static_cast<long long>(x)) : json(x);
    };
    const std::string refused = " is outside " + f.AllowedText();
    const auto expect_refused = [&](const json& v) {
      const std::string m = MessageOf(f, v);
      EXPECT_EQ(m.rfind(f.name + ": value ", 0), 0u) << f.name << " " << v << ": " << m;
      EXPECT_NE(m.find(refused), std::string::npos) << f.name << " " << v << ": " << m;
    };
    if (f.lo_open)
      expect_refused(value(f.lo));
    else
      EXPECT_EQ(MessageOf(f, value(f.lo)), "") << f.name;
    if (f.hi_open)
      expect_refused(value(f.hi));
    else
      EXPECT_EQ(MessageOf(f, value(f.hi)), "") << f.name;
    expect_refused(integer ? value(f.lo - 1) : value(std::nextafter(f.lo, -HUGE_VAL)));
    expect_refused(integer ? value(f.hi + 1) : value(std::nextafter(f.hi, HUGE_VAL)));
    if (!integer) expect_refused(json(std::nan("")));
    EXPECT_TRUE(MessageOf(f, "x").find(f.name + ": expected ") == 0) << f.name;
  }
  EXPECT_GT(ranges, 100);
  // A command's field keyed by its path where its keyword names another field too.
  EXPECT_EQ(FindKeyword("max_iterations")->name, "solver.max_iterations");
  EXPECT_EQ(FindKeyword("optimize.max_iterations")->name, "optimize.max_iterations");
  EXPECT_EQ(FindKeyword("samples")->name, "target_orbit.sso.samples");
  EXPECT_FALSE(Field("family.steps").in_mission);
}

TEST(FieldReader, FlagTextBecomesTheFieldsJson) {
  const FieldSpec& n = Field("parking_orbit.perigee_altitude_km");
  EXPECT_EQ(FieldValueFromText(n, "-300"), json(-300));
  EXPECT_EQ(FieldValueFromText(n, "2.5e2"), json(250.0));
  EXPECT_EQ(FieldValueFromText(n, "+7"), json(7));
  EXPECT_EQ(FieldValueFromText(n, "abc"), json("abc"));
  EXPECT_EQ(FieldValueFromText(n, ""), json(""));
  EXPECT_EQ(FieldValueFromText(Field("path_constraints.rate_limit"), "false"), json(false));
  EXPECT_EQ(FieldValueFromText(Field("earth_gm"), "standard"), json("standard"));
}

// Each scalar mission field set by SetMissionField reads back from MissionToJson: the table's
// setters and the writer agree on where the field lives.
TEST(FieldReader, EverySetterReachesTheWrittenMission) {
  const json defaults = json::parse(MissionToJson(Mission()));
  for (const FieldSpec& f : FieldTable()) {
    if (!f.in_mission || f.name == "guess_grid.windows_pi") continue;
    std::string pointer = "/" + f.name;
    for (char& c : pointer)
      if (c == '.') c = '/';
    const json::json_pointer ptr(pointer);
    ASSERT_TRUE(defaults.contains(ptr)) << f.name;
    json value;
    switch (f.kind) {
      case FieldKind::kNumber:
        value = f.lo_open ? f.hi : f.lo;
        break;
      case FieldKind::kInteger:
        value = static_cast<long long>(f.lo);
        break;
      case FieldKind::kBool:
        value = !defaults[ptr].get<bool>();
        break;
      case FieldKind::kChoice:
        value = f.choices.back();
        break;
      case FieldKind::kText:
        value = "x";
        break;
    }
    Mission m;
    SetMissionField(&m, f, value);
    const json written = json::parse(MissionToJson(m));
    if (f.kind == FieldKind::kNumber)
      EXPECT_NEAR(written[ptr].get<double>(), value.get<double>(),
                  1e-12 * (1 + std::abs(value.get<double>())))
          << f.name;
    else
      EXPECT_EQ(written[ptr], value) << f.name;
  }
}

}  // namespace
}  // namespace sailtraj
