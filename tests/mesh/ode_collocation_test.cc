// Tests of mesh/ode_collocation.h: the Jacobian (free-time columns included) and the objective
// gradient against central differences, the Lobatto quadrature's degree, and two optima known
// from outside this code: Bryson & Ho's maximum-radius orbit transfer (1975, Sec. 2.5; the
// PSOPT and GPOPS examples) and the brachistochrone's cycloid with free final time.
#include "sailtraj/mesh/ode_collocation.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "sailtraj/mesh/gauss_lobatto7.h"
#include "sailtraj/solver/jacobian_check.h"
#include "sailtraj/solver/nlp_solver.h"
#include "support/hessian_check.h"
#include "support/ode_test_problems.h"

namespace sailtraj {
namespace {

using testing::HessianByCentralDifferences;
using testing::Symmetric;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A nonlinear test system: n = 3, m = 2, explicit t dependence, two boundary conditions.
OdeCollocationSpec TestSpec(bool free_t0, bool free_tf) {
  OdeCollocationSpec s;
  s.num_states = 3;
  s.num_controls = 2;
  s.node_fractions = {0.0, 0.15, 0.5, 0.7, 1.0};
  s.t0 = 0.2;
  s.tf = 1.5;
  s.free_t0 = free_t0;
  s.free_tf = free_tf;
  // Generic in the scalar (complex step and hyper-dual numbers); unqualified calls find std::
  // for Complex and lib/hyper_dual.h for HyperDual.
  s.SetDynamics([](const auto& t, const auto* x, const auto* u, auto* f) {
    f[0] = x[1] * sin(u[0]) + t * x[2];
    f[1] = -x[0] + u[1] * x[2] * x[2];
    f[2] = exp(0.3 * x[0]) * cos(t) - u[0] * u[1] + sqrt(1.5 + x[1] * u[1]);
  });
  s.boundary_conditions.push_back(OdeBoundaryCondition::Of(
      2, [](const auto& t0, const auto* x0, const auto& tf, const auto* xf, auto* c) {
        c[0] = x0[0] * xf[1] - t0;
        c[1] = xf[2] * xf[2] + tf * x0[1];
      }));
  s.path_constraints.push_back(OdePathConstraint::Of(
      1, [](const auto& t, const auto* x, const auto* u, auto* c) { c[0] = u[0] * x[1] - t * t; }));
  s.boundary_conditions.push_back(
      OdeBoundaryCondition::Of(1, [](const auto&, const auto* x0, const auto& tf, const auto*,
                                     auto* c) { c[0] = sin(x0[2]) * tf; }));
  return s;
}

// A Mayer + Lagrange objective on TestSpec, generic in the scalar.
OdeObjective TestObjective(const OdeCollocation& oc) {
  return OdeObjective::Of(
      oc,
      [](const auto& t0, const auto* x0, const auto& tf, const auto* xf) {
        return xf[0] * xf[0] - x0[1] * tf + cos(t0 * xf[2]);
      },
      [](const auto& t, const auto* x, const auto* u) {
        return x[0] * x[1] + u[0] * u[0] * sin(t) + 0.5 * u[1] * x[2] * x[0];
      });
}

Eigen::VectorXd RandomPoint(const OdeCollocation& oc, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::VectorXd X(oc.NumVariables());
  for (int i = 0; i < X.size(); ++i) X[i] = U(rng);
  if (oc.T0Index() >= 0) X[oc.T0Index()] = 0.2;
  if (oc.TfIndex() >= 0) X[oc.TfIndex()] = 1.5;
  return X;
}

TEST(OdeCollocation, RejectsAnInvalidSpecNamingTheFieldAndValue) {
  OdeCollocationSpec s = TestSpec(false, false);
  s.num_states = 0;
  try {
    OdeCollocation oc(s);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "OdeCollocation: num_states 0 must be >= 1");
  }
  s = TestSpec(false, false);
  s.node_fractions = {0.0, 0.6, 0.4, 1.0};
  EXPECT_THROW(OdeCollocation{s}, std::invalid_argument);
  s = TestSpec(false, false);
  s.boundary_conditions[1].size = 0;
  EXPECT_THROW(OdeCollocation{s}, std::invalid_argument);
}

TEST(OdeCollocation, LayoutPutsFreeTimesLast) {
  const OdeCollocation oc(TestSpec(true, true));
  // 4 segments x (3n + m) + n + m + 2 times.
  EXPECT_EQ(oc.NumVariables(), 4 * 11 + 5 + 2);
  // 4 defect blocks of 3n, a 1-row path constraint at 5 nodes, boundary conditions 2 + 1.
  EXPECT_EQ(oc.NumConstraints(), 4 * 9 + 5 + 3);
  EXPECT_EQ(oc.PathRow(2, 0), 36 + 2);
  EXPECT_EQ(oc.BoundaryRow(1), 36 + 5 + 2);
  EXPECT_EQ(oc.T0Index(), 49);
  EXPECT_EQ(oc.TfIndex(), 50);
  EXPECT_EQ(oc.InternalStateIndex(1, 1), 11 + 3 + 2 + 3);
}

TEST(OdeCollocation, JacobianWithFreeTimesMatchesCentralDifferences) {
  for (const auto& [free_t0, free_tf] :
       {std::pair{false, false}, {false, true}, {true, false}, {true, true}}) {
    const OdeCollocation oc(TestSpec(free_t0, free_tf));
    const Eigen::VectorXd X = RandomPoint(oc, 7);
    JacobianCheckResult r;
    ASSERT_TRUE(CheckJacobian(oc, X, JacobianCheckOptions(), &r)) << r.message;
    // Complex step is exact to rounding; central differences with h = 6e-6 err by
    // ~h^2 |f'''| + eps / h ~ 1e-10 on O(1) entries.
    EXPECT_LT(r.worst_scaled_error, 1e-6) << r.message;
    EXPECT_FALSE(r.worst_outside_pattern);
  }
}

TEST(OdeObjective, GradientMatchesCentralDifferences) {
  const OdeCollocation oc(TestSpec(true, true));
  const OdeObjective objective = TestObjective(oc);
  const Eigen::VectorXd X = RandomPoint(oc, 11);
  double value = 0.0;
  Eigen::VectorXd gradient;
  ASSERT_TRUE(objective.Evaluate(X, &value, &gradient));
  ASSERT_EQ(gradient.size(), X.size());
  double worst = 0.0;
  for (int j = 0; j < X.size(); ++j) {
    const double h = 6e-6 * std::max(1.0, std::abs(X[j]));
    Eigen::VectorXd Xp = X, Xm = X;
    Xp[j] += h;
    Xm[j] -= h;
    double fp, fm;
    ASSERT_TRUE(objective.Evaluate(Xp, &fp, nullptr));
    ASSERT_TRUE(objective.Evaluate(Xm, &fm, nullptr));
    const double fd = (fp - fm) / (2 * h);
    worst = std::max(worst, std::abs(gradient[j] - fd) / std::max(1.0, std::abs(fd)));
  }
  // Same argument as for the Jacobian: O(1e-10) expected.
  EXPECT_LT(worst, 1e-6);
}

TEST(OdeCollocation, LagrangianHessianMatchesDifferencesOfTheExactJacobian) {
  for (const auto& [free_t0, free_tf] :
       {std::pair{false, false}, {false, true}, {true, false}, {true, true}}) {
    const OdeCollocation oc(TestSpec(free_t0, free_tf));
    ASSERT_NE(oc.LagrangianHessianPattern(), nullptr);
    const Eigen::VectorXd X = RandomPoint(oc, 5);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-2.0, 2.0);
    Eigen::VectorXd lambda(oc.NumConstraints());
    for (int i = 0; i < lambda.size(); ++i) lambda[i] = U(rng);
    SparseMatrixd H = *oc.LagrangianHessianPattern();
    ASSERT_TRUE(oc.EvaluateLagrangianHessian(X, lambda, &H));
    SparseMatrixd J = oc.JacobianPattern();
    const Eigen::MatrixXd reference = HessianByCentralDifferences(X, [&](const Eigen::VectorXd& x) {
      Eigen::VectorXd F;
      EXPECT_TRUE(oc.EvaluateJacobian(x, &F, &J));
      return Eigen::VectorXd(J.transpose() * lambda);
    });
    const Eigen::MatrixXd exact = Symmetric(H);
    const double scale = std::max(1.0, reference.cwiseAbs().maxCoeff());
    // Entries outside the pattern are zero in the reference too (to its noise).
    EXPECT_LT((exact - reference).cwiseAbs().maxCoeff() / scale, 1e-7)
        << "free t0 " << free_t0 << ", free tf " << free_tf;
  }
}

