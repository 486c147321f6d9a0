// Verification of transfer solutions by re-propagation (see verify.h).
#include "sailtraj/scenarios/transfer/verify.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double WrapPi(double a) {  // to (-pi, pi]
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a;
}

std::string Where(int phase, int segment) {
  std::ostringstream os;
  os << "phase " << phase << " segment " << segment;
  return os.str();
}

// Minimum of g over one dense step: samples, then golden-section search around the best.
template <typename G>
void MinOverStep(const DenseStep& step, const G& g, double* best, double* t_best) {
  constexpr int kSamples = 16;
  const double a = step.t_begin, b = step.t_end;
  double v_best = kInf, t_min = a;
  int k_best = 0;
  for (int k = 0; k <= kSamples; ++k) {
    const double t = a + (b - a) * k / kSamples;
    const double v = g(step.Evaluate(t));
    if (v < v_best) v_best = v, k_best = k, t_min = t;
  }
  if (k_best > 0 && k_best < kSamples) {  // interior minimum: refine in its bracket
    double lo = a + (b - a) * (k_best - 1) / kSamples, hi = a + (b - a) * (k_best + 1) / kSamples;
    const double r = (std::sqrt(5.0) - 1.0) / 2.0;
    double c = hi - r * (hi - lo), d = lo + r * (hi - lo);
    double gc = g(step.Evaluate(c)), gd = g(step.Evaluate(d));
    for (int it = 0; it < 80 && std::abs(hi - lo) > 1e-13; ++it) {
      if (gc < gd) {
        hi = d, d = c, gd = gc, c = hi - r * (hi - lo), gc = g(step.Evaluate(c));
      } else {
        lo = c, c = d, gc = gd, d = lo + r * (hi - lo), gd = g(step.Evaluate(d));
      }
    }
    const double tm = 0.5 * (lo + hi);
    const double vm = g(step.Evaluate(tm));
    if (vm < v_best) v_best = vm, t_min = tm;
  }
  if (v_best < *best) *best = v_best, *t_best = t_min;
}

void Add(VerificationReport* r, std::string name, double value, std::string relation, double bound,
         double tolerance, std::string unit, std::string detail = "", bool angle = false) {
  r->checks.push_back(MakeCheck(std::move(name), value, std::move(relation), bound, tolerance,
                                std::move(unit), std::move(detail), angle));
}

}  // namespace

bool VerifyOptions::Validate(std::string* message) const {
  const std::string why = [&]() -> std::string {
    std::ostringstream os;
    auto positive = [&](const char* name, double v) {
      if (!(v > 0) || !std::isfinite(v)) os << name << ": invalid value " << v << " (must be > 0)";
      return os.str().empty();
    };
    auto nonneg = [&](const char* name, double v) {
      if (!(v >= 0) || !std::isfinite(v))
        os << name << ": invalid value " << v << " (must be >= 0)";
      return os.str().empty();
    };
    if (!positive("rtol", rtol) || !positive("propagation_tolerance", propagation_tolerance) ||
        !nonneg("min_earth_altitude_km", min_earth_altitude_km) ||
        !nonneg("min_moon_altitude_km", min_moon_altitude_km) ||
        !nonneg("altitude_tolerance_km", altitude_tolerance_km) ||
        !positive("max_rotation_rate_deg_per_day", max_rotation_rate_deg_per_day) ||
        !nonneg("rate_tolerance_deg_per_day", rate_tolerance_deg_per_day) ||
        !nonneg("cone_tolerance_deg", cone_tolerance_deg) ||
        !nonneg("unit_norm_tolerance", unit_norm_tolerance) ||
        !nonneg("control_continuity_tolerance", control_continuity_tolerance) ||
        !nonneg("continuity_tolerance", continuity_tolerance) ||
        !nonneg("arrival_state_tolerance", arrival_state_tolerance) ||
        !nonneg("arrival_control_tolerance", arrival_control_tolerance) ||
        !nonneg("departure_altitude_tolerance_km", departure_altitude_tolerance_km) ||
        !nonneg("perigee_tolerance_km", perigee_tolerance_km) ||
        !nonneg("angle_tolerance_deg", angle_tolerance_deg) ||
        !positive("earth_gm_km3_s2", earth_gm_km3_s2))
      return os.str();
    if (!std::isfinite(target_time_offset))
      return "target_time_offset: invalid value " + std::to_string(target_time_offset);
    if (!(geo_altitude_km > 0) || !std::isfinite(geo_altitude_km))
      return "geo_altitude_km: invalid value " + std::to_string(geo_altitude_km);
    if (!(inclination_deg >= 0 && inclination_deg <= 180))
      return "inclination_deg: invalid value " + std::to_string(inclination_deg);
    if (!std::isfinite(argp_deg)) return "argp_deg: invalid value " + std::to_string(argp_deg);
    if (!std::isfinite(perigee_altitude_km))
      return "perigee_altitude_km: invalid value " + std::to_string(perigee_altitude_km);
    return "";
  }();
  if (why.empty()) return true;
  if (message != nullptr) *message = why;
  return false;
}

