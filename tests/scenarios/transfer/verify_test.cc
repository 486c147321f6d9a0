// Tests of scenarios/verify.h on a real HEO-feasible transfer (arrival phase 0.125, window 1,
// produced by DesignTransfer) and on corrupted copies of it: each corruption must fail the
// check that owns it while the untouched conditions keep passing.
#include "sailtraj/scenarios/transfer/verify.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

const std::string kData = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/";

class VerifyTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sol_ = new Solution(ReadSolutionFile(kData + "verify_heo_0125_w1.json"));
    sso_ = new OrbitTable(ReadOrbitFile(kData + "verify_sso_theta0.json"));
  }
  static void TearDownTestSuite() {
    delete sol_;
    delete sso_;
  }
  static bool Passes(const VerificationReport& r, const std::string& name) {
    const VerifyCheck* c = r.Find(name);
    EXPECT_NE(c, nullptr) << name;
    return c && c->pass;
  }
  static std::string Failed(const VerificationReport& r) {
    std::string s;
    for (const VerifyCheck& c : r.checks)
      if (!c.pass) s += c.name + "=" + std::to_string(c.value) + " ";
    return s;
  }
  // The reference transfer was designed without the rate limit (paper Sec. 9.1: its sail
  // phase has no eta4 slack; max |udot| = 276 deg/day), so the checks run with it off unless
  // a test says otherwise.
  static VerifyOptions Opts() {
    VerifyOptions o;
    o.rate_limit = false;
    return o;
  }
  static Solution* sol_;
  static OrbitTable* sso_;
};
Solution* VerifyTest::sol_ = nullptr;
OrbitTable* VerifyTest::sso_ = nullptr;

TEST_F(VerifyTest, ProvidedTransferPassesEveryCheck) {
  const VerificationReport r = VerifyTransfer(*sol_, *sso_, Opts());
  EXPECT_TRUE(r.ok()) << Failed(r) << r.failure;
  EXPECT_EQ(r.segments, 13 + 184);
  // The mesh is refined to a predicted local error of 1e-12 and the defects are solved to
  // 1.5e-13; an independent rtol-1e-12 propagation over one segment agrees to well below 1e-8.
  EXPECT_LT(r.max_mismatch_du, 1e-8);
  // Expected figures of this transfer (pipeline log): 53.69 days; departure at GEO altitude on
  // the Soyuz HEO (i 6 deg, argp 178 deg, perigee 250 km). Its constraints are solved to
  // ~1e-12 DU (4e-7 km), so 1e-3 km / 1e-6 deg are loose bounds on the solver's work.
  EXPECT_NEAR(r.transfer_days, 53.69, 0.005);  // printed to 2 decimals
  EXPECT_NEAR(r.departure_altitude_km, kGeoAltitudeKm, 1e-3);
  EXPECT_NEAR(r.perigee_altitude_km, 250.0, 1e-3);
  EXPECT_NEAR(r.departure.i * kRadToDeg, 6.0, 1e-6);
  EXPECT_NEAR(r.departure.argp * kRadToDeg, 178.0, 1e-6);
  EXPECT_NEAR(r.apogee_altitude_km, 359076.0, 1.0);  // quoted to the km
  // The path constraints hold at the nodes; the arcs between them must stay above too.
  EXPECT_GE(r.min_earth_altitude_km, kMinEarthAltitudeKm - 1.0);
  EXPECT_GE(r.min_moon_altitude_km, kMinMoonAltitudeKm - 1.0);
  EXPECT_LE(r.max_cone_deg, 90.0 + 1e-6);
}

TEST_F(VerifyTest, RateLimitFailsOnlyTheRateCheckOfAnUnlimitedTransfer) {
  // Designed without Eq. 45: with the 20 deg/day limit on, exactly that check fails.
  const VerificationReport r = VerifyTransfer(*sol_, *sso_);  // defaults: rate limit on
  EXPECT_FALSE(r.ok());
  for (const VerifyCheck& c : r.checks) EXPECT_EQ(c.pass, c.name != "max_rotation_rate") << c.name;
  EXPECT_GT(r.max_rate_deg_per_day, 100.0);  // 276 deg/day measured; the LOSL turns fast
}