TEST(OdeObjective, HessianMatchesDifferencesOfTheExactGradient) {
  const OdeCollocation oc(TestSpec(true, true));
  const OdeObjective objective = TestObjective(oc);
  ASSERT_TRUE(objective.HasHessian());
  const Eigen::VectorXd X = RandomPoint(oc, 13);
  const int n = oc.NumVariables();
  Eigen::MatrixXd lower = Eigen::MatrixXd::Zero(n, n);
  bool above_diagonal = false;
  ASSERT_TRUE(objective.AddHessian(X, 2.0, [&](int r, int c, double v) {
    above_diagonal |= r < c;
    lower(r, c) += v;
  }));
  EXPECT_FALSE(above_diagonal);
  Eigen::MatrixXd exact = lower + lower.transpose();
  exact.diagonal() = lower.diagonal();
  const Eigen::MatrixXd reference = HessianByCentralDifferences(X, [&](const Eigen::VectorXd& x) {
    double v;
    Eigen::VectorXd g;
    EXPECT_TRUE(objective.Evaluate(x, &v, &g));
    return Eigen::VectorXd(2.0 * g);
  });
  const double scale = std::max(1.0, reference.cwiseAbs().maxCoeff());
  EXPECT_LT((exact - reference).cwiseAbs().maxCoeff() / scale, 1e-7);
}

