// What each feature of the ephemeris model does to a CR3BP transfer before any re-convergence
// (issue 36's must-show, open-loop part; docs/ephemeris.md): the solution's controls
// re-propagated in lib/synodic_ephemeris_dynamics.h with each homotopy parameter at 1 alone,
// then all at 1, at the arrival date whose true synodic Sun angle is the transfer's arrival
// angle (lib/sun_phase_epoch.h, the first after --after). Prints a markdown table.
//
//   ephemeris_features SOLUTION.json [--after 2027-03-01T00:00:00] [--optics optical]
//
// A plain program (not a *_benchmark.cc, not a test): bench/results/ephemeris_features.md is
// its output for guess 52.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>

#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/lib/sun_phase_epoch.h"
#include "sailtraj/mesh/ephemeris_repropagation.h"
#include "sailtraj/mesh/solution_io.h"

using namespace sailtraj;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SOLUTION.json [--after ISO] [--optics NAME]\n", argv[0]);
    return 2;
  }
  std::string after = "2027-03-01T00:00:00", optics = "optical";
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--after")) after = argv[i + 1];
    if (!std::strcmp(argv[i], "--optics")) optics = argv[i + 1];
  }
  try {
    const Solution s = ReadSolutionFile(argv[1]);
    const double t0 = s.phases.front().t.front(), tf = s.phases.back().t.back();
    const double angle = s.model.omega_s * tf + s.model.theta_s0;
    const TtJulianDate arrival =
        FirstEpochOfSunAngle(angle, ParseIsoEpoch(after, "after"), s.model.mu, "after");
    SynodicEphemerisModel m = MakeSynodicEphemerisModel(s.model, arrival, tf, t0, tf);
    if (!FromString(optics, &m.optics.model)) {
      std::fprintf(stderr, "optics: unknown model \"%s\"\n", optics.c_str());
      return 2;
    }
    m.shadow_width = 0.0;  // the exact shadow
    std::printf("solution %s: t = [%.6f, %.6f] TU (%.3f days), arrival Sun angle %.6f rad\n",
                argv[1], t0, tf, (tf - t0) * kTimeUnitDays,
                std::remainder(angle, 2 * std::numbers::pi));
    std::printf(
        "arrival %s UTC (first date after %s with that true synodic Sun angle), "
        "departure %s UTC\n\n",
        FormatUtcEpoch(arrival).c_str(), after.c_str(), FormatUtcEpoch(EpochOf(m, t0)).c_str());
    // The departure state in GCRS (J2000 equator; the equator of date is within 0.2 deg) with the
    // frame of the CR3BP end (circular Moon in the true plane) and the true frame.
    for (double lambda : {0.0, 1.0}) {
      m.homotopy = EphemerisHomotopy::Uniform(lambda);
      const State6d x = SynodicToGcrs<double>(m, t0, s.phases.front().x.front());
      const KeplerElements k = CartesianToElements({x.head<3>(), x.tail<3>()},
                                                   lambda == 0.0 ? kMuEarthCr3bpKm3S2 : m.mu_earth);
      std::printf(
          "departure in GCRS, %s frame: perigee altitude %.1f km, apogee radius %.0f km, "
          "i %.3f deg, argp %.3f deg, RAAN %.3f deg\n",
          lambda == 0.0 ? "CR3BP-end" : "true", k.PerigeeRadiusKm() - kEarthRadiusKm,
          k.ApogeeRadiusKm(), k.i * 180 / std::numbers::pi, k.argp * 180 / std::numbers::pi,
          k.raan * 180 / std::numbers::pi);
    }
    std::printf("\n");
    std::printf(
        "| model | max segment mismatch [DU] | open-loop arrival miss [km] | [m/s] | "
        "full-shadow time [min] | reached [days of the transfer] |\n|---|---|---|---|---|---|\n");
    struct Row {
      std::string name;
      EphemerisHomotopy h;
    };
    const EphemerisHomotopy zero = EphemerisHomotopy::Uniform(0.0);
    EphemerisHomotopy moon = zero, grav = zero, sun = zero, ecl = zero, opt = zero;
    moon.moon = grav.gravity = sun.sun = ecl.eclipses = opt.optics = 1.0;
    const Row rows[] = {{"CR3BP (all 0)", zero},
                        {"Moon's eccentricity and inclination", moon},
                        {"GMs (CR3BP units -> true)", grav},
                        {"Sun's direction, distance and gravity", sun},
                        {"eclipses (exact shadow)", ecl},
                        {"optics: " + optics, opt},
                        {"all features", EphemerisHomotopy::Uniform(1.0)}};
    for (const Row& r : rows) {
      m.homotopy = r.h;
      const SegmentMismatch mm = EphemerisSegmentMismatch(m, s.phases);
      const EphemerisOpenLoop ol = PropagateOpenLoop(m, s.phases);
      std::printf("| %s | %.3g | %.4g | %.4g | %.3f | %.2f%s |\n", r.name.c_str(), mm.max,
                  ol.final_mismatch.head<3>().norm() * kLengthUnitKm,
                  ol.final_mismatch.tail<3>().norm() * kVelocityUnitKmS * 1e3,
                  ol.shadow_tu * kTimeUnitS / 60.0, (ol.t_reached - t0) * kTimeUnitDays,
                  ol.ok ? "" : " (stopped)");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
