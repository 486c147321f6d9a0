#include "sailtraj/scenarios/polesitter/pole_sitter_optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "sailtraj/lib/dop853.h"
#include "sailtraj/lib/pole_sitter_kinematics.h"
#include "sailtraj/mesh/ode_multipliers.h"
#include "sailtraj/scenarios/polesitter/distance_shapes.h"
#include "sailtraj/scenarios/polesitter/inverse_method.h"

namespace sailtraj {
namespace {

constexpr double kYear = 2.0 * std::numbers::pi;
// States: x (7) and z = [T(0), s(0)] (4, constant), which carries the node-0 thrust to tf.
constexpr int kStates = 11, kControls = 7, kCarried = 4;
const double kObliquity = kPoleSitterObliquityDeg * kDegToRad;

// The unit vectors a_1 = p' / |p'| = [-sin t, -cos t, 0] and a_2 = p x a_1 =
// [cos(e) cos t, -cos(e) sin t, -sin(e)] orthogonal to the polar axis p(t) of Eq. 13.
template <typename T>
void AxisFrame(const T& t, Vec3<T>* p, Vec3<T>* a1, Vec3<T>* a2) {
  const double se = std::sin(kObliquity), ce = std::cos(kObliquity);
  const T c = internal::Cos(t), s = internal::Sin(t);
  *p = Vec3<T>(se * c, -se * s, T(ce));
  *a1 = Vec3<T>(-s, -c, T(0));
  *a2 = Vec3<T>(ce * c, -ce * s, T(-se));
}

// The SEP force of the raw controls u = [n, q, s]: s q / |q| (D85).
template <typename T>
Vec3<T> ThrustOf(const T* u) {
  const T qn = internal::Sqrt(u[3] * u[3] + u[4] * u[4] + u[5] * u[5]);
  return Vec3<T>(u[6] * u[3] / qn, u[6] * u[4] / qn, u[6] * u[5] / qn);
}

// f(x, u) of the transcription: HybridDynamics with n / |n|, the force ThrustOf and the mass
// flow -s / v_e (or -|T| / v_e with norm_mass_flow).
template <typename T>
HybridState<T> TranscribedDynamics(const HybridModel& model, const T* x, const T* u,
                                   bool norm_mass_flow = false) {
  HybridState<T> xs;
  for (int i = 0; i < 7; ++i) xs(i) = x[i];
  const T nn = internal::Sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  const Vec3<T> thrust = ThrustOf(u);
  HybridControl<T> us;
  us << u[0] / nn, u[1] / nn, u[2] / nn, thrust(0), thrust(1), thrust(2);
  HybridState<T> f = HybridDynamics<T>(model, xs, us);
  if (!norm_mass_flow) f(6) = -u[6] / T(model.exhaust_velocity);
  return f;
}

double LinearInterp(const std::vector<double>& t, const std::vector<double>& y, double at) {
  if (at <= t.front()) return y.front();
  if (at >= t.back()) return y.back();
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  const size_t i = static_cast<size_t>(it - t.begin()) - 1;
  const double w = (at - t[i]) / (t[i + 1] - t[i]);
  return (1 - w) * y[i] + w * y[i + 1];
}

OdeCollocationSpec BuildSpec(const HybridModel& model, int segments) {
  OdeCollocationSpec s;
  s.num_states = kStates;
  s.num_controls = kControls;
  s.num_segments = segments;
  s.t0 = 0.0;
  s.tf = kYear;
  // Every function generic in the scalar: complex step for the Jacobian, hyper-dual numbers for
  // the exact Hessian (D122).
  s.SetDynamics([model](const auto&, const auto* x, const auto* u, auto* f) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(x)>>;
    const HybridState<T> fx = TranscribedDynamics<T>(model, x, u);
    for (int i = 0; i < 7; ++i) f[i] = fx(i);
    for (int i = 7; i < kStates; ++i) f[i] = 0.0;
  });
  // 0: |n|^2 - 1, 1: |q|^2 - 1, 2: the axis (2 rows), 3: d.
  s.path_constraints.push_back(
      OdePathConstraint::Of(1, [](const auto&, const auto*, const auto* u, auto* c) {
        c[0] = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] - 1.0;
      }));
  s.path_constraints.push_back(
      OdePathConstraint::Of(1, [](const auto&, const auto*, const auto* u, auto* c) {
        c[0] = u[3] * u[3] + u[4] * u[4] + u[5] * u[5] - 1.0;
      }));
  const double mu = model.mu;
  s.path_constraints.push_back(
      OdePathConstraint::Of(2, [mu](const auto& t, const auto* x, const auto*, auto* c) {
        using T = std::remove_cv_t<std::remove_reference_t<decltype(t)>>;
        Vec3<T> p, a1, a2;
        AxisFrame<T>(t, &p, &a1, &a2);
        const Vec3<T> r2(x[0] - (1.0 - mu), x[1], x[2]);
        c[0] = internal::Dot3<T>(r2, a1);
        c[1] = internal::Dot3<T>(r2, a2);
      }));
  s.path_constraints.push_back(
      OdePathConstraint::Of(1, [mu](const auto& t, const auto* x, const auto*, auto* c) {
        using T = std::remove_cv_t<std::remove_reference_t<decltype(t)>>;
        Vec3<T> p, a1, a2;
        AxisFrame<T>(t, &p, &a1, &a2);
        const Vec3<T> r2(x[0] - (1.0 - mu), x[1], x[2]);
        c[0] = internal::Dot3<T>(r2, p);
      }));
  // 4: z - [T, s], bounded to 0 at t0 and tf only: the thrust is periodic (D81).
  s.path_constraints.push_back(
      OdePathConstraint::Of(kCarried, [](const auto&, const auto* x, const auto* u, auto* c) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(x)>>;
        const Vec3<T> thrust = ThrustOf(u);
        for (int k = 0; k < 3; ++k) c[k] = x[7 + k] - thrust(k);
        c[3] = x[10] - u[6];
      }));
  // m(0) = 1; d(tf) = d(0) (p(tf) = p(0)); v(tf) = v(0).
  s.boundary_conditions.push_back(OdeBoundaryCondition::Of(
      5, [mu](const auto&, const auto* x0, const auto&, const auto* xf, auto* c) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(x0)>>;
        Vec3<T> p, a1, a2;
        AxisFrame<T>(T(0.0), &p, &a1, &a2);
        const Vec3<T> dr(xf[0] - x0[0], xf[1] - x0[1], xf[2] - x0[2]);
        c[0] = x0[6] - 1.0;
        c[1] = internal::Dot3<T>(dr, p);
        c[2] = xf[3] - x0[3];
        c[3] = xf[4] - x0[4];
        c[4] = xf[5] - x0[5];
      }));
  return s;
}

}  // namespace