TEST(OdeCollocation, NoHessianWithoutEveryHyperDualForm) {
  OdeCollocationSpec s = TestSpec(false, true);
  s.path_constraints[0].evaluate_hd = nullptr;
  EXPECT_EQ(OdeCollocation(s).LagrangianHessianPattern(), nullptr);
}

TEST(OdeObjective, LobattoWeightsSumToOneAndIntegrateDegreeEleven) {
  const std::array<double, 7>& W = OdeObjective::QuadratureWeights();
  const auto& tau = GaussLobatto7Constants().tau;
  double sum = 0.0;
  for (double w : W) sum += w;
  EXPECT_NEAR(sum, 1.0, 4e-16);
  EXPECT_NEAR(W[0], 1.0 / 42.0, 1e-17);
  // sum_k W_k tau_k^p = 1 / (p + 1) for p <= 2 * 7 - 3 = 11 (rounding only), not for p = 12.
  for (int p = 0; p <= 12; ++p) {
    double q = 0.0;
    for (int k = 0; k < 7; ++k) q += W[k] * std::pow(tau[k], p);
    if (p <= 11)
      EXPECT_NEAR(q, 1.0 / (p + 1), 1e-15) << "degree " << p;
    else
      EXPECT_GT(std::abs(q - 1.0 / (p + 1)), 1e-9) << "degree 12 should not be exact";
  }
  // The Lagrange integral of t^k over [t0, tf] (both free variables, uneven segments).
  OdeCollocationSpec s;
  s.num_states = 1;
  s.node_fractions = {0.0, 0.3, 0.45, 1.0};
  s.free_t0 = s.free_tf = true;
  s.dynamics = [](const Complex&, const Complex*, const Complex*, Complex* f) { f[0] = 0.0; };
  const OdeCollocation oc(s);
  Eigen::VectorXd X = Eigen::VectorXd::Zero(oc.NumVariables());
  const double t0 = 0.3, tf = 1.7;
  X[oc.T0Index()] = t0;
  X[oc.TfIndex()] = tf;
  for (int p = 0; p <= 11; ++p) {
    const OdeObjective integral(
        oc, {}, [p](const Complex& t, const Complex*, const Complex*) { return std::pow(t, p); });
    double value = 0.0;
    Eigen::VectorXd gradient;
    ASSERT_TRUE(integral.Evaluate(X, &value, &gradient));
    const double exact = (std::pow(tf, p + 1) - std::pow(t0, p + 1)) / (p + 1);
    // Terms are at most tf^11 ~ 340; allow a few ulps of that.
    EXPECT_NEAR(value, exact, 1e-13 * std::max(1.0, exact)) << "degree " << p;
    // d/dtf = tf^p, d/dt0 = -t0^p.
    EXPECT_NEAR(gradient[oc.TfIndex()], std::pow(tf, p), 1e-12 * std::pow(tf, p)) << p;
    EXPECT_NEAR(gradient[oc.T0Index()], -std::pow(t0, p), 1e-12) << p;
  }
}

struct Timed {
  NlpSummary summary;
  double seconds = 0.0;
};

