// A periodic orbit of the sail CR3BP as a table of states over one period, with the model
// and the fixed SSF steering law that generate it. Written/read as sailtraj.orbit.v1
// (docs/orbit-format.md, scenarios/orbit_io.h). Used by the target-orbit generator and by
// everything that arrives on a target orbit (LOSL map, initial guesses, transfers).
#pragma once

#include <complex>
#include <vector>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

struct OrbitTable {
  SailModel model;         // mu, a0, omega_s, theta_s0
  double cone = 0.0;       // steering: n_SSF = ConeClockToSsf(cone, clock) [rad]
  double clock = 0.0;      // [rad]
  double period = 0.0;     // [TU]
  int revolutions = 1;     // revolutions about L2 per period
  std::vector<double> t;   // from 0 to period inclusive [TU]
  std::vector<State6d> x;  // states at t [DU, DU/TU]
  std::vector<std::complex<double>> monodromy_eigenvalues;  // optional (empty = unknown)
};

}  // namespace sailtraj
