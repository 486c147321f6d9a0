// Initial guesses for the transfer (paper Secs. 4, 7.1 and 9.1): from a state on the target
// orbit, propagate backward under the locally optimal steering law, cut the arc at the Earth
// flyby closest to GEO altitude within a maximum transfer time, and lay the node grid of the
// collocation problem over it (100 nodes per lunar period; the first day ballistic).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"

namespace sailtraj {

// The four maximum transfer times of the batch study [TU] (3 pi .. 6 pi, paper Sec. 9.1).
inline constexpr int kNumTransferWindows = 4;
double TransferWindow(int window_index);  // window 0..3 -> (3 + index) pi [TU]

struct LoslArcOptions {
  double max_transfer_time = 6.0 * 3.14159265358979323846;  // backward span [TU]
  double stop_earth_altitude_km = 250.0;  // stop below this altitude (paper Sec. 8)
  double max_earth_distance_du = 2.0;     // stop beyond two Earth-Moon distances
  double stop_moon_altitude_km = 0.0;     // stop at Moon impact
  PropagatorOptions propagator;           // rtol/atol (1e-12 default)
};

// A backward LOSL arc from the arrival state at t_arrival = phase * period.
struct LoslArc {
  SailModel model;           // the orbit's model (the transfer flies the same one)
  double arrival_phase = 0;  // fraction of the orbit period [-]
  double t_arrival = 0;      // [TU]
  State6d x_arrival = State6d::Zero();
  SailTrajectory trajectory;  // t decreasing from t_arrival; dense output recorded
  std::string stop_reason;    // "time-limit", "earth-altitude", "earth-distance", "moon-impact",
                              // or a propagation failure
  bool ok = false;            // the arrival state and the propagation succeeded
};
LoslArc PropagateLoslArc(const OrbitTable& orbit, double arrival_phase,
                         const LoslArcOptions& options = LoslArcOptions());

// Cut-off of an arc within a window: among the local minima of the Earth distance (flybys)
// with t_arrival - t <= window, the one whose distance is closest to the GEO radius; with no
// flyby in the window, the point of the window closest to the GEO radius.
struct Cutoff {
  bool found = false;
  double t = 0;  // departure time [TU] (< t_arrival)
  double earth_distance_km = 0;
  bool at_flyby = false;  // a local minimum of the distance (else the fallback point)
};
Cutoff FindCutoff(const LoslArc& arc, double window_tu, double geo_radius_km = kGeoRadiusKm);

// The node grid of a guess: a ballistic phase of `ballistic_days` then the sail phase to the
// arrival, nodes spaced at most `node_spacing` apart (paper: 100 per lunar period, 2 pi / 100).
struct TransferGrid {
  std::vector<double> ballistic_t;  // [t_dep, t_dep + 1 day]
  std::vector<double> sail_t;       // [t_dep + 1 day, t_arrival]
};
TransferGrid MakeTransferGrid(double t_departure, double t_arrival, double ballistic_days = 1.0,
                              double node_spacing = 2.0 * 3.14159265358979323846 / 100.0);

}  // namespace sailtraj
