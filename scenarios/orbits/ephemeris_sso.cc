#include "sailtraj/scenarios/orbits/ephemeris_sso.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/eclipse.h"
#include "sailtraj/lib/third_body_table.h"
#include "sailtraj/lib/validation.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kL = kLengthUnitKm;     // scaling of the positions [km]
constexpr double kV = kVelocityUnitKmS;  // of the velocities [km/s]
constexpr double kTu = kTimeUnitS;       // the integration's time unit [s]

double Wrap(double a) { return std::remainder(a, kTwoPi); }  // (-pi, pi]

double AngleAt(const SunMoonSource& s, double t_s) {
  return TrueSunAngle(s.frame(t_s), s.state(t_s).sun_r_km);
}

// The first t in (t_lo, t_lo + window] where the true Sun angle passes `target` (mod 2 pi)
// upwards: a scan every 6 h (the angle advances 11-15 deg/day), then bisection to 1e-6 s.
double NextSunAngleCrossing(const SunMoonSource& s, double target, double t_lo, double window_s) {
  const double h = 6.0 * 3600.0;
  double a = t_lo, ga = Wrap(AngleAt(s, a) - target);
  if (ga == 0.0) return a;
  for (double b = t_lo + h; b <= t_lo + window_s + h; b += h) {
    const double gb = Wrap(AngleAt(s, b) - target);
    if (ga < 0.0 && gb >= 0.0 && gb - ga < std::numbers::pi) {
      for (int i = 0; i < 80 && b - a > 1e-6; ++i) {
        const double m = 0.5 * (a + b);
        const double gm = Wrap(AngleAt(s, m) - target);
        (gm < 0.0 ? a : b) = m;
      }
      return b;
    }
    a = b;
    ga = gb;
  }
  throw std::runtime_error("the true Sun angle did not reach its target within the window");
}

// The scaled right-hand side s' = f(tau, s): s = [r / L, v / V], tau = t / TU.
struct ArcModel {
  const SunMoonSource* source = nullptr;
  EphemerisModel model;
  Vec3d n_ssf;

  ThirdBodies BodiesAt(double tau) const {
    const SunMoonState b = source->state(tau * kTu);
    return ThirdBodies{b.sun_r_km, b.moon_r_km, b.moon_v_kms};
  }
  template <typename T>
  State<T> Scaled(const ThirdBodies& tb, const State<T>& s) const {
    State<T> x;
    x.template head<3>() = s.template head<3>() * T(kL);
    x.template tail<3>() = s.template tail<3>() * T(kV);
    const Vec3<T> n = n_ssf.cast<T>();
    const State<T> f = EphemerisDynamics<T>(model, tb, x, n, model.a0_kms2 > 0.0);
    State<T> ds;
    ds.template head<3>() = f.template head<3>() * T(kTu / kL);
    ds.template tail<3>() = f.template tail<3>() * T(kTu / kV);
    return ds;
  }
};

struct ArcEnd {
  bool ok = false;
  State6d s = State6d::Zero();
  Eigen::Matrix<double, 6, 6> stm = Eigen::Matrix<double, 6, 6>::Identity();
};

ArcEnd PropagateArc(const ArcModel& m, double tau0, const State6d& s0, double tau1, bool with_stm,
                    const PropagatorOptions& options) {
  ArcEnd out;
  const int n = with_stm ? 42 : 6;
  Eigen::VectorXd y0 = Eigen::VectorXd::Zero(n);
  y0.head<6>() = s0;
  if (with_stm)
    for (int k = 0; k < 6; ++k) y0(6 + 7 * k) = 1.0;  // Phi = I, column-major
  const Rhs rhs = [&m, with_stm](double tau, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
    const ThirdBodies tb = m.BodiesAt(tau);
    const State6d s = y.head<6>();
    dy->resize(y.size());
    dy->head<6>() = m.Scaled<double>(tb, s);
    if (!with_stm) return;
    // d f / d s by complex step (exact to rounding: no subtraction).
    constexpr double h = 1e-30;
    Eigen::Matrix<double, 6, 6> A;
    for (int k = 0; k < 6; ++k) {
      State<std::complex<double>> sc = s.cast<std::complex<double>>();
      sc(k) += std::complex<double>(0.0, h);
      const State<std::complex<double>> f = m.Scaled<std::complex<double>>(tb, sc);
      for (int i = 0; i < 6; ++i) A(i, k) = f(i).imag() / h;
    }
    const Eigen::Map<const Eigen::Matrix<double, 6, 6>> phi(y.data() + 6);
    Eigen::Map<Eigen::Matrix<double, 6, 6>>(dy->data() + 6) = A * phi;
  };
  // Node to node of the source's interpolant (forward arcs only: tau1 > tau0).
  const double node = m.source->node_step_s / kTu;
  Eigen::VectorXd y = y0;
  for (double a = tau0; a < tau1;) {
    double b = tau1;
    if (node > 0.0) b = std::min(tau1, (std::floor(a / node + 1e-9) + 1.0) * node);
    if (b - a < 1e-12) b = std::min(tau1, b + node);  // a on a node to rounding
    const GenericResult r = IntegrateDop853(rhs, a, y, b, {}, options);
    if (r.status != PropagationStatus::kReachedFinalTime || !r.x_final.allFinite()) return out;
    y = r.x_final;
    a = b;
  }
  out.ok = true;
  out.s = y.head<6>();
  if (with_stm) out.stm = Eigen::Map<const Eigen::Matrix<double, 6, 6>>(y.data() + 6);
  return out;
}

