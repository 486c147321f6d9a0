#include "sailtraj/scenarios/dgeo/dgeo_transfer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "sailtraj/lib/displaced_geo.h"
#include "sailtraj/lib/validation.h"
#include "sailtraj/scenarios/dgeo/dgeo_steady.h"

namespace sailtraj {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
constexpr int kStates = 7, kControls = 4, kHybridControls = 7;

// The problem's constants in the units of the header (r_GEO, 1 / omega_GEO).
struct Scales {
  double omega = 0;           // omega_GEO [rad/s]
  double time_days = 0;       // 1 / omega [days]
  double speed_m_s = 0;       // r_GEO omega [m/s]
  double accel_m_s2 = 0;      // r_GEO omega^2 [m/s^2]
  double gmax = 0;            // T_max / m0 [r_GEO omega^2]
  double k = 0;               // mass fraction per unit q: gmax r_GEO omega / c [-]
  double phi_f = 0, v_f = 0;  // the displaced GEO's out-of-plane angle and speed
  // The two ends (r, phi, V_theta; V_r = V_phi = 0) and the options that shape the problem.
  double r0 = 1, phi0 = 0, vt0 = 1, r1 = 1, phi1 = 0, vt1 = 1;
  bool keep_longitude = false;  // theta_f = omega tf (Eq. 4.20)
  double keep_out = 0;          // Delta d / r_GEO (Eq. 4.23)
  double max_tf = 0;            // [1 / omega]
  // Hybrid (beta0 > 0): beta0 mu_sun / AU^2 [r_GEO omega^2] and the Sun line's elevation [rad].
  double sail_gravity = 0, psi = 0;
  bool hybrid() const { return sail_gravity > 0; }
};

Scales ScalesOf(const DgeoTransferOptions& o) {
  Scales s;
  s.omega = GeoAngularVelocity();
  s.time_days = 1.0 / s.omega / kSecondsPerDay;
  s.speed_m_s = kThesisGeoRadiusKm * 1e3 * s.omega;
  s.accel_m_s2 = s.speed_m_s * s.omega;
  s.gmax = o.t_max_n / o.m0_kg / s.accel_m_s2;
  s.k = s.gmax * s.speed_m_s / (o.isp_s * kStandardGravityMS2);
  s.phi_f = std::asin(o.h_km / kThesisGeoRadiusKm);
  s.v_f = std::cos(s.phi_f);
  const double rp = 1.0 - o.h_km / kThesisGeoRadiusKm;  // the parking orbit (Fig. 4.8)
  switch (o.kind) {
    case DgeoTransferKind::kGeoToDgeo:
      s.phi1 = s.phi_f, s.vt1 = s.v_f;
      break;
    case DgeoTransferKind::kNorthToSouth:
      s.phi0 = s.phi_f, s.vt0 = s.v_f, s.phi1 = -s.phi_f, s.vt1 = s.v_f;
      s.keep_longitude = true;
      break;
    case DgeoTransferKind::kParkingToDgeo:
      s.r0 = rp, s.vt0 = std::sqrt(1.0 / rp), s.phi1 = s.phi_f, s.vt1 = s.v_f;
      break;
    case DgeoTransferKind::kDgeoToParking:
      s.phi0 = s.phi_f, s.vt0 = s.v_f, s.r1 = rp, s.vt1 = std::sqrt(1.0 / rp);
      break;
  }
  s.keep_out = o.keep_out_km / kThesisGeoRadiusKm;
  s.max_tf = o.MaxDays() / s.time_days;
  s.sail_gravity = o.beta0 * kSunGravityAt1AuKmS2 * 1e3 / s.accel_m_s2;
  s.psi = o.SunElevationDeg() * kDegToRad;
  return s;
}

// The transcription of Secs. 4.1-4.2 on `fractions`.
OdeCollocationSpec Spec(const Scales& s, const std::vector<double>& fractions, double tf_guess) {
  OdeCollocationSpec sp;
  sp.num_states = kStates;
  sp.num_controls = s.hybrid() ? kHybridControls : kControls;
  sp.node_fractions = fractions;
  sp.t0 = 0.0;
  sp.tf = tf_guess;
  sp.free_tf = true;
  const double k = s.k, g = s.gmax;
  if (!s.hybrid()) {
    sp.SetDynamics([k, g](const auto&, const auto* x, const auto* u, auto* f) {
      using T = std::decay_t<decltype(x[0])>;
      const T m = T(1.0) - k * x[6];  // m / m0
      const T gm = g * u[3] / m;      // T = T_max Gamma d
      const T a[3] = {gm * u[0], gm * u[1], gm * u[2]};
      SphericalTwoBodyRates<T>(x, a, 1.0, f);
      f[6] = u[3];
    });
  } else {  // Eq. 4.5, hybrid: T / m + beta0 (m0 / m) mu_sun / AU^2 (n.r_s)^2 n
    const double sg = s.sail_gravity, psi = s.psi;
    sp.SetDynamics([k, g, sg, psi](const auto&, const auto* x, const auto* u, auto* f) {
      using T = std::decay_t<decltype(x[0])>;
      const T m = T(1.0) - k * x[6];
      const T gm = g * u[3] / m;
      T a[3] = {gm * u[0], gm * u[1], gm * u[2]};
      T rs[3];
      SunSailDirectionSpherical<T>(x[1], x[2], psi, rs);
      AddIdealSailAcceleration<T>(u + 4, rs, sg / m, a);
      SphericalTwoBodyRates<T>(x, a, 1.0, f);
      f[6] = u[3];
    });
  }
  // |d|^2 = 1: d is the thrust direction.
  sp.path_constraints.push_back(
      OdePathConstraint::Of(1, [](const auto&, const auto*, const auto* u, auto* c) {
        c[0] = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] - 1.0;
      }));
  if (s.hybrid()) {  // Eqs. 4.7-4.8: |n|^2 = 1, n.r_s >= 0
    const double psi = s.psi;
    sp.path_constraints.push_back(
        OdePathConstraint::Of(2, [psi](const auto&, const auto* x, const auto* u, auto* c) {
          using T = std::decay_t<decltype(x[0])>;
          T rs[3];
          SunSailDirectionSpherical<T>(x[1], x[2], psi, rs);
          c[0] = u[4] * u[4] + u[5] * u[5] + u[6] * u[6] - 1.0;
          c[1] = u[4] * rs[0] + u[5] * rs[1] + u[6] * rs[2];
        }));
  }
  if (s.keep_out > 0) {  // Eq. 4.23: |r - r_GEO(theta)|^2 - Delta d^2 >= 0
    const double d2 = s.keep_out * s.keep_out;
    sp.path_constraints.push_back(
        OdePathConstraint::Of(1, [d2](const auto&, const auto* x, const auto*, auto* c) {
          using std::cos;
          c[0] = x[0] * x[0] - 2.0 * x[0] * cos(x[2]) + 1.0 - d2;
        }));
  }
  const Scales e = s;
  // theta0 = 0 only without the sail (header): the fixed Sun line breaks the symmetry.
  const int rows = (s.keep_longitude ? 13 : 12) - (s.hybrid() ? 1 : 0);
  sp.boundary_conditions.push_back(OdeBoundaryCondition::Of(
      rows, [e](const auto&, const auto* x0, const auto& tf, const auto* xf, auto* c) {
        c[0] = x0[0] - e.r0;  // Eqs. 4.11, 4.19, 4.24-4.25
        c[1] = x0[2] - e.phi0;
        c[2] = x0[3];
        c[3] = x0[4] - e.vt0;
        c[4] = x0[5];
        c[5] = x0[6];
        c[6] = xf[0] - e.r1;
        c[7] = xf[2] - e.phi1;
        c[8] = xf[3];
        c[9] = xf[4] - e.vt1;
        c[10] = xf[5];
        int row = 11;
        if (!e.hybrid()) c[row++] = x0[1];            // theta0 = 0: see the header
        if (e.keep_longitude) c[row++] = xf[1] - tf;  // Eq. 4.20 (omega = 1)
      }));
  return sp;
}

