// OrbitStateAt (declared in scenarios/orbit_io.h). Kept apart from the file I/O so that the
// reader and writer link without the propagator.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "sailtraj/lib/steering_law.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {

namespace {

OrbitStateResult StateAtUntimed(const OrbitTable& orbit, double t,
                                const PropagatorOptions& options) {
  OrbitStateResult r;
  if (orbit.t.empty() || orbit.x.size() != orbit.t.size() || !(orbit.period > 0) ||
      !std::isfinite(t)) {
    r.status = PropagationStatus::kNonFinite;
    r.message = "an empty or inconsistent orbit table, or a time that is not finite";
    return r;
  }
  double tau = std::fmod(t, orbit.period);
  if (tau < 0) tau += orbit.period;
  if (tau >= orbit.period) tau = 0.0;  // -tiny + period rounds up to the period
  r.t_mod = tau;
  // Largest k with t[k] <= tau: never propagate from a later or a distant state (the orbit
  // is unstable; errors grow ~10^3 per revolution).
  const size_t k = std::upper_bound(orbit.t.begin(), orbit.t.end(), tau) - orbit.t.begin() - 1;
  r.propagated_from = static_cast<int>(k);
  if (orbit.t[k] == tau) {
    r.x = orbit.x[k];
    r.status = PropagationStatus::kReachedFinalTime;
    return r;
  }
  const ConeClockSteering steering(orbit.cone, orbit.clock);
  const double dt = tau - orbit.t[k];
  if (dt <= 1e-12) {
    // Too short for an adaptive step (t + 2T - 2T lands an ulp off a table time): one Euler
    // step, whose error dt^2 |f'| / 2 <= 1e-24 is far below the table's own accuracy.
    r.x = orbit.x[k] +
          dt * SailDynamics<double>(orbit.model, orbit.t[k], orbit.x[k],
                                    steering.NormalSsf(orbit.model, orbit.t[k], orbit.x[k]));
    r.status = PropagationStatus::kReachedFinalTime;
    return r;
  }
  const SailTrajectory traj =
      PropagateSail(orbit.model, steering, orbit.t[k], orbit.x[k], tau, {}, options);
  r.status = traj.status;
  if (!r.ok()) r.message = traj.StopDescription();
  if (!traj.x.empty()) r.x = traj.x.back();
  return r;
}

}  // namespace

OrbitStateResult OrbitStateAt(const OrbitTable& orbit, double t, const PropagatorOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  OrbitStateResult r = StateAtUntimed(orbit, t, options);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace sailtraj
