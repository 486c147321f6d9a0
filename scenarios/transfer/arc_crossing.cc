#include "sailtraj/scenarios/transfer/arc_crossing.h"

#include <cmath>
#include <utility>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

double OutboundCrossing(const SailTrajectory& tr, double mu, double radius) {
  auto f = [&](const State6d& x) { return EarthDistance<double>(mu, x.head<3>()) - radius; };
  auto rdot = [&](const State6d& x) { return (x(0) + mu) * x(3) + x(1) * x(4) + x(2) * x(5); };
  // A root of g on [a, b] (the arc's order) by bisection; a_positive: g(a) > 0, and g(b) of
  // the other sign.
  auto root = [](const DenseStep& d, const auto& g, double a, double b, bool a_positive) {
    for (int it = 0; it < 100 && std::abs(b - a) > 1e-14; ++it) {
      const double mid = 0.5 * (a + b);
      ((g(d.Evaluate(mid).template head<6>()) > 0) == a_positive ? a : b) = mid;
    }
    return 0.5 * (a + b);
  };
  // Between recorded points (the search before D97, to the bit: the side of a step's start
  // is the recorded state's).
  for (size_t k = 0; k + 1 < tr.t.size(); ++k) {
    const double fa = f(tr.x[k]), fb = f(tr.x[k + 1]);
    if ((fa > 0) == (fb > 0)) continue;
    const double tc = root(tr.dense[k], f, tr.t[k], tr.t[k + 1], fa > 0);
    if (rdot(tr.dense[k].Evaluate(tc).head<6>()) > 0) return tc;
  }
  // The dips (and bumps) inside one step: split at the extremum of r (r.v changes sign).
  for (size_t k = 0; k + 1 < tr.t.size(); ++k) {
    if ((rdot(tr.x[k]) > 0) == (rdot(tr.x[k + 1]) > 0)) continue;
    const DenseStep& d = tr.dense[k];
    const double te = root(d, rdot, tr.t[k], tr.t[k + 1], rdot(tr.x[k]) > 0);
    for (const auto& [a, b] : {std::pair(tr.t[k], te), std::pair(te, tr.t[k + 1])}) {
      const bool fa = f(d.Evaluate(a).head<6>()) > 0;
      if (fa == (f(d.Evaluate(b).head<6>()) > 0)) continue;
      const double tc = root(d, f, a, b, fa);
      if (rdot(d.Evaluate(tc).head<6>()) > 0) return tc;
    }
  }
  return std::nan("");
}

}  // namespace sailtraj