NlpBounds Bounds(const OdeCollocation& oc, const Scales& s, const DgeoTransferOptions& o,
                 double control_max) {
  NlpBounds b;
  const int nv = oc.NumVariables();
  b.x_lower = Eigen::VectorXd::Constant(nv, -kInf);
  b.x_upper = Eigen::VectorXd::Constant(nv, kInf);
  // Eq. 4.9 on the node states, without the lower bounds of theta and q: theta(0) = 0 and
  // q(0) = 0 are boundary conditions, and a bound active on a variable an equality also fixes
  // makes the two multipliers indeterminate (IPOPT's duals grew without bound, its dual
  // infeasibility stuck at 2e-2 of rounding); theta and q only grow.
  const double v10 = 10e3 / s.speed_m_s;
  const double lo[kStates] = {
      (kEarthRadiusKm + 100) / kThesisGeoRadiusKm, -kInf, -kPi / 2, -v10, -v10, -v10, -kInf};
  const double hi[kStates] = {
      (kEarthRadiusKm + 100000) / kThesisGeoRadiusKm, 4 * kPi, kPi / 2, v10, v10, v10, 1.0 / s.k};
  for (int i = 0; i < oc.NumNodes(); ++i) {
    for (int r = 0; r < kStates; ++r) {
      b.x_lower[oc.StateIndex(i) + r] = lo[r];
      b.x_upper[oc.StateIndex(i) + r] = hi[r];
    }
    b.x_lower[oc.ControlIndex(i) + 3] = 0.0;
    b.x_upper[oc.ControlIndex(i) + 3] = control_max;
    // Hybrid: theta0 is free over one turn, [-pi, pi] (every start phase once; Eq. 4.9's lower
    // bound 0 was active at theta0 = 0, the SEP optimum's phase, D190), the other nodes' theta
    // below 4 pi. n is left unbounded as d is: |n| = 1 bounds it, and a bounded control's turn
    // would count as a switch for the refiner.
    if (s.hybrid() && i == 0) {
      b.x_lower[oc.StateIndex(i) + 1] = -kPi;
      b.x_upper[oc.StateIndex(i) + 1] = kPi;
    }
  }
  b.x_lower[oc.TfIndex()] = 1e-3;
  b.x_upper[oc.TfIndex()] = s.max_tf;
  b.f_lower = Eigen::VectorXd::Zero(oc.NumConstraints());
  b.f_upper = Eigen::VectorXd::Zero(oc.NumConstraints());
  const int keep_out_row = s.hybrid() ? 2 : 1;
  for (int i = 0; i < oc.NumNodes(); ++i) {
    if (s.hybrid()) b.f_upper[oc.PathRow(i, 1) + 1] = kInf;             // n.r_s >= 0
    if (s.keep_out > 0) b.f_upper[oc.PathRow(i, keep_out_row)] = kInf;  // the keep-out row
  }
  return b;
}