// Multiple shooting: X = [s_0 .. s_M], F_j = phi(tau_{j+1}; tau_j, s_j) - s_{j+1}.
class ShootingSystem : public NonlinearSystem {
 public:
  ShootingSystem(const ArcModel& m, std::vector<double> tau, const PropagatorOptions& o)
      : m_(m), tau_(std::move(tau)), options_(o) {
    const int arcs = NumArcs();
    std::vector<Eigen::Triplet<double>> trip;
    for (int j = 0; j < arcs; ++j)
      for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 6; ++c) trip.emplace_back(6 * j + r, 6 * j + c, 1.0);
        trip.emplace_back(6 * j + r, 6 * (j + 1) + r, -1.0);
      }
    pattern_.resize(NumConstraints(), NumVariables());
    pattern_.setFromTriplets(trip.begin(), trip.end());
    pattern_.makeCompressed();
  }
  int NumArcs() const { return static_cast<int>(tau_.size()) - 1; }
  int NumVariables() const override { return 6 * (NumArcs() + 1); }
  int NumConstraints() const override { return 6 * NumArcs(); }
  const SparseMatrixd& JacobianPattern() const override { return pattern_; }
  bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* residual) const override {
    return Evaluate(x, residual, nullptr);
  }
  bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                        SparseMatrixd* jacobian) const override {
    return Evaluate(x, residual, jacobian);
  }

 private:
  bool Evaluate(const Eigen::VectorXd& x, Eigen::VectorXd* residual, SparseMatrixd* jac) const {
    residual->resize(NumConstraints());
    for (int j = 0; j < NumArcs(); ++j) {
      const ArcEnd e =
          PropagateArc(m_, tau_[j], x.segment<6>(6 * j), tau_[j + 1], jac != nullptr, options_);
      if (!e.ok) return false;
      residual->segment<6>(6 * j) = e.s - x.segment<6>(6 * (j + 1));
      if (jac)
        for (int r = 0; r < 6; ++r) {
          for (int c = 0; c < 6; ++c) jac->coeffRef(6 * j + r, 6 * j + c) = e.stm(r, c);
          jac->coeffRef(6 * j + r, 6 * (j + 1) + r) = -1.0;
        }
    }
    return residual->allFinite();
  }

  ArcModel m_;
  std::vector<double> tau_;
  PropagatorOptions options_;
  SparseMatrixd pattern_;
};

// From a solution X of F = 0, the nearest one to X0: Newton on the optimality conditions of
// min ||X - X0||^2 s.t. F = 0, each step the minimum-distance step of the linearisation,
// dX = -(X - X0) + J^T (J J^T)^{-1} (J (X - X0) - F) (J J^T by sparse LDL^T: it is block
// tridiagonal). Returns the iterations, or -1 when it did not settle.
int ProjectToNearest(const ShootingSystem& system, const Eigen::VectorXd& X0, double tolerance,
                     int max_iterations, Eigen::VectorXd* X) {
  SparseMatrixd J = system.JacobianPattern();
  Eigen::VectorXd F;
  for (int it = 0; it < max_iterations; ++it) {
    if (!system.EvaluateJacobian(*X, &F, &J)) return -1;
    const Eigen::VectorXd d = *X - X0;
    const SparseMatrixd JJt = J * J.transpose();
    Eigen::SimplicialLDLT<SparseMatrixd> ldlt(JJt);
    if (ldlt.info() != Eigen::Success) return -1;
    const Eigen::VectorXd dx = -d + J.transpose() * ldlt.solve(J * d - F);
    *X += dx;
    if (dx.cwiseAbs().maxCoeff() <= tolerance) {
      if (!system.EvaluateResidual(*X, &F)) return -1;
      if (F.cwiseAbs().maxCoeff() <= tolerance) return it + 1;
    }
  }
  return -1;
}

