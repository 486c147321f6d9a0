#include "sailtraj/scenarios/orbits/periodic_orbit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

#include "sailtraj/lib/validation.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Distance of an angle to the nearest multiple of pi [rad].
double DistanceToMultipleOfPi(double angle) {
  const double r = std::remainder(angle, std::numbers::pi);
  return std::abs(r);
}

State6d TipFrom(double x0, double z0, double vy0) {
  State6d s;
  s << x0, 0.0, z0, 0.0, vy0, 0.0;
  return s;
}

// Right-hand side of the sail CR3BP for a problem (Eqs. 2-5, 10).
State6d ProblemRhs(const SymmetricOrbitProblem& p, const Vec3d& n, double t, const State6d& x) {
  return SailDynamics<double>(p.model, t, x, n, p.model.a0 != 0.0);
}

}  // namespace

bool SymmetricOrbitProblem::Validate(std::string* message) const {
  std::ostringstream os;
  os.precision(15);
  if (!(model.mu > 0.0 && model.mu < 0.5)) {
    os << "model.mu = " << model.mu << " must lie in (0, 0.5)";
  } else if (!std::isfinite(model.a0) || model.a0 < 0.0) {
    os << "model.a0 = " << model.a0 << " must be finite and >= 0";
  } else if (!(std::isfinite(model.omega_s) && model.omega_s > 0.0)) {
    os << "model.omega_s = " << model.omega_s << " must be finite and > 0";
  } else if (!(std::isfinite(period) && period > 0.0)) {
    os << "period = " << period << " must be finite and > 0";
  } else if (revolutions < 1) {
    os << "revolutions = " << revolutions << " must be >= 1";
  } else if (!std::isfinite(cone) || !std::isfinite(clock)) {
    os << "cone = " << cone << ", clock = " << clock << " must be finite";
  } else if (free_period && model.a0 != 0.0) {
    os << "free_period needs a0 = 0 (a0 = " << model.a0
       << "): with a sail the period is fixed by the Sun's synodic motion";
  } else if (model.a0 != 0.0) {
    const double n_y = std::sin(cone) * std::sin(clock);
    const double cycles = model.omega_s * period / kTwoPi;
    if (std::abs(n_y) > 1e-12) {
      os << "cone = " << cone << " rad, clock = " << clock << " rad give n_y,SSF = " << n_y
         << "; the symmetric formulation needs n_y,SSF = 0 (clock 0 or pi)";
    } else if (DistanceToMultipleOfPi(model.theta_s0) > 1e-12) {
      os << "model.theta_s0 = " << model.theta_s0
         << " rad must be 0 or pi for the symmetric formulation";
    } else if (std::abs(cycles - std::round(cycles)) > 1e-9 || std::round(cycles) < 1.0) {
      os << "period = " << period << " TU is " << cycles
         << " synodic periods; with a0 > 0 it must be a whole number of 2 pi / omega_s";
    }
  }
  return ValidIfEmpty(os.str(), message);
}

bool ShootingOptions::Validate(std::string* message) const {
  std::ostringstream os;
  if (arcs_per_revolution < 1) {
    os << "arcs_per_revolution = " << arcs_per_revolution << " must be >= 1";
  } else if (!(tolerance > 0.0)) {
    os << "tolerance = " << tolerance << " must be > 0";
  } else if (max_iterations < 1) {
    os << "max_iterations = " << max_iterations << " must be >= 1";
  } else {
    return ValidIfEmpty(propagator.Validate(), message);
  }
  return ValidIfEmpty(os.str(), message);
}

int HalfPeriodArcs(const SymmetricOrbitProblem& problem, const ShootingOptions& options) {
  const int n = (options.arcs_per_revolution * problem.revolutions + 1) / 2;
  return std::max(2, n);
}

ConeClockSteering ProblemSteering(const SymmetricOrbitProblem& problem) {
  return ConeClockSteering(problem.cone, problem.clock);
}

State6d MirrorState(const State6d& x) {
  State6d m = x;
  m(1) = -m(1);
  m(3) = -m(3);
  m(5) = -m(5);
  return m;
}

