// The sail CR3BP on DOP853 (lib/dop853.h): the state propagation with stop events and the
// variational equations (STM and d x / d a0 by complex steps).
#include "sailtraj/lib/propagator.h"

#include <cmath>
#include <complex>
#include <sstream>
#include <stdexcept>

namespace sailtraj {

std::string SailTrajectory::StopDescription() const {
  std::ostringstream os;
  os.precision(10);
  const double tf = t.empty() ? 0.0 : t.back();
  os << ToString(status);
  if (status == PropagationStatus::kEvent) os << " (event " << event_index << ")";
  os << " at t = " << tf << " TU (" << TuToDays(tf) << " days) after " << accepted_steps
     << " accepted and " << rejected_steps << " rejected steps";
  return os.str();
}

namespace {

Eigen::VectorXd ToVectorXd(const State6d& x) { return Eigen::VectorXd(x); }

std::vector<EventFunction> MakeStopEvents(double mu, const std::vector<StopEvent>& events) {
  std::vector<EventFunction> out;
  for (const StopEvent& ev : events) {
    EventFunction fn;
    std::ostringstream os;
    if (!std::isfinite(ev.value)) {
      os << "StopEvent: value " << ev.value << " is not finite";
      throw std::invalid_argument(os.str());
    }
    switch (ev.kind) {
      case StopEventKind::kEarthAltitudeBelow: {
        const double limit = KmToDu(kEarthRadiusKm + ev.value);
        os << "earth-altitude-below " << ev.value << " km";
        fn.g = [mu, limit](double, const Eigen::VectorXd& x) {
          return EarthDistance<double>(mu, x.head<3>()) - limit;
        };
        break;
      }
      case StopEventKind::kEarthDistanceAbove: {
        const double limit = ev.value;
        os << "earth-distance-above " << ev.value << " DU";
        fn.g = [mu, limit](double, const Eigen::VectorXd& x) {
          return EarthDistance<double>(mu, x.head<3>()) - limit;
        };
        break;
      }
      case StopEventKind::kMoonAltitudeBelow: {
        const double limit = KmToDu(kMoonRadiusKm + ev.value);
        os << "moon-altitude-below " << ev.value << " km";
        fn.g = [mu, limit](double, const Eigen::VectorXd& x) {
          return MoonDistance<double>(mu, x.head<3>()) - limit;
        };
        break;
      }
    }
    fn.name = os.str();
    out.push_back(std::move(fn));
  }
  return out;
}

}  // namespace

SailTrajectory PropagateSail(const SailModel& model, const SteeringLaw& steering, double t0,
                             const State6d& x0, double tf, const std::vector<StopEvent>& events,
                             const PropagatorOptions& options) {
  const bool sail_on = steering.SailOn();
  Rhs rhs = [&](double t, const Eigen::VectorXd& x, Eigen::VectorXd* dxdt) {
    const State6d s = x;
    const Vec3d n = sail_on ? steering.NormalSsf(model, t, s) : Vec3d::UnitX();
    *dxdt = SailDynamics<double>(model, t, s, n, sail_on);
  };
  const GenericResult g =
      IntegrateDop853(rhs, t0, ToVectorXd(x0), tf, MakeStopEvents(model.mu, events), options);
  SailTrajectory out;
  out.status = g.status;
  out.event_index = g.event_index;
  out.accepted_steps = g.accepted_steps;
  out.rejected_steps = g.rejected_steps;
  out.rhs_evaluations = g.rhs_evaluations;
  out.t = g.t;
  out.dense = g.dense;
  out.x.reserve(g.x.size());
  out.n_syn.reserve(g.x.size());
  for (size_t i = 0; i < g.x.size(); ++i) {
    const State6d s = g.x[i];
    out.x.push_back(s);
    if (sail_on) {
      out.n_syn.push_back(SunSailFrame<double>(model, g.t[i]) *
                          steering.NormalSsf(model, g.t[i], s));
    } else {
      out.n_syn.push_back(Vec3d::Zero());
    }
  }
  return out;
}

StmResult PropagateWithStm(const SailModel& model, const SteeringLaw& steering, double t0,
                           const State6d& x0, double tf, const PropagatorOptions& options) {
  if (!steering.StateIndependent())
    throw std::invalid_argument("PropagateWithStm: steering law '" + steering.Name() +
                                "' depends on the state; the variational equations need a "
                                "state-independent law");
  using Cd = std::complex<double>;
  const bool sail_on = steering.SailOn();
  // Complex-step step: the derivative is Im f(x + i h e_j) / h, exact to rounding for
  // any h this small (no subtraction), see Martins et al. (2003).
  constexpr double kCs = 1e-30;
  Rhs rhs = [&](double t, const Eigen::VectorXd& y, Eigen::VectorXd* dydt) {
    const State6d s = y.head<6>();
    const Vec3d n = sail_on ? steering.NormalSsf(model, t, s) : Vec3d::UnitX();
    const Vec3<Cd> nc = n.cast<Cd>();
    Eigen::Matrix<double, 6, 6> A;
    for (int j = 0; j < 6; ++j) {
      State<Cd> xc = s.cast<Cd>();
      xc(j) += Cd(0.0, kCs);
      const State<Cd> fc = SailDynamics<Cd>(model, Cd(t), xc, nc, sail_on);
      for (int i = 0; i < 6; ++i) A(i, j) = fc(i).imag() / kCs;
    }
    dydt->resize(48);
    dydt->head<6>() = SailDynamics<double>(model, t, s, n, sail_on);
    const Eigen::Map<const Eigen::Matrix<double, 6, 6>> phi(y.data() + 6);
    Eigen::Map<Eigen::Matrix<double, 6, 6>>(dydt->data() + 6) = A * phi;
    // d/dt (dx/da0) = A dx/da0 + df/da0, and df/da0 = [0; n_x^2 n_syn] (Eq. 10).
    Vec3d dfda0 = Vec3d::Zero();
    if (sail_on) dfda0 = (n(0) * n(0)) * (SunSailFrame<double>(model, t) * n);
    dydt->segment<6>(42) = A * y.segment<6>(42);
    dydt->segment<3>(45) += dfda0;
  };
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(48);
  y0.head<6>() = x0;
  Eigen::Map<Eigen::Matrix<double, 6, 6>>(y0.data() + 6).setIdentity();
  PropagatorOptions o = options;
  o.record_steps = false;
  const GenericResult g = IntegrateDop853(rhs, t0, y0, tf, {}, o);
  StmResult out;
  out.status = g.status;
  out.x_final = g.x_final.head<6>();
  out.stm = Eigen::Map<const Eigen::Matrix<double, 6, 6>>(g.x_final.data() + 6);
  out.dx_da0 = g.x_final.segment<6>(42);
  out.t_final = g.t_final;
  out.accepted_steps = g.accepted_steps;
  out.rejected_steps = g.rejected_steps;
  return out;
}

}  // namespace sailtraj