Timed Solve(const OdeCollocation& oc, const NlpObjective& objective, const NlpBounds& bounds,
            NlpHessian hessian, Eigen::VectorXd* X) {
  NlpOptions options;
  options.hessian = hessian;
  const auto start = std::chrono::steady_clock::now();
  Timed t;
  t.summary = SolveNlp(oc, objective, bounds, options, X);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

// Bryson & Ho's transfer (tests/support/ode_test_problems.h) on a graded mesh. A thrust angle
// instead of the unit vector lets IPOPT's early steps jump the angle by ~2 pi within a segment,
// where the linear control then sweeps the wrong way (measured from phi = 0.1: r(tf) = 1.43
// unbounded, 1.51 with phi in [-1, 2 pi + 1]).
class MaxRadiusProblem {
 public:
  explicit MaxRadiusProblem(int segments)
      : oc_(test::MaxRadius::Spec(test::MaxRadius::GradedMesh(segments))) {}

  // From the unpowered circular orbit with thrust near v_theta, or from a coarser solution.
  Timed Solve(NlpHessian hessian, const MaxRadiusProblem* from = nullptr) {
    X_ = from ? oc_.InitialGuess([&](double t) { return from->oc_.StateAt(from->X_, t); },
                                 [&](double t) { return from->oc_.ControlAt(from->X_, t); })
              : test::MaxRadius::Guess(oc_);
    const OdeObjective objective = test::MaxRadius::Objective(oc_);
    const Timed t = sailtraj::Solve(oc_, objective, NlpBounds(), hessian, &X_);
    std::printf("max radius N=%d %s%s: r(tf) = %.9f, %d iterations, %.2f s, violation %.1e, %s\n",
                oc_.NumSegments(), ToString(hessian).c_str(), from ? " (from coarse)" : "", rf(),
                t.summary.iterations, t.seconds, t.summary.constraint_violation,
                t.summary.termination.c_str());
    return t;
  }
  double rf() const { return oc_.state(X_, oc_.NumSegments())[0]; }

 private:
  OdeCollocation oc_;
  Eigen::VectorXd X_;
};

TEST(OdeCollocationSolve, BrysonHoMaximumRadiusOrbitTransferReachesPublishedRadius) {
  // The exact Hessian: with the default L-BFGS one the 80-segment solve stops at IPOPT's
  // "acceptable" level (KKT error 2e-8 > tolerance 1e-8) after 74 iterations, at the same r(tf).
  // kExact is the hyper-dual Hessian here (every function is generic in the scalar).
  const NlpHessian hessian = NlpHessian::kExact;
  MaxRadiusProblem coarse(40), fine(80);
  const Timed coarse_solve = coarse.Solve(hessian);
  const Timed fine_solve = fine.Solve(hessian, &coarse);  // mesh continuation
  for (const Timed* t : {&coarse_solve, &fine_solve}) {
    EXPECT_TRUE(t->summary.converged) << t->summary.termination;
    EXPECT_EQ(t->summary.hessian_method, "analytic");
    EXPECT_TRUE(t->summary.second_order_certified) << t->summary.ToString();
    EXPECT_LE(t->summary.constraint_violation, 1e-9);
  }
  // The differenced Hessian reaches the same optimum (the two agree to its ~1e-7 error).
  MaxRadiusProblem by_differences(40);
  const Timed differences_solve = by_differences.Solve(NlpHessian::kDifferences);
  EXPECT_TRUE(differences_solve.summary.converged) << differences_solve.summary.termination;
  EXPECT_EQ(differences_solve.summary.hessian_method, "differences");
  EXPECT_NEAR(by_differences.rf(), coarse.rf(), 1e-8);
  // Bryson & Ho (and the PSOPT, GPOPS examples) print r(tf) = 1.5252; both meshes give 1.525278.
  EXPECT_NEAR(coarse.rf(), 1.5252, 1e-4);
  EXPECT_NEAR(fine.rf(), 1.5252, 1e-4);
  // The transcription converges (~h^4, the linear control's order in the objective): 40 and 80
  // graded segments agree to 1e-7 (uniform meshes: 20/40 differ by 1e-4, 80/160 by 2e-7).
  EXPECT_NEAR(coarse.rf(), fine.rf(), 1e-6);
}

// (p - sin p) / (1 - cos p) = ratio on (0, 2 pi): the left side increases from 0 to infinity.
double CycloidAngle(double ratio) {
  double lo = 1e-6, hi = 2 * std::numbers::pi - 1e-6;
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double p = 0.5 * (lo + hi);
    ((p - std::sin(p)) / (1 - std::cos(p)) < ratio ? lo : hi) = p;
  }
  return 0.5 * (lo + hi);
}

