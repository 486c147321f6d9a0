#include "sailtraj/scenarios/polesitter/pole_sitter_transfer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/hybrid_dynamics.h"
#include "sailtraj/lib/pole_sitter_kinematics.h"
#include "sailtraj/lib/validation.h"

namespace sailtraj {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
constexpr int kStates = 7, kControls = 4;
constexpr double kObliquity = kPoleSitterObliquityDeg * kDegToRad;

// The pole-sitter's position and velocity at t: North (side +1) or South (side -1).
template <typename T>
void PoleSitterState(double d, int side, const T& t, T* out) {
  DistanceSample<T> s;
  s.d = T(side * d);
  const PathPoint<T> p = PoleSitterKinematics<T>(kMuSunEarth, kObliquity, t, s);
  for (int k = 0; k < 3; ++k) out[k] = p.r(k), out[3 + k] = p.v(k);
}

// The problem's constants in the header's units.
struct Scales {
  double d = 0.01;
  double g = 0;  // T_max / m_inj [LU/TU^2]
  double c = 0;  // Isp g0 [LU/TU]
  double w = 0;  // Eq. 7.14's weight
  double eps = 0;
  double keep_out = 0;  // minimum distance from the Earth [LU]
  TimeWindow window{};
  PoleSitterAccelerationIntegral integral{0.01};
};

Scales ScalesOf(const PoleSitterTransferOptions& o) {
  Scales s{o.d_au,
           o.t_max_n / o.m_inj_kg / kSunEarthAccelerationUnitMS2,
           o.isp_s * o.g0_m_s2 / kSunEarthVelocityUnitMS,
           o.weight,
           o.direction_regularization,
           o.min_earth_distance_au,
           WindowOf(o.window),
           PoleSitterAccelerationIntegral(o.d_au)};
  return s;
}

OdeCollocationSpec Spec(const Scales& s, const std::vector<double>& fractions, double t0,
                        double tf) {
  OdeCollocationSpec sp;
  sp.num_states = kStates;
  sp.num_controls = kControls;
  sp.node_fractions = fractions;
  sp.t0 = t0;
  sp.tf = tf;
  sp.free_t0 = sp.free_tf = true;
  const double g = s.g, c = s.c;
  sp.SetDynamics([g, c](const auto&, const auto* x, const auto* u, auto* f) {
    using T = std::decay_t<decltype(x[0])>;
    const Vec3<T> r(x[0], x[1], x[2]);
    Vec3<T> acc = PotentialAcceleration<T>(kMuSunEarth, r);
    const T gm = g * u[3] / x[6];  // T / m = T_max G d / m
    acc(0) += T(2) * x[4] + gm * u[0];
    acc(1) += -T(2) * x[3] + gm * u[1];
    acc(2) += gm * u[2];
    for (int k = 0; k < 3; ++k) f[k] = x[3 + k], f[3 + k] = acc(k);
    f[6] = -(g / c) * u[3];
  });
  sp.path_constraints.push_back(
      OdePathConstraint::Of(1, [](const auto&, const auto*, const auto* u, auto* c) {
        c[0] = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] - 1.0;
      }));
  if (s.keep_out > 0) {  // |r - r_E|^2 - d_min^2 >= 0
    const double k2 = s.keep_out * s.keep_out;
    sp.path_constraints.push_back(
        OdePathConstraint::Of(1, [k2](const auto&, const auto* x, const auto*, auto* c) {
          const auto dx = x[0] - (1.0 - kMuSunEarth);
          c[0] = dx * dx + x[1] * x[1] + x[2] * x[2] - k2;
        }));
  }
  const PoleSitterAccelerationIntegral integral = s.integral;
  const double d = s.d;
  sp.boundary_conditions.push_back(OdeBoundaryCondition::Of(
      13,
      [integral, d, c](const auto& t0, const auto* x0, const auto& tf, const auto* xf, auto* out) {
        using T = std::decay_t<decltype(x0[0])>;
        using std::exp;
        T north[6], south[6];
        PoleSitterState<T>(d, +1, t0, north);
        PoleSitterState<T>(d, -1, tf, south);
        for (int k = 0; k < 6; ++k) out[k] = x0[k] - north[k];      // Eq. 7.8
        out[6] = x0[6] - exp(-integral.Integral(t0) / c);           // m_N(t0)
        for (int k = 0; k < 6; ++k) out[7 + k] = xf[k] - south[k];  // Eq. 7.9
      }));
  return sp;
}

