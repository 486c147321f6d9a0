// The optimal hybrid sail/SEP steering of an out-of-plane displaced GEO (thesis Sec. 3.4.1,
// Eqs. 3.13-3.28): at one instant (a given lightness number and Sun elevation) the sail attitude
// that minimises the SEP acceleration |a - a_s| the orbit still needs, with the sail normal never
// facing away from the Sun (n.r_s >= 0). The yaw is 0 (Eq. 3.25); the pitch is the global
// minimum over its feasible interval (a scan, then Newton on the exact derivatives of
// |a_SEP|^2, the condition of Eq. 3.26), or Newton from a warm start where the caller marches in
// time. Units: km/s^2, rad.
#pragma once

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

struct HybridSteering {
  double alpha_s = 0;    // sail pitch from z_E [rad] (yaw 0: n = [sin a, 0, cos a])
  double a_sep = 0;      // |a_SEP| [km/s^2]
  Vec3d a_sep_vec;       // a_SEP in E [km/s^2] (y component 0)
  double alpha_sep = 0;  // SEP thrust pitch from z_E, acos(a_SEP,z / |a_SEP|) (Eq. 3.27) [rad]
  double cone = 0;       // angle between r_s and n, acos(n.r_s) [rad]
  bool warm = false;     // found by Newton from the warm start (else by the scan)
};

// The minimum of |a_SEP| for the Sun elevation psi [rad], the sail's solar acceleration
// sail_gravity = beta mu_sun / r_s^2 [km/s^2] and the required acceleration a_z along z_E
// (mu h / r_GEO^3, signed: negative below the equator) [km/s^2]. With warm_alpha (the previous
// instant's pitch) Newton starts there and keeps its answer when it converges to an interior
// minimum no worse than the interval's ends; otherwise, and without it, the global scan runs.
// sail_gravity = 0 gives the pure-SEP answer (|a_SEP| = |a_z|).
HybridSteering OptimalHybridSteering(double psi, double sail_gravity, double a_z,
                                     const double* warm_alpha = nullptr);

// |a_SEP| for the normal of pitch alpha and yaw delta (no attitude constraint applied) [km/s^2]:
// the function the search minimises, for brute-force checks.
double HybridSepAccelerationNorm(double alpha, double delta, double psi, double sail_gravity,
                                 double a_z);

}  // namespace sailtraj
