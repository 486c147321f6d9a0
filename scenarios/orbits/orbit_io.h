// Orbit files: OrbitTable <-> JSON "sailtraj.orbit.v1" (docs/orbit-format.md), and the state
// anywhere on a tabulated orbit, propagated (paper Sec. 3.1 dynamics, Eqs. 2-13, with the
// orbit's fixed SSF steering) from the nearest tabulated state at or before the asked time.
#pragma once

#include <stdexcept>
#include <string>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"

namespace sailtraj {

inline constexpr char kOrbitFormatV1[] = "sailtraj.orbit.v1";
// Fewest states a written or read orbit file may hold (the orbit is so unstable that sparser
// tables would force long propagations in OrbitStateAt).
inline constexpr int kMinOrbitSamples = 200;

// A malformed orbit file or an unwritable OrbitTable. The message names the source (file
// path), the field (for example "x[17]") and the offending value.
class OrbitFormatError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Checks what the file format requires: n >= kMinOrbitSamples, x.size() == t.size(),
// t[0] = 0, t strictly increasing, |t[n-1] - period| <= 1e-9 period, period > 0,
// revolutions >= 1, every number finite. Throws OrbitFormatError naming the field.
void ValidateOrbitTable(const OrbitTable& orbit, const std::string& source = "orbit");

// The JSON text of the orbit (one state per line; doubles in shortest round-trip form, so
// reading it back gives the same bits). Validates first.
std::string OrbitToJson(const OrbitTable& orbit);
// Parses and validates; `source` names the input in error messages.
OrbitTable OrbitFromJson(const std::string& text, const std::string& source = "<string>");

// Files. WriteOrbitFile writes a temporary beside `path` and renames it, so a failed write
// leaves no partial file; I/O failures throw std::runtime_error naming the path.
void WriteOrbitFile(const OrbitTable& orbit, const std::string& path);
OrbitTable ReadOrbitFile(const std::string& path);

// State on the orbit at time t [TU] (any real t; taken modulo the period). The Sun angle at
// the returned state is omega_s (t mod period) + theta_s0, so this is the state of the
// periodic orbit when the period is a whole number of synodic Sun cycles (the SSO) or a0 = 0.
// The result shape of lib/outcome.h with the propagator's own, finer status.
struct OrbitStateResult {
  PropagationStatus status = PropagationStatus::kMaxSteps;  // kReachedFinalTime on success
  std::string message;                                      // why not ok (empty when ok)
  double wall_s = 0.0;                                      // wall time of the call [s]
  double t_mod = 0.0;                                       // t reduced to [0, period) [TU]
  State6d x = State6d::Zero();                              // state at t_mod [DU, DU/TU]
  int propagated_from = -1;  // index of the tabulated state propagated from
  bool ok() const { return status == PropagationStatus::kReachedFinalTime; }
};
OrbitStateResult OrbitStateAt(const OrbitTable& orbit, double t,
                              const PropagatorOptions& options = PropagatorOptions());

}  // namespace sailtraj