bool OrbitGuessFromTip(const SymmetricOrbitProblem& problem, const State6d& tip,
                       const ShootingOptions& options, PeriodicOrbit* orbit, std::string* message) {
  const int n = HalfPeriodArcs(problem, options);
  const ConeClockSteering steering = ProblemSteering(problem);
  orbit->problem = problem;
  orbit->node_times.assign(n, 0.0);
  orbit->nodes.assign(n, State6d::Zero());
  orbit->nodes[0] = TipFrom(tip(0), tip(2), tip(4));
  for (int k = 1; k < n; ++k) {
    const double t0 = (k - 1) * problem.period / (2.0 * n);
    const double t1 = k * problem.period / (2.0 * n);
    orbit->node_times[k] = t1;
    const SailTrajectory arc =
        PropagateSail(problem.model, steering, t0, orbit->nodes[k - 1], t1, {}, options.propagator);
    if (arc.status != PropagationStatus::kReachedFinalTime) {
      if (message) *message = "initial guess: propagation failed: " + arc.StopDescription();
      return false;
    }
    orbit->nodes[k] = arc.x.back();
  }
  return true;
}

bool VerticalLyapunovGuess(double mu, CollinearPoint point, double z0,
                           const ShootingOptions& options, PeriodicOrbit* orbit,
                           std::string* message) {
  const double xl = CollinearPointX(mu, point);
  const double r1 = std::abs(xl + mu), r2 = std::abs(xl - 1.0 + mu);
  const double omega_z = std::sqrt((1.0 - mu) / (r1 * r1 * r1) + mu / (r2 * r2 * r2));
  SymmetricOrbitProblem p;
  p.model.mu = mu;
  p.model.a0 = 0.0;
  p.period = 2.0 * std::numbers::pi / omega_z;
  p.revolutions = 1;
  p.free_period = true;
  State6d tip;
  tip << xl, 0.0, z0, 0.0, 0.0, 0.0;
  return OrbitGuessFromTip(p, tip, options, orbit, message);
}

// --- The shooting system ------------------------------------------------------------------

SymmetricShootingSystem::SymmetricShootingSystem(const PeriodicOrbit& guess,
                                                 const ShootingOptions& options)
    : problem_(guess.problem), options_(options) {
  arcs_ = static_cast<int>(guess.nodes.size());
  z0_fixed_ = guess.nodes.front()(2);
  num_variables_ = 3 + 6 * (arcs_ - 1);
  // Pattern: arc k's rows depend on node k (3 tip columns for k = 0), on node k+1 (-I) and
  // on the period column (index 1) when the period is free.
  std::vector<Eigen::Triplet<double>> entries;
  auto node_cols = [&](int k, std::vector<int>* cols) {
    cols->clear();
    if (k == 0) {
      *cols = {0, 1, 2};
    } else {
      for (int j = 0; j < 6; ++j) cols->push_back(3 + 6 * (k - 1) + j);
    }
  };
  std::vector<int> cols;
  for (int k = 0; k < arcs_; ++k) {
    const bool last = (k == arcs_ - 1);
    const int rows = last ? 3 : 6;
    node_cols(k, &cols);
    if (problem_.free_period && k > 0) cols.push_back(1);
    for (int r = 0; r < rows; ++r) {
      for (int c : cols) entries.emplace_back(6 * k + r, c, 1.0);
      if (!last) entries.emplace_back(6 * k + r, 3 + 6 * k + r, 1.0);
    }
  }
  pattern_.resize(num_variables_, num_variables_);
  pattern_.setFromTriplets(entries.begin(), entries.end());
  pattern_.makeCompressed();
}

Eigen::VectorXd SymmetricShootingSystem::Pack(const PeriodicOrbit& orbit) const {
  Eigen::VectorXd v(num_variables_);
  const State6d& tip = orbit.nodes.front();
  v(0) = tip(0);
  v(1) = problem_.free_period ? orbit.problem.period : tip(2);
  v(2) = tip(4);
  for (int k = 1; k < arcs_; ++k) v.segment<6>(3 + 6 * (k - 1)) = orbit.nodes[k];
  return v;
}

PeriodicOrbit SymmetricShootingSystem::Unpack(const Eigen::VectorXd& v) const {
  PeriodicOrbit o;
  o.problem = problem_;
  if (problem_.free_period) o.problem.period = v(1);
  const double z0 = problem_.free_period ? z0_fixed_ : v(1);
  o.nodes.resize(arcs_);
  o.node_times.resize(arcs_);
  o.nodes[0] = TipFrom(v(0), z0, v(2));
  for (int k = 0; k < arcs_; ++k) {
    o.node_times[k] = k * o.problem.period / (2.0 * arcs_);
    if (k > 0) o.nodes[k] = v.segment<6>(3 + 6 * (k - 1));
  }
  return o;
}

