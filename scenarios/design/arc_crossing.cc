#include "sailtraj/scenarios/design/arc_crossing.h"

#include <cmath>
#include <utility>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

double OutboundCrossing(const SailTrajectory& tr, double mu, double radius) {
  auto f = [&](const State6d& x) { return EarthDistance<double>(mu, x.head<3>()) - radius; };
  auto rdot = [&](const State6d& x) { return (x(0) + mu) * x(3) + x(1) * x(4) + x(2) * x(5); };
  // Between recorded points (the search before D97, kept to the bit: its side of a step's
  // start is the recorded state's).
  for (size_t k = 0; k + 1 < tr.t.size(); ++k) {
    const double fa = f(tr.x[k]), fb = f(tr.x[k + 1]);
    if ((fa > 0) == (fb > 0)) continue;
    const DenseStep& d = tr.dense[k];
    double a = tr.t[k], b = tr.t[k + 1];
    const bool a_positive = fa > 0;
    for (int it = 0; it < 100 && std::abs(b - a) > 1e-14; ++it) {
      const double mid = 0.5 * (a + b);
      ((f(d.Evaluate(mid).head<6>()) > 0) == a_positive ? a : b) = mid;
    }
    const double tc = 0.5 * (a + b);
    if (rdot(d.Evaluate(tc).head<6>()) > 0) return tc;
  }
  // A root of g on [a, b] (the arc's order) by bisection, g(a) and g(b) of opposite signs.
  auto root = [](const DenseStep& d, const auto& g, double a, double b) {
    const bool a_positive = g(d.Evaluate(a).template head<6>()) > 0;
    for (int it = 0; it < 100 && std::abs(b - a) > 1e-14; ++it) {
      const double mid = 0.5 * (a + b);
      ((g(d.Evaluate(mid).template head<6>()) > 0) == a_positive ? a : b) = mid;
    }
    return 0.5 * (a + b);
  };
  // The dips (and bumps) inside one step: split at the extremum of r (r.v changes sign).
  for (size_t k = 0; k + 1 < tr.t.size(); ++k) {
    if ((rdot(tr.x[k]) > 0) == (rdot(tr.x[k + 1]) > 0)) continue;
    const DenseStep& d = tr.dense[k];
    const double te = root(d, rdot, tr.t[k], tr.t[k + 1]);
    for (const auto& [a, b] : {std::pair(tr.t[k], te), std::pair(te, tr.t[k + 1])}) {
      if ((f(d.Evaluate(a).head<6>()) > 0) == (f(d.Evaluate(b).head<6>()) > 0)) continue;
      const double tc = root(d, f, a, b);
      if (rdot(d.Evaluate(tc).head<6>()) > 0) return tc;
    }
  }
  return std::nan("");
}

}  // namespace sailtraj
