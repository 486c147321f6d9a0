#include "sailtraj/lib/hybrid_dynamics.h"

#include <cmath>
#include <sstream>

namespace sailtraj {

std::string HybridModel::Validate() const {
  auto message = [](const char* name, double v, const char* rule) {
    std::ostringstream os;
    os.precision(17);
    os << "HybridModel." << name << " = " << v << " " << rule;
    return os.str();
  };
  if (!(std::isfinite(mu) && mu > 0.0 && mu < 0.5)) return message("mu", mu, "must be in (0, 0.5)");
  if (!(std::isfinite(beta0) && beta0 >= 0.0))
    return message("beta0", beta0, "must be non-negative and finite");
  if (!(std::isfinite(m0) && m0 > 0.0)) return message("m0", m0, "must be positive and finite");
  if (!(std::isfinite(exhaust_velocity) && exhaust_velocity > 0.0))
    return message("exhaust_velocity", exhaust_velocity, "must be positive and finite");
  return optics.Validate();
}

}  // namespace sailtraj
