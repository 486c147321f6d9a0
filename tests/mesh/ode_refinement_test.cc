// Tests of mesh/ode_refinement.h: mesh refinement inside the optimisation on problems with
// known optima. The minimum-fuel double integrator (rest to rest over distance 1 in T = 3 with
// |u| <= 1) is bang-off-bang: u = +1 on [0, t1], 0 on [t1, T - t1], -1 after, with
// t1 = (T - sqrt(T^2 - 4)) / 2 = 0.381966 and fuel 2 t1 = 3 - sqrt(5); the refiner must put its
// segments at the two switches and find those times. Bryson & Ho's maximum-radius transfer and
// the Brachistochrone are smooth: there the objective's change decides the mesh.
#include "sailtraj/mesh/ode_refinement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "support/ode_test_problems.h"

namespace sailtraj {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kT = 3.0;

std::vector<double> Uniform(int segments) {
  std::vector<double> s;
  for (int i = 0; i <= segments; ++i) s.push_back(static_cast<double>(i) / segments);
  return s;
}

// x'' = u+ - u-, 0 <= u+-, u- <= 1, min int (u+ + u-) dt, x: 0 -> 1, v: 0 -> 0 in T.
OdeProblem MinimumFuelDoubleIntegrator() {
  OdeProblem p;
  p.spec = [](const std::vector<double>&) {
    OdeCollocationSpec s;
    s.num_states = 2;
    s.num_controls = 2;
    s.t0 = 0.0;
    s.tf = kT;
    s.SetDynamics([](const auto&, const auto* x, const auto* u, auto* f) {
      f[0] = x[1];
      f[1] = u[0] - u[1];
    });
    s.boundary_conditions.push_back(OdeBoundaryCondition::Of(
        4, [](const auto&, const auto* x0, const auto&, const auto* xf, auto* c) {
          c[0] = x0[0];
          c[1] = x0[1];
          c[2] = xf[0] - 1.0;
          c[3] = xf[1];
        }));
    return s;
  };
  p.objective = [](const OdeCollocation& oc) {
    return std::make_unique<OdeObjective>(OdeObjective::Of(
        oc, nullptr, [](const auto&, const auto*, const auto* u) { return u[0] + u[1]; }));
  };
  p.bounds = [](const OdeCollocation& oc) {
    NlpBounds b;
    b.x_lower = Eigen::VectorXd::Constant(oc.NumVariables(), -kInf);
    b.x_upper = Eigen::VectorXd::Constant(oc.NumVariables(), kInf);
    for (int i = 0; i < oc.NumNodes(); ++i)
      for (int k = 0; k < 2; ++k) {
        b.x_lower[oc.ControlIndex(i) + k] = 0.0;
        b.x_upper[oc.ControlIndex(i) + k] = 1.0;
      }
    return b;
  };
  return p;
}

Eigen::VectorXd StraightLine(const OdeCollocation& oc) {
  return oc.InitialGuess([](double t) { return Eigen::Vector2d(t / kT, 1.0 / kT).eval(); },
                         [](double) { return Eigen::Vector2d(0.1, 0.1).eval(); });
}

// The time where control k of the linear interpolant crosses `level`, from above (falling)
// or below (rising), searched from `from`; NaN when it does not.
double Crossing(const OdeCollocation& oc, const Eigen::VectorXd& X, int k, double level,
                bool falling, double from) {
  const std::vector<double> t = oc.NodeTimes(X);
  for (int i = 0; i < oc.NumSegments(); ++i) {
    if (t[i] < from) continue;
    const double a = oc.control(X, i)[k] - level, b = oc.control(X, i + 1)[k] - level;
    if ((falling && a >= 0 && b < 0) || (!falling && a <= 0 && b > 0))
      return t[i] + (t[i + 1] - t[i]) * a / (a - b);
  }
  return NAN;
}

TEST(OdeRefinement, PlacesSegmentsAtTheSwitchesOfABangOffBangOptimum) {
  OdeRefinementOptions o;
  o.min_switch_fraction = 1e-6;  // switch segments down to 3e-6 time units
  // A switch time is ill-conditioned against the fuel (an error dt costs ~dt^2): IPOPT's
  // default 1e-8 leaves ~3e-7 of fuel noise, so switch times ~5e-4 apart and meshes whose
  // fuel differs by more than 1e-7. 1e-10 makes both a few 1e-6.
  o.nlp.tolerance = 1e-10;
  o.nlp.acceptable_iterations = 0;  // iterate to the tolerance, never stop "acceptable"
  const OdeRefinementResult r = SolveWithMeshRefinement(
      MinimumFuelDoubleIntegrator(), Uniform(10), StraightLine, o, [](const OdeMeshRecord& m) {
        std::printf("  %d segments: %s, %d it, J %.12f, %d switch segments, worst %.1e, %.2f s\n",
                    m.segments, m.converged ? "converged" : "FAILED", m.iterations, m.objective,
                    m.switch_segments, m.max_error, m.seconds);
      });
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.partial);
  const double t1 = (kT - std::sqrt(kT * kT - 4.0)) / 2.0;
  const OdeCollocation& oc = *r.collocation;
  // u+ falls from 1 at t1; u- rises to 1 at T - t1 (the crossing of the level 1/2).
  const double off = Crossing(oc, r.x, 0, 0.5, /*falling=*/true, 0.0);
  const double on = Crossing(oc, r.x, 1, 0.5, /*falling=*/false, 0.0);
  std::printf(
      "bang-off-bang: %d segments, %zu meshes, fuel %.12f (closed form %.12f), switches "
      "%.7f / %.7f (closed form %.7f / %.7f), %.2f s\n",
      oc.NumSegments(), r.meshes.size(), r.nlp.objective, 2 * t1, off, on, t1, kT - t1, r.wall_s);
  // The switches are bracketed by segments of at most 3e-6: their times to a few of those; the
  // fuel's excess is the ramps' over such segments plus IPOPT's tolerance.
  EXPECT_NEAR(off, t1, 1e-5);
  EXPECT_NEAR(on, kT - t1, 1e-5);
  EXPECT_NEAR(r.nlp.objective, 2 * t1, 1e-7);
  // Refined at the switches only: far fewer segments than a uniform mesh of 3e-5.
  EXPECT_LT(oc.NumSegments(), 200);
  // The re-propagation of every segment (exact here: the dynamics are linear).
  for (double e : SegmentErrors(oc, r.x)) EXPECT_LE(e, 1e-9);
  // And of the whole trajectory from x(0): it reaches the boundary condition x = 1, v = 0.
  Eigen::VectorXd end;
  ASSERT_TRUE(PropagateTrajectory(oc, r.x, &end));
  EXPECT_NEAR(end[0], 1.0, 1e-9);
  EXPECT_NEAR(end[1], 0.0, 1e-9);
}