std::string PoleSitterOptions::Validate() const {
  std::ostringstream os;
  if (!(beta0 >= 0.0))
    os << "beta0 " << beta0 << " must be >= 0";
  else if (!(d_max >= 0.0))
    os << "d_max " << d_max << " must be >= 0 (0 = none)";
  else if (!(d_min > 0.0) || (d_max > 0.0 && d_min >= d_max))
    os << "d_min " << d_min << " must be > 0 and < d_max";
  else if (!(isp_s > 0.0))
    os << "isp_s " << isp_s << " must be > 0";
  else if (!(m0_kg > 0.0))
    os << "m0_kg " << m0_kg << " must be > 0";
  else if (segments < 2)
    os << "segments " << segments << " must be >= 2";
  else if (max_iterations < 1)
    os << "max_iterations " << max_iterations << " must be >= 1";
  else if (inverse_steps < 10)
    os << "inverse_steps " << inverse_steps << " must be >= 10";
  else if (guess_d0 < 0.0 || guess_d1 < 0.0)
    os << "guess_d0/guess_d1 must be >= 0";
  else if (!(slack_epsilon >= 0.0))
    os << "slack_epsilon " << slack_epsilon << " must be >= 0";
  return os.str();
}

std::string PoleSitterResult::ToString() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "N=%zu %s: %s, %d it, %.1f s, KKT %.1e%s, viol %.1e | m_f %.3f kg (guess %.3f), "
                "d %.6f..%.6f AU, prop %.4f, T_max %.1f mN",
                t.empty() ? size_t{0} : t.size() - 1, summary.converged ? "converged" : "FAILED",
                summary.termination.c_str(), summary.iterations, seconds, summary.kkt_error,
                summary.second_order_certified ? " (second-order certified)" : "",
                summary.constraint_violation, final_mass_kg, guess_final_mass_kg, min_d, max_d,
                propellant_fraction, peak_thrust_mN);
  return buf;
}

HybridModel PoleSitterModel(const PoleSitterOptions& options) {
  HybridModel model;
  model.beta0 = options.beta0;
  model.exhaust_velocity = ExhaustVelocityLuTu(options.isp_s);
  return model;
}

std::shared_ptr<const OdeCollocation> PoleSitterTranscription(const PoleSitterOptions& options) {
  return std::make_shared<OdeCollocation>(BuildSpec(PoleSitterModel(options), options.segments));
}

