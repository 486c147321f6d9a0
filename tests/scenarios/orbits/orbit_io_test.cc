// Tests of scenarios/orbit_io.h: sailtraj.orbit.v1 round trips bit-exactly, and malformed
// files fail with messages that name the field.
#include "sailtraj/scenarios/orbits/orbit_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

namespace sailtraj {
namespace {

using nlohmann::json;

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A synthetic orbit with awkward doubles (non-terminating binary fractions, tiny and huge
// magnitudes, negative zero) so that any lossy formatting shows up.
OrbitTable SyntheticOrbit(int n = 250) {
  OrbitTable o;
  o.model.mu = kMuEarthMoon;
  o.model.a0 = 0.1;
  o.model.omega_s = kOmegaSun;
  o.model.theta_s0 = std::numbers::pi;
  o.cone = kSsoPitchDeg * kDegToRad;
  o.clock = 1.0 / 3.0;
  o.period = 4.0 * std::numbers::pi / kOmegaSun;
  o.revolutions = 3;
  o.monodromy_eigenvalues = {{1234.5678901234567, 0.0},
                             {0.3, -0.95393920141694566},
                             {0.3, 0.95393920141694566},
                             {1.0 / 1234.5678901234567, 0.0}};
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < n; ++i) {
    o.t.push_back(i == n - 1 ? o.period : o.period * i / (n - 1));
    State6d s;
    for (int c = 0; c < 6; ++c) s(c) = u(rng) * std::pow(10.0, (i + c) % 7 - 3);
    o.x.push_back(s);
  }
  o.x[1](2) = -0.0;
  o.x[2](3) = 1e-300;
  return o;
}

void ExpectBitExact(const OrbitTable& a, const OrbitTable& b) {
  EXPECT_TRUE(SameBits(a.model.mu, b.model.mu));
  EXPECT_TRUE(SameBits(a.model.a0, b.model.a0));
  EXPECT_TRUE(SameBits(a.model.omega_s, b.model.omega_s));
  EXPECT_TRUE(SameBits(a.model.theta_s0, b.model.theta_s0));
  EXPECT_TRUE(SameBits(a.cone, b.cone)) << a.cone << " vs " << b.cone;
  EXPECT_TRUE(SameBits(a.clock, b.clock)) << a.clock << " vs " << b.clock;
  EXPECT_TRUE(SameBits(a.period, b.period));
  EXPECT_EQ(a.revolutions, b.revolutions);
  ASSERT_EQ(a.t.size(), b.t.size());
  ASSERT_EQ(a.x.size(), b.x.size());
  for (size_t i = 0; i < a.t.size(); ++i) {
    ASSERT_TRUE(SameBits(a.t[i], b.t[i])) << "t[" << i << "]";
    for (int c = 0; c < 6; ++c) ASSERT_TRUE(SameBits(a.x[i](c), b.x[i](c))) << i << "," << c;
  }
  ASSERT_EQ(a.monodromy_eigenvalues.size(), b.monodromy_eigenvalues.size());
  for (size_t k = 0; k < a.monodromy_eigenvalues.size(); ++k) {
    EXPECT_TRUE(SameBits(a.monodromy_eigenvalues[k].real(), b.monodromy_eigenvalues[k].real()));
    EXPECT_TRUE(SameBits(a.monodromy_eigenvalues[k].imag(), b.monodromy_eigenvalues[k].imag()));
  }
}

TEST(OrbitIo, StringRoundTripIsBitExact) {
  const OrbitTable o = SyntheticOrbit();
  const std::string text = OrbitToJson(o);
  const OrbitTable back = OrbitFromJson(text);
  ExpectBitExact(o, back);
  // Writing what was read gives the same text again.
  EXPECT_EQ(OrbitToJson(back), text);
}

TEST(OrbitIo, FileRoundTripIsBitExact) {
  const OrbitTable o = SyntheticOrbit(200);  // the minimum size is accepted
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("orbit_io_test_" + std::to_string(::getpid()) + ".json"))
                               .string();
  WriteOrbitFile(o, path);
  const OrbitTable back = ReadOrbitFile(path);
  std::filesystem::remove(path);
  ExpectBitExact(o, back);
}

TEST(OrbitIo, AnglesRoundTripThroughDegrees) {
  // The file stores degrees; the writer picks the degree value that converts back
  // (deg * kDegToRad) to the same radians. Every angle that was made from degrees (as the
  // SSO's -35.26 deg is) comes back bit-exactly. Not every double in radians is such a
  // product (the degree grid is coarser in some binades), so arbitrary radians come back
  // within 1 ulp.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-180.0, 180.0);
  OrbitTable o = SyntheticOrbit();
  int inexact = 0;
  for (int k = 0; k < 600; ++k) {
    const bool from_degrees = k % 2 == 0;
    o.cone = from_degrees ? (u(rng) / 2.0) * kDegToRad : u(rng) / 2.0 / 57.0;
    o.clock = from_degrees ? u(rng) * kDegToRad : u(rng) / 57.0;
    const json j = json::parse(OrbitToJson(o));
    const double cone = j["steering"]["alpha_deg"].get<double>() * kDegToRad;
    const double clock = j["steering"]["delta_deg"].get<double>() * kDegToRad;
    if (from_degrees) {
      ASSERT_TRUE(SameBits(cone, o.cone)) << o.cone;
      ASSERT_TRUE(SameBits(clock, o.clock)) << o.clock;
    } else {
      ASSERT_LE(std::abs(cone - o.cone), std::nextafter(std::abs(o.cone), 1e9) - std::abs(o.cone))
          << o.cone;  // 1 ulp
      ASSERT_LE(std::abs(clock - o.clock),
                std::nextafter(std::abs(o.clock), 1e9) - std::abs(o.clock))
          << o.clock;
      inexact += (cone != o.cone) + (clock != o.clock);
    }
  }
  // Most arbitrary angles still come back exactly.
  EXPECT_LT(inexact, 300);  // of 600 arbitrary angles
}

TEST(OrbitIo, WrittenFieldsHaveTheDocumentedShape) {
  const json j = json::parse(OrbitToJson(SyntheticOrbit()));
  EXPECT_EQ(j["format"], "sailtraj.orbit.v1");
  EXPECT_EQ(j["steering"]["type"], "cone-clock");
  // -35.26 deg written as degrees (to the last bit of the radians it came from).
  EXPECT_NEAR(j["steering"]["alpha_deg"].get<double>(), -35.26, 1e-13);
  EXPECT_EQ(j["t"].size(), 250u);
  EXPECT_EQ(j["x"].size(), 250u);
  EXPECT_EQ(j["x"][0].size(), 6u);
  EXPECT_EQ(j["stability"].size(), 4u);
  EXPECT_EQ(j["stability"][0].size(), 2u);
  EXPECT_EQ(j["revolutions"], 3);
  EXPECT_EQ(j["t"][0].get<double>(), 0.0);
  EXPECT_EQ(j["t"][249].get<double>(), j["period"].get<double>());
}

TEST(OrbitIo, OptionalFieldsMayBeAbsent) {
  OrbitTable o = SyntheticOrbit();
  o.monodromy_eigenvalues.clear();
  json j = json::parse(OrbitToJson(o));
  EXPECT_FALSE(j.contains("stability"));
  j.erase("revolutions");
  const OrbitTable back = OrbitFromJson(j.dump());
  EXPECT_EQ(back.revolutions, 1);
  EXPECT_TRUE(back.monodromy_eigenvalues.empty());
}

// Parses a mutated copy of a valid file and returns the error message ("" if accepted).
std::string ErrorOf(const std::function<void(json&)>& mutate) {
  json j = json::parse(OrbitToJson(SyntheticOrbit()));
  mutate(j);
  try {
    OrbitFromJson(j.dump(), "bad.json");
  } catch (const OrbitFormatError& e) {
    return e.what();
  }
  return "";
}

void ExpectMentions(const std::string& message, const std::string& what) {
  EXPECT_NE(message.find(what), std::string::npos)
      << "message: '" << message << "' should mention '" << what << "'";
  EXPECT_NE(message.find("bad.json"), std::string::npos) << message;
}

TEST(OrbitIo, MalformedFilesNameTheField) {
  ExpectMentions(ErrorOf([](json& j) { j["format"] = "sailtraj.orbit.v2"; }), "'format'");
  ExpectMentions(ErrorOf([](json& j) { j.erase("format"); }), "'format': missing");
  ExpectMentions(ErrorOf([](json& j) { j["model"].erase("mu"); }), "'model.mu': missing");
  ExpectMentions(ErrorOf([](json& j) { j["model"]["a0"] = "0.1"; }), "'model.a0'");
  ExpectMentions(ErrorOf([](json& j) { j.erase("steering"); }), "'steering': missing");
  ExpectMentions(ErrorOf([](json& j) { j["steering"]["type"] = "losl"; }), "'steering.type'");
  ExpectMentions(ErrorOf([](json& j) { j["steering"].erase("delta_deg"); }),
                 "'steering.delta_deg': missing");
  ExpectMentions(ErrorOf([](json& j) { j.erase("period"); }), "'period': missing");
  ExpectMentions(ErrorOf([](json& j) { j["period"] = -1.0; }), "'period'");
  ExpectMentions(ErrorOf([](json& j) { j.erase("t"); }), "'t': missing");
  ExpectMentions(ErrorOf([](json& j) { j.erase("x"); }), "'x': missing");
  // Wrong shapes.
  ExpectMentions(ErrorOf([](json& j) { j["x"][17].erase(5); }), "'x[17]'");
  ExpectMentions(ErrorOf([](json& j) { j["x"][3][2] = nullptr; }), "'x[3][2]'");
  ExpectMentions(ErrorOf([](json& j) { j["x"].erase(249); }), "'x'");
  ExpectMentions(ErrorOf([](json& j) { j["stability"][1] = json::array({1.0}); }),
                 "'stability[1]'");
  ExpectMentions(ErrorOf([](json& j) { j["revolutions"] = 2.5; }), "'revolutions'");
  // Times: non-monotonic, not starting at 0, not ending at the period.
  ExpectMentions(ErrorOf([](json& j) { std::swap(j["t"][10], j["t"][11]); }), "'t[11]'");
  ExpectMentions(ErrorOf([](json& j) { j["t"][20] = j["t"][19]; }), "'t[20]'");
  ExpectMentions(ErrorOf([](json& j) { j["t"][0] = -1e-3; }), "'t[0]'");
  ExpectMentions(ErrorOf([](json& j) { j["period"] = j["period"].get<double>() * 1.001; }),
                 "'t[249]'");
  // Too few samples (with x kept consistent, so that only n is wrong).
  const std::string few = ErrorOf([](json& j) {
    j["t"].erase(j["t"].begin() + 100, j["t"].begin() + 151);
    j["x"].erase(j["x"].begin() + 100, j["x"].begin() + 151);
  });
  ExpectMentions(few, "'t'");
  ExpectMentions(few, "199 samples");
  // Not JSON / not an object.
  EXPECT_THROW(OrbitFromJson("{\"format\": ", "bad.json"), OrbitFormatError);
  EXPECT_THROW(OrbitFromJson("[1, 2]", "bad.json"), OrbitFormatError);
}

TEST(OrbitIo, WritingRejectsUnderfilledOrInconsistentTables) {
  OrbitTable o = SyntheticOrbit(199);
  try {
    OrbitToJson(o);
    FAIL() << "199 samples accepted";
  } catch (const OrbitFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("199 samples"), std::string::npos) << e.what();
  }
  o = SyntheticOrbit();
  o.x.pop_back();
  EXPECT_THROW(OrbitToJson(o), OrbitFormatError);
  o = SyntheticOrbit();
  o.x[5](0) = std::nan("");
  try {
    OrbitToJson(o);
    FAIL() << "NaN accepted";
  } catch (const OrbitFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("x[5][0]"), std::string::npos) << e.what();
  }
  // A failed write leaves no file behind.
  const std::string path =
      (std::filesystem::temp_directory_path() / "orbit_io_test_unwritten.json").string();
  std::filesystem::remove(path);
  EXPECT_THROW(WriteOrbitFile(o, path), OrbitFormatError);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_THROW(ReadOrbitFile("/nonexistent/orbit.json"), std::runtime_error);
}

}  // namespace
}  // namespace sailtraj