NlpBounds Bounds(const OdeCollocation& oc, const Scales& s, double control_max) {
  NlpBounds b;
  const int nv = oc.NumVariables();
  b.x_lower = Eigen::VectorXd::Constant(nv, -kInf);
  b.x_upper = Eigen::VectorXd::Constant(nv, kInf);
  // Eq. 7.5 on the node states (the mass's upper bound m_inj left out: m(t0) < m_inj is a
  // boundary condition and the mass only falls).
  const double x_e = 1.0 - kMuSunEarth;
  const double lo[kStates] = {x_e - 0.02, -0.02, -0.02, -0.1, -0.1, -0.1, 0.0};
  const double hi[kStates] = {x_e + 0.02, 0.02, 0.02, 0.1, 0.1, 0.1, kInf};
  for (int i = 0; i < oc.NumNodes(); ++i) {
    for (int r = 0; r < kStates; ++r) {
      b.x_lower[oc.StateIndex(i) + r] = lo[r];
      b.x_upper[oc.StateIndex(i) + r] = hi[r];
    }
    b.x_lower[oc.ControlIndex(i) + 3] = 0.0;
    b.x_upper[oc.ControlIndex(i) + 3] = control_max;
  }
  b.x_lower[oc.T0Index()] = s.window.t0_lo;
  b.x_upper[oc.T0Index()] = s.window.t0_hi;
  b.x_lower[oc.TfIndex()] = s.window.tf_lo;
  b.x_upper[oc.TfIndex()] = s.window.tf_hi;
  b.f_lower = Eigen::VectorXd::Zero(oc.NumConstraints());
  b.f_upper = Eigen::VectorXd::Zero(oc.NumConstraints());
  if (s.keep_out > 0)  // the keep-out row is an inequality
    for (int i = 0; i < oc.NumNodes(); ++i) b.f_upper[oc.PathRow(i, 1)] = kInf;
  return b;
}

// Sec. 7.3, Eqs. 7.10-7.13: the cubic Hermite path between North(t0) and South(tf) (parabolic
// velocity), the thrust that flies it and the mass by the rocket equation along it.
Eigen::VectorXd HermiteGuess(const OdeCollocation& oc, const Scales& s, double t0, double tf) {
  double n[6], so[6];
  PoleSitterState<double>(s.d, +1, t0, n);
  PoleSitterState<double>(s.d, -1, tf, so);
  const Eigen::Vector3d r0(n[0], n[1], n[2]), v0(n[3], n[4], n[5]);
  const Eigen::Vector3d rf(so[0], so[1], so[2]), vf(so[3], so[4], so[5]);
  const double T = tf - t0;
  const Eigen::Vector3d a1 = -6.0 / (T * T * T) * (rf - r0 - 0.5 * (v0 + vf) * T);
  auto path = [&](double t, Eigen::Vector3d* r, Eigen::Vector3d* v) {
    const double tau = std::clamp(t - t0, 0.0, T);
    *r = a1 * (tau * tau * tau / 3 - T * tau * tau / 2) + (vf - v0) * tau * tau / (2 * T) +
         v0 * tau + r0;
    *v = a1 * (tau * tau - T * tau) + (vf - v0) * tau / T + v0;
    const Eigen::Vector3d acc = a1 * (2 * tau - T) + (vf - v0) / T;
    return Eigen::Vector3d(RequiredAcceleration<double>(kMuSunEarth, *r, *v, acc));  // Eq. 7.13
  };
  // The mass on a fine grid (trapezoids of |a| / c), then linear in between.
  const int grid = 4000;
  std::vector<double> mass(grid + 1);
  mass[0] = std::exp(-s.integral.Integral(t0) / s.c);
  Eigen::Vector3d r, v;
  double prev = path(t0, &r, &v).norm();
  for (int k = 1; k <= grid; ++k) {
    const double a = path(t0 + T * k / grid, &r, &v).norm();
    mass[k] = mass[k - 1] * std::exp(-0.5 * (a + prev) * (T / grid) / s.c);
    prev = a;
  }
  auto mass_at = [&](double t) {
    const double f = std::clamp((t - t0) / T, 0.0, 1.0) * grid;
    const int k = std::min(static_cast<int>(f), grid - 1);
    return mass[k] + (mass[k + 1] - mass[k]) * (f - k);
  };
  auto state = [&](double t) {
    path(t, &r, &v);
    Eigen::VectorXd x(kStates);
    x << r, v, mass_at(t);
    return x;
  };
  auto control = [&](double t) {
    const Eigen::Vector3d a = path(t, &r, &v);
    Eigen::VectorXd u(kControls);
    const double norm = a.norm();
    u << (norm > 0 ? Eigen::Vector3d(a / norm) : Eigen::Vector3d::UnitZ()), mass_at(t) * norm / s.g;
    return u;
  };
  return oc.InitialGuess(state, control);
}