// Sec. 4.2.1: a straight line from the start to the end in the frame rotating with GEO, with a
// parabolic speed (the position's fraction sigma = 3 tau^2 - 2 tau^3), and the thrust of Eq. 4.18
// that flies it (m = m0).
Eigen::VectorXd StraightLineGuess(const OdeCollocation& oc, const Scales& s, double tf) {
  const Eigen::Vector3d p0(s.r0 * std::cos(s.phi0), 0, s.r0 * std::sin(s.phi0));
  const Eigen::Vector3d p1(s.r1 * std::cos(s.phi1), 0, s.r1 * std::sin(s.phi1));
  auto rotating = [&](double t, Eigen::Vector3d* p, Eigen::Vector3d* v, Eigen::Vector3d* a) {
    const double tau = t / tf;
    *p = p0 + (p1 - p0) * (3 * tau * tau - 2 * tau * tau * tau);
    *v = (p1 - p0) * (6 * tau - 6 * tau * tau) / tf;
    *a = (p1 - p0) * (6 - 12 * tau) / (tf * tf);
  };
  auto state = [&](double t) {
    Eigen::Vector3d p, v, a;
    rotating(t, &p, &v, &a);
    const double r = p.norm(), phi = std::atan2(p.z(), p.x());
    Eigen::VectorXd x(kStates);
    x << r, t, phi, (p.x() * v.x() + p.z() * v.z()) / r, r * std::cos(phi),
        (p.x() * v.z() - p.z() * v.x()) / r, 0.0;
    return x;
  };
  auto control = [&](double t) {
    Eigen::Vector3d p, v, a;
    rotating(t, &p, &v, &a);
    const double r3 = std::pow(p.norm(), 3);
    // Eq. 4.18 (omega = 1, y_R = 0): the thrust acceleration in the rotating axes.
    const Eigen::Vector3d acc(a.x() + p.x() / r3 - p.x(), 2.0 * v.x(), a.z() + p.z() / r3);
    const double phi = std::atan2(p.z(), p.x());
    const Eigen::Vector3d er(std::cos(phi), 0, std::sin(phi)), et(0, 1, 0),
        ep(-std::sin(phi), 0, std::cos(phi));
    Eigen::VectorXd u(kControls);
    u << acc.dot(er), acc.dot(et), acc.dot(ep), 0.0;
    u[3] = u.head<3>().norm() / s.gmax;
    if (u[3] > 0)
      u.head<3>().normalize();
    else
      u.head<3>() << 1, 0, 0;
    return u;
  };
  return oc.InitialGuess(state, control);
}