bool SymmetricShootingSystem::Evaluate(const Eigen::VectorXd& v, Eigen::VectorXd* residual,
                                       Eigen::MatrixXd* jac) const {
  if (!v.allFinite()) return false;
  const PeriodicOrbit o = Unpack(v);
  const double period = o.problem.period;
  if (!(period > 0.0)) return false;
  const ConeClockSteering steering = ProblemSteering(problem_);
  const Vec3d n = ConeClockToSsf(problem_.cone, problem_.clock);
  residual->setZero(num_variables_);
  if (jac) jac->setZero(num_variables_, num_variables_);
  const double dt_arc = period / (2.0 * arcs_);
  for (int k = 0; k < arcs_; ++k) {
    const double t0 = k * dt_arc, t1 = (k + 1) * dt_arc;
    const bool last = (k == arcs_ - 1);
    const State6d& x0 = o.nodes[k];
    State6d x1;
    Eigen::Matrix<double, 6, 6> phi;
    if (jac) {
      const StmResult r =
          PropagateWithStm(problem_.model, steering, t0, x0, t1, options_.propagator);
      if (r.status != PropagationStatus::kReachedFinalTime) return false;
      x1 = r.x_final;
      phi = r.stm;
    } else {
      const SailTrajectory r =
          PropagateSail(problem_.model, steering, t0, x0, t1, {}, options_.propagator);
      if (r.status != PropagationStatus::kReachedFinalTime) return false;
      x1 = r.x.back();
    }
    if (!x1.allFinite()) return false;
    // Rows: continuity x(t_{k+1}; t_k, X_k) - X_{k+1}, or y, vx, vz at T/2 for the last arc.
    static constexpr int kSym[3] = {1, 3, 5};
    const int rows = last ? 3 : 6;
    for (int r = 0; r < rows; ++r) {
      const int comp = last ? kSym[r] : r;
      (*residual)(6 * k + r) = x1(comp) - (last ? 0.0 : o.nodes[k + 1](comp));
    }
    if (!jac) continue;
    // d x1 / d (node-k unknowns).
    Eigen::Matrix<double, 6, Eigen::Dynamic> d_node;
    std::vector<int> cols;
    if (k == 0) {
      d_node.resize(6, 3);
      d_node.col(0) = phi.col(0);
      d_node.col(2) = phi.col(4);
      d_node.col(1) = problem_.free_period ? State6d::Zero().eval() : phi.col(2).eval();
      cols = {0, 1, 2};
    } else {
      d_node = phi;
      for (int j = 0; j < 6; ++j) cols.push_back(3 + 6 * (k - 1) + j);
    }
    // d x1 / dT when the period is free: t_k = k T / (2N), so
    // dx1/dT = f(t1, x1) (k+1)/(2N) - Phi f(t0, x0) k/(2N).
    State6d d_period = State6d::Zero();
    if (problem_.free_period) {
      d_period = ProblemRhs(problem_, n, t1, x1) * ((k + 1) / (2.0 * arcs_)) -
                 phi * ProblemRhs(problem_, n, t0, x0) * (k / (2.0 * arcs_));
    }
    for (int r = 0; r < rows; ++r) {
      const int comp = last ? kSym[r] : r;
      const int row = 6 * k + r;
      for (size_t c = 0; c < cols.size(); ++c) (*jac)(row, cols[c]) += d_node(comp, c);
      if (problem_.free_period) (*jac)(row, 1) += d_period(comp);
      if (!last) (*jac)(row, 3 + 6 * k + r) -= 1.0;
    }
  }
  return residual->allFinite();
}

bool SymmetricShootingSystem::EvaluateResidual(const Eigen::VectorXd& x,
                                               Eigen::VectorXd* residual) const {
  return Evaluate(x, residual, nullptr);
}

bool SymmetricShootingSystem::EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                                               SparseMatrixd* jacobian) const {
  Eigen::MatrixXd dense;
  if (!Evaluate(x, residual, &dense)) return false;
  double* values = jacobian->valuePtr();
  int idx = 0;
  for (int c = 0; c < pattern_.outerSize(); ++c)
    for (SparseMatrixd::InnerIterator it(pattern_, c); it; ++it) values[idx++] = dense(it.row(), c);
  return dense.allFinite();
}