void DescribePoleSitter(const PoleSitterOptions& options, PoleSitterResult* result_ptr) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  PoleSitterResult& result = *result_ptr;
  const OdeCollocation* oc = result.collocation.get();
  const Eigen::VectorXd& X = result.decision;
  const HybridModel& model = result.model;
  result.t.clear();
  result.x.clear();
  result.u.clear();
  result.s.clear();
  result.peak_thrust_mN = 0.0;
  result.t = oc->NodeTimes(X);
  result.min_d = kInf;
  result.max_d = -kInf;
  for (int i = 0; i < oc->NumNodes(); ++i) {
    const Eigen::VectorXd x = oc->state(X, i), u = oc->control(X, i);
    result.x.push_back(x.head<7>());
    HybridControl6d physical;
    physical << u.head<3>(), ThrustOf(u.data());
    result.u.push_back(physical);
    result.s.push_back(u(6));
    Vec3d p, a1, a2;
    AxisFrame<double>(result.t[i], &p, &a1, &a2);
    const double d = (x.head<3>() - Vec3d(1.0 - model.mu, 0, 0)).dot(p);
    result.min_d = std::min(result.min_d, d);
    result.max_d = std::max(result.max_d, d);
    result.peak_thrust_mN = std::max(
        result.peak_thrust_mN, 1e3 * ThrustUnitNewtons(options.m0_kg) * physical.tail<3>().norm());
  }
  result.final_mass_kg = result.x.back()(6) * options.m0_kg;
  result.propellant_fraction = 1.0 - result.x.back()(6) / result.x.front()(6);
}

