#include "sailtraj/scenarios/cli/cli_orbit_start.h"

#include <sstream>

#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj::cli {

std::optional<OrbitStart> ReadOrbitStart(const std::string& state_text,
                                         const std::string& orbit_path,
                                         const std::string& phase_text) {
  if (!state_text.empty() && !orbit_path.empty())
    throw InputError("--state, --from-orbit: give one of them, not both (--state '" + state_text +
                     "', --from-orbit '" + orbit_path + "')");
  if (state_text.empty() && orbit_path.empty())
    throw InputError("--state, --from-orbit: give one of them (neither was given)");
  if (orbit_path.empty()) {
    if (!phase_text.empty())
      throw InputError("--phase: '" + phase_text + "' needs --from-orbit (not --state)");
    return std::nullopt;
  }
  OrbitStart s;
  if (!phase_text.empty()) {
    s.phase = FlagField(Field("orbit_start.phase"), phase_text).get<double>();
  }
  s.orbit = ReadOrbitFlag("--from-orbit", orbit_path);
  s.t = s.phase * s.orbit.period;
  PropagatorOptions po;
  po.rtol = po.atol = 1e-13;
  po.record_steps = false;
  const OrbitStateResult r = OrbitStateAt(s.orbit, s.t, po);
  if (!r.ok())
    throw InputError("--from-orbit '" + orbit_path + "': the state at phase " + phase_text +
                     " could not be propagated (" + ToString(r.status) + ")");
  s.x = r.x;
  return s;
}

std::string StateText(const State6d& x) {
  std::ostringstream os;
  os.precision(17);
  for (int i = 0; i < 6; ++i) os << (i ? "," : "") << x(i);
  return os.str();
}

}  // namespace sailtraj::cli