namespace {

// The report's status and message from its checks and propagation failure.
void SetOutcome(VerificationReport* r) {
  const std::string failed = FailedCheckNames(r->checks);
  const bool ok = r->failure.empty() && !r->checks.empty() && failed.empty();
  r->status = ok ? Status::kOk : Status::kFailed;
  r->message = !r->failure.empty() ? r->failure
               : r->checks.empty() ? "no checks"
               : failed.empty()    ? ""
                                   : "failed: " + failed;
}

}  // namespace

const VerifyCheck* VerificationReport::Find(const std::string& name) const {
  return FindCheck(checks, name);
}

namespace {

// Model consistency with the target orbit (the arrival comparison needs the same Sun).
void AddModelMatch(const SailModel& m, const OrbitTable& target, VerificationReport* r) {
  const double d = std::max({std::abs(m.mu - target.model.mu), std::abs(m.a0 - target.model.a0),
                             std::abs(m.omega_s - target.model.omega_s),
                             std::abs(WrapPi(m.theta_s0 - target.model.theta_s0))});
  Add(r, "model_match", d, "<=", 0.0, 1e-12, "-",
      "max difference of mu, a0, omega_s, theta_s0 between solution and target orbit");
}

// The worst values over the segments' re-propagations and controls, and where they are.
struct SegmentSweep {
  double worst = 0, worst_pos = 0, worst_vel = 0;
  std::string worst_at = "none";
  double min_re = kInf, min_rm = kInf, t_re = 0, t_rm = 0;
  double max_rate = 0, max_cone = 0, max_norm_err = 0, max_cont = 0, max_turn = 0;
  std::string rate_at = "none", cone_at = "none", cont_at = "none";
};

// Segment i of phase p re-propagated from its start node: the node mismatch and the minimum
// Earth and Moon altitudes along the arc; false when the propagation fails.
bool SweepPropagation(const SailModel& m, const SteeringLaw& law, const PhaseValues& ph, int p,
                      int i, const PropagatorOptions& po, SegmentSweep* s, VerificationReport* r) {
  const double mu = m.mu;
  auto earth_alt = [mu](const Eigen::VectorXd& x) {
    return EarthDistance<double>(mu, x.head<3>()) * kLengthUnitKm - kEarthRadiusKm;
  };
  auto moon_alt = [mu](const Eigen::VectorXd& x) {
    return MoonDistance<double>(mu, x.head<3>()) * kLengthUnitKm - kMoonRadiusKm;
  };
  const SailTrajectory tr = PropagateSail(m, law, ph.t[i], ph.x[i], ph.t[i + 1], {}, po);
  if (tr.status != PropagationStatus::kReachedFinalTime) {
    if (r->failure.empty())
      r->failure = Where(p, i) + ": propagation failed: " + tr.StopDescription();
    s->worst = kInf;
    s->worst_at = Where(p, i);
    return false;
  }
  const State6d d = tr.x.back() - ph.x[i + 1];
  const double e = d.cwiseAbs().maxCoeff();
  if (e > s->worst || !std::isfinite(e)) s->worst = e, s->worst_at = Where(p, i);
  s->worst_pos = std::max(s->worst_pos, d.head<3>().norm() * kLengthUnitKm);
  s->worst_vel = std::max(s->worst_vel, d.tail<3>().norm() * kVelocityUnitKmS * 1000.0);
  for (const DenseStep& step : tr.dense) {
    MinOverStep(step, earth_alt, &s->min_re, &s->t_re);
    MinOverStep(step, moon_alt, &s->min_rm, &s->t_rm);
  }
  return true;
}

// The control of sail-on segment i of phase p: rotation and turn rates, cone angle and
// continuity with the next node.
void SweepControl(const PhaseValues& ph, int p, int i, SegmentSweep* s) {
  const double rate = ph.udot[i].norm();
  if (rate > s->max_rate) s->max_rate = rate, s->rate_at = Where(p, i);
  const double dt = ph.t[i + 1] - ph.t[i];
  const Vec3d u_end = ph.u[i] + dt * ph.udot[i];
  // Mean turn rate of the normalised normal over the segment [rad/TU]: the angle it
  // sweeps, which |udot_i| approximates for short segments (paper Sec. 5.3.3).
  const double turn = std::atan2(ph.u[i].cross(u_end).norm(), ph.u[i].dot(u_end)) / dt;
  s->max_turn = std::max(s->max_turn, turn);
  // n_x is linear in t on the segment (Eq. 31 before normalising): its extremes, and so
  // the largest cone angle, are at the segment's ends.
  for (const Vec3d& u : {ph.u[i], u_end}) {
    const double cone = std::acos(std::clamp(u(0) / u.norm(), -1.0, 1.0)) * kRadToDeg;
    if (!(cone <= s->max_cone)) s->max_cone = cone, s->cone_at = Where(p, i);
  }
  if (ph.control == ControlMode::kFree) {
    const double c = (u_end - ph.u[i + 1]).cwiseAbs().maxCoeff();
    if (c > s->max_cont) s->max_cont = c, s->cont_at = Where(p, i);
  }
}

// Re-propagation of every segment from its start node under its own control.
SegmentSweep SweepSegments(const Solution& sol, const VerifyOptions& o, VerificationReport* r) {
  PropagatorOptions po;
  po.rtol = o.rtol;
  po.atol = o.rtol;
  po.record_steps = true;
  SegmentSweep s;
  for (int p = 0; p < static_cast<int>(sol.phases.size()); ++p) {
    const PhaseValues& ph = sol.phases[p];
    const int n = static_cast<int>(ph.t.size());
    std::unique_ptr<SteeringLaw> law;
    if (ph.sail_on())
      law = std::make_unique<TabulatedSteering>(ph.t, ph.u, ph.udot);
    else
      law = std::make_unique<SailOffSteering>();
    for (int i = 0; i + 1 < n; ++i) {
      ++r->segments;
      if (SweepPropagation(sol.model, *law, ph, p, i, po, &s, r) && ph.sail_on())
        SweepControl(ph, p, i, &s);
    }
    if (ph.control == ControlMode::kFree)
      for (const Vec3d& u : ph.u) s.max_norm_err = std::max(s.max_norm_err, std::abs(u.norm() - 1));
  }
  return s;
}

// The sweep's values into the report, and its checks.
void AddSegmentChecks(const SegmentSweep& s, const VerifyOptions& o, VerificationReport* r) {
  r->max_mismatch_du = s.worst;
  r->max_position_mismatch_km = s.worst_pos;
  r->max_velocity_mismatch_m_s = s.worst_vel;
  r->min_earth_altitude_km = s.min_re;
  r->min_moon_altitude_km = s.min_rm;
  r->max_rate_deg_per_day = s.max_rate / DegPerDayToRadPerTu(1.0);
  r->max_cone_deg = s.max_cone;
  Add(r, "propagation_mismatch", s.worst, "<=", o.propagation_tolerance, 0.0, "DU|DU/TU",
      r->failure.empty() ? "worst at " + s.worst_at : r->failure);
  Add(r, "position_mismatch", s.worst_pos, "info", 0, 0, "km");
  Add(r, "velocity_mismatch", s.worst_vel, "info", 0, 0, "m/s");
  std::ostringstream a, b;
  a << "dense arcs, at t = " << s.t_re << " TU";
  b << "dense arcs, at t = " << s.t_rm << " TU";
  Add(r, "min_earth_altitude", s.min_re, ">=", o.min_earth_altitude_km, o.altitude_tolerance_km,
      "km", a.str());
  Add(r, "min_moon_altitude", s.min_rm, ">=", o.min_moon_altitude_km, o.altitude_tolerance_km, "km",
      b.str());
  if (o.rate_limit)
    Add(r, "max_rotation_rate", r->max_rate_deg_per_day, "<=", o.max_rotation_rate_deg_per_day,
        o.rate_tolerance_deg_per_day, "deg/day", "|udot_i| (Eq. 45), worst at " + s.rate_at);
  else
    Add(r, "max_rotation_rate", r->max_rate_deg_per_day, "info", 0, 0, "deg/day",
        "|udot_i| (Eq. 45, not limited), worst at " + s.rate_at);
  Add(r, "max_turn_rate", s.max_turn / DegPerDayToRadPerTu(1.0), "info", 0, 0, "deg/day",
      "angle swept by n over a segment / its duration");
  Add(r, "max_cone_angle", s.max_cone, "<=", 90.0, o.cone_tolerance_deg, "deg",
      "n_x >= 0 (Eq. 38), worst at " + s.cone_at);
  Add(r, "unit_norm", s.max_norm_err, "<=", 0.0, o.unit_norm_tolerance, "-",
      "| |u_i| - 1 | (Eq. 39)");
  Add(r, "control_continuity", s.max_cont, "<=", 0.0, o.control_continuity_tolerance, "-",
      "|u_i + dt udot_i - u_i+1| (Eqs. 40-42), worst at " + s.cont_at);
}

// Phase boundaries: time and state continuous.
void AddPhaseContinuity(const Solution& sol, const VerifyOptions& o, VerificationReport* r) {
  double d = 0;
  std::string at = "single phase";
  for (size_t p = 0; p + 1 < sol.phases.size(); ++p) {
    const PhaseValues &a = sol.phases[p], &b = sol.phases[p + 1];
    const double e = std::max((a.x.back() - b.x.front()).cwiseAbs().maxCoeff(),
                              std::abs(a.t.back() - b.t.front()));
    if (e >= d) d = e, at = "boundary " + std::to_string(p) + "/" + std::to_string(p + 1);
  }
  Add(r, "phase_continuity", d, "<=", 0.0, o.continuity_tolerance, "DU|DU/TU|TU", at);
}

// Arrival on the target orbit (Eq. 46).
void AddArrival(const Solution& sol, const OrbitTable& target, const VerifyOptions& o,
                VerificationReport* r) {
  const PhaseValues& last = sol.phases.back();
  const double tf = last.t.back();
  const OrbitStateResult on = OrbitStateAt(target, tf + o.target_time_offset);
  double es = kInf;
  std::ostringstream det;
  det << "t_f = " << tf << " TU, orbit time " << on.t_mod << " TU (" << on.t_mod / target.period
      << " of the period)";
  if (on.ok())
    es = (last.x.back() - on.x).cwiseAbs().maxCoeff();
  else
    det << "; orbit propagation failed";
  const Vec3d u_target = ConeClockToSsf(target.cone, target.clock);
  const double ec = (last.u.back() - u_target).cwiseAbs().maxCoeff();
  r->arrival_state_error = es;
  r->arrival_control_error = ec;
  Add(r, "arrival_state", es, "<=", 0.0, o.arrival_state_tolerance, "DU|DU/TU", det.str());
  Add(r, "arrival_control", ec, "<=", 0.0, o.arrival_control_tolerance, "-",
      "u_f vs ConeClockToSsf(target cone, clock)");
}

// Departure (Eq. 47, Sec. 7.3): ECI osculating elements of the first node.
void AddDeparture(const Solution& sol, const VerifyOptions& o, VerificationReport* r) {
  const PhaseValues& first = sol.phases.front();
  const double t0 = first.t.front();
  const CartesianKm eci =
      SynodicToEci(sol.model.mu, t0, sol.phi20_deg * kDegToRad, first.x.front());
  r->departure = CartesianToElements(eci, o.earth_gm_km3_s2);
  r->departure_altitude_km = eci.r_km.norm() - kEarthRadiusKm;
  r->perigee_altitude_km = r->departure.PerigeeRadiusKm() - kEarthRadiusKm;
  r->apogee_altitude_km =
      r->departure.e < 1 ? r->departure.ApogeeRadiusKm() - kEarthRadiusKm : kInf;
  Add(r, "departure_altitude", r->departure_altitude_km, "=", o.geo_altitude_km,
      o.departure_altitude_tolerance_km, "km", "|r13| - R_E at the first node");
  if (o.expect_heo) {
    Add(r, "perigee_altitude", r->perigee_altitude_km, "=", o.perigee_altitude_km,
        o.perigee_tolerance_km, "km", "osculating ECI orbit at departure");
    Add(r, "inclination", r->departure.i * kRadToDeg, "=", o.inclination_deg, o.angle_tolerance_deg,
        "deg", "ECI, phi20 = " + std::to_string(sol.phi20_deg) + " deg");
    Add(r, "arg_perigee", r->departure.argp * kRadToDeg, "=", o.argp_deg, o.angle_tolerance_deg,
        "deg", "ECI", /*angle=*/true);
  } else {
    Add(r, "perigee_altitude", r->perigee_altitude_km, "info", 0, 0, "km");
    Add(r, "inclination", r->departure.i * kRadToDeg, "info", 0, 0, "deg");
    Add(r, "arg_perigee", r->departure.argp * kRadToDeg, "info", 0, 0, "deg");
  }
  Add(r, "apogee_altitude", r->apogee_altitude_km, "info", 0, 0, "km");
}

}  // namespace