std::string ToString(CorrectionStatus s) {
  switch (s) {
    case CorrectionStatus::kConverged:
      return "converged";
    case CorrectionStatus::kNotConverged:
      return "not-converged";
    case CorrectionStatus::kEvaluationFailed:
      return "evaluation-failed";
    case CorrectionStatus::kInvalidInput:
      return "invalid-input";
  }
  return "unknown";
}

namespace {

CorrectionSummary CorrectUntimed(const ShootingOptions& options, PeriodicOrbit* orbit) {
  CorrectionSummary s;
  std::string err;
  if (orbit->problem.Validate(&err)) options.Validate(&err);
  if (err.empty() && orbit->nodes.size() < 2) err = "the orbit has fewer than 2 shooting nodes";
  if (err.empty() && orbit->nodes.size() != orbit->node_times.size())
    err = "nodes and node_times differ in size";
  if (!err.empty()) {
    s.status = CorrectionStatus::kInvalidInput;
    s.message = err;
    return s;
  }
  SymmetricShootingSystem system(*orbit, options);
  Eigen::VectorXd v = system.Pack(*orbit);
  Eigen::VectorXd f;
  if (!system.EvaluateResidual(v, &f)) {
    s.status = CorrectionStatus::kEvaluationFailed;
    s.message = "the initial guess cannot be propagated";
    return s;
  }
  s.initial_residual = f.lpNorm<Eigen::Infinity>();

  GaussNewtonOptions gn;
  gn.linear_solver_type = LinearSolverType::kDense;
  gn.constraint_tolerance = options.tolerance;
  gn.max_iterations = options.max_iterations;
  const GaussNewtonSummary summary = Solve(system, gn, &v);
  const bool ok = summary.converged();
  s.iterations = summary.num_iterations;
  if (!system.EvaluateResidual(v, &f)) {
    s.status = CorrectionStatus::kEvaluationFailed;
    s.message = "the corrected orbit cannot be propagated: " + summary.message;
    return s;
  }
  s.final_residual = f.lpNorm<Eigen::Infinity>();
  if (!ok || !(s.final_residual <= options.tolerance)) {
    s.status = CorrectionStatus::kNotConverged;
    std::ostringstream os;
    os << "shooting correction did not converge (max|F| = " << s.final_residual << " after "
       << s.iterations << " iterations): " << summary.message;
    s.message = os.str();
    return s;
  }
  *orbit = system.Unpack(v);
  s.status = CorrectionStatus::kConverged;
  s.message = "converged";
  return s;
}

}  // namespace

