// Locally optimal steering law (LOSL, paper Eqs. 19-26): the sail normal that maximises the
// rate of change of the spacecraft's inertial energy, a . v = a0 n_x^2 (n . v).
#pragma once

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

// Inertial velocity (v + w x r) projected on the SSF axes (Eq. 19).
Vec3d InertialVelocitySsf(const SailModel& m, double t, const State6d& x);

// LOSL normal in SSF for a given SSF inertial velocity. The optimum lies in the plane of
// the Sun line and v; with tan(cone) = k, both roots of 2 v_l k^2 + 3 v_x k - v_l = 0
// (v_l = |v_y, v_z|; Eqs. 21-25 written without the division by v_y) are evaluated and the
// one with the larger a . v (Eq. 26) kept. For v along the Sun line: n = [1, 0, 0] when
// v_x >= 0, otherwise the sail is edge-on ([0, 1, 0]: no acceleration is better than any).
Vec3d LoslNormalSsf(const Vec3d& v_ssf);

// Eq. 26 without a0: n_x^2 (n . v).
inline double LoslObjective(const Vec3d& n_ssf, const Vec3d& v_ssf) {
  return n_ssf(0) * n_ssf(0) * n_ssf.dot(v_ssf);
}

}  // namespace sailtraj
