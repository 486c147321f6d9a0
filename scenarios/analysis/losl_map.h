// The LOSL map of paper Sec. 8 / Fig. 11: for arrival phases k / samples along the target
// orbit, propagate backward under the locally optimal steering law (Eqs. 19-26) until 250 km
// Earth altitude, two Earth-Moon distances, Moon impact or a time limit; record the stop, the
// Earth distance once a day and the cut-off points of Secs. 7.1 / 9.1 (flyby closest to GEO
// within windows of 3 pi .. 6 pi TU).
#pragma once

#include <functional>
#include <iosfwd>
#include <numbers>
#include <string>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"

namespace sailtraj {

struct LoslMapOptions {
  int samples = 2000;       // arrival phases k / samples, k = 0 .. samples - 1
  double max_days = 365.0;  // backward propagation limit [days]
  int jobs = 2;             // worker threads (>= 1)
  double stop_earth_altitude_km = kHeoPerigeeAltitudeKm;  // stop below 250 km altitude
  double max_earth_distance_du = 2.0;  // stop beyond this distance from Earth [DU]
  double stop_moon_altitude_km = 0.0;  // stop at this Moon altitude (0 = impact) [km]
  // a0 of the transfer [DU/TU^2]; negative = the orbit's own a0 (set it to map transfers
  // onto a natural orbit table with a0 = 0).
  double transfer_a0 = -1.0;
  // Cut-off windows: maximum transfer times [TU] (paper Sec. 9.1: 3 pi, 4 pi, 5 pi, 6 pi).
  std::vector<double> cutoff_windows_tu = {3 * std::numbers::pi, 4 * std::numbers::pi,
                                           5 * std::numbers::pi, 6 * std::numbers::pi};
  double distance_interval_days = 1.0;  // Earth distance sampled every this many days
  PropagatorOptions propagator;         // DOP853 tolerances (1e-12 default)
  // Polled from the calling thread about every 20 ms while the samples run (the workers never
  // call it); true stops the map: the samples not started are dropped, the running ones
  // finish, and the result is kAborted (D50's hook, as GaussNewtonOptions::should_abort).
  std::function<bool()> should_abort;
  // True when valid; else false, and *message (when given) names the field and its value.
  bool Validate(std::string* message) const;
  // The same as a string ("" when valid), for the callers outside the analysis files.
  std::string Validate() const {
    std::string m;
    Validate(&m);
    return m;
  }
};

enum class LoslStop { kEarthAltitude, kEarthDistance, kMoonImpact, kTimeLimit, kFailed };
// "earth-altitude", "earth-distance", "moon-impact", "time-limit", "failed".
std::string ToString(LoslStop stop);
// Inverse of ToString; throws std::invalid_argument naming the text.
LoslStop LoslStopFromString(const std::string& text);

struct LoslCutoffPoint {
  bool found = false;
  double transfer_days = 0;      // t_arrival - t_cutoff [days]
  double t = 0;                  // cut-off (departure) time [TU]
  double earth_distance_km = 0;  // |r13| at the cut-off [km]
  bool at_flyby = false;         // a local minimum of the Earth distance (else the fallback)
};

struct LoslMapSample {
  int index = 0;
  double arrival_phase = 0;  // k / samples, fraction of the orbit period [-]
  double t_arrival = 0;      // [TU]
  LoslStop stop = LoslStop::kFailed;
  std::string failure;                    // what failed when stop == kFailed
  double t_stop = 0;                      // [TU] (< t_arrival)
  double stop_days = 0;                   // transfer time at the stop, t_arrival - t_stop [days]
  State6d x_stop = State6d::Zero();       // state at the stop
  double min_earth_altitude_km = 0;       // over the whole arc (minima refined on dense output)
  double min_altitude_days = 0;           // transfer time at that minimum [days]
  std::vector<double> earth_distance_km;  // at transfer times 0, 1, 2, ... days <= stop_days
  std::vector<LoslCutoffPoint> cutoffs;   // one per option window, same order
  int steps = 0;                          // accepted integration steps
};

// The shared result shape (lib/outcome.h): status kOk once every sample is computed (a
// sample's own failure is its stop, kFailed); kAborted when should_abort stopped the map
// (message: how many samples were computed; the others are kFailed, failure "not computed:
// the map was stopped"); wall_s is the whole map's wall time.
struct LoslMapResult : Outcome {
  LoslMapOptions options;              // as used (transfer_a0 resolved; should_abort cleared)
  std::vector<LoslMapSample> samples;  // in index order whatever the thread count
};

// Called after each finished sample (from worker threads, serialised by a mutex).
using LoslMapProgress = std::function<void(int done, int total)>;

// One sample. Numerical failures give stop == kFailed and a message, never a throw.
LoslMapSample ComputeLoslMapSample(const OrbitTable& orbit, int index,
                                   const LoslMapOptions& options);
// All samples over options.jobs threads. Throws std::invalid_argument for invalid options.
LoslMapResult ComputeLoslMap(const OrbitTable& orbit, const LoslMapOptions& options,
                             const LoslMapProgress& progress = nullptr);

// Figures of a map (paper Sec. 8 prose).
struct PhaseRange {
  double first = 0, last = 0;  // arrival phases of a run of consecutive samples [-]
  int count = 0;
};
struct LoslMapSummary {
  int counts[5] = {0, 0, 0, 0, 0};   // samples per LoslStop value
  int quickest_altitude_index = -1;  // quickest earth-altitude stop (-1: none)
  double quickest_altitude_phase = 0, quickest_altitude_days = 0;
  std::vector<PhaseRange> escape_ranges;       // runs of earth-distance stops
  std::vector<PhaseRange> moon_impact_ranges;  // runs of moon-impact stops
};
LoslMapSummary SummarizeLoslMap(const LoslMapResult& map);

// MAP.csv: one row per sample, header
//   sample,arrival_phase,t_arrival_tu,stop_reason,stop_days,min_earth_altitude_km,
//   min_altitude_days,steps,cutoff_<w>_days,cutoff_<w>_earth_distance_km,cutoff_<w>_flyby,...
// with <w> = 3pi, 4pi, ... (the window in units of pi TU); "nan" when a window has no point.
void WriteLoslMapCsv(const LoslMapResult& map, std::ostream& out);
// MAP_distance.csv, long format: sample,day,earth_distance_km.
void WriteLoslDistanceCsv(const LoslMapResult& map, std::ostream& out);

}  // namespace sailtraj