std::vector<double> Uniform(int n) {
  std::vector<double> f;
  for (int i = 0; i <= n; ++i) f.push_back(static_cast<double>(i) / n);
  return f;
}

}  // namespace

std::string ToString(PoleSitterTransferWindow window) {
  return window == PoleSitterTransferWindow::kShort ? "short" : "long";
}

bool FromString(std::string_view text, PoleSitterTransferWindow* window) {
  if (text == "short")
    *window = PoleSitterTransferWindow::kShort;
  else if (text == "long")
    *window = PoleSitterTransferWindow::kLong;
  else
    return false;
  return true;
}

TimeWindow WindowOf(PoleSitterTransferWindow window) {
  if (window == PoleSitterTransferWindow::kShort) return {kPi, 1.5 * kPi, 1.5 * kPi, 2 * kPi};
  return {1.5 * kPi, 2 * kPi, 3 * kPi, 3.5 * kPi};
}

PoleSitterAccelerationIntegral::PoleSitterAccelerationIntegral(double d_au, int harmonics)
    : d_(d_au), a_(harmonics), b_(harmonics) {
  const int samples = 4 * harmonics + 8;
  std::vector<double> f(samples);
  for (int j = 0; j < samples; ++j) f[j] = Acceleration(2 * kPi * j / samples);
  for (double v : f) mean_ += v / samples;
  for (int k = 1; k <= harmonics; ++k)
    for (int j = 0; j < samples; ++j) {
      const double t = 2 * kPi * j / samples;
      a_[k - 1] += 2.0 / samples * f[j] * std::cos(k * t);
      b_[k - 1] += 2.0 / samples * f[j] * std::sin(k * t);
    }
}

double PoleSitterAccelerationIntegral::Acceleration(double t) const {
  DistanceSample<double> s;
  s.d = d_;
  const PathPoint<double> p = PoleSitterKinematics<double>(kMuSunEarth, kObliquity, t, s);
  return RequiredAcceleration<double>(kMuSunEarth, p.r, p.v, p.a).norm();
}

bool PoleSitterTransferOptions::Validate(std::string* message) const {
  std::ostringstream os;
  const TimeWindow w = WindowOf(window);
  if (!(d_au >= 1e-3 && d_au <= 0.05))
    os << "d_au: value " << d_au << " is outside [0.001, 0.05] AU";
  else if (!(m_inj_kg > 0 && std::isfinite(m_inj_kg)))
    os << "m_inj_kg: value " << m_inj_kg << " must be finite and > 0 kg";
  else if (!(t_max_n > 0 && std::isfinite(t_max_n)))
    os << "t_max_n: value " << t_max_n << " must be finite and > 0 N";
  else if (!(isp_s > 0 && std::isfinite(isp_s)))
    os << "isp_s: value " << isp_s << " must be finite and > 0 s";
  else if (!(g0_m_s2 > 0 && std::isfinite(g0_m_s2)))
    os << "g0_m_s2: value " << g0_m_s2 << " must be finite and > 0 m/s^2";
  else if (!(weight >= 0 && weight <= 100))
    os << "weight: value " << weight << " is outside [0, 100]";
  else if (!(min_earth_distance_au >= 0 && min_earth_distance_au < d_au))
    os << "min_earth_distance_au: value " << min_earth_distance_au
       << " is outside [0, d_au = " << d_au << ") AU";
  else if (!(segments >= 4 && segments <= 2000))
    os << "segments: value " << segments << " is outside [4, 2000]";
  else if (t0_guess >= 0 && !(t0_guess >= w.t0_lo && t0_guess <= w.t0_hi))
    os << "t0_guess: value " << t0_guess << " is outside the " << ToString(window) << " window ["
       << w.t0_lo << ", " << w.t0_hi << "] TU";
  else if (tf_guess >= 0 && !(tf_guess >= w.tf_lo && tf_guess <= w.tf_hi))
    os << "tf_guess: value " << tf_guess << " is outside the " << ToString(window) << " window ["
       << w.tf_lo << ", " << w.tf_hi << "] TU";
  else if (!(direction_regularization >= 0 && direction_regularization < 1))
    os << "direction_regularization: value " << direction_regularization << " is outside [0, 1)";
  else if (const std::string why = refine.Validate(); !why.empty())
    os << why;
  return ValidIfEmpty(os.str(), message);
}

