// Test fixture shared by the scenarios tests: the natural (a0 = 0) L2 vertical Lyapunov
// member whose three revolutions last two synodic periods (REFERENCE.md), tabulated as an
// OrbitTable from one propagated revolution repeated three times (valid because a0 = 0).
#pragma once

#include <numbers>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"

namespace sailtraj::testing {

// Northern tip state and single-revolution period (REFERENCE.md; closes to 4e-13).
inline State6d NaturalTipState() {
  State6d x;
  x << 0.9784508971820044, 0, 0.2658305477407798, 0, 0.1427754126775297, 0;
  return x;
}
inline constexpr double kNaturalRevolutionPeriod = 4.527442936431464;  // [TU]

// samples_per_revolution states per revolution; n = 3 * samples_per_revolution + 1 states.
inline OrbitTable NaturalTargetOrbit(int samples_per_revolution = 200) {
  OrbitTable o;
  o.model.a0 = 0.0;
  o.model.theta_s0 = 0.0;
  o.cone = kSsoPitchDeg * kDegToRad;
  o.clock = 0.0;
  o.revolutions = 3;
  o.period = 3 * kNaturalRevolutionPeriod;
  PropagatorOptions opt;
  opt.rtol = opt.atol = 1e-13;
  const SailTrajectory rev = PropagateSail(o.model, SailOffSteering(), 0.0, NaturalTipState(),
                                           kNaturalRevolutionPeriod, {}, opt);
  std::vector<State6d> one(samples_per_revolution);
  size_t k = 0;
  for (int i = 0; i < samples_per_revolution; ++i) {
    const double t = kNaturalRevolutionPeriod * i / samples_per_revolution;
    while (k + 1 < rev.dense.size() && rev.dense[k].t_end < t) ++k;
    one[i] = i == 0 ? NaturalTipState() : State6d(rev.dense[k].Evaluate(t).head<6>());
  }
  const int n = 3 * samples_per_revolution + 1;
  for (int i = 0; i < n; ++i) {
    o.t.push_back(i == n - 1 ? o.period : o.period * i / (n - 1));
    o.x.push_back(one[i % samples_per_revolution]);
  }
  return o;
}

}  // namespace sailtraj::testing