// A smooth problem: no switches, every segment re-propagates from the first mesh, so the
// objective's change between two meshes decides: each mesh is bisected until r(tf) moves by
// less than 1e-7 relative (the linear control's error in r(tf) falls ~h^4).
TEST(OdeRefinement, BrysonHoRefinesUntilTheObjectiveSettles) {
  OdeProblem p;
  p.spec = test::MaxRadius::Spec;
  p.objective = [](const OdeCollocation& oc) {
    return std::make_unique<OdeObjective>(test::MaxRadius::Objective(oc));
  };
  p.bounds = [](const OdeCollocation&) { return NlpBounds(); };
  OdeRefinementOptions o;
  o.nlp.hessian = NlpHessian::kExact;
  const OdeRefinementResult r = SolveWithMeshRefinement(
      p, test::MaxRadius::GradedMesh(20), test::MaxRadius::Guess, o, [](const OdeMeshRecord& m) {
        std::printf("  %d segments: %s, %d it, r(tf) %.10f, worst mismatch %.1e, %.2f s\n",
                    m.segments, m.converged ? "converged" : "FAILED", m.iterations, -m.objective,
                    m.max_error, m.seconds);
      });
  ASSERT_TRUE(r.ok()) << r.message;
  const double rf = -r.nlp.objective;
  EXPECT_NEAR(rf, 1.525278, 2e-6);  // PSOPT's and GPOPS-II's 1.525278 (Bryson & Ho: 1.5252)
  ASSERT_GE(r.meshes.size(), 2u);
  const double before = -r.meshes[r.meshes.size() - 2].objective;
  EXPECT_LE(std::abs(rf - before), 1e-7 * rf);
  for (double e : SegmentErrors(*r.collocation, r.x)) EXPECT_LE(e, 1e-9);
  EXPECT_EQ(r.nlp.hessian_method, "analytic");
}