std::vector<double> Uniform(int n) {
  std::vector<double> f;
  for (int i = 0; i <= n; ++i) f.push_back(static_cast<double>(i) / n);
  return f;
}

// The sail normal (r, theta, phi components) on the hemisphere n.r_s >= 0 that pushes hardest
// along the unit direction d, max (n.r_s)^2 (n.d): the hybrid's first guess from the SEP
// optimum, by a brute-force search (cone 0..90 deg in 1 deg, clock in 2 deg; a guess only).
Eigen::Vector3d SailNormalAlong(const Eigen::Vector3d& d, const double* rs_local) {
  const Eigen::Vector3d rs(rs_local[0], rs_local[1], rs_local[2]);
  Eigen::Vector3d e1 = rs.unitOrthogonal(), e2 = rs.cross(e1);
  Eigen::Vector3d best = rs;
  double best_value = -kInf;
  for (int i = 0; i <= 90; ++i) {
    const double a = i * kPi / 180;
    for (int j = 0; j < 180; ++j) {
      const double b = j * kPi / 90;
      const Eigen::Vector3d n =
          std::cos(a) * rs + std::sin(a) * (std::cos(b) * e1 + std::sin(b) * e2);
      const double c = n.dot(rs), value = c * c * n.dot(d);
      if (value > best_value) best_value = value, best = n;
    }
  }
  return best;
}

