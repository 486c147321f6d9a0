#include "sailtraj/lib/nonideal_sail.h"

#include <cmath>
#include <sstream>

#include "sailtraj/lib/validation.h"

namespace sailtraj {

bool NonIdealSailOptics::Validate(std::string* message) const {
  const struct {
    const char* name;
    double value;
  } fields[] = {{"sail_reflectivity", sail_reflectivity},
                {"film_reflectivity", film_reflectivity},
                {"film_area_fraction", film_area_fraction}};
  for (const auto& f : fields) {
    if (std::isfinite(f.value) && f.value >= 0.0 && f.value <= 1.0) continue;
    std::ostringstream os;
    os.precision(17);
    os << "NonIdealSailOptics." << f.name << " = " << f.value << " must be in [0, 1]";
    return ValidIfEmpty(os.str(), message);
  }
  return true;
}

SailForceCoefficients ForceCoefficients(const NonIdealSailOptics& o) {
  // Eq. 3.
  const double mix = o.film_area_fraction * (o.film_reflectivity - o.sail_reflectivity);
  return {1.0 + o.sail_reflectivity + mix, 1.0 - o.sail_reflectivity - mix};
}

}  // namespace sailtraj
