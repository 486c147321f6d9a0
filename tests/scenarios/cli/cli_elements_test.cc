// End-to-end tests of `sailtraj elements`: a synodic state built from known ECI elements
// (through the library's inverse transformation) is printed back with those elements;
// bad input exits 2 naming the flag and the value.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "support/cli_test_util.h"

namespace {

using namespace sailtraj;
using cli_test::CliRun;
using cli_test::CliStderr;

CliRun Sailtraj(const std::string& args) { return cli_test::Sailtraj(args, CliStderr::kSeparate); }

std::string StateText(const State6d& x) {
  std::ostringstream os;
  os.precision(17);
  for (int i = 0; i < 6; ++i) os << (i ? "," : "") << x(i);
  return os.str();
}

TEST(CliElements, RecoversKnownElements) {
  // A HEO like the paper's (perigee 250 km, apogee 335,200 km, i = 6 deg, argp = 178 deg).
  KeplerElements el;
  const double rp = kEarthRadiusKm + 250.0, ra = kEarthRadiusKm + 335200.0;
  el.a_km = 0.5 * (rp + ra);
  el.e = (ra - rp) / (ra + rp);
  el.i = 6.0 * kDegToRad;
  el.raan = 250.0 * kDegToRad;
  el.argp = 178.0 * kDegToRad;
  el.ta = 40.0 * kDegToRad;
  const double t = 1.7, phi20_deg = 135.4;
  const CartesianKm eci = ElementsToCartesian(el);
  const State6d x = EciToSynodic(kMuEarthMoon, t, phi20_deg * kDegToRad, eci);
  const CliRun r = Sailtraj("elements --state " + StateText(x) + " --t 1.7 --phi20 135.4");
  ASSERT_EQ(r.status, 0) << r.output << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  // %.17g text of the state and two frame rotations: relative errors ~1e-15; angles of an
  // e = 0.93 orbit are well conditioned, so 1e-9 (relative or degrees) is generous.
  EXPECT_NEAR(j["a_km"].get<double>() / el.a_km, 1.0, 1e-12);
  EXPECT_NEAR(j["e"].get<double>(), el.e, 1e-12);
  EXPECT_NEAR(j["i_deg"].get<double>(), 6.0, 1e-9);
  EXPECT_NEAR(j["raan_deg"].get<double>(), 250.0, 1e-9);
  EXPECT_NEAR(j["argp_deg"].get<double>(), 178.0, 1e-9);
  EXPECT_NEAR(j["ta_deg"].get<double>(), 40.0, 1e-9);
  EXPECT_NEAR(j["perigee_altitude_km"].get<double>(), 250.0, 1e-6);
  EXPECT_NEAR(j["apogee_altitude_km"].get<double>(), 335200.0, 1e-5);
  ASSERT_EQ(j["r_eci_km"].size(), 3u);
  ASSERT_EQ(j["v_eci_kms"].size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["r_eci_km"][i].get<double>(), eci.r_km(i), 1e-8);
    EXPECT_NEAR(j["v_eci_kms"][i].get<double>(), eci.v_kms(i), 1e-12);
  }
}

TEST(CliElements, HyperbolicHasNullApogeeAndDefaultsApply) {
  // 0.062 DU from the Earth at 8 DU/TU (escape speed there is 5.6 DU/TU): unbound.
  // Defaults --t 0 --phi20 0.
  const CliRun r = Sailtraj("elements --state 0.05,0.0,0.01,0,8,0");
  ASSERT_EQ(r.status, 0) << r.output << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_GT(j["e"].get<double>(), 1.0);
  EXPECT_LT(j["a_km"].get<double>(), 0.0);
  EXPECT_TRUE(j["apogee_altitude_km"].is_null());
  // At t = 0, phi20 = 0 the synodic x-axis is the ecliptic x-axis (vernal equinox), and
  // ECI shares it: r_eci_x = (x + mu) DU.
  EXPECT_NEAR(j["r_eci_km"][0].get<double>(), (0.05 + kMuEarthMoon) * kLengthUnitKm, 1e-8);
}