// Minimum propellant with the thrust limit (Eq. 4.1) and D128's direction term (on the sail
// normal too when there is one: it gives a normal the dynamics leave undetermined, as on a
// propellant-free transfer, the same curvature).
OdeProblem PropellantProblem(const Scales& s, const DgeoTransferOptions& o, double tf_guess) {
  OdeProblem problem;
  problem.spec = [s, tf_guess](const std::vector<double>& f) { return Spec(s, f, tf_guess); };
  const double eps = o.direction_regularization;
  if (!s.hybrid()) {
    problem.objective = [eps](const OdeCollocation& oc) {
      return std::make_unique<OdeObjective>(OdeObjective::Of(
          oc, [](const auto&, const auto*, const auto&, const auto* xf) { return xf[6]; },
          [eps](const auto&, const auto*, const auto* u) {
            return eps * (1.0 - u[0] * u[0] - u[1] * u[1] - u[2] * u[2]);
          }));
    };
  } else {
    problem.objective = [eps](const OdeCollocation& oc) {
      return std::make_unique<OdeObjective>(OdeObjective::Of(
          oc, [](const auto&, const auto*, const auto&, const auto* xf) { return xf[6]; },
          [eps](const auto&, const auto*, const auto* u) {
            return eps * (2.0 - u[0] * u[0] - u[1] * u[1] - u[2] * u[2] - u[4] * u[4] -
                          u[5] * u[5] - u[6] * u[6]);
          }));
    };
  }
  problem.bounds = [s, o](const OdeCollocation& oc) { return Bounds(oc, s, o, 1.0); };
  return problem;
}

}  // namespace

std::string ToString(DgeoTransferKind kind) {
  switch (kind) {
    case DgeoTransferKind::kGeoToDgeo:
      return "geo-to-dgeo";
    case DgeoTransferKind::kNorthToSouth:
      return "north-to-south";
    case DgeoTransferKind::kParkingToDgeo:
      return "parking-to-dgeo";
    case DgeoTransferKind::kDgeoToParking:
      return "dgeo-to-parking";
  }
  return "?";
}

bool FromString(std::string_view text, DgeoTransferKind* kind) {
  for (DgeoTransferKind k : {DgeoTransferKind::kGeoToDgeo, DgeoTransferKind::kNorthToSouth,
                             DgeoTransferKind::kParkingToDgeo, DgeoTransferKind::kDgeoToParking})
    if (text == ToString(k)) {
      *kind = k;
      return true;
    }
  return false;
}

double DgeoTransferOptions::SunElevationDeg() const {
  if (!std::isnan(sun_elevation_deg)) return sun_elevation_deg;
  return kind == DgeoTransferKind::kGeoToDgeo ? kThesisObliquityDeg : 0.0;  // Sec. 4.5
}

OdeCollocationSpec DgeoTransferSpec(const DgeoTransferOptions& options,
                                    const std::vector<double>& node_fractions, double tf_guess) {
  return Spec(ScalesOf(options), node_fractions, tf_guess);
}

double PropellantPerThrustTime(const DgeoTransferOptions& options) { return ScalesOf(options).k; }

double DgeoTransferOptions::MaxDays() const {
  if (max_days > 0) return max_days;
  return kind == DgeoTransferKind::kNorthToSouth ? 1.0 : 10.0;  // Eqs. 4.12, 4.21, 4.26
}

bool DgeoTransferOptions::Validate(std::string* message) const {
  std::ostringstream os;
  if (!(h_km > 0 && h_km <= 10000))
    os << "h_km: value " << h_km << " is outside (0, 10000] km";
  else if (!(m0_kg >= 0 && std::isfinite(m0_kg)))
    os << "m0_kg: value " << m0_kg << " must be finite and >= 0 kg (0: the maximum)";
  else if (!(t_max_n > 0 && std::isfinite(t_max_n)))
    os << "t_max_n: value " << t_max_n << " must be finite and > 0 N";
  else if (!(isp_s > 0 && std::isfinite(isp_s)))
    os << "isp_s: value " << isp_s << " must be finite and > 0 s";
  else if (!(max_days >= 0 && max_days <= 100))
    os << "max_days: value " << max_days << " is outside [0, 100] days (0: the thesis's)";
  else if (!(keep_out_km >= 0 && keep_out_km <= h_km))
    os << "keep_out_km: value " << keep_out_km << " is outside [0, h_km = " << h_km
       << "] km (both ends are h from GEO)";
  else if (!(guess_days > 0 && guess_days <= MaxDays()))
    os << "guess_days: value " << guess_days << " is outside (0, max_days = " << MaxDays() << "]";
  else if (!(segments >= 4 && segments <= 2000))
    os << "segments: value " << segments << " is outside [4, 2000]";
  else if (!(beta0 >= 0 && beta0 <= 1))
    os << "beta0: value " << beta0 << " is outside [0, 1]";
  else if (beta0 > 0 && kind == DgeoTransferKind::kNorthToSouth)
    os << "beta0: value " << beta0
       << " is not solved for north-to-south (the thesis's Sec. 4.5 leaves the seasonal "
          "transfer to SEP: it is almost free)";
  else if (!(std::isnan(sun_elevation_deg) ||
             (sun_elevation_deg >= -90 && sun_elevation_deg <= 90)))
    os << "sun_elevation_deg: value " << sun_elevation_deg << " is outside [-90, 90] deg";
  else if (!(beta0_step > 0 && beta0_step <= 1))
    os << "beta0_step: value " << beta0_step << " is outside (0, 1]";
  else if (const std::string why = refine.Validate(); !why.empty())
    os << why;
  return ValidIfEmpty(os.str(), message);
}