std::vector<std::vector<double>> SegmentAltitudeMargins(const Solution& sol,
                                                        const VerifyOptions& o) {
  PropagatorOptions po;
  po.rtol = o.rtol;
  po.atol = o.rtol;
  po.record_steps = true;
  std::vector<std::vector<double>> margins(sol.phases.size());
  for (int p = 0; p < static_cast<int>(sol.phases.size()); ++p) {
    const PhaseValues& ph = sol.phases[p];
    const int n = static_cast<int>(ph.t.size());
    std::unique_ptr<SteeringLaw> law;
    if (ph.sail_on())
      law = std::make_unique<TabulatedSteering>(ph.t, ph.u, ph.udot);
    else
      law = std::make_unique<SailOffSteering>();
    for (int i = 0; i + 1 < n; ++i) {
      SegmentSweep s;
      VerificationReport ignored;
      margins[p].push_back(
          SweepPropagation(sol.model, *law, ph, p, i, po, &s, &ignored)
              ? std::min(s.min_re - o.min_earth_altitude_km, s.min_rm - o.min_moon_altitude_km)
              : -kInf);
    }
  }
  return margins;
}

VerificationReport VerifyTransfer(const Solution& sol, const OrbitTable& target,
                                  const VerifyOptions& o) {
  const auto t_start = std::chrono::steady_clock::now();
  if (std::string msg; !o.Validate(&msg)) throw std::invalid_argument("VerifyOptions: " + msg);
  ValidateSolution(sol, "solution");
  VerificationReport r;
  AddModelMatch(sol.model, target, &r);
  AddSegmentChecks(SweepSegments(sol, o, &r), o, &r);
  AddPhaseContinuity(sol, o, &r);
  AddArrival(sol, target, o, &r);
  AddDeparture(sol, o, &r);
  r.transfer_days = TuToDays(sol.phases.back().t.back() - sol.phases.front().t.front());
  Add(&r, "transfer_time", r.transfer_days, "info", 0, 0, "days");
  SetOutcome(&r);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return r;
}

}  // namespace sailtraj