TEST_F(VerifyTest, DenseMinimumAltitudeIsBelowEveryNodeAltitude) {
  // The dense minimum is a minimum over a superset of the nodes: it cannot exceed the node
  // minimum (to rounding of the propagated end state, 1e-8 DU = 4 mm), and it must be close
  // to it on this smooth arc (no node gap hides a deep dip: within 1% of the altitude).
  const VerificationReport r = VerifyTransfer(*sol_, *sso_, Opts());
  double node_min_earth = 1e300, node_min_moon = 1e300;
  for (const PhaseValues& ph : sol_->phases)
    for (const State6d& x : ph.x) {
      node_min_earth = std::min(
          node_min_earth,
          EarthDistance<double>(kMuEarthMoon, x.head<3>()) * kLengthUnitKm - kEarthRadiusKm);
      node_min_moon =
          std::min(node_min_moon,
                   MoonDistance<double>(kMuEarthMoon, x.head<3>()) * kLengthUnitKm - kMoonRadiusKm);
    }
  EXPECT_LE(r.min_earth_altitude_km, node_min_earth + 1e-5);
  EXPECT_LE(r.min_moon_altitude_km, node_min_moon + 1e-5);
  EXPECT_GT(r.min_earth_altitude_km, 0.99 * node_min_earth);
  EXPECT_GT(r.min_moon_altitude_km, 0.99 * node_min_moon);
}

TEST_F(VerifyTest, DenseMinimumAgreesWithBruteForceSampling) {
  // Brute force: every segment re-propagated and its dense output sampled at 400 points; the
  // refined minimum must not be above the sampled one (to rounding, 1e-6 km) and the sampled
  // one must come within the curvature error of a 400-point grid (well under 1 km here).
  const VerificationReport r = VerifyTransfer(*sol_, *sso_, Opts());
  PropagatorOptions po;
  double brute = 1e300;
  for (const PhaseValues& ph : sol_->phases) {
    std::unique_ptr<SteeringLaw> law;
    if (ph.sail_on())
      law = std::make_unique<TabulatedSteering>(ph.t, ph.u, ph.udot);
    else
      law = std::make_unique<SailOffSteering>();
    for (size_t i = 0; i + 1 < ph.t.size(); ++i) {
      const SailTrajectory tr =
          PropagateSail(sol_->model, *law, ph.t[i], ph.x[i], ph.t[i + 1], {}, po);
      ASSERT_EQ(tr.status, PropagationStatus::kReachedFinalTime);
      for (const DenseStep& st : tr.dense)
        for (int k = 0; k <= 400; ++k) {
          const Eigen::VectorXd x = st.Evaluate(st.t_begin + (st.t_end - st.t_begin) * k / 400);
          brute = std::min(brute, EarthDistance<double>(kMuEarthMoon, x.head<3>()) * kLengthUnitKm -
                                      kEarthRadiusKm);
        }
    }
  }
  EXPECT_LE(r.min_earth_altitude_km, brute + 1e-6);
  EXPECT_GT(r.min_earth_altitude_km, brute - 1.0);
  // The turn rate of the normalised normal is what |udot| approximates (Sec. 5.3.3): with
  // ~0.06 TU segments they agree to within 10% at the peak.
  const double turn = r.Find("max_turn_rate")->value;
  EXPECT_NEAR(turn, r.max_rate_deg_per_day, 0.1 * r.max_rate_deg_per_day);
}

