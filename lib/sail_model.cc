#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

ConeClock SsfToConeClock(const Vec3d& n_ssf) {
  const Vec3d n = n_ssf.normalized();
  const double lateral = std::hypot(n(1), n(2));
  ConeClock cc;
  cc.cone = std::atan2(lateral, n(0));
  cc.clock = lateral == 0.0 ? 0.0 : std::atan2(n(1), n(2));
  return cc;
}

}  // namespace sailtraj