TEST(CliElements, BadInputExitsTwo) {
  struct Case {
    std::string args, must_name;
  };
  for (const Case& c :
       std::initializer_list<Case>{{"elements --state 0.1,0,0,0,2.9", "--state"},
                                   {"elements --state 0.1,0,0,0,2.9,nan", "nan"},
                                   {"elements --state 0.1,0,0,0,2.9,0 --t abc",
                                    "elements.t: expected a number, got \"abc\""},
                                   {"elements --state 0.1,0,0,0,2.9,0 --phi20 inf",
                                    "elements.phi20_deg: value inf is outside [-360, 360] deg"},
                                   {"elements --state -0.01215,0,0,0,1,0", "Earth's centre"},
                                   {"elements --t 0", "--state"}}) {
    const CliRun r = Sailtraj(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.must_name), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.output.empty()) << r.output;
  }
}

// --from-orbit FILE --phase F: the orbit's state at t = F * period, and --t defaults to that
// time; the same elements as --state with that state and time.
TEST(CliElements, FromOrbitIsTheOrbitStateAtThePhase) {
  const std::string file = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_sso_theta0.json";
  const OrbitTable orbit = ReadOrbitFile(file);
  PropagatorOptions po;
  po.rtol = po.atol = 1e-13;
  const OrbitStateResult s = OrbitStateAt(orbit, 0.25 * orbit.period, po);
  ASSERT_TRUE(s.ok());
  std::ostringstream t;
  t.precision(17);
  t << 0.25 * orbit.period;
  const CliRun a = Sailtraj("elements --from-orbit " + file + " --phase 0.25 --phi20 30");
  ASSERT_EQ(a.status, 0) << a.err;
  const CliRun b =
      Sailtraj("elements --state " + StateText(s.x) + " --t " + t.str() + " --phi20 30");
  ASSERT_EQ(b.status, 0) << b.err;
  const nlohmann::json ja = nlohmann::json::parse(a.output), jb = nlohmann::json::parse(b.output);
  // The same propagation (OrbitStateAt, rtol 1e-13) and %.17g texts: equal to rounding.
  for (const char* k : {"a_km", "e", "i_deg", "raan_deg", "argp_deg", "ta_deg"}) {
    const double v = jb[k].get<double>();
    EXPECT_NEAR(ja[k].get<double>(), v, 1e-9 * std::max(1.0, std::abs(v))) << k;
  }
  // --t overrides the orbit's clock: the rotation of the frames uses it.
  const CliRun c = Sailtraj("elements --from-orbit " + file + " --phase 0.25 --t 0");
  ASSERT_EQ(c.status, 0) << c.err;
  const CartesianKm eci = SynodicToEci(orbit.model.mu, 0.0, 0.0, s.x);
  const nlohmann::json jc = nlohmann::json::parse(c.output);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(jc["r_eci_km"][i].get<double>(), eci.r_km(i), 1e-7) << i;
}

TEST(CliElements, FromOrbitAndStateAreExclusive) {
  const std::string file = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_sso_theta0.json";
  struct Case {
    std::string args, must_name;
  };
  for (const Case& c : std::initializer_list<Case>{
           {"elements --state 0.1,0,0,0,2.9,0 --from-orbit " + file, "--state, --from-orbit"},
           {"elements --phase 0.5", "--state, --from-orbit"},
           {"elements --from-orbit " + file + " --phase 1.5",
            "orbit_start.phase: value 1.5 is outside [0, 1)"},
           {"elements --state 0.1,0,0,0,2.9,0 --phase 0.5", "--phase"},
           {"elements --from-orbit /nonexistent/orbit.json", "--from-orbit"}}) {
    const CliRun r = Sailtraj(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.must_name), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.output.empty()) << r.output;
  }
}

TEST(CliElements, HelpExplainsUnits) {
  const CliRun r = Sailtraj("elements --help");
  EXPECT_EQ(r.status, 0);
  for (const char* s : {"--state", "[DU, DU/TU]", "--t", "[TU]", "--phi20", "[deg]"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
}

}  // namespace
