#include "sailtraj/mesh/segment_bisection.h"

#include <cmath>
#include <limits>
#include <memory>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"

namespace sailtraj {

int SegmentMismatch::CountAbove(double tolerance) const {
  int n = 0;
  for (const std::vector<double>& phase : error)
    for (double e : phase) n += !(e <= tolerance);
  return n;
}

SegmentMismatch PhaseSegmentMismatch(const SailModel& model, const std::vector<PhaseValues>& phases,
                                     double rtol) {
  PropagatorOptions po;
  po.rtol = rtol;
  po.atol = rtol;
  SegmentMismatch m;
  m.error.resize(phases.size());
  for (size_t p = 0; p < phases.size(); ++p) {
    const PhaseValues& ph = phases[p];
    std::unique_ptr<SteeringLaw> law;
    if (ph.sail_on())
      law = std::make_unique<TabulatedSteering>(ph.t, ph.u, ph.udot);
    else
      law = std::make_unique<SailOffSteering>();
    const int ns = static_cast<int>(ph.t.size()) - 1;
    m.error[p].assign(ns, std::numeric_limits<double>::infinity());
    for (int i = 0; i < ns; ++i) {
      const SailTrajectory tr = PropagateSail(model, *law, ph.t[i], ph.x[i], ph.t[i + 1], {}, po);
      if (tr.status == PropagationStatus::kReachedFinalTime)
        m.error[p][i] = (tr.x.back() - ph.x[i + 1]).cwiseAbs().maxCoeff();
      if (m.worst_phase < 0 || !(m.error[p][i] <= m.max)) {
        m.max = m.error[p][i];
        m.worst_phase = static_cast<int>(p);
        m.worst_segment = i;
      }
    }
  }
  return m;
}

std::vector<std::vector<double>> BisectedNodeTimes(const std::vector<PhaseValues>& phases,
                                                   const SegmentMismatch& mismatch,
                                                   double tolerance) {
  std::vector<std::vector<double>> out(phases.size());
  for (size_t p = 0; p < phases.size(); ++p) {
    const std::vector<double>& t = phases[p].t;
    out[p].push_back(t.front());
    for (size_t i = 0; i + 1 < t.size(); ++i) {
      if (!(mismatch.error[p][i] <= tolerance)) out[p].push_back(0.5 * (t[i] + t[i + 1]));
      out[p].push_back(t[i + 1]);
    }
  }
  return out;
}

}  // namespace sailtraj