PoleSitterResult OptimizePoleSitter(const PoleSitterOptions& options,
                                    std::function<bool(const NlpIterate&)> progress) {
  if (const std::string e = options.Validate(); !e.empty())
    throw std::invalid_argument("PoleSitterOptions: " + e);
  PoleSitterResult result;
  result.model = PoleSitterModel(options);
  const HybridModel& model = result.model;
  auto oc = PoleSitterTranscription(options);
  result.collocation = oc;

  // The guess.
  Eigen::VectorXd X;
  if (options.warm_start) {
    const PoleSitterResult& w = *options.warm_start;
    X = oc->InitialGuess([&](double t) { return w.collocation->StateAt(w.decision, t); },
                         [&](double t) { return w.collocation->ControlAt(w.decision, t); });
    result.guess_final_mass_kg = w.final_mass_kg;
  } else {
    DistanceLaw law;
    const double cap = options.d_max > 0.0 ? options.d_max : 1.0;
    if (options.guess == PoleSitterGuessShape::kFlat) {
      law = FlatShape{options.guess_d0 > 0 ? options.guess_d0 : std::min(cap, 0.0175)}.Law();
    } else {
      law = TiltedShape{options.guess_d0 > 0 ? options.guess_d0 : std::min(cap, 0.0132),
                        options.guess_d1 > 0 ? options.guess_d1 : std::min(cap, 0.0234)}
                .Law();
    }
    const PathFunction path = PoleSitterPath(law, model.mu, kObliquity);
    InverseMethodOptions io;
    io.num_steps = options.inverse_steps;
    const InverseMethodResult inv = RunInverseMethod(model, path, io);
    if (inv.status != InverseMethodStatus::kCompleted)
      throw std::invalid_argument("OptimizePoleSitter: the inverse-method guess stopped: " +
                                  inv.message);
    result.guess_final_mass_kg = inv.final_mass * options.m0_kg;
    std::vector<double> ts, ms;
    std::vector<std::vector<double>> us(kControls);
    for (const InverseMethodSample& smp : inv.samples) {
      ts.push_back(smp.t);
      ms.push_back(smp.mass);
      const Mat3d R = SunLineFrame<double>(model.mu, smp.r);
      const Vec3d thrust_b = R.transpose() * (smp.mass * smp.sail.sep_acceleration);
      for (int k = 0; k < 3; ++k) us[k].push_back(smp.sail.normal_b(k));
      for (int k = 0; k < 3; ++k) us[3 + k].push_back(thrust_b(k));
      us[6].push_back(thrust_b.norm());
    }
    X = oc->InitialGuess(
        [&](double t) {
          const PathPoint<double> pt = path(t);
          Eigen::VectorXd x(kStates);
          x << pt.r, pt.v, LinearInterp(ts, ms, t), us[3][0], us[4][0], us[5][0],
              Vec3d(us[3][0], us[4][0], us[5][0]).norm();
          return x;
        },
        [&](double t) {
          Eigen::VectorXd u(kControls);
          for (int k = 0; k < kControls; ++k) u(k) = LinearInterp(ts, us[k], t);
          const double nn = u.head<3>().norm();
          u.head<3>() /= nn;
          const double thrust = u.segment<3>(3).norm();
          u(6) = thrust;
          u.segment<3>(3) = thrust > 0 ? Vec3d(u.segment<3>(3) / thrust) : Vec3d(1, 0, 0);
          return u;
        });
  }

  // Bounds.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  NlpBounds bounds;
  bounds.x_lower = Eigen::VectorXd::Constant(oc->NumVariables(), -kInf);
  bounds.x_upper = Eigen::VectorXd::Constant(oc->NumVariables(), kInf);
  for (int i = 0; i < oc->NumNodes(); ++i) {
    bounds.x_lower[oc->ControlIndex(i)] = 0.0;      // n_r1 >= 0
    bounds.x_lower[oc->ControlIndex(i) + 6] = 0.0;  // s >= 0
    bounds.x_lower[oc->StateIndex(i) + 6] = 0.1;    // 0.1 <= m <= 1 (D82)
    // m <= 1 except at node 0, where m(0) = 1 is a boundary condition (both active at once
    // would be dependent, D85).
    if (i > 0) bounds.x_upper[oc->StateIndex(i) + 6] = 1.0;
    // The guess strictly inside the bounds (IPOPT would push it in anyway).
    X[oc->ControlIndex(i)] = std::max(X[oc->ControlIndex(i)], 1e-8);
    X[oc->ControlIndex(i) + 6] = std::max(X[oc->ControlIndex(i) + 6], 1e-8);
  }
  bounds.f_lower = Eigen::VectorXd::Zero(oc->NumConstraints());
  bounds.f_upper = Eigen::VectorXd::Zero(oc->NumConstraints());
  for (int i = 0; i < oc->NumNodes(); ++i) {
    bounds.f_lower[oc->PathRow(i, 3)] = options.d_min;
    bounds.f_upper[oc->PathRow(i, 3)] = options.d_max > 0.0 ? options.d_max : kInf;
  }
  // d(tf) = d(0) is a boundary condition: bounding it again at tf would make the active rows
  // of a flat orbit at d_max linearly dependent (D80).
  bounds.f_lower[oc->PathRow(oc->NumSegments(), 3)] = -kInf;
  bounds.f_upper[oc->PathRow(oc->NumSegments(), 3)] = kInf;
  for (int i = 1; i < oc->NumSegments(); ++i)
    for (int k = 0; k < kCarried; ++k) {
      bounds.f_lower[oc->PathRow(i, 4) + k] = -kInf;
      bounds.f_upper[oc->PathRow(i, 4) + k] = kInf;
    }

  const OdeObjective objective = OdeObjective::Of(
      *oc, [](const auto&, const auto*, const auto&, const auto* xf) { return -xf[6]; });
  NlpOptions nlp;
  nlp.hessian = options.hessian;
  nlp.max_iterations = options.max_iterations;
  nlp.max_wall_s = options.max_wall_s;
  nlp.tolerance = options.tolerance;
  nlp.constraint_tolerance = options.constraint_tolerance;
  nlp.initial_barrier = options.initial_barrier;
  nlp.adaptive_barrier = options.adaptive_barrier;
  nlp.max_infeasibility_factor = options.max_infeasibility_factor;
  nlp.print_level = options.print_level;
  nlp.progress = std::move(progress);
  const auto start = std::chrono::steady_clock::now();
  NlpMultipliers& multipliers = result.multipliers;
  if (options.warm_start && options.warm_multipliers)
    multipliers =
        TransferMultipliers(*options.warm_start->collocation, options.warm_start->multipliers, *oc);
  result.summary = SolveNlp(*oc, objective, bounds, nlp, &X, &multipliers);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.decision = X;
  DescribePoleSitter(options, &result);
  return result;
}

std::string PoleSitterVerification::ToString() const {
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "verify: %s | per segment |dr| %.2e AU |dv| %.2e |dm| %.2e | open loop |dr| %.2e "
                "AU |dm| %.2e (m_f %.6f) | m_f with |T| %.6f | ||n|-1| %.1e, cone %.2f..%.2f deg, "
                "axis %.1e AU, d %.6f..%.6f AU, s-|T| <= %.1e",
                propagated ? "propagated" : "PROPAGATION FAILED", max_segment_position,
                max_segment_velocity, max_segment_mass, open_loop_position, open_loop_mass,
                open_loop_final_mass, norm_mass_final, max_unit_error, min_cone_deg, max_cone_deg,
                max_axis_error, min_d, max_d, max_slack_gap);
  return buf;
}

