#include "sailtraj/lib/hybrid_dynamics.h"

#include <cmath>
#include <sstream>

#include "sailtraj/lib/validation.h"

namespace sailtraj {

bool HybridModel::Validate(std::string* message) const {
  auto invalid = [message](const char* name, double v, const char* rule) {
    std::ostringstream os;
    os.precision(17);
    os << "HybridModel." << name << " = " << v << " " << rule;
    return ValidIfEmpty(os.str(), message);
  };
  if (!(std::isfinite(mu) && mu > 0.0 && mu < 0.5)) return invalid("mu", mu, "must be in (0, 0.5)");
  if (!(std::isfinite(beta0) && beta0 >= 0.0))
    return invalid("beta0", beta0, "must be non-negative and finite");
  if (!(std::isfinite(m0) && m0 > 0.0)) return invalid("m0", m0, "must be positive and finite");
  if (!(std::isfinite(exhaust_velocity) && exhaust_velocity > 0.0))
    return invalid("exhaust_velocity", exhaust_velocity, "must be positive and finite");
  return optics.Validate(message);
}

}  // namespace sailtraj
