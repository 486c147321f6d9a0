// The paper's target orbit (SSO, Sec. 3.1, Figs. 4-5): a solar-sail displaced L2 vertical
// Lyapunov orbit with the pitched Sun-tracking law n_SSF = [cos a, 0, sin a], a = -35.26 deg,
// a0 = 0.1 and a period of two synodic periods, built as the paper does: three revolutions of
// the natural member with period 2 P_syn / 3, continued in a0 from 0 at fixed period.
#pragma once

#include <numbers>
#include <string>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/orbits/orbit_continuation.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/orbits/periodic_orbit.h"

namespace sailtraj {

// Northern-tip state [x0, 0, z0, 0, vy0, 0] of the natural (a0 = 0) L2 vertical Lyapunov
// orbit with single-revolution period 2 P_syn / 3 = 4.527442936431464 TU (REFERENCE.md).
State6d SsoNaturalTip();

struct SsoOptions {
  double a0 = kDefaultA0;                   // final characteristic acceleration [DU/TU^2]
  double pitch = kSsoPitchDeg * kDegToRad;  // cone angle a of n_SSF = [cos a, 0, sin a] [rad]
  int synodic_periods = 2;                  // period = synodic_periods * 2 pi / omega_s
  int revolutions = 3;                      // revolutions per period of the natural start
  double theta_s0 = std::numbers::pi;       // Sun angle at the northern tip, 0 or pi [rad]
                                            // (docs/DECISIONS.md: "SSO default Sun phase")
  int samples = 400;                        // table intervals over one period (n = samples + 1)
  ShootingOptions shooting;                 // multiple-shooting discretisation and tolerance
  ContinuationOptions continuation = [] {
    ContinuationOptions c;
    c.initial_step = 0.01;
    c.max_step = 0.01;
    c.min_step = 1e-4;
    return c;
  }();  // a0 steps (the paper: 0.005-0.01)
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// Status kOk when the orbit was built; kNotConverged when the natural start or the
// continuation did not converge, kFailed when no natural start exists or the analysis failed;
// message says what failed, or "ok"; wall_s the time of the whole construction.
struct SsoResult : Outcome {
  CorrectionSummary natural;        // correction of the natural three-revolution start
  ContinuationResult continuation;  // a0 from 0 to the target
  PeriodicOrbit orbit;              // converged shooting solution at the final a0
  OrbitAnalysis analysis;           // monodromy, periodicity, Moon distance
  OrbitTable table;                 // ready for WriteOrbitFile
};

// Runs the construction. Numerical failure (an impossible continuation step) gives !ok()
// and a message; bad options throw std::invalid_argument naming the field.
SsoResult GenerateSso(const SsoOptions& options, const ContinuationCallback& callback = nullptr);

// An OrbitTable from a converged orbit and its tabulation.
OrbitTable MakeOrbitTable(const PeriodicOrbit& orbit, const OrbitAnalysis& analysis,
                          const std::vector<double>& t, const std::vector<State6d>& x);

}  // namespace sailtraj
