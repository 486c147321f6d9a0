#include "sailtraj/mesh/ephemeris_repropagation.h"

#include <cmath>
#include <limits>
#include <memory>

#include "sailtraj/lib/dop853.h"
#include "sailtraj/lib/steering_law.h"

namespace sailtraj {
namespace {

std::unique_ptr<SteeringLaw> LawOf(const PhaseValues& ph) {
  if (ph.sail_on()) return std::make_unique<TabulatedSteering>(ph.t, ph.u, ph.udot);
  return std::make_unique<SailOffSteering>();
}

// State [x (6), shadow integral] from t0 to t1; nullopt-like: ok = false on failure.
struct Leg {
  bool ok = false;
  double t = 0.0;
  Eigen::VectorXd y;
};
Leg Propagate(const SynodicEphemerisModel& model, const PhaseValues& ph, const SteeringLaw& law,
              double t0, const State6d& x0, double t1, double rtol, bool shadow) {
  const SailModel dummy;  // the tabulated law ignores the CR3BP model
  PropagatorOptions po;
  po.rtol = rtol;
  po.atol = rtol;
  po.record_steps = false;
  const int n = shadow ? 7 : 6;
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(n);
  y0.head<6>() = x0;
  const bool sail = ph.sail_on();
  const GenericResult r = IntegrateDop853(
      [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
        const State6d x = y.head<6>();
        const Vec3d u = sail ? law.NormalSsf(dummy, t, x) : Vec3d(1, 0, 0);
        dy->resize(n);
        dy->head<6>() = SynodicEphemerisDynamics<double>(model, t, x, u, sail);
        if (shadow) (*dy)(6) = 1.0 - SynodicEphemerisLitFraction<double>(model, t, x);
      },
      t0, y0, t1, {}, po);
  Leg leg;
  leg.ok = r.status == PropagationStatus::kReachedFinalTime;
  leg.y = r.x_final;
  leg.t = r.t_final;
  return leg;
}

}  // namespace

SegmentMismatch EphemerisSegmentMismatch(const SynodicEphemerisModel& model,
                                         const std::vector<PhaseValues>& phases, double rtol) {
  SegmentMismatch m;
  m.error.resize(phases.size());
  for (size_t p = 0; p < phases.size(); ++p) {
    const PhaseValues& ph = phases[p];
    const std::unique_ptr<SteeringLaw> law = LawOf(ph);
    const int ns = static_cast<int>(ph.t.size()) - 1;
    m.error[p].assign(ns, std::numeric_limits<double>::infinity());
    for (int i = 0; i < ns; ++i) {
      const Leg leg = Propagate(model, ph, *law, ph.t[i], ph.x[i], ph.t[i + 1], rtol, false);
      if (leg.ok) m.error[p][i] = (State6d(leg.y.head<6>()) - ph.x[i + 1]).cwiseAbs().maxCoeff();
      if (m.worst_phase < 0 || !(m.error[p][i] <= m.max)) {
        m.max = m.error[p][i];
        m.worst_phase = static_cast<int>(p);
        m.worst_segment = i;
      }
    }
  }
  return m;
}

EphemerisOpenLoop PropagateOpenLoop(const SynodicEphemerisModel& model,
                                    const std::vector<PhaseValues>& phases, double rtol) {
  EphemerisOpenLoop out;
  out.final_state.setConstant(std::numeric_limits<double>::quiet_NaN());
  out.final_mismatch = out.final_state;
  if (phases.empty() || phases.front().t.empty()) return out;
  out.t_reached = phases.front().t.front();
  State6d x = phases.front().x.front();
  double shadow = 0.0;
  for (const PhaseValues& ph : phases) {
    const std::unique_ptr<SteeringLaw> law = LawOf(ph);
    // Node by node, so that the control's segments start where the law's table does.
    for (size_t i = 0; i + 1 < ph.t.size(); ++i) {
      const Leg leg = Propagate(model, ph, *law, ph.t[i], x, ph.t[i + 1], rtol, true);
      out.t_reached = leg.t;
      if (!leg.ok) return out;
      x = leg.y.head<6>();
      shadow += leg.y(6);
    }
  }
  out.ok = true;
  out.final_state = x;
  out.final_mismatch = x - phases.back().x.back();
  out.shadow_tu = shadow;
  return out;
}

}  // namespace sailtraj