State6d ToScaled(const State6d& x) {
  State6d s;
  s << x.head<3>() / kL, x.tail<3>() / kV;
  return s;
}
State6d FromScaled(const State6d& s) {
  State6d x;
  x << s.head<3>() * kL, s.tail<3>() * kV;
  return x;
}

State6d Cr3bpState(const OrbitTable& orbit, double tau, const std::string& what) {
  const OrbitStateResult r = OrbitStateAt(orbit, tau);
  if (!r.ok()) throw std::runtime_error("the CR3BP orbit's state at " + what + ": " + r.message);
  return r.x;
}

void CheckSunLocked(const OrbitTable& orbit) {
  const double p_syn = kTwoPi / orbit.model.omega_s;
  const double n = orbit.period / p_syn;
  if (!(std::isfinite(n) && std::round(n) >= 1.0 && std::abs(n - std::round(n)) <= 1e-6)) {
    std::ostringstream os;
    os.precision(17);
    os << "orbit.period: value " << orbit.period << " TU is not a whole number of synodic periods ("
       << p_syn << " TU): the orbit is not locked to the Sun angle";
    throw std::invalid_argument(os.str());
  }
}

// The sail normal of the sample in the frame of its date against the CR3BP's at the same Sun
// angle, and the Sun's latitude above the Moon's plane.
void SteeringOf(const OrbitTable& orbit, const ArcModel& m, const SunMoonState& b,
                EphemerisSsoSample* q) {
  const ThirdBodies tb{b.sun_r_km, b.moon_r_km, b.moon_v_kms};
  const Vec3d n_gcrs = EphemerisSunSailFrame<double>(tb, Vec3d(q->x.head<3>())) * m.n_ssf;
  Mat3d C;  // the frame's axes (lib/ephemeris_frames.h)
  C.col(0) = b.moon_r_km.normalized();
  C.col(2) = b.moon_r_km.cross(b.moon_v_kms).normalized();
  C.col(1) = C.col(2).cross(C.col(0));
  q->normal_syn = C.transpose() * n_gcrs;
  const Vec3d n_cr3bp = SunSailFrame(orbit.model, q->cr3bp_t) * m.n_ssf;
  q->normal_offset = std::acos(std::clamp(q->normal_syn.dot(n_cr3bp), -1.0, 1.0));
  const Vec3d s = C.transpose() * (b.sun_r_km - orbit.model.mu * b.moon_r_km);
  q->sun_latitude = std::asin(s(2) / s.norm());
}

