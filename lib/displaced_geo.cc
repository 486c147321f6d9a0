#include "sailtraj/lib/displaced_geo.h"

#include <stdexcept>
#include <string>

namespace sailtraj {

double OptimalDisplacedGeoRadiusKm(double h_km, double r_geo_km) {
  if (!(std::abs(h_km) < r_geo_km))
    throw std::invalid_argument("h_km: value " + std::to_string(h_km) +
                                " must be smaller than the GEO radius in magnitude");
  // Eq. 3.1 in units of r_GEO: with x = r / r_GEO and k = r_GEO^3, it reads
  // p(x) = x^6 + x^3 - 3 (h / r_GEO)^2 x - 2 = 0; p(1) = -3 (h/r_GEO)^2 < 0 and p is convex for
  // x > 0, so Newton from x = 2 decreases monotonically onto the one positive root (> 1).
  const double eta2 = (h_km / r_geo_km) * (h_km / r_geo_km);
  double x = 2.0;
  for (int it = 0; it < 100; ++it) {
    const double x2 = x * x, x3 = x2 * x;
    const double p = x3 * x3 + x3 - 3.0 * eta2 * x - 2.0;
    const double dp = 6.0 * x3 * x2 + 3.0 * x2 - 3.0 * eta2;
    const double step = p / dp;
    x -= step;
    if (std::abs(step) < 1e-16) break;
  }
  const double r = x * r_geo_km;
  return std::sqrt(r * r - h_km * h_km);
}

}  // namespace sailtraj
