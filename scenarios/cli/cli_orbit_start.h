// The start state of `propagate` and `elements`: --state x,y,z,vx,vy,vz, or --from-orbit FILE
// --phase F, the state of a periodic orbit file (sailtraj.orbit.v1) at t = F * period on the
// orbit's own clock (OrbitStateAt, scenarios/orbits/orbit_io.h).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sailtraj/lib/sail_model.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"

namespace sailtraj::cli {

struct OrbitStart {
  OrbitTable orbit;
  double phase = 0.0;           // F in [0, 1)
  double t = 0.0;               // F * period [TU], the orbit's clock
  State6d x = State6d::Zero();  // the orbit's state at t [DU, DU/TU]
};

// Exactly one of `state_text` (--state) and `orbit_path` (--from-orbit) must be non-empty,
// else InputError naming both flags; `phase_text` (--phase, default 0 when empty) needs
// --from-orbit and must lie in [0, 1). Returns the orbit start for --from-orbit, nullopt for
// --state (which the caller parses). An unreadable orbit file or a failed propagation to the
// phase is an InputError naming --from-orbit.
std::optional<OrbitStart> ReadOrbitStart(const std::string& state_text,
                                         const std::string& orbit_path,
                                         const std::string& phase_text);

// The state as full-precision text "x,y,z,vx,vy,vz" (for messages and reproducible commands).
std::string StateText(const State6d& x);

}  // namespace sailtraj::cli