// The later meshes warm-started from the moved multipliers too (carry_multipliers, D160), on
// the bang-off-bang problem, whose control bounds' multipliers are what a primal-only warm
// start loses: fewer iterations on the refined meshes, to the same fuel.
TEST(OdeRefinement, CarryingTheMultipliersSavesIterations) {
  OdeRefinementResult r[2];
  int refined_iterations[2] = {0, 0};
  for (int carry = 0; carry < 2; ++carry) {
    OdeRefinementOptions o;
    o.nlp.tolerance = 1e-10;  // as PlacesSegmentsAtTheSwitchesOfABangOffBangOptimum
    o.nlp.acceptable_iterations = 0;
    o.carry_multipliers = carry;
    r[carry] = SolveWithMeshRefinement(
        MinimumFuelDoubleIntegrator(), Uniform(10), StraightLine, o, [](const OdeMeshRecord& m) {
          std::printf("    %d segments: %d it, J %.12f\n", m.segments, m.iterations, m.objective);
        });
    ASSERT_TRUE(r[carry].ok()) << r[carry].message;
    for (size_t k = 1; k < r[carry].meshes.size(); ++k)
      refined_iterations[carry] += r[carry].meshes[k].iterations;
    std::printf(
        "  carry_multipliers %d: %zu meshes, %d segments, %d iterations after the first "
        "mesh, fuel %.12f\n",
        carry, r[carry].meshes.size(), r[carry].collocation->NumSegments(),
        refined_iterations[carry], r[carry].nlp.objective);
  }
  EXPECT_LT(refined_iterations[1], refined_iterations[0]);
  // Both at the closed form within PlacesSegmentsAtTheSwitchesOfABangOffBangOptimum's 1e-7.
  const double t1 = (kT - std::sqrt(kT * kT - 4.0)) / 2.0;
  EXPECT_NEAR(r[1].nlp.objective, 2 * t1, 1e-7);
  EXPECT_NEAR(r[1].nlp.objective, r[0].nlp.objective, 1e-7);
  EXPECT_EQ(r[1].multipliers.constraints.size(), r[1].collocation->NumConstraints());
}

TEST(OdeRefinement, AFailedSolveIsNotASolution) {
  OdeRefinementOptions o;
  o.nlp.max_iterations = 2;
  const OdeRefinementResult r =
      SolveWithMeshRefinement(MinimumFuelDoubleIntegrator(), Uniform(10), StraightLine, o);
  EXPECT_EQ(r.status, Status::kNotConverged);
  EXPECT_FALSE(r.partial);
  EXPECT_EQ(r.collocation, nullptr);
  EXPECT_NE(r.message.find("did not converge"), std::string::npos) << r.message;
}

TEST(OdeRefinement, RejectsInvalidOptionsNamingTheField) {
  OdeRefinementOptions o;
  o.state_tolerance = -1;
  const OdeRefinementResult r =
      SolveWithMeshRefinement(MinimumFuelDoubleIntegrator(), Uniform(10), StraightLine, o);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("state_tolerance -1"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace sailtraj