// Samples of the converged orbit: every step from each patch epoch, the arc's dense output.
void Sample(const OrbitTable& orbit, const ArcModel& m, const std::vector<double>& tau,
            double tau_epoch, int patches, const EphemerisSsoOptions& o, EphemerisSsoResult* r) {
  PropagatorOptions po = o.propagator;
  po.record_steps = true;
  const double h = o.step_hours * 3600.0 / kTu;
  const int arcs = static_cast<int>(tau.size()) - 1;
  const double p_syn = kTwoPi / orbit.model.omega_s;
  for (int j = 0; j <= arcs; ++j) {
    const State6d s0 = ToScaled(r->patches[j]);
    GenericResult g;
    if (j < arcs) {
      const Rhs rhs = [&m](double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
        *dy = m.Scaled<double>(m.BodiesAt(t), State6d(y));
      };
      g = IntegrateDop853(rhs, tau[j], s0, tau[j + 1], {}, po);
      if (g.status != PropagationStatus::kReachedFinalTime)
        throw std::runtime_error("the converged arc " + std::to_string(j) + " did not propagate");
    }
    size_t step = 0;
    for (int k = 0;; ++k) {
      const double t = tau[j] + k * h;
      if (j == arcs ? k > 0 : t >= tau[j + 1] - 1e-9 * h) break;
      State6d s = s0;
      if (k > 0) {
        while (step + 1 < g.dense.size() && g.dense[step].t_end < t) ++step;
        s = g.dense[step].Evaluate(t);
      }
      EphemerisSsoSample q;
      q.t_s = (t - tau_epoch) * kTu;
      q.patch = k == 0 ? j : -1;
      q.x = FromScaled(s);
      EarthMoonFrame f = m.source->frame(t * kTu);
      f.mu = orbit.model.mu;
      const SunMoonState b = m.source->state(t * kTu);
      q.rho = InertialToSynodic<double>(f, q.x);
      const double base = kTwoPi * j / patches;
      q.sun_advance = base + Wrap(TrueSunAngle(f, b.sun_r_km) - orbit.model.theta_s0 - base);
      q.cr3bp_t = std::fmod(q.sun_advance / orbit.model.omega_s, orbit.period);
      if (q.cr3bp_t < 0.0) q.cr3bp_t += orbit.period;
      q.cr3bp = Cr3bpState(orbit, q.cr3bp_t, "a sample");
      q.earth_moon_km = b.moon_r_km.norm();
      q.deviation_km = (q.rho.head<3>() - q.cr3bp.head<3>()).norm() * q.earth_moon_km;
      q.moon_distance_km = (q.x.head<3>() - b.moon_r_km).norm();
      const Vec3d rr = q.x.head<3>();
      q.earth_lit = LitFractionBehind(
          ShadowGeometryOf<double>(rr, b.sun_r_km, Vec3d::Zero(), kEarthRadiusKm));
      q.moon_lit =
          LitFractionBehind(ShadowGeometryOf<double>(rr, b.sun_r_km, b.moon_r_km, kMoonRadiusKm));
      SteeringOf(orbit, m, b, &q);
      r->samples.push_back(q);
    }
  }
  const int periods = static_cast<int>(std::lround(arcs / static_cast<double>(patches)));
  r->per_period.assign(periods, EphemerisSsoPeriodStats());
  std::vector<int> count(periods, 0);
  r->min_moon_distance_km = r->samples.front().moon_distance_km;
  r->max_moon_distance_km = r->min_moon_distance_km;
  for (size_t i = 0; i < r->samples.size(); ++i) {
    const EphemerisSsoSample& q = r->samples[i];
    const int p = std::clamp(static_cast<int>(std::floor(q.sun_advance / kTwoPi)), 0, periods - 1);
    r->per_period[p].max_deviation_km = std::max(r->per_period[p].max_deviation_km, q.deviation_km);
    r->per_period[p].rms_deviation_km += q.deviation_km * q.deviation_km;
    ++count[p];
    r->min_moon_distance_km = std::min(r->min_moon_distance_km, q.moon_distance_km);
    r->max_moon_distance_km = std::max(r->max_moon_distance_km, q.moon_distance_km);
    r->max_normal_offset = std::max(r->max_normal_offset, q.normal_offset);
    r->max_sun_latitude = std::max(r->max_sun_latitude, std::abs(q.sun_latitude));
    if (i + 1 < r->samples.size()) {
      const double dt_h = (r->samples[i + 1].t_s - q.t_s) / 3600.0;
      if (q.earth_lit < 1.0) r->earth_shadow_hours += dt_h;
      if (q.moon_lit < 1.0) r->moon_shadow_hours += dt_h;
    }
  }
  for (int p = 0; p < periods; ++p)
    if (count[p] > 0)
      r->per_period[p].rms_deviation_km = std::sqrt(r->per_period[p].rms_deviation_km / count[p]);
  (void)p_syn;
}

}  // namespace

SunMoonSource ErfaSunMoonSource(const TtJulianDate& start, double span_s,
                                const std::string& field) {
  auto table = std::make_shared<const ThirdBodyTable>(start, span_s, 3600.0, field);
  SunMoonSource s;
  s.node_step_s = table->step_s();
  s.state = [table](double t_s) { return table->StateAt(t_s); };
  s.frame = [start, field](double t_s) {
    return EarthMoonFrameAt(AddDays(start, t_s / kSecondsPerDay), field);
  };
  return s;
}

double TrueSunAngle(const EarthMoonFrame& f, const Vec3d& sun_km) {
  State6d x = State6d::Zero();
  x.head<3>() = sun_km;
  const State6d rho = InertialToSynodic<double>(f, x);
  return std::atan2(-rho(1), rho(0));
}