// The per-segment altitude margins of the optimiser's refinement (D135) are verify's dense
// minima: their least is the report's lowest altitude over its bound, and a bound moved from
// 1 km below that lowest point to 1 km above it turns at least one segment negative.
TEST_F(VerifyTest, SegmentAltitudeMarginsAreVerifysDenseMinima) {
  const VerifyOptions o = Opts();
  const VerificationReport r = VerifyTransfer(*sol_, *sso_, o);
  const std::vector<std::vector<double>> m = SegmentAltitudeMargins(*sol_, o);
  ASSERT_EQ(m.size(), sol_->phases.size());
  double least = 1e300;
  for (size_t p = 0; p < m.size(); ++p) {
    ASSERT_EQ(m[p].size() + 1, sol_->phases[p].t.size());
    for (double v : m[p]) least = std::min(least, v);
  }
  EXPECT_DOUBLE_EQ(least, std::min(r.min_earth_altitude_km - o.min_earth_altitude_km,
                                   r.min_moon_altitude_km - o.min_moon_altitude_km));
  // A bound 1 km below the Earth's dense minimum, then 1 km above it: no segment below it,
  // then at least one.
  VerifyOptions lo = o, hi = o;
  lo.min_moon_altitude_km = hi.min_moon_altitude_km = 0;
  lo.min_earth_altitude_km = r.min_earth_altitude_km - 1.0;
  hi.min_earth_altitude_km = r.min_earth_altitude_km + 1.0;
  int below_lo = 0, below_hi = 0;
  for (const auto& phase : SegmentAltitudeMargins(*sol_, lo))
    for (double v : phase) below_lo += v < 0;
  for (const auto& phase : SegmentAltitudeMargins(*sol_, hi))
    for (double v : phase) below_hi += v < 0;
  EXPECT_EQ(below_lo, 0);
  EXPECT_GE(below_hi, 1);
}

TEST_F(VerifyTest, PerturbedNodeStateFailsThePropagationCheck) {
  Solution bad = *sol_;
  bad.phases[1].x[80](0) += 1e-4;  // 38 km
  const VerificationReport r = VerifyTransfer(bad, *sso_, Opts());
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(Passes(r, "propagation_mismatch"));
  // The segment ending at the perturbed node misses it by the perturbation itself (the rest
  // of the trajectory agrees to < 1e-8).
  EXPECT_GT(r.max_mismatch_du, 0.9e-4);
  EXPECT_NE(r.Find("propagation_mismatch")->detail.find("phase 1 segment"), std::string::npos);
  // Untouched conditions still hold.
  for (const char* name : {"arrival_state", "arrival_control", "departure_altitude",
                           "perigee_altitude", "inclination", "arg_perigee", "phase_continuity",
                           "control_continuity", "max_rotation_rate", "max_cone_angle"})
    EXPECT_TRUE(Passes(r, name)) << name;
}

TEST_F(VerifyTest, PerturbedControlFailsTheControlChecks) {
  {  // Rotate one node's control by 1e-3 rad (kept unit): continuity of Eqs. 40-42 breaks.
    Solution bad = *sol_;
    Vec3d& u = bad.phases[1].u[60];
    const double c = std::cos(1e-3), s = std::sin(1e-3);
    u = Vec3d(c * u(0) - s * u(1), s * u(0) + c * u(1), u(2));
    const VerificationReport r = VerifyTransfer(bad, *sso_, Opts());
    EXPECT_FALSE(Passes(r, "control_continuity"));
    EXPECT_TRUE(Passes(r, "unit_norm"));
    // The control of the segment changed: the propagated arc no longer meets the next node.
    EXPECT_GT(r.max_mismatch_du, 1e-7);
  }
  {  // A sail facing away from the Sun (n_x < 0, cone > 90 deg).
    Solution bad = *sol_;
    bad.phases[1].u[100] = Vec3d(-0.1, std::sqrt(1 - 0.01), 0.0);
    const VerificationReport r = VerifyTransfer(bad, *sso_, Opts());
    EXPECT_FALSE(Passes(r, "max_cone_angle"));
    EXPECT_GT(r.max_cone_deg, 95.0);  // acos(-0.1) = 95.7 deg
  }
  {  // Wrong arrival attitude (n_z flipped, the spacecraft-2 mirror image of Sec. 7.4).
    Solution bad = *sol_;
    bad.phases.back().u.back()(2) *= -1;
    const VerificationReport r = VerifyTransfer(bad, *sso_, Opts());
    EXPECT_FALSE(Passes(r, "arrival_control"));
    EXPECT_NEAR(r.arrival_control_error, 2 * std::sin(35.26 * kDegToRad), 1e-6);
    EXPECT_TRUE(Passes(r, "arrival_state"));
  }
  {  // A fast rotation: |udot| of 1000 deg/day on one segment, against a 300 deg/day limit
     // that the unperturbed transfer (276 deg/day) meets.
    VerifyOptions lim;
    lim.max_rotation_rate_deg_per_day = 300.0;
    EXPECT_TRUE(Passes(VerifyTransfer(*sol_, *sso_, lim), "max_rotation_rate"));
    Solution bad = *sol_;
    bad.phases[1].udot[30] = Vec3d(0, DegPerDayToRadPerTu(1000.0), 0);
    const VerificationReport r = VerifyTransfer(bad, *sso_, lim);
    EXPECT_FALSE(Passes(r, "max_rotation_rate"));
    EXPECT_NEAR(r.max_rate_deg_per_day, 1000.0, 1e-9);                 // conversion round trip
    const VerificationReport r2 = VerifyTransfer(bad, *sso_, Opts());  // reported, not checked
    EXPECT_TRUE(Passes(r2, "max_rotation_rate"));
    EXPECT_EQ(r2.Find("max_rotation_rate")->relation, "info");
  }
}

