#include "sailtraj/lib/libration_points.h"

#include <cmath>
#include <stdexcept>

namespace sailtraj {

double CollinearPointX(double mu, CollinearPoint point) {
  // Solve g(x) = x - (1-mu)(x+mu)/|x+mu|^3 - mu(x-1+mu)/|x-1+mu|^3 = 0 on the interval of
  // the requested point, starting from Hill's approximation.
  const double hill = std::cbrt(mu / 3.0);
  double x = 0;
  switch (point) {
    case CollinearPoint::kL1:
      x = 1.0 - mu - hill;
      break;
    case CollinearPoint::kL2:
      x = 1.0 - mu + hill;
      break;
    case CollinearPoint::kL3:
      x = -1.0 - 5.0 * mu / 12.0;
      break;
  }
  for (int it = 0; it < 100; ++it) {
    const double d1 = x + mu, d2 = x - 1.0 + mu;
    const double a1 = std::abs(d1), a2 = std::abs(d2);
    const double g = x - (1.0 - mu) * d1 / (a1 * a1 * a1) - mu * d2 / (a2 * a2 * a2);
    const double dg = 1.0 + 2.0 * (1.0 - mu) / (a1 * a1 * a1) + 2.0 * mu / (a2 * a2 * a2);
    const double step = g / dg;
    x -= step;
    if (std::abs(step) <= 1e-16 * std::abs(x)) return x;
  }
  throw std::runtime_error("CollinearPointX: Newton iteration did not converge");
}

}  // namespace sailtraj