PoleSitterTransferResult DesignPoleSitterTransfer(const PoleSitterTransferOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PoleSitterTransferResult res;
  res.options = options;
  auto finish = [&](Status status, std::string message) {
    res.status = status;
    res.message = std::move(message);
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  };
  if (std::string why; !options.Validate(&why)) return finish(Status::kInvalidInput, why);
  PoleSitterTransferOptions& o = res.options;
  const double day = kSunEarthTimeUnitS / kSecondsPerDay;  // 1 TU [days]
  if (o.window == PoleSitterTransferWindow::kShort) {
    if (o.t0_guess < 0) o.t0_guess = kPi;  // xi = 0: half a year (Sec. 7.3)
    if (o.tf_guess < 0) o.tf_guess = 2 * kPi;
  } else {
    const double tof = 294.0 / day;  // xi = 145 deg: 294 days, x0 = xf (Sec. 7.3)
    if (o.t0_guess < 0) o.t0_guess = (5 * kPi - tof) / 2;
    if (o.tf_guess < 0) o.tf_guess = (5 * kPi + tof) / 2;
  }
  if (!(o.tf_guess > o.t0_guess))
    return finish(Status::kInvalidInput,
                  "tf_guess: value " + std::to_string(o.tf_guess) + " is not after t0_guess");
  const Scales s = ScalesOf(o);
  res.guess_start_mass_kg = o.m_inj_kg * std::exp(-s.integral.Integral(o.t0_guess) / s.c);

  // 1. Minimum energy, int G^2 dt, without the thrust limit, from the Hermite guess.
  const std::vector<double> first = Uniform(o.segments);
  const OdeCollocation energy_oc(Spec(s, first, o.t0_guess, o.tf_guess));
  const OdeObjective energy = OdeObjective::Of(
      energy_oc, nullptr, [](const auto&, const auto*, const auto* u) { return u[3] * u[3]; });
  Eigen::VectorXd X = HermiteGuess(energy_oc, s, o.t0_guess, o.tf_guess);
  const NlpSummary pre = SolveNlp(energy_oc, energy, Bounds(energy_oc, s, 50.0), o.refine.nlp, &X);
  res.iterations += pre.iterations;
  if (!pre.converged)
    return finish(Status::kNotConverged,
                  "the minimum-energy solve did not converge (" + pre.termination + ")");

  // 2. Minimum propellant (Eq. 7.14) with the thrust limit, refined until it re-propagates.
  const double t0_pre = energy_oc.t0(X), tf_pre = energy_oc.tf(X);
  OdeProblem problem;
  problem.spec = [s, t0_pre, tf_pre](const std::vector<double>& f) {
    return Spec(s, f, t0_pre, tf_pre);
  };
  const double w = s.w / (2 * kPi), eps = s.eps;
  const bool all = o.count_pole_sitting;
  problem.objective = [w, eps, all](const OdeCollocation& oc) {
    return std::make_unique<OdeObjective>(OdeObjective::Of(
        oc,
        [w, all](const auto& t0, const auto* x0, const auto& tf, const auto* xf) {
          return (all ? 1.0 - xf[6] : x0[6] - xf[6]) + w * (tf - t0);
        },
        [eps](const auto&, const auto*, const auto* u) {
          return eps * (1.0 - u[0] * u[0] - u[1] * u[1] - u[2] * u[2]);
        }));
  };
  problem.bounds = [s](const OdeCollocation& oc) { return Bounds(oc, s, 1.0); };
  const OdeRefinementResult r = SolveWithMeshRefinement(
      problem, first,
      [&](const OdeCollocation& oc) {
        return oc.InitialGuess([&](double t) { return energy_oc.StateAt(X, t); },
                               [&](double t) {
                                 Eigen::VectorXd u = energy_oc.ControlAt(X, t);
                                 u.head<3>().normalize();
                                 u[3] = std::min(u[3], 1.0);
                                 return u;
                               });
      },
      o.refine, o.on_mesh);
  res.meshes = r.meshes;
  for (const OdeMeshRecord& m : r.meshes) res.iterations += m.iterations;
  if (!r.ok() && !r.partial) return finish(r.status, r.message);
  const OdeCollocation& oc = *r.collocation;
  const Eigen::VectorXd& Y = r.x;

  res.segments = oc.NumSegments();
  res.node_fractions = oc.node_fractions();
  res.x = Y;
  res.second_order_certified = r.nlp.second_order_certified;
  res.kkt_error = r.nlp.kkt_error;
  res.objective = r.nlp.objective;
  res.t = oc.NodeTimes(Y);
  res.t0 = res.t.front();
  res.tf = res.t.back();
  res.t0_days = res.t0 * day;
  res.tf_days = res.tf * day;
  res.transfer_days = (res.tf - res.t0) * day;
  // Per pole and cycle: the symmetric South-to-North transfer follows half a year (short) or
  // a year and a half (long) later, so each pole is observed half the cycle minus a transfer.
  const double half_cycle = o.window == PoleSitterTransferWindow::kShort ? kPi : 3 * kPi;
  res.observation_days = half_cycle * day - res.transfer_days;
  const int last = oc.NumNodes() - 1;
  res.start_mass_kg = o.m_inj_kg * oc.state(Y, 0)[6];
  res.final_mass_kg = o.m_inj_kg * oc.state(Y, last)[6];
  res.propellant_kg = res.start_mass_kg - res.final_mass_kg;
  for (double e : SegmentErrors(oc, Y)) res.max_segment_error = std::max(res.max_segment_error, e);
  res.verified = res.max_segment_error <= o.refine.state_tolerance;
  double north[6], south[6];
  PoleSitterState<double>(s.d, +1, res.t0, north);
  PoleSitterState<double>(s.d, -1, res.tf, south);
  const Eigen::VectorXd x0 = oc.state(Y, 0), xf = oc.state(Y, last);
  for (int k = 0; k < 6; ++k) {
    res.start_error = std::max(res.start_error, std::abs(x0[k] - north[k]));
    res.end_error = std::max(res.end_error, std::abs(xf[k] - south[k]));
  }
  res.start_error =
      std::max(res.start_error, std::abs(x0[6] - std::exp(-s.integral.Integral(res.t0) / s.c)));
  Eigen::VectorXd end;
  if (PropagateTrajectory(oc, Y, &end)) {
    for (int k = 0; k < 6; ++k)
      res.end_propagated_error = std::max(res.end_propagated_error, std::abs(end[k] - south[k]));
  } else {
    res.end_propagated_error = kInf;
  }
  res.min_earth_distance_au = kInf;
  for (int i = 0; i < oc.NumNodes(); ++i) {
    const Eigen::VectorXd x = oc.state(Y, i), u = oc.control(Y, i);
    res.min_earth_distance_au = std::min(
        res.min_earth_distance_au, Eigen::Vector3d(x[0] - (1.0 - kMuSunEarth), x[1], x[2]).norm());
    res.states.emplace_back(x.data(), x.data() + kStates);
    const Eigen::Vector3d thrust = o.t_max_n * u[3] * u.head<3>();
    res.thrust_n.push_back({thrust[0], thrust[1], thrust[2]});
    res.max_thrust_n = std::max(res.max_thrust_n, thrust.norm());
    if (i > 0) {  // G's crossings of 1/2: the switches of the bang-off-bang thrust
      const double a = oc.control(Y, i - 1)[3] - 0.5, b = u[3] - 0.5;
      if ((a < 0) != (b < 0)) {
        res.switch_days.push_back((res.t[i - 1] + (res.t[i] - res.t[i - 1]) * a / (a - b)) * day);
        res.switch_segment_days.push_back((res.t[i] - res.t[i - 1]) * day);
      }
    }
  }
  if (!r.ok()) return finish(r.status, r.message);
  return finish(Status::kOk, r.message);
}

}  // namespace sailtraj