bool EphemerisSsoOptions::Validate(std::string* message) const {
  std::ostringstream os;
  os.precision(17);
  if (!(periods >= 4 && periods <= 36))
    os << "ephemeris_orbit.periods: value " << periods << " is outside [4, 36]";
  else if (!(patches >= 4 && patches <= 64))
    os << "ephemeris_orbit.patches: value " << patches << " is outside [4, 64]";
  else if (!(std::isfinite(step_hours) && step_hours > 0.0 && step_hours <= 24.0))
    os << "ephemeris_orbit.step_hours: value " << step_hours << " is outside (0, 24] h";
  else if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0))
    os << "ephemeris_orbit.tolerance: value " << tolerance << " is outside (0, 1)";
  else if (!(max_iterations >= 1 && max_iterations <= 1000))
    os << "ephemeris_orbit.max_iterations: value " << max_iterations << " is outside [1, 1000]";
  else if (const std::string p = propagator.Validate(); !p.empty())
    os << "ephemeris_orbit.propagator: " << p;
  return ValidIfEmpty(os.str(), message);
}

EphemerisModel EphemerisSsoModel(const OrbitTable& orbit) {
  EphemerisModel m;
  m.a0_kms2 = orbit.model.a0 * kAccelerationUnitKmS2;
  return m;
}