PoleSitterVerification VerifyPoleSitter(const PoleSitterResult& result, int samples_per_segment) {
  PoleSitterVerification v;
  const OdeCollocation& oc = *result.collocation;
  const Eigen::VectorXd& X = result.decision;
  const HybridModel model = result.model;
  const Vec3d earth(1.0 - model.mu, 0.0, 0.0);
  auto rhs = [&](bool norm_flow) {
    return [&, norm_flow](double t, const Eigen::VectorXd& x, Eigen::VectorXd* dx) {
      const Eigen::VectorXd u = oc.ControlAt(X, t);
      *dx = TranscribedDynamics<double>(model, x.data(), u.data(), norm_flow);
    };
  };
  PropagatorOptions po;
  po.rtol = po.atol = 1e-12;
  po.record_steps = false;
  v.propagated = true;
  v.min_cone_deg = 180.0;
  v.min_d = std::numeric_limits<double>::infinity();
  v.max_d = -v.min_d;
  const int N = oc.NumSegments();
  Eigen::VectorXd x_open = result.x.front(), x_norm = result.x.front();
  for (int i = 0; i < N; ++i) {
    const double ta = result.t[i], tb = result.t[i + 1];
    v.max_unit_error = std::max(v.max_unit_error, std::abs(result.u[i].head<3>().norm() - 1.0));
    // Restart from the collocated node, sampled within the segment for the path checks.
    Eigen::VectorXd x = result.x[i];
    for (int k = 1; k <= samples_per_segment; ++k) {
      const double t0 = ta + (tb - ta) * (k - 1) / samples_per_segment;
      const double t1 = ta + (tb - ta) * k / samples_per_segment;
      const GenericResult g = IntegrateDop853(rhs(false), t0, x, t1, {}, po);
      if (g.status != PropagationStatus::kReachedFinalTime) v.propagated = false;
      x = g.x_final;
      Vec3d p, a1, a2;
      AxisFrame<double>(t1, &p, &a1, &a2);
      const Vec3d r2 = x.head<3>() - earth;
      const double d = r2.dot(p);
      v.min_d = std::min(v.min_d, d);
      v.max_d = std::max(v.max_d, d);
      v.max_axis_error = std::max(v.max_axis_error, (r2 - d * p).norm());
      const Eigen::VectorXd u = oc.ControlAt(X, t1);
      const double cone = std::acos(std::clamp(u(0) / u.head<3>().norm(), -1.0, 1.0)) / kDegToRad;
      v.min_cone_deg = std::min(v.min_cone_deg, cone);
      v.max_cone_deg = std::max(v.max_cone_deg, cone);
      v.max_slack_gap = std::max(v.max_slack_gap, u(6) - ThrustOf(u.data()).norm());
    }
    const Eigen::VectorXd& xc = result.x[i + 1];
    v.max_segment_position = std::max(v.max_segment_position, (x.head<3>() - xc.head<3>()).norm());
    v.max_segment_velocity =
        std::max(v.max_segment_velocity, (x.segment<3>(3) - xc.segment<3>(3)).norm());
    v.max_segment_mass = std::max(v.max_segment_mass, std::abs(x(6) - xc(6)));
    // Open loop from x(0), and the physical mass flow -|T| / v_e (restarted in r, v).
    const GenericResult g = IntegrateDop853(rhs(false), ta, x_open, tb, {}, po);
    if (g.status != PropagationStatus::kReachedFinalTime) v.propagated = false;
    x_open = g.x_final;
    v.open_loop_position = std::max(v.open_loop_position, (x_open.head<3>() - xc.head<3>()).norm());
    v.open_loop_mass = std::max(v.open_loop_mass, std::abs(x_open(6) - xc(6)));
    Eigen::VectorXd xs = result.x[i];
    xs(6) = x_norm(6);
    const GenericResult gn = IntegrateDop853(rhs(true), ta, xs, tb, {}, po);
    if (gn.status != PropagationStatus::kReachedFinalTime) v.propagated = false;
    x_norm = gn.x_final;
  }
  v.max_unit_error = std::max(v.max_unit_error, std::abs(result.u.back().head<3>().norm() - 1.0));
  v.open_loop_final_mass = x_open(6);
  v.norm_mass_final = x_norm(6);
  return v;
}

}  // namespace sailtraj