CorrectionSummary CorrectSymmetricOrbit(const ShootingOptions& options, PeriodicOrbit* orbit) {
  const auto start = std::chrono::steady_clock::now();
  CorrectionSummary s = CorrectUntimed(options, orbit);
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

// --- Full-period analysis --------------------------------------------------------------------

namespace {

// The full-period shooting nodes and their times: the half-period nodes, then their mirrors
// x(T - t_k) = M x(t_k) in increasing time (the symmetric point at T/2 is reached by the last
// half-period arc); false (with a->message) when the propagation to T/2 fails.
bool FullPeriodNodes(const PeriodicOrbit& orbit, const ConeClockSteering& steering,
                     const ShootingOptions& options, std::vector<double>* tn,
                     std::vector<State6d>* xn, OrbitAnalysis* a) {
  const SymmetricOrbitProblem& p = orbit.problem;
  const double period = p.period;
  const int n = static_cast<int>(orbit.nodes.size());
  for (int k = 0; k < n; ++k) {
    tn->push_back(orbit.node_times[k]);
    xn->push_back(orbit.nodes[k]);
  }
  // The state at T/2 from the last arc, mirrored onto itself: keep the propagated value.
  const SailTrajectory r =
      PropagateSail(p.model, steering, tn->back(), xn->back(), period / 2, {}, options.propagator);
  if (r.status != PropagationStatus::kReachedFinalTime) {
    a->message = "propagation to T/2 failed: " + r.StopDescription();
    return false;
  }
  State6d half = r.x.back();
  half(1) = 0.0;
  half(3) = 0.0;
  half(5) = 0.0;
  tn->push_back(period / 2);
  xn->push_back(half);
  for (int k = n - 1; k >= 1; --k) {
    tn->push_back(period - orbit.node_times[k]);
    xn->push_back(MirrorState(orbit.nodes[k]));
  }
  tn->push_back(period);
  xn->push_back(orbit.nodes[0]);
  return true;
}

std::vector<std::complex<double>> SortedEigenvalues(const Eigen::Matrix<double, 6, 6>& m) {
  Eigen::EigenSolver<Eigen::Matrix<double, 6, 6>> es(m, false);
  std::vector<std::complex<double>> ev;
  for (int i = 0; i < 6; ++i) ev.push_back(es.eigenvalues()(i));
  std::stable_sort(ev.begin(), ev.end(),
                   [](const std::complex<double>& l, const std::complex<double>& r) {
                     return std::abs(l) > std::abs(r);
                   });
  return ev;
}

// Monodromy = product of the arc STMs; continuity error between consecutive arcs. The
// inverse is accumulated from the (well-conditioned) arc inverses: the smallest eigenvalues
// of the monodromy (~1e-7 beside ~1e6) are taken as reciprocals of the largest of the
// inverse, because an eigensolver on the monodromy resolves them only to ~eps * |M|.
bool MonodromyAndStability(const SymmetricOrbitProblem& p, const ConeClockSteering& steering,
                           const ShootingOptions& options, const std::vector<double>& tn,
                           const std::vector<State6d>& xn, OrbitAnalysis* a) {
  const int arcs = static_cast<int>(tn.size()) - 1;
  Eigen::Matrix<double, 6, 6> inverse = Eigen::Matrix<double, 6, 6>::Identity();
  a->monodromy.setIdentity();
  a->continuity_error = 0.0;
  for (int k = 0; k < arcs; ++k) {
    const StmResult r =
        PropagateWithStm(p.model, steering, tn[k], xn[k], tn[k + 1], options.propagator);
    if (r.status != PropagationStatus::kReachedFinalTime) {
      a->message = "STM propagation failed on arc " + std::to_string(k);
      return false;
    }
    a->monodromy = r.stm * a->monodromy;
    inverse = inverse * r.stm.partialPivLu().inverse();
    a->continuity_error =
        std::max(a->continuity_error, (r.x_final - xn[k + 1]).lpNorm<Eigen::Infinity>());
  }
  const std::vector<std::complex<double>> ev = SortedEigenvalues(a->monodromy);
  const std::vector<std::complex<double>> ev_inv = SortedEigenvalues(inverse);
  // Two largest from M, the middle pair from M, the two smallest as 1 / (largest of M^-1).
  a->eigenvalues = {ev[0], ev[1], ev[2], ev[3], 1.0 / ev_inv[1], 1.0 / ev_inv[0]};
  for (int k = 0; k < 3; ++k)
    a->stability_indices.push_back(0.5 * (a->eigenvalues[k] + a->eigenvalues[5 - k]).real());
  return true;
}

// One full-period propagation from the tip (limited by the instability, ~1e-9).
bool PeriodicityError(const PeriodicOrbit& orbit, const ConeClockSteering& steering,
                      const ShootingOptions& options, OrbitAnalysis* a) {
  const SymmetricOrbitProblem& p = orbit.problem;
  const SailTrajectory r =
      PropagateSail(p.model, steering, 0.0, orbit.nodes[0], p.period, {}, options.propagator);
  if (r.status != PropagationStatus::kReachedFinalTime) {
    a->message = "full-period propagation failed: " + r.StopDescription();
    return false;
  }
  a->periodicity_error = (r.x.back() - orbit.nodes[0]).lpNorm<Eigen::Infinity>();
  return true;
}

// The table of samples + 1 equally spaced states over the period: each sample propagated from
// the last full-period node at or before it; a->min_moon_distance over the samples.
bool Tabulate(const PeriodicOrbit& orbit, const ConeClockSteering& steering,
              const ShootingOptions& options, const std::vector<double>& tn,
              const std::vector<State6d>& xn, int samples, std::vector<double>* t,
              std::vector<State6d>* x, OrbitAnalysis* a) {
  const SymmetricOrbitProblem& p = orbit.problem;
  const double period = p.period;
  const int arcs = static_cast<int>(tn.size()) - 1;
  t->resize(samples + 1);
  x->resize(samples + 1);
  a->min_moon_distance = std::numeric_limits<double>::infinity();
  int node = 0;
  for (int j = 0; j <= samples; ++j) {
    const double tj = (j == samples) ? period : period * j / samples;
    const double tiny = 1e-12 * period;
    while (node + 1 < arcs && tn[node + 1] <= tj + tiny) ++node;
    (*t)[j] = tj;
    if (j == samples) {
      (*x)[j] = orbit.nodes[0];
    } else if (std::abs(tj - tn[node]) <= tiny) {
      (*x)[j] = xn[node];
    } else {
      const SailTrajectory r =
          PropagateSail(p.model, steering, tn[node], xn[node], tj, {}, options.propagator);
      if (r.status != PropagationStatus::kReachedFinalTime) {
        a->message = "tabulation failed at t = " + std::to_string(tj);
        return false;
      }
      (*x)[j] = r.x.back();
    }
    a->min_moon_distance =
        std::min(a->min_moon_distance, MoonDistance<double>(p.model.mu, (*x)[j].head<3>()));
  }
  return true;
}

// Golden-section search for a minimum of f on [lo, hi], 40 iterations; the last two values.
template <typename F>
std::pair<double, double> GoldenSection(const F& f, double lo, double hi) {
  constexpr double kGolden = 0.6180339887498949;
  double c1 = hi - kGolden * (hi - lo), c2 = lo + kGolden * (hi - lo);
  double f1 = f(c1), f2 = f(c2);
  for (int it = 0; it < 40; ++it) {
    if (f1 < f2) {
      hi = c2;
      c2 = c1;
      f2 = f1;
      c1 = hi - kGolden * (hi - lo);
      f1 = f(c1);
    } else {
      lo = c1;
      c1 = c2;
      f1 = f2;
      c2 = lo + kGolden * (hi - lo);
      f2 = f(c2);
    }
  }
  return {f1, f2};
}

// Refines each sampled local minimum of the Moon distance by golden-section search over the
// two neighbouring intervals, propagating from the sample before it.
void RefineMoonDistanceMinima(const PeriodicOrbit& orbit, const ConeClockSteering& steering,
                              const ShootingOptions& options, const std::vector<double>& t,
                              const std::vector<State6d>& x, OrbitAnalysis* a) {
  const SymmetricOrbitProblem& p = orbit.problem;
  const double period = p.period;
  const int samples = static_cast<int>(t.size()) - 1;
  std::vector<double> d(samples + 1);
  for (int j = 0; j <= samples; ++j) d[j] = MoonDistance<double>(p.model.mu, x[j].head<3>());
  for (int j = 0; j < samples; ++j) {
    const int jm = (j == 0) ? samples - 1 : j - 1, jp = j + 1;
    if (!(d[j] <= d[jm] && d[j] <= d[jp])) continue;
    const double ta = (j == 0) ? t[samples - 1] - period : t[jm];
    const State6d& xa = x[jm];
    const double t_base = (j == 0) ? t[samples - 1] : t[jm];
    auto dist = [&](double tt) {
      const SailTrajectory r =
          PropagateSail(p.model, steering, t_base, xa, t_base + (tt - ta), {}, options.propagator);
      if (r.status != PropagationStatus::kReachedFinalTime) return d[j];
      return MoonDistance<double>(p.model.mu, r.x.back().head<3>());
    };
    const auto [f1, f2] = GoldenSection(dist, ta, t[jp]);
    a->min_moon_distance = std::min({a->min_moon_distance, f1, f2});
  }
}

OrbitAnalysis AnalyzeUntimed(const PeriodicOrbit& orbit, const ShootingOptions& options,
                             int samples, std::vector<double>* t_out, std::vector<State6d>* x_out) {
  OrbitAnalysis a;
  a.status = Status::kFailed;  // until the analysis is complete
  const ConeClockSteering steering = ProblemSteering(orbit.problem);
  std::vector<double> tn, t;
  std::vector<State6d> xn, x;
  if (!FullPeriodNodes(orbit, steering, options, &tn, &xn, &a) ||
      !MonodromyAndStability(orbit.problem, steering, options, tn, xn, &a) ||
      !PeriodicityError(orbit, steering, options, &a) ||
      !Tabulate(orbit, steering, options, tn, xn, std::max(samples, 1), &t, &x, &a))
    return a;
  RefineMoonDistanceMinima(orbit, steering, options, t, x, &a);
  if (t_out) *t_out = std::move(t);
  if (x_out) *x_out = std::move(x);
  a.status = Status::kOk;
  a.message = "ok";
  return a;
}

}  // namespace

OrbitAnalysis AnalyzeOrbit(const PeriodicOrbit& orbit, const ShootingOptions& options, int samples,
                           std::vector<double>* t_out, std::vector<State6d>* x_out) {
  const auto start = std::chrono::steady_clock::now();
  OrbitAnalysis a = AnalyzeUntimed(orbit, options, samples, t_out, x_out);
  a.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return a;
}

}  // namespace sailtraj