TEST_F(VerifyTest, ArrivalAndBoundaryCorruptionsFailTheirChecks) {
  {  // Final node moved off the orbit by 1e-6 DU (384 m).
    Solution bad = *sol_;
    bad.phases.back().x.back()(1) += 1e-6;
    const VerificationReport r = VerifyTransfer(bad, *sso_, Opts());
    EXPECT_FALSE(Passes(r, "arrival_state"));
    EXPECT_NEAR(r.arrival_state_error, 1e-6, 1e-8);
  }
  {  // Phase boundary broken: the ballistic phase ends elsewhere than the sail phase starts.
    Solution bad = *sol_;
    bad.phases[0].x.back()(3) += 1e-5;
    const VerificationReport r = VerifyTransfer(bad, *sso_, Opts());
    EXPECT_FALSE(Passes(r, "phase_continuity"));
  }
  {  // A target orbit half a period on: the arrival no longer matches.
    VerifyOptions o = Opts();
    o.target_time_offset = 0.5 * sso_->period;
    EXPECT_FALSE(Passes(VerifyTransfer(*sol_, *sso_, o), "arrival_state"));
  }
  {  // Wrong phi20: the departure elements change, the HEO checks fail; --no-heo skips them.
    Solution bad = *sol_;
    bad.phi20_deg += 10.0;
    const VerificationReport r = VerifyTransfer(bad, *sso_, Opts());
    EXPECT_FALSE(Passes(r, "arg_perigee"));
    VerifyOptions o = Opts();
    o.expect_heo = false;
    const VerificationReport r2 = VerifyTransfer(bad, *sso_, o);
    EXPECT_TRUE(r2.ok()) << Failed(r2);
  }
  {  // Bounds the trajectory cannot meet: a Moon altitude above its closest approach.
    VerifyOptions o = Opts();
    o.min_moon_altitude_km = 1e6;
    const VerificationReport r = VerifyTransfer(*sol_, *sso_, o);
    EXPECT_FALSE(Passes(r, "min_moon_altitude"));
    EXPECT_TRUE(Passes(r, "min_earth_altitude"));
  }
}

TEST_F(VerifyTest, ModelMismatchWithTheTargetFails) {
  OrbitTable other = *sso_;
  other.model.theta_s0 = 3.14159265358979;
  EXPECT_FALSE(Passes(VerifyTransfer(*sol_, other, Opts()), "model_match"));
}

TEST(VerifyOptionsTest, ValidateNamesTheField) {
  VerifyOptions o;
  std::string why;
  EXPECT_TRUE(o.Validate(&why));
  EXPECT_TRUE(o.Validate(nullptr));
  o.propagation_tolerance = -1;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("propagation_tolerance"), std::string::npos);
  EXPECT_NE(why.find("-1"), std::string::npos);
  o = VerifyOptions();
  o.inclination_deg = 200;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_NE(why.find("inclination_deg"), std::string::npos);
  Solution s;
  EXPECT_THROW(VerifyTransfer(s, OrbitTable(), o), std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
