#include "sailtraj/scenarios/transfer/initial_guess.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sailtraj/lib/steering_law.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {

double TransferWindow(int window_index) {
  if (window_index < 0 || window_index >= kNumTransferWindows)
    throw std::invalid_argument("window: index " + std::to_string(window_index) +
                                " is outside 0.." + std::to_string(kNumTransferWindows - 1));
  return (3.0 + window_index) * std::numbers::pi;
}

LoslArc PropagateLoslArc(const OrbitTable& orbit, double arrival_phase,
                         const LoslArcOptions& options) {
  LoslArc arc;
  arc.model = orbit.model;
  arc.arrival_phase = arrival_phase;
  arc.t_arrival = arrival_phase * orbit.period;
  const OrbitStateResult arrival = OrbitStateAt(orbit, arc.t_arrival, options.propagator);
  if (!arrival.ok()) {
    arc.stop_reason = "arrival state: " + ToString(arrival.status);
    return arc;
  }
  arc.x_arrival = arrival.x;
  const std::vector<StopEvent> events = {
      {StopEventKind::kEarthAltitudeBelow, options.stop_earth_altitude_km},
      {StopEventKind::kEarthDistanceAbove, options.max_earth_distance_du},
      {StopEventKind::kMoonAltitudeBelow, options.stop_moon_altitude_km}};
  PropagatorOptions prop = options.propagator;
  prop.record_steps = true;
  arc.trajectory = PropagateSail(orbit.model, LoslSteering(), arc.t_arrival, arc.x_arrival,
                                 arc.t_arrival - options.max_transfer_time, events, prop);
  static const char* kEventNames[] = {"earth-altitude", "earth-distance", "moon-impact"};
  switch (arc.trajectory.status) {
    case PropagationStatus::kReachedFinalTime:
      arc.stop_reason = "time-limit";
      break;
    case PropagationStatus::kEvent:
      arc.stop_reason = kEventNames[arc.trajectory.event_index];
      break;
    default:
      arc.stop_reason = ToString(arc.trajectory.status);
      return arc;
  }
  arc.ok = true;
  return arc;
}

namespace {

double EarthDistanceKm(const SailModel& m, const State6d& x) {
  return EarthDistance<double>(m.mu, x.head<3>()) * kLengthUnitKm;
}

}  // namespace

Cutoff FindCutoff(const LoslArc& arc, double window_tu, double geo_radius_km) {
  Cutoff best;
  if (!arc.ok || arc.trajectory.dense.empty()) return best;
  const SailModel& m = arc.model;
  const double t_min = arc.t_arrival - window_tu;
  // Local minima of r(t): d r^2/dt = 2 r13 . v changes sign from - to + in forward time.
  // In the backward arc (t decreasing) this is a sign change of r.v from + to - between
  // consecutive recorded points; the minimum inside a step is located on the dense output by
  // bisection on r.v.
  auto rdotv = [&](const State6d& x) { return (x(0) + m.mu) * x(3) + x(1) * x(4) + x(2) * x(5); };
  double best_miss = 1e300;
  const auto& tr = arc.trajectory;
  for (size_t k = 0; k + 1 < tr.t.size(); ++k) {
    const double ta = tr.t[k], tb = tr.t[k + 1];  // ta > tb (backward)
    if (tb < t_min && ta < t_min) break;
    const double ga = rdotv(tr.x[k]), gb = rdotv(tr.x[k + 1]);
    if (!(ga > 0 && gb <= 0)) continue;  // forward in time (tb -> ta): - to +, a minimum
    const DenseStep& d = tr.dense[k];
    double lo = tb, hi = ta;  // g(lo) <= 0 < g(hi)
    for (int it = 0; it < 80 && hi - lo > 1e-13; ++it) {
      const double mid = 0.5 * (lo + hi);
      const State6d xm = d.Evaluate(mid).head<6>();
      (rdotv(xm) <= 0 ? lo : hi) = mid;
    }
    const double tm = 0.5 * (lo + hi);
    if (tm < t_min) continue;
    const double r = EarthDistanceKm(m, d.Evaluate(tm).head<6>());
    const double miss = std::abs(r - geo_radius_km);
    if (miss < best_miss) {
      best_miss = miss;
      best = Cutoff{true, tm, r, true};
    }
  }
  if (best.found) return best;
  // No flyby in the window: the recorded point of the window closest to the GEO radius.
  for (size_t k = 0; k < tr.t.size(); ++k) {
    if (tr.t[k] < t_min) break;
    if (tr.t[k] >= arc.t_arrival) continue;
    const double r = EarthDistanceKm(m, tr.x[k]);
    const double miss = std::abs(r - geo_radius_km);
    if (miss < best_miss) {
      best_miss = miss;
      best = Cutoff{true, tr.t[k], r, false};
    }
  }
  return best;
}

TransferGrid MakeTransferGrid(double t_departure, double t_arrival, double ballistic_days,
                              double node_spacing) {
  if (!(t_arrival > t_departure))
    throw std::invalid_argument("transfer grid: arrival time " + std::to_string(t_arrival) +
                                " is not after departure " + std::to_string(t_departure));
  if (!(node_spacing > 0))
    throw std::invalid_argument("transfer grid: node spacing must be positive");
  const double t_deploy = t_departure + DaysToTu(ballistic_days);
  if (!(t_deploy < t_arrival))
    throw std::invalid_argument("transfer grid: the transfer is shorter than the ballistic phase");
  auto linspace = [node_spacing](double a, double b) {
    const int segments = std::max(2, static_cast<int>(std::ceil((b - a) / node_spacing - 1e-9)));
    std::vector<double> t(segments + 1);
    for (int i = 0; i <= segments; ++i) t[i] = a + (b - a) * i / segments;
    t.back() = b;
    return t;
  };
  return TransferGrid{linspace(t_departure, t_deploy), linspace(t_deploy, t_arrival)};
}

}  // namespace sailtraj