EphemerisSsoResult BuildEphemerisSso(const OrbitTable& orbit, const EphemerisSsoOptions& options,
                                     const SunMoonSource* source, const EphemerisModel* model) {
  const auto wall0 = std::chrono::steady_clock::now();
  std::string msg;
  if (!options.Validate(&msg)) throw std::invalid_argument(msg);
  ValidateOrbitTable(orbit, "orbit");
  CheckSunLocked(orbit);
  const TtJulianDate start = ParseIsoEpoch(options.epoch, "ephemeris_orbit.epoch");
  const double p_syn_days = kTwoPi / orbit.model.omega_s * kTimeUnitDays;
  const double search_window_s = 31.0 * kSecondsPerDay;  // the longest synodic month is 29.8 d
  // Each synodic period lasts at most 29.8 days (the CR3BP's is p_syn_days); 2 days' margin.
  const double span_s =
      search_window_s +
      (options.periods * std::max(30.0, 1.05 * p_syn_days) + 2.0) * kSecondsPerDay;
  SunMoonSource erfa;
  if (!source) {
    // The frames take the Moon's acceleration by ERFA's velocities 600 s either side.
    if (!EpochInEphemerisRange(AddDays(start, -700.0 / kSecondsPerDay)) ||
        !EpochInEphemerisRange(AddDays(start, (span_s + 700.0) / kSecondsPerDay))) {
      std::ostringstream os;
      os.precision(4);
      os << "ephemeris_orbit.epoch: value \"" << options.epoch
         << "\" needs the ephemeris from 600 s before it to " << span_s / kSecondsPerDay
         << " days after it (the Moon's acceleration, a 31-day search and " << options.periods
         << " synodic periods), which leaves the ephemeris range [" << kEphemerisFirstEpoch << ", "
         << kEphemerisEndEpoch << ") UTC";
      throw std::invalid_argument(os.str());
    }
    erfa = ErfaSunMoonSource(start, span_s, "ephemeris_orbit.epoch");
    source = &erfa;
  }
  EphemerisSsoResult r;
  r.theta_s0 = orbit.model.theta_s0;
  r.cone = orbit.cone;
  r.clock = orbit.clock;
  ArcModel m;
  m.source = source;
  m.model = model ? *model : EphemerisSsoModel(orbit);
  if (!m.model.Validate(&msg)) throw std::invalid_argument(msg);
  m.n_ssf = ConeClockToSsf(orbit.cone, orbit.clock);
  r.a0_kms2 = m.model.a0_kms2;

  // The epoch, then the patch epochs by the true Sun angle (times since `start`).
  const double t_epoch = NextSunAngleCrossing(*source, orbit.model.theta_s0, 0.0, search_window_s);
  r.epoch = AddDays(start, t_epoch / kSecondsPerDay);
  r.epoch_utc = FormatUtcEpoch(r.epoch);
  r.search_days = t_epoch / kSecondsPerDay;
  const int K = options.patches;
  const int M = options.periods * K;
  const double p_syn = kTwoPi / orbit.model.omega_s;
  std::vector<double> t_s{t_epoch};
  for (int j = 1; j <= M; ++j)
    t_s.push_back(options.patches_at_cr3bp_times
                      ? t_epoch + j * p_syn / K * kTu
                      : NextSunAngleCrossing(*source, orbit.model.theta_s0 + kTwoPi * j / K,
                                             t_s.back() + 1.0, 10.0 * kSecondsPerDay));
  std::vector<double> tau(t_s.size());
  Eigen::VectorXd X(6 * (M + 1));
  for (int j = 0; j <= M; ++j) {
    tau[j] = t_s[j] / kTu;
    r.patch_t_s.push_back(t_s[j] - t_epoch);
    r.patch_tau.push_back(std::fmod(j * p_syn / K, orbit.period));
    EarthMoonFrame f = source->frame(t_s[j]);
    f.mu = orbit.model.mu;
    const State6d rho = Cr3bpState(orbit, r.patch_tau.back(), "patch " + std::to_string(j));
    r.initial_patches.push_back(SynodicToInertial<double>(f, rho));
    X.segment<6>(6 * j) = ToScaled(r.initial_patches.back());
  }

  const ShootingSystem system(m, tau, options.propagator);
  Eigen::VectorXd F;
  if (system.EvaluateResidual(X, &F)) r.initial_max_defect = F.cwiseAbs().maxCoeff();
  GaussNewtonOptions gn;
  gn.constraint_tolerance = options.tolerance;
  gn.max_iterations = options.max_iterations;
  r.solve = Solve(system, gn, &X);
  Eigen::VectorXd X0(X.size());
  for (int j = 0; j <= M; ++j) X0.segment<6>(6 * j) = ToScaled(r.initial_patches[j]);
  r.distance_solved = r.distance = (X - X0).norm();
  bool projected = true;
  if (options.nearest_member && r.solve.converged()) {
    r.projection_iterations =
        ProjectToNearest(system, X0, options.tolerance, options.max_iterations, &X);
    projected = r.projection_iterations >= 0;
    r.distance = (X - X0).norm();
  }
  for (int j = 0; j <= M; ++j) {
    r.patches.push_back(FromScaled(X.segment<6>(6 * j)));
    r.max_patch_correction_km =
        std::max(r.max_patch_correction_km,
                 (r.patches[j].head<3>() - r.initial_patches[j].head<3>()).norm());
  }
  if (!r.solve.converged() || !projected) {
    r.status = Status::kNotConverged;
    r.message = !r.solve.converged()
                    ? "the multiple shooting did not converge: " + r.solve.BriefReport()
                    : "the projection to the nearest member did not settle in " +
                          std::to_string(options.max_iterations) + " iterations";
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return r;
  }
  // The defects again, by a fresh propagation of every arc.
  for (int j = 0; j < M; ++j) {
    const ArcEnd e =
        PropagateArc(m, tau[j], ToScaled(r.patches[j]), tau[j + 1], false, options.propagator);
    const State6d d = FromScaled(e.s) - r.patches[j + 1];
    r.max_position_defect_km = std::max(r.max_position_defect_km, d.head<3>().norm());
    r.max_velocity_defect_kms = std::max(r.max_velocity_defect_kms, d.tail<3>().norm());
  }
  Sample(orbit, m, tau, tau[0], K, options, &r);
  r.status = Status::kOk;
  r.message = "ok";
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

void WriteEphemerisSsoCsv(const EphemerisSsoResult& r, std::ostream& out) {
  out << "utc,t_s,patch,x_km,y_km,z_km,vx_km_s,vy_km_s,vz_km_s,syn_x,syn_y,syn_z,syn_vx,syn_vy,"
         "syn_vz,sun_advance_deg,cr3bp_t,cr3bp_x,cr3bp_y,cr3bp_z,deviation_km,earth_moon_km,"
         "moon_distance_km,earth_lit,moon_lit,nx_syn,ny_syn,nz_syn,normal_offset_deg,sun_latitude_"
         "deg\n";
  std::ostringstream row;
  row.precision(17);
  for (const EphemerisSsoSample& q : r.samples) {
    row.str("");
    row << FormatUtcEpoch(AddDays(r.epoch, q.t_s / kSecondsPerDay)) << ',' << q.t_s << ','
        << q.patch;
    for (int i = 0; i < 6; ++i) row << ',' << q.x(i);
    for (int i = 0; i < 6; ++i) row << ',' << q.rho(i);
    row << ',' << q.sun_advance * 180.0 / std::numbers::pi << ',' << q.cr3bp_t;
    for (int i = 0; i < 3; ++i) row << ',' << q.cr3bp(i);
    row << ',' << q.deviation_km << ',' << q.earth_moon_km << ',' << q.moon_distance_km << ','
        << q.earth_lit << ',' << q.moon_lit;
    for (int i = 0; i < 3; ++i) row << ',' << q.normal_syn(i);
    row << ',' << q.normal_offset * 180.0 / std::numbers::pi << ','
        << q.sun_latitude * 180.0 / std::numbers::pi << '\n';
    out << row.str();
  }
}

}  // namespace sailtraj
