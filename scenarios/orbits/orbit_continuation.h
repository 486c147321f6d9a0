// Natural-parameter continuation of symmetric periodic orbits (scenarios/periodic_orbit.h):
// in the sail acceleration a0, the Sun rate omega_s, the pitch (cone) angle, or the tip height
// z0 of a free-period natural (a0 = 0) family. The paper's construction of the SSO family
// (Sec. 3.1, Fig. 4) is continuation in a0 at fixed period and fixed steering.
//
// Step control: a failed correction, or one whose shooting nodes moved more than a bound
// (the guard against jumping to another family), is rejected and the step halved; when the
// step falls below the minimum the continuation stops with kStepTooSmall and a message (the
// orbit families' rule of the one step controller, lib/continuation_step.h).
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "sailtraj/scenarios/orbits/periodic_orbit.h"

namespace sailtraj {

enum class ContinuationParameter {
  kA0,         // model.a0 [DU/TU^2], period fixed
  kOmegaSun,   // model.omega_s [rad/TU]; the period follows as (synodic periods) 2 pi / omega_s
  kCone,       // steering cone (pitch) angle [rad]
  kTipHeight,  // tip height z0 [DU] of a free-period natural orbit (a0 = 0)
};
std::string ToString(ContinuationParameter p);
// "a0", "omega-s", "cone", "z0"; false if unknown.
bool FromString(std::string_view text, ContinuationParameter* p);

struct ContinuationOptions {
  double initial_step = 0.01;       // first |step| in the parameter's unit
  double max_step = 0.01;           // |step| <= max_step
  double min_step = 1e-5;           // stop (kStepTooSmall) when |step| would fall below this
  double shrink = 0.5;              // step factor after a failed or rejected step, in (0, 1)
  double grow = 1.5;                // step factor after a step that took <= fast_iterations
  int fast_iterations = 3;          // Gauss-Newton iterations that count as an easy step
  double max_node_change = 0.05;    // reject a step when any shooting-node component changes
                                    // by more than this [DU, DU/TU] (family-jump guard)
  double max_period_change = 0.05;  // free period only: reject when |dT| / T exceeds this
  int max_attempts = 2000;          // accepted + rejected steps before kMaxAttempts
  bool secant_predictor = true;     // predict from the last two members (else the last one)
  // True when valid; else false, and *message (when given) names the field and its value.
  bool Validate(std::string* message) const;
  // The same as a string ("" when valid), for the callers outside these files.
  std::string Validate() const {
    std::string m;
    Validate(&m);
    return m;
  }
};

// One attempted step.
struct ContinuationAttempt {
  double parameter = 0;     // value tried
  double step = 0;          // signed step from the last accepted member
  int iterations = -1;      // Gauss-Newton iterations (-1 when not run)
  double residual = -1;     // final max|F|
  double node_change = -1;  // max change of a shooting-node component from the last member
  bool accepted = false;
  std::string note;  // why it was rejected
};

enum class ContinuationStatus {
  kReachedTarget,
  kStepTooSmall,  // an impossible step: the message says at which parameter value and why
  kStartFailed,   // the start orbit could not be corrected
  kMaxAttempts,
  kInvalidInput,
};
std::string ToString(ContinuationStatus s);

struct ContinuationResult {
  ContinuationStatus status = ContinuationStatus::kInvalidInput;
  std::string message;
  std::vector<PeriodicOrbit> members;  // accepted orbits, members[0] = the corrected start
  std::vector<double> parameters;      // parameter value of each member
  std::vector<int> iterations;         // Gauss-Newton iterations of each member
  std::vector<ContinuationAttempt> attempts;
  int accepted_steps = 0, rejected_steps = 0, total_iterations = 0;
  double wall_s = 0;  // wall time of the whole continuation [s]
  // The shared result shape (lib/outcome.h) with its own finer status.
  bool ok() const { return status == ContinuationStatus::kReachedTarget; }
  std::string BriefReport() const;
};

// Current value of the parameter on an orbit, and an orbit with the parameter set (for
// kOmegaSun the period is rescaled to keep the number of synodic periods; for kTipHeight
// the tip's z0 is set, which the free-period system holds fixed).
double GetParameter(const PeriodicOrbit& orbit, ContinuationParameter p);
void SetParameter(ContinuationParameter p, double value, PeriodicOrbit* orbit);

// Optional progress callback (the library never prints), called after every attempt.
using ContinuationCallback = std::function<void(const ContinuationAttempt&)>;

// Corrects `start`, then steps the parameter to `target` (exactly reached on success).
ContinuationResult ContinueOrbit(const PeriodicOrbit& start, ContinuationParameter parameter,
                                 double target, const ContinuationOptions& options,
                                 const ShootingOptions& shooting,
                                 const ContinuationCallback& callback = nullptr);

}  // namespace sailtraj
