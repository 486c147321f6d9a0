// Tests of scenarios/losl_map.h on the natural target orbit (a0 = 0 table, transfers flown
// with a0 = 0.1): stops are where they say, the output does not depend on the thread
// count, daily distances and cut-offs agree with an independent evaluation.
#include "sailtraj/scenarios/analysis/losl_map.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sailtraj/lib/losl_steering.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/orbits/sso.h"
#include "sailtraj/scenarios/transfer/initial_guess.h"
#include "support/natural_orbit_fixture.h"

namespace sailtraj {
namespace {

LoslMapOptions SmallMap(int samples, double days) {
  LoslMapOptions o;
  o.samples = samples;
  o.max_days = days;
  o.transfer_a0 = 0.1;
  o.jobs = 2;
  return o;
}

const OrbitTable& Orbit() {
  static const OrbitTable o = testing::NaturalTargetOrbit();
  return o;
}

// The full small map, computed once for several tests.
const LoslMapResult& Map() {
  static const LoslMapResult m = ComputeLoslMap(Orbit(), SmallMap(16, 365.0));
  return m;
}

// Independent check: classical fixed-step RK4 on the same dynamics and steering law (no
// adaptive steps, no dense output, no event location).
State6d Rk4Losl(const SailModel& m, double t0, State6d x, double tf, double h) {
  const int n = static_cast<int>(std::ceil(std::abs(tf - t0) / h));
  const double dt = (tf - t0) / n;
  auto f = [&](double t, const State6d& s) {
    return SailDynamics<double>(m, t, s, LoslNormalSsf(InertialVelocitySsf(m, t, s)));
  };
  double t = t0;
  for (int i = 0; i < n; ++i) {
    const State6d k1 = f(t, x), k2 = f(t + dt / 2, x + dt / 2 * k1),
                  k3 = f(t + dt / 2, x + dt / 2 * k2), k4 = f(t + dt, x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t = t0 + (i + 1) * dt;
  }
  return x;
}

SailModel TransferModel() {
  SailModel m = Orbit().model;
  m.a0 = 0.1;
  return m;
}

double AltitudeKm(const State6d& x) {
  return EarthDistance<double>(kMuEarthMoon, x.head<3>()) * kLengthUnitKm - kEarthRadiusKm;
}

TEST(LoslMap, StopsAreWhereTheySay) {
  const LoslMapResult& m = Map();
  ASSERT_EQ(m.samples.size(), 16u);
  EXPECT_EQ(m.options.transfer_a0, 0.1);
  int altitude_stops = 0;
  for (const auto& s : m.samples) {
    ASSERT_NE(s.stop, LoslStop::kFailed) << s.failure;
    EXPECT_EQ(s.index, &s - &m.samples[0]);
    EXPECT_DOUBLE_EQ(s.arrival_phase, s.index / 16.0);
    EXPECT_NEAR(s.stop_days, TuToDays(s.t_arrival - s.t_stop), 1e-9);
    EXPECT_LE(s.stop_days, 365.0 + 1e-9);
    // Event located to 1e-12 TU; at <= 11 km/s that is < 1e-5 km: 1e-3 km is generous.
    switch (s.stop) {
      case LoslStop::kEarthAltitude:
        ++altitude_stops;
        EXPECT_NEAR(AltitudeKm(s.x_stop), 250.0, 1e-3);
        EXPECT_NEAR(s.min_earth_altitude_km, 250.0, 1e-3);
        break;
      case LoslStop::kEarthDistance:
        EXPECT_NEAR(EarthDistance<double>(kMuEarthMoon, s.x_stop.head<3>()), 2.0, 1e-8);
        break;
      case LoslStop::kMoonImpact:
        EXPECT_NEAR(MoonDistance<double>(kMuEarthMoon, s.x_stop.head<3>()) * kLengthUnitKm,
                    kMoonRadiusKm, 1e-3);
        break;
      case LoslStop::kTimeLimit:
        EXPECT_NEAR(s.stop_days, 365.0, 1e-9);
        EXPECT_GT(s.min_earth_altitude_km, 250.0);
        break;
      case LoslStop::kFailed:
        break;
    }
  }
  EXPECT_GE(altitude_stops, 4);  // most arrivals reach 250 km (paper Sec. 8)
}

TEST(LoslMap, A250KmStopIsAt250KmInAnIndependentPropagation) {
  // The quickest 250-km stop of the small map, re-flown with fixed-step RK4 from the arrival
  // state to the reported stop time. Measured: h = 1e-4 TU misses by 0.1-0.8 km and 3e-5 TU
  // by <= 0.002 km on every 250-km sample of this map (RK4 error ~ h^4): 0.05 km holds
  // the propagations to the same trajectory over the whole spiral.
  const LoslMapResult& m = Map();
  const LoslMapSummary sum = SummarizeLoslMap(m);
  ASSERT_GE(sum.quickest_altitude_index, 0);
  const LoslMapSample& s = m.samples[sum.quickest_altitude_index];
  const OrbitStateResult a = OrbitStateAt(Orbit(), s.t_arrival);
  ASSERT_TRUE(a.ok());
  const State6d x = Rk4Losl(TransferModel(), s.t_arrival, a.x, s.t_stop, 3e-5);
  EXPECT_NEAR(AltitudeKm(x), 250.0, 0.05) << "phase " << s.arrival_phase;
  // And the RK4 state agrees with the reported stop state to ~1 km (0.05 km of altitude
  // error; velocity along the track ~8 km/s times a timing shift ~1e-4 s).
  EXPECT_LT((x - s.x_stop).head<3>().norm() * kLengthUnitKm, 1.0);
}

TEST(LoslMap, DailyDistancesMatchDirectPropagation) {
  const LoslMapSample& s = Map().samples[4];
  ASSERT_GT(s.earth_distance_km.size(), 40u);
  EXPECT_EQ(s.earth_distance_km.size(), static_cast<size_t>(std::floor(s.stop_days)) + 1);
  const OrbitStateResult a = OrbitStateAt(Orbit(), s.t_arrival);
  // Day 0 is the arrival state on the orbit.
  EXPECT_NEAR(s.earth_distance_km[0],
              EarthDistance<double>(kMuEarthMoon, a.x.head<3>()) * kLengthUnitKm, 1e-6);
  for (int day : {1, 10, 40}) {
    const SailTrajectory tr = PropagateSail(TransferModel(), LoslSteering(), s.t_arrival, a.x,
                                            s.t_arrival - DaysToTu(day), {}, PropagatorOptions());
    ASSERT_EQ(tr.status, PropagationStatus::kReachedFinalTime);
    const double r = EarthDistance<double>(kMuEarthMoon, tr.x.back().head<3>()) * kLengthUnitKm;
    // Dense output (7th order) against an integration ending on the day: both at
    // tolerance 1e-12 over ~1e5 km arcs; 1e-3 km allows for a differing last step.
    EXPECT_NEAR(s.earth_distance_km[day], r, 1e-3) << "day " << day;
  }
}

TEST(LoslMap, CutoffsAreTheFlybyClosestToGeoWithinEachWindow) {
  const LoslMapSample& s = Map().samples[1];
  ASSERT_EQ(s.cutoffs.size(), 4u);
  // Brute force: the backward arc sampled every 1e-4 TU, discrete local minima of the
  // Earth distance within each window, the one closest to the GEO radius.
  const OrbitStateResult a = OrbitStateAt(Orbit(), s.t_arrival);
  const SailTrajectory tr = PropagateSail(TransferModel(), LoslSteering(), s.t_arrival, a.x,
                                          s.t_stop, {}, PropagatorOptions());
  std::vector<std::pair<double, double>> pts;  // (t, r_km), t decreasing
  size_t k = 0;
  for (double t = s.t_arrival; t >= s.t_stop; t -= 1e-4) {
    while (k + 1 < tr.dense.size() && tr.t[k + 1] > t) ++k;
    pts.emplace_back(
        t, EarthDistance<double>(kMuEarthMoon, tr.dense[k].Evaluate(t).head<3>()) * kLengthUnitKm);
  }
  for (int w = 0; w < 4; ++w) {
    const double window = (3 + w) * std::numbers::pi;
    double best_t = NAN, best_miss = 1e300;
    for (size_t i = 1; i + 1 < pts.size(); ++i) {
      if (s.t_arrival - pts[i].first > window) break;
      if (pts[i].second < pts[i - 1].second && pts[i].second < pts[i + 1].second &&
          std::abs(pts[i].second - kGeoRadiusKm) < best_miss) {
        best_miss = std::abs(pts[i].second - kGeoRadiusKm);
        best_t = pts[i].first;
      }
    }
    const LoslCutoffPoint& c = s.cutoffs[w];
    ASSERT_TRUE(c.found) << w;
    if (std::isnan(best_t)) {
      EXPECT_FALSE(c.at_flyby) << w;
      continue;
    }
    EXPECT_TRUE(c.at_flyby) << w;
    // The sampled minimum is within one sampling interval of the true one.
    EXPECT_NEAR(c.t, best_t, 1.5e-4) << "window " << w;
    EXPECT_LE(TuToDays(window) - c.transfer_days, TuToDays(window));
    EXPECT_LE(c.transfer_days, TuToDays(window) + 1e-9);
    EXPECT_NEAR(std::abs(c.earth_distance_km - kGeoRadiusKm), best_miss, 1.0);
  }
  // Wider windows can only get closer to GEO.
  for (int w = 1; w < 4; ++w)
    EXPECT_LE(std::abs(s.cutoffs[w].earth_distance_km - kGeoRadiusKm),
              std::abs(s.cutoffs[w - 1].earth_distance_km - kGeoRadiusKm) + 1e-9);
}

TEST(LoslMap, MirrorSymmetryOfTheNaturalOrbit) {
  // Half a period after the northern tip the natural orbit is at the z-mirror image
  // (3 revolutions in the period, each symmetric about z = 0), and the Sun (in the x-y
  // plane) has turned by two full cycles; the sail problem is symmetric under z -> -z, so
  // samples k and k + n/2 are mirror transfers with the same stop and time.
  const LoslMapResult& m = Map();
  for (int k = 0; k < 8; ++k) {
    const LoslMapSample &a = m.samples[k], &b = m.samples[k + 8];
    EXPECT_EQ(a.stop, b.stop) << k;
    // Same arcs up to the table's and the integrator's rounding amplified along the
    // transfer: measured < 2e-9 days, also on the 356-day spiral; 1e-6 days is the bound.
    EXPECT_NEAR(a.stop_days, b.stop_days, 1e-6) << k;
  }
}

TEST(LoslMap, OutputDoesNotDependOnTheThreadCount) {
  LoslMapOptions o = SmallMap(6, 60.0);
  o.jobs = 1;
  const LoslMapResult one = ComputeLoslMap(Orbit(), o);
  o.jobs = 3;
  int calls = 0, last = 0;
  const LoslMapResult three = ComputeLoslMap(Orbit(), o, [&](int done, int total) {
    ++calls;
    EXPECT_EQ(total, 6);
    EXPECT_EQ(done, last + 1);  // serialised, counting up
    last = done;
  });
  EXPECT_EQ(calls, 6);
  std::ostringstream a, b, da, db;
  WriteLoslMapCsv(one, a);
  WriteLoslMapCsv(three, b);
  WriteLoslDistanceCsv(one, da);
  WriteLoslDistanceCsv(three, db);
  EXPECT_EQ(a.str(), b.str());
  EXPECT_EQ(da.str(), db.str());
}

TEST(LoslMap, CsvLayout) {
  std::ostringstream map, dist;
  WriteLoslMapCsv(Map(), map);
  WriteLoslDistanceCsv(Map(), dist);
  std::istringstream in(map.str());
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "sample,arrival_phase,t_arrival_tu,stop_reason,stop_days,min_earth_altitude_km,"
            "min_altitude_days,steps,cutoff_3pi_days,cutoff_3pi_earth_distance_km,"
            "cutoff_3pi_flyby,cutoff_4pi_days,cutoff_4pi_earth_distance_km,cutoff_4pi_flyby,"
            "cutoff_5pi_days,cutoff_5pi_earth_distance_km,cutoff_5pi_flyby,cutoff_6pi_days,"
            "cutoff_6pi_earth_distance_km,cutoff_6pi_flyby");
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 16);
  size_t total_days = 0;
  for (const auto& s : Map().samples) total_days += s.earth_distance_km.size();
  const std::string d = dist.str();
  EXPECT_EQ(static_cast<size_t>(std::count(d.begin(), d.end(), '\n')), total_days + 1);
  EXPECT_EQ(d.rfind("sample,day,earth_distance_km\n0,0,", 0), 0u);
}

TEST(LoslMap, SummaryAndEnums) {
  const LoslMapSummary s = SummarizeLoslMap(Map());
  int total = 0;
  for (int c : s.counts) total += c;
  EXPECT_EQ(total, 16);
  for (const auto& x : Map().samples) {
    if (x.stop == LoslStop::kEarthAltitude) {
      EXPECT_GE(x.stop_days, s.quickest_altitude_days);
    }
  }
  int escapes = 0;
  for (const auto& r : s.escape_ranges) escapes += r.count;
  EXPECT_EQ(escapes, s.counts[static_cast<int>(LoslStop::kEarthDistance)]);
  for (LoslStop st : {LoslStop::kEarthAltitude, LoslStop::kEarthDistance, LoslStop::kMoonImpact,
                      LoslStop::kTimeLimit, LoslStop::kFailed})
    EXPECT_EQ(LoslStopFromString(ToString(st)), st);
  EXPECT_THROW(LoslStopFromString("crash"), std::invalid_argument);
}

TEST(LoslMap, InvalidOptionsNameTheField) {
  LoslMapOptions o;
  o.samples = 0;
  EXPECT_NE(o.Validate().find("samples = 0"), std::string::npos) << o.Validate();
  o = LoslMapOptions();
  o.cutoff_windows_tu[2] = -1;
  EXPECT_NE(o.Validate().find("cutoff_windows_tu[2] = -1"), std::string::npos) << o.Validate();
  EXPECT_THROW(ComputeLoslMap(Orbit(), o), std::invalid_argument);
}

// --- The paper's SSO (theta_s0 = pi) ------------------------------------------------------
TEST(LoslMap, PaperQuickestTransferAndCutoffsOnTheSso) {
  const SsoResult sso = GenerateSso(SsoOptions());
  ASSERT_TRUE(sso.ok()) << sso.message;
  ASSERT_EQ(sso.table.model.theta_s0, std::numbers::pi);
  // Paper Sec. 8: the quickest transfer reaching 250 km arrives at 0.1205 P_SSO and takes
  // 50.7 days. Sample 241 of 2000 is that phase; the full 2000-sample map (docs/losl-map.md)
  // finds it the quickest, at 50.69 days. 0.06 days = the paper's rounding plus margin for
  // the SSO's own digits.
  LoslMapOptions o;
  o.samples = 2000;
  const LoslMapSample s = ComputeLoslMapSample(sso.table, 241, o);
  EXPECT_DOUBLE_EQ(s.arrival_phase, 0.1205);
  ASSERT_EQ(s.stop, LoslStop::kEarthAltitude) << ToString(s.stop) << " " << s.failure;
  EXPECT_NEAR(s.stop_days, 50.7, 0.06);
  // The design process cuts its initial guesses with initial_guess.h's FindCutoff; the map's
  // crosses must be the same points (same arc: both propagate from OrbitStateAt with
  // default tolerances, so they agree to rounding).
  LoslArcOptions ao;
  ao.max_transfer_time = DaysToTu(o.max_days);
  const LoslArc arc = PropagateLoslArc(sso.table, s.arrival_phase, ao);
  ASSERT_TRUE(arc.ok) << arc.stop_reason;
  EXPECT_EQ(arc.stop_reason, ToString(s.stop));
  for (int w = 0; w < kNumTransferWindows; ++w) {
    const Cutoff c = FindCutoff(arc, TransferWindow(w));
    ASSERT_EQ(c.found, s.cutoffs[w].found) << w;
    EXPECT_EQ(c.at_flyby, s.cutoffs[w].at_flyby) << w;
    EXPECT_NEAR(c.t, s.cutoffs[w].t, 1e-9) << w;
    EXPECT_NEAR(c.earth_distance_km, s.cutoffs[w].earth_distance_km, 1e-3) << w;
  }
}

// --- The CLI ------------------------------------------------------------------------------
struct CliRun {
  int status = -1;
  std::string output;
};
CliRun Sailtraj(const std::string& args) {
  const std::string cmd = std::string(SAILTRAJ_BINARY_DIR) + "/sailtraj " + args + " 2>&1";
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

TEST(LoslMapCli, WritesBothFilesAndRejectsBadInput) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("losl_map_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string orbit = (dir / "natural.json").string();
  WriteOrbitFile(Orbit(), orbit);
  const std::string out = (dir / "map.csv").string();
  const CliRun ok = Sailtraj("losl-map --sso " + orbit + " --samples 4 --days 40 --jobs 2 " +
                             "--transfer-a0 0.1 --quiet --out " + out);
  ASSERT_EQ(ok.status, 0) << ok.output;
  ASSERT_TRUE(fs::exists(out));
  ASSERT_TRUE(fs::exists(dir / "map_distance.csv"));
  // Same numbers as the library with the same options.
  LoslMapOptions o = SmallMap(4, 40.0);
  std::ostringstream expected;
  WriteLoslMapCsv(ComputeLoslMap(Orbit(), o), expected);
  std::ifstream in(out);
  std::stringstream got;
  got << in.rdbuf();
  EXPECT_EQ(got.str(), expected.str());
  EXPECT_NE(ok.output.find("earth-altitude"), std::string::npos) << ok.output;

  struct Case {
    std::string args, what;
  };
  // The field table's messages (Python's losl_map gives the same).
  for (const Case& c :
       {Case{"--samples 0", "losl_map.samples: value 0 is outside [1, 1000000]"},
        Case{"--samples 2.5", "losl_map.samples: expected an integer, got 2.5"},
        Case{"--days -3", "losl_map.max_days: value -3 is outside (0, 10000] days"},
        Case{"--jobs x", "losl_map.jobs: expected an integer, got \"x\""},
        Case{"--transfer-a0 -1", "losl_map.transfer_a0: value -1 is outside [0, 10] DU/TU^2"},
        Case{"--tolerance 0", "losl_map.tolerance: value 0 is outside (0, 0.001)"},
        Case{"--tolerance 1e-3", "losl_map.tolerance: value 1e-3 is outside (0, 0.001)"}}) {
    const CliRun r = Sailtraj("losl-map --sso " + orbit + " --out " + out + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.what), std::string::npos) << c.args << "\n" << r.output;
  }
  const CliRun missing =
      Sailtraj("losl-map --sso " + (dir / "none.json").string() + " --out " + out);
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_NE(missing.output.find("--sso"), std::string::npos) << missing.output;
  const CliRun unwritable = Sailtraj("losl-map --sso " + orbit + " --out /nonexistent/dir/m.csv");
  EXPECT_EQ(unwritable.status, 2) << unwritable.output;
  EXPECT_NE(unwritable.output.find("--out"), std::string::npos) << unwritable.output;
  fs::remove_all(dir);
}

TEST(LoslMap, ResultAndOptionsFollowTheSharedConventions) {
  static_assert(ResultShape<LoslMapResult>);
  LoslMapOptions o;
  std::string why;
  EXPECT_TRUE(o.Validate(&why));
  EXPECT_TRUE(why.empty());
  o.jobs = 0;
  EXPECT_FALSE(o.Validate(&why));
  EXPECT_EQ(why, "LoslMapOptions.jobs = 0 must be >= 1");
  EXPECT_EQ(o.Validate(), why);
}

TEST(LoslMap, ACallersStopDropsTheSamplesNotStartedAndSaysSo) {
  LoslMapOptions o = SmallMap(40, 365.0);
  int polls = 0;  // from the calling thread only: no lock needed
  o.should_abort = [&polls] { return ++polls > 1; };
  const LoslMapResult r = ComputeLoslMap(Orbit(), o);
  EXPECT_EQ(r.status, Status::kAborted);
  EXPECT_NE(r.message.find("stopped by the caller after"), std::string::npos) << r.message;
  ASSERT_EQ(r.samples.size(), 40u);
  int dropped = 0;
  for (const LoslMapSample& s : r.samples) {
    EXPECT_EQ(s.index, &s - r.samples.data());
    if (s.failure == "not computed: the map was stopped") ++dropped;
  }
  EXPECT_GT(dropped, 0);
  EXPECT_FALSE(r.options.should_abort);  // the caller's hook is not kept
  // The samples that ran are the ones a full map computes.
  o.should_abort = [] { return false; };
  const LoslMapResult full = ComputeLoslMap(Orbit(), o);
  EXPECT_TRUE(full.ok());
  for (size_t i = 0; i < r.samples.size(); ++i) {
    if (r.samples[i].failure.empty()) {
      EXPECT_EQ(r.samples[i].stop_days, full.samples[i].stop_days);
    }
  }
}

}  // namespace
}  // namespace sailtraj