DgeoTransferResult DesignDgeoTransfer(const DgeoTransferOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  DgeoTransferResult res;
  res.options = options;
  auto finish = [&](Status status, std::string message) {
    res.status = status;
    res.message = std::move(message);
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  };
  if (std::string why; !options.Validate(&why)) return finish(Status::kInvalidInput, why);
  DgeoTransferOptions& o = res.options;
  if (o.m0_kg == 0) {  // Fig. 3.15b's maximum for beta0 = 0.2 (Sec. 4.2: "conservative")
    DgeoSteadyOptions steady;
    steady.h_km = o.h_km;
    steady.beta0 = 0.2;
    steady.seasonal_switch = true;
    o.m0_kg = MaxInitialMassKg(steady, o.t_max_n);
  }
  const Scales s = ScalesOf(o);
  const double c = o.isp_s * kStandardGravityMS2;
  // The impulsive plane change bounds the SEP's propellant only: a sail's push is free.
  res.impulsive_bound_g = o.kind == DgeoTransferKind::kGeoToDgeo && o.beta0 == 0
                              ? 1e3 * o.m0_kg * (1 - std::exp(-s.speed_m_s * s.phi_f / c))
                              : std::numeric_limits<double>::quiet_NaN();

  // 1. Minimum energy, int |T|^2 dt, without the thrust limit (Sec. 4.2.1), from the straight
  // line.
  const std::vector<double> first = Uniform(o.segments);
  const double tf0 = o.guess_days / s.time_days;
  Scales sep = s;  // pure SEP: the first guesses, and the continuation's start
  sep.sail_gravity = 0;
  const OdeCollocation energy_oc(Spec(sep, first, tf0));
  const OdeObjective energy = OdeObjective::Of(
      energy_oc, nullptr, [](const auto&, const auto*, const auto* u) { return u[3] * u[3]; });
  Eigen::VectorXd X = StraightLineGuess(energy_oc, sep, tf0);
  const NlpBounds energy_bounds = Bounds(energy_oc, sep, o, 50.0);
  const NlpSummary pre = SolveNlp(energy_oc, energy, energy_bounds, o.refine.nlp, &X);
  res.iterations += pre.iterations;
  if (!pre.converged)
    return finish(Status::kNotConverged,
                  "the minimum-energy solve did not converge (" + pre.termination + ")");

  // 2. Minimum propellant with the thrust limit, refined until the optimum re-propagates: pure
  // SEP (a continuation's first step when beta0 > 0).
  const double tf_pre = energy_oc.tf(X);
  OdeProblem problem = PropellantProblem(sep, o, tf_pre);
  OdeRefinementResult r = SolveWithMeshRefinement(
      problem, first,
      [&](const OdeCollocation& oc) {
        // d renormalised (the linear interpolation shortens it).
        return oc.InitialGuess([&](double t) { return energy_oc.StateAt(X, t); },
                               [&](double t) {
                                 Eigen::VectorXd u = energy_oc.ControlAt(X, t);
                                 u.head<3>().normalize();
                                 return u;
                               });
      },
      o.refine);
  res.meshes = r.meshes;
  for (const OdeMeshRecord& m : r.meshes) res.iterations += m.iterations;
  if (!r.ok() && !r.partial) return finish(r.status, r.message);

  // 3. Hybrid: the continuation in beta0 from the SEP optimum (D190), each step from the last
  // one's optimum on its final mesh, refined again.
  if (s.hybrid()) {
    auto record = [&](double beta0, const OdeRefinementResult& step, double seconds) {
      DgeoHybridStep h;
      h.beta0 = beta0;
      h.converged = step.ok();
      h.meshes = static_cast<int>(step.meshes.size());
      for (const OdeMeshRecord& m : step.meshes) h.iterations += m.iterations;
      if (step.collocation) {
        const OdeCollocation& c = *step.collocation;
        h.propellant_g = 1e3 * o.m0_kg * s.k * c.state(step.x, c.NumNodes() - 1)[6];
        h.tf_days = c.tf(step.x) * s.time_days;
        h.segments = c.NumSegments();
        h.second_order_certified = step.nlp.second_order_certified;
        for (double e : SegmentErrors(c, step.x))
          h.max_segment_error = std::max(h.max_segment_error, e);
      }
      h.seconds = seconds;
      res.continuation.push_back(h);
    };
    if (!r.ok())
      return finish(r.status, "the SEP optimum the continuation starts from: " + r.message);
    record(0.0, r, 0.0);
    // The refined meshes start from the moved multipliers too (D160): without them the warm
    // starts of the first hybrid step left its optimum for worse ones (D190).
    OdeRefinementOptions hybrid_refine = o.refine;
    hybrid_refine.carry_multipliers = true;
    const int steps = std::max(1, static_cast<int>(std::ceil(o.beta0 / o.beta0_step - 1e-9)));
    for (int k = 1; k <= steps; ++k) {
      const auto step_start = std::chrono::steady_clock::now();
      const double beta0 = k == steps ? o.beta0 : k * o.beta0_step;
      Scales hs = s;
      hs.sail_gravity = beta0 * kSunGravityAt1AuKmS2 * 1e3 / s.accel_m_s2;
      const std::shared_ptr<const OdeCollocation> prev = r.collocation;
      const Eigen::VectorXd prev_x = r.x;
      const bool from_sep = k == 1;
      OdeProblem hp = PropellantProblem(hs, o, prev->tf(prev_x));
      OdeRefinementResult next = SolveWithMeshRefinement(
          hp, prev->node_fractions(),
          [&](const OdeCollocation& oc) {
            return oc.InitialGuess([&](double t) { return prev->StateAt(prev_x, t); },
                                   [&](double t) {
                                     const Eigen::VectorXd p = prev->ControlAt(prev_x, t);
                                     if (!from_sep) return p;
                                     Eigen::VectorXd u(kHybridControls);
                                     u.head<4>() = p.head<4>();
                                     u.head<3>().normalize();
                                     const Eigen::VectorXd x = prev->StateAt(prev_x, t);
                                     double rs[3];
                                     SunSailDirectionSpherical<double>(x[1], x[2], s.psi, rs);
                                     u.tail<3>() = SailNormalAlong(u.head<3>(), rs);
                                     return u;
                                   });
          },
          hybrid_refine);
      for (const OdeMeshRecord& m : next.meshes) {
        res.iterations += m.iterations;
        res.meshes.push_back(m);
      }
      record(beta0, next,
             std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count());
      if (!next.ok()) {
        std::ostringstream os;
        os << "the hybrid continuation stopped at beta0 = " << beta0 << ": " << next.message;
        return finish(next.status == Status::kOk ? Status::kNotConverged : next.status, os.str());
      }
      r = std::move(next);
    }
  }
  const OdeCollocation& oc = *r.collocation;
  const Eigen::VectorXd& Y = r.x;
  res.node_fractions = oc.node_fractions();
  res.x = Y;

  // The optimum in physical units.
  res.segments = oc.NumSegments();
  res.second_order_certified = r.nlp.second_order_certified;
  res.kkt_error = r.nlp.kkt_error;
  const std::vector<double> t = oc.NodeTimes(Y);
  res.tf_days = t.back() * s.time_days;
  res.theta0_deg = oc.state(Y, 0)[1] * kRadToDeg;
  res.thetaf_deg = oc.state(Y, oc.NumNodes() - 1)[1] * kRadToDeg;
  res.propellant_g = 1e3 * o.m0_kg * s.k * oc.state(Y, oc.NumNodes() - 1)[6];
  for (double e : SegmentErrors(oc, Y)) res.max_segment_error = std::max(res.max_segment_error, e);
  for (int i = 0; i < oc.NumNodes(); ++i) {
    const Eigen::VectorXd x = oc.state(Y, i), u = oc.control(Y, i);
    res.t_days.push_back(t[i] * s.time_days);
    res.dr_km.push_back((x[0] - 1.0) * kThesisGeoRadiusKm);
    res.theta_deg.push_back(x[1] * kRadToDeg);
    res.phi_deg.push_back(x[2] * kRadToDeg);
    res.thrust_r_n.push_back(u[3] * u[0] * o.t_max_n);
    res.thrust_theta_n.push_back(u[3] * u[1] * o.t_max_n);
    res.thrust_phi_n.push_back(u[3] * u[2] * o.t_max_n);
    res.thrust_n.push_back(u[3] * u.head<3>().norm() * o.t_max_n);
    res.mass_kg.push_back(o.m0_kg * (1 - s.k * x[6]));
    if (s.hybrid()) {
      double rs[3];
      SunSailDirectionSpherical<double>(x[1], x[2], s.psi, rs);
      const Eigen::Vector3d n = u.segment<3>(4);
      const double c = n[0] * rs[0] + n[1] * rs[1] + n[2] * rs[2];
      res.sail_r.push_back(n[0]);
      res.sail_theta.push_back(n[1]);
      res.sail_phi.push_back(n[2]);
      res.sail_cone_deg.push_back(std::acos(std::clamp(c, -1.0, 1.0)) * kRadToDeg);
      res.sail_accel_mm_s2.push_back(s.sail_gravity / (1 - s.k * x[6]) * c * c * n.norm() *
                                     s.accel_m_s2 * 1e3);
    }
    res.max_thrust_n = std::max(res.max_thrust_n, res.thrust_n.back());
    if (i > 0) {  // Gamma's crossings of 1/2: the switches of the bang-off-bang thrust
      const double a = oc.control(Y, i - 1)[3] - 0.5, b = u[3] - 0.5;
      if ((a < 0) != (b < 0)) {
        res.switch_days.push_back((t[i - 1] + (t[i] - t[i - 1]) * a / (a - b)) * s.time_days);
        res.switch_segment_days.push_back((t[i] - t[i - 1]) * s.time_days);
      }
    }
  }
  Eigen::VectorXd end;
  if (PropagateTrajectory(oc, Y, &end)) {
    Eigen::VectorXd target = oc.state(Y, oc.NumNodes() - 1);
    target[0] = s.r1, target[2] = s.phi1, target[3] = 0, target[4] = s.vt1, target[5] = 0;
    const auto ce = SphericalToCartesian(end.data()), ct = SphericalToCartesian(target.data());
    res.end_position_error_km = (ce.head<3>() - ct.head<3>()).norm() * kThesisGeoRadiusKm;
    res.end_velocity_error_m_s = (ce.tail<3>() - ct.tail<3>()).norm() * s.speed_m_s;
  } else {
    res.end_position_error_km = res.end_velocity_error_m_s = kInf;
  }
  if (!r.ok()) return finish(r.status, r.message);
  return finish(Status::kOk, r.message);
}

}  // namespace sailtraj