TEST(OdeCollocationSolve, BrachistochroneWithFreeFinalTimeFollowsTheCycloid) {
  // y measured downward, g = 1; end point (2, 1).
  constexpr double kG = 1.0, kXf = 2.0, kYf = 1.0;
  constexpr int kSegments = 20;
  const double pf = CycloidAngle(kXf / kYf);
  const double R = kYf / (1 - std::cos(pf));
  const double tf_star = pf * std::sqrt(R / kG);
  OdeCollocationSpec s;
  s.num_states = 3;  // x, y, v
  s.num_controls = 1;
  s.num_segments = kSegments;
  s.t0 = 0.0;
  s.tf = 2.0;  // guess
  s.free_tf = true;
  s.SetDynamics([=](const auto&, const auto* x, const auto* u, auto* f) {
    f[0] = x[2] * sin(u[0]);
    f[1] = x[2] * cos(u[0]);
    f[2] = kG * cos(u[0]);
  });
  s.boundary_conditions.push_back(OdeBoundaryCondition::Of(
      5, [=](const auto&, const auto* x0, const auto&, const auto* xf, auto* c) {
        c[0] = x0[0];
        c[1] = x0[1];
        c[2] = x0[2];
        c[3] = xf[0] - kXf;
        c[4] = xf[1] - kYf;
      }));
  const OdeCollocation oc(s);
  // Guess: the straight chord at constant angle, speed growing linearly.
  const double chord = std::atan2(kXf, kYf);
  Eigen::VectorXd X = oc.InitialGuess(
      [&](double t) {
        const double f = t / s.tf;
        return Eigen::Vector3d(kXf * f, kYf * f, std::sqrt(2 * kG * kYf) * f).eval();
      },
      [&](double) { return Eigen::VectorXd::Constant(1, chord); });
  NlpBounds bounds;
  bounds.x_lower = Eigen::VectorXd::Constant(oc.NumVariables(), -kInf);
  bounds.x_upper = Eigen::VectorXd::Constant(oc.NumVariables(), kInf);
  for (int i = 0; i < oc.NumNodes(); ++i) {
    bounds.x_lower[oc.ControlIndex(i)] = -std::numbers::pi;
    bounds.x_upper[oc.ControlIndex(i)] = std::numbers::pi;
  }
  bounds.x_lower[oc.TfIndex()] = 0.1;
  const OdeObjective objective = OdeObjective::Of(
      oc, [](const auto&, const auto*, const auto& tf, const auto*) { return tf; });
  // The exact (hyper-dual) Hessian; L-BFGS meets the tolerances here too.
  const Timed solve = Solve(oc, objective, bounds, NlpHessian::kExact, &X);
  EXPECT_EQ(solve.summary.hessian_method, "analytic");
  const double tf = oc.tf(X);
  double path_error = 0.0, angle_error = 0.0;
  const std::vector<double> t = oc.NodeTimes(X);
  for (int i = 0; i < oc.NumNodes(); ++i) {
    const double p = t[i] * std::sqrt(kG / R);
    const Eigen::VectorXd x = oc.state(X, i);
    path_error = std::max({path_error, std::abs(x[0] - R * (p - std::sin(p))),
                           std::abs(x[1] - R * (1 - std::cos(p)))});
    angle_error = std::max(angle_error, std::abs(oc.control(X, i)[0] - p / 2));
  }
  // Between the nodes: the segment polynomials and the linear control (theta = p / 2 is linear).
  double between_error = 0.0;
  for (int i = 0; i < oc.NumSegments(); ++i) {
    const double tm = 0.5 * (t[i] + t[i + 1]), p = tm * std::sqrt(kG / R);
    const Eigen::VectorXd x = oc.StateAt(X, tm);
    between_error = std::max({between_error, std::abs(x[0] - R * (p - std::sin(p))),
                              std::abs(x[1] - R * (1 - std::cos(p))),
                              std::abs(oc.ControlAt(X, tm)[0] - p / 2)});
  }
  std::printf(
      "brachistochrone N=%d: tf = %.15f, tf* = %.15f, |path| %.1e, |theta| %.1e, between %.1e, "
      "%d iterations, %.2f s, %s\n",
      kSegments, tf, tf_star, path_error, angle_error, between_error, solve.summary.iterations,
      solve.seconds, solve.summary.termination.c_str());
  EXPECT_TRUE(solve.summary.converged) << solve.summary.termination;
  EXPECT_LE(solve.summary.constraint_violation, 1e-9);
  // The cycloid is smooth: 20 order-12 segments carry ~1e-12 truncation, so the solver's
  // tolerances set these bounds.
  EXPECT_NEAR(tf, tf_star, 1e-8);
  EXPECT_LT(path_error, 1e-7);
  EXPECT_LT(angle_error, 1e-6);  // the control is the least determined: |theta| 6e-8 measured
  EXPECT_LT(between_error, 1e-6);
}

}  // namespace
}  // namespace sailtraj
