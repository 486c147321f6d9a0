// Families of vertical Lyapunov orbits (paper Sec. 3.1, Fig. 4): the natural (a0 = 0) family
// labelled by the tip height z0 with a free period, or the sail-displaced family of the SSO
// continued in a0 at a fixed period of two synodic periods with the pitched Sun-tracking law.
// Members are written at evenly spaced values of the label; between them the continuation of
// orbit_continuation.h takes its own steps.
#pragma once

#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/libration_points.h"
#include "sailtraj/lib/outcome.h"
#include "sailtraj/scenarios/orbits/orbit_continuation.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/orbits/periodic_orbit.h"

namespace sailtraj {

struct FamilyOptions {
  CollinearPoint point = CollinearPoint::kL2;  // L1 or L2 (the sail family: L2 only)
  // a0_max > 0: the sail-displaced family from a0 = 0 to a0_max [DU/TU^2]; else the natural
  // family from tip height z0_min to z0_max [DU].
  double a0_max = 0.0;
  double z0_min = 0.02, z0_max = 0.7;  // [DU]
  double alpha_deg = kSsoPitchDeg;     // sail family: pitch (cone) angle [deg]
  double theta_s0 = std::numbers::pi;  // sail family: Sun angle at the tip, 0 or pi [rad]
  int steps = 0;                       // intervals between members; 0 = 10 (sail) or 20 (natural)
  double max_step = 0.0;  // largest continuation step; 0 = 0.01 (sail) / 0.02 (natural)
  double min_step = 0.0;  // smallest step before giving up; 0 = the continuation's default
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

struct FamilyMember {
  double parameter = 0;  // the label: a0 [DU/TU^2] or tip height z0 [DU]
  PeriodicOrbit orbit;
  OrbitAnalysis analysis;  // monodromy, stability indices
  int iterations = 0;      // corrector iterations of the member's last solve
};

// Status kOk when every member was found; kNotConverged when the continuation to a member
// failed, kFailed when a guess or an analysis did; message says what failed, or "ok"; wall_s
// the time of the whole run.
struct FamilyResult : Outcome {
  ContinuationParameter parameter = ContinuationParameter::kA0;
  std::vector<FamilyMember> members;
  int accepted_steps = 0, rejected_steps = 0, total_iterations = 0;
};

// Runs the continuation; `on_member` (may be empty) sees each member as it is found. Numerical
// failure gives !ok() with the members found so far; invalid options throw
// std::invalid_argument naming the field.
FamilyResult ContinueFamily(const FamilyOptions& options,
                            const std::function<void(const FamilyMember&)>& on_member = {});

// A member as an orbit table (sailtraj.orbit.v1), tabulated at `samples` intervals.
OrbitTable FamilyMemberTable(const FamilyMember& member, int samples = 400);

}  // namespace sailtraj
