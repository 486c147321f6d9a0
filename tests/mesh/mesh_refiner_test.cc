// Tests of mesh/mesh_refiner.h: the 7th-derivative estimate against a closed form, the
// equidistribution of the error after refinement, the reduction of the true error (against a
// tight DOP853 propagation), and phase boundaries kept as nodes.
#include "sailtraj/mesh/mesh_refiner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/trajectory_guess.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {
namespace {

std::vector<double> Linspace(double a, double b, int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = a + (b - a) * i / (n - 1);
  t.back() = b;
  return t;
}

// Eccentric inclined orbit about the Earth: strongly non-uniform error on a uniform mesh.
State6d EarthArcX0() {
  State6d x0;
  x0 << 0.1 - kMuEarthMoon, 0, 0, 0, 3.6, 1.5;
  return x0;
}
constexpr double kArcTf = 2.5;
// Refinement passes (solve, refine, solve ...): measured spread max/min e_i 117, 3.3, 1.4.
constexpr int kPasses = 3;

SailTrajectory Propagate(const State6d& x0, double tf, double rtol) {
  PropagatorOptions o;
  o.rtol = o.atol = rtol;
  SailOffSteering off;
  return PropagateSail(SailModel(), off, 0.0, x0, tf, {}, o);
}

TranscriptionSpec BallisticSpec(const std::vector<std::vector<double>>& phase_times) {
  TranscriptionSpec spec;
  for (const auto& t : phase_times) {
    PhaseSpec ph;
    ph.t = t;
    ph.control = ControlMode::kNone;
    ph.path = PathConstraintOptions::None();
    spec.phases.push_back(ph);
  }
  spec.point_constraints.push_back({{0, 0}, std::make_shared<FixedStateConstraint>(EarthArcX0())});
  return spec;
}

GaussNewtonSummary SolveTight(const Transcription& tr, Eigen::VectorXd* X) {
  GaussNewtonOptions o;
  o.constraint_tolerance = 1e-13;
  return Solve(tr, o, X);
}

TEST(MeshRefiner, SeventhDerivativeOfAPolynomialArc) {
  // Free fall is not polynomial in the CR3BP, but the estimate's y_i must match the exact
  // 7th derivative of the segment polynomial: check it against finite differences of
  // InterpolateState (8th-order difference table of a degree-7 polynomial is exact).
  Transcription tr(BallisticSpec({Linspace(0.0, 1.0, 5)}));
  const SailTrajectory g = Propagate(EarthArcX0(), 1.0, 1e-10);
  Eigen::VectorXd X = tr.InitialGuess(DenseStateFunction(g));
  const auto est = EstimateSegmentErrors(tr, X);
  for (int i = 0; i < 4; ++i) {
    const double t0 = tr.time(0, i), dt = tr.time_step(0, i), h = dt / 7;
    // 7th forward difference over 8 points of the segment / h^7 = p^(7) exactly.
    State6d d7 = State6d::Zero();
    double binom = 1;
    for (int k = 0; k <= 7; ++k) {
      d7 += ((7 - k) % 2 ? -1.0 : 1.0) * binom * tr.InterpolateState(X, 0, t0 + k * h);
      binom = binom * (7 - k) / (k + 1);
    }
    d7 /= std::pow(h, 7);
    const State6d y = est[0].seventh_derivative[i];
    // Differencing loses ~2^7 * eps * |x| / h^7 (h = 0.036): ~1e-4 relative to |y| ~ 1e5.
    EXPECT_LT((d7 - y).cwiseAbs().maxCoeff(), 1e-6 * y.cwiseAbs().maxCoeff() + 1e-3)
        << "segment " << i;
  }
}

TEST(MeshRefiner, EquidistributesAndReducesTheError) {
  const int n = 48;
  Transcription tr(BallisticSpec({Linspace(0.0, kArcTf, n + 1)}));
  Eigen::VectorXd X = tr.InitialGuess(DenseStateFunction(Propagate(EarthArcX0(), kArcTf, 1e-8)));
  ASSERT_TRUE(SolveTight(tr, &X).converged());
  const State6d ref = Propagate(EarthArcX0(), kArcTf, 1e-14).x.back();
  const double true_before = (tr.state(X, 0, n) - ref).cwiseAbs().maxCoeff();
  const auto est_before = EstimateSegmentErrors(tr, X)[0];

  MeshRefinerOptions opt;
  opt.num_segments = n;  // same size: only the distribution changes
  // Several passes (the paper refines after every solve): the first estimate comes from an
  // under-resolved perigee, later ones from meshes that resolve it.
  RefinedMesh rm = RefineMesh(tr, X, opt);
  ASSERT_EQ(rm.segments_per_phase[0], n);
  Eigen::VectorXd X2 = rm.guess;
  ASSERT_TRUE(SolveTight(*rm.transcription, &X2).converged());
  std::string passes;
  for (int pass = 1; pass < kPasses; ++pass) {
    const auto e = EstimateSegmentErrors(*rm.transcription, X2)[0];
    char b[96];
    std::snprintf(b, sizeof b, "pass %d: spread %.3g max %.3g; ", pass,
                  *std::max_element(e.error.begin(), e.error.end()) /
                      *std::min_element(e.error.begin(), e.error.end()),
                  e.MaxError());
    passes += b;
    RefinedMesh next = RefineMesh(*rm.transcription, X2, opt);
    X2 = next.guess;
    rm = std::move(next);
    ASSERT_TRUE(SolveTight(*rm.transcription, &X2).converged());
  }
  RecordProperty("passes", passes);
  const double true_after = (rm.transcription->state(X2, 0, n) - ref).cwiseAbs().maxCoeff();
  const auto est_after = EstimateSegmentErrors(*rm.transcription, X2)[0];

  const auto [emin0, emax0] = std::minmax_element(est_before.error.begin(), est_before.error.end());
  const auto [emin1, emax1] = std::minmax_element(est_after.error.begin(), est_after.error.end());
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "uniform: e in [%.2e, %.2e], true %.2e; refined: e in [%.2e, %.2e], "
                "predicted %.2e, true %.2e",
                *emin0, *emax0, true_before, *emin1, *emax1, rm.predicted_error, true_after);
  RecordProperty("refinement", buf);
  // On the uniform mesh the estimate spans many decades (perigee vs apogee).
  EXPECT_GT(*emax0 / *emin0, 1e3) << buf;
  // After the passes the spread is a small factor: e ~ (dt * theta^(1/8))^8, so a 10-15%
  // mismatch between the old-mesh density and the new solution's (the estimate is a
  // piecewise-constant, one-sided-at-the-ends difference quotient) gives 1.15^8 ~ 3.
  EXPECT_LT(*emax1 / *emin1, 3.0) << buf;
  EXPECT_LT(*emax1, *emax0) << buf;
  // The true error falls with the same number of variables.
  EXPECT_LT(true_after, 1e-3 * true_before) << buf;  // measured 4e-4 -> 1e-8
}

TEST(MeshRefiner, ToleranceModeMeetsItsPrediction) {
  Transcription tr(BallisticSpec({Linspace(0.0, kArcTf, 41)}));
  Eigen::VectorXd X = tr.InitialGuess(DenseStateFunction(Propagate(EarthArcX0(), kArcTf, 1e-8)));
  ASSERT_TRUE(SolveTight(tr, &X).converged());
  MeshRefinerOptions opt;
  opt.tolerance = 1e-13;
  RefinedMesh rm = RefineMesh(tr, X, opt);
  EXPECT_LE(rm.predicted_error, 1e-13);
  EXPECT_GT(rm.segments_per_phase[0], 40);
  Eigen::VectorXd X2 = rm.guess;
  ASSERT_TRUE(SolveTight(*rm.transcription, &X2).converged());
  RefinedMesh rm2 = RefineMesh(*rm.transcription, X2, opt);  // second pass
  X2 = rm2.guess;
  ASSERT_TRUE(SolveTight(*rm2.transcription, &X2).converged());
  const auto est = EstimateSegmentErrors(*rm2.transcription, X2)[0];
  RecordProperty("segments", std::to_string(rm.segments_per_phase[0]) + ", " +
                                 std::to_string(rm2.segments_per_phase[0]));
  RecordProperty("max_error_after", std::to_string(est.MaxError() * 1e13) + "e-13");
  // The re-estimated errors are within the equidistribution spread (x3) of the target.
  EXPECT_LT(est.MaxError(), 3e-13);
  opt.max_segments = 10;  // the cap wins
  EXPECT_LE(RefineMesh(tr, X, opt).segments_per_phase[0], 10);
  opt.tolerance = -1;
  EXPECT_THROW(RefineMesh(tr, X, opt), std::invalid_argument);
}

TEST(MeshRefiner, PhaseBoundariesStayNodes) {
  const double tb = 0.9;
  Transcription tr(BallisticSpec({Linspace(0.0, tb, 25), Linspace(tb, kArcTf, 25)}));
  Eigen::VectorXd X = tr.InitialGuess(DenseStateFunction(Propagate(EarthArcX0(), kArcTf, 1e-8)));
  ASSERT_TRUE(SolveTight(tr, &X).converged());
  MeshRefinerOptions opt;
  opt.num_segments = 60;
  RefinedMesh rm = RefineMesh(tr, X, opt);
  const Transcription& nt = *rm.transcription;
  ASSERT_EQ(nt.NumPhases(), 2);
  EXPECT_EQ(nt.time(0, nt.NumNodes(0) - 1), tb);
  EXPECT_EQ(nt.time(1, 0), tb);
  EXPECT_EQ(nt.time(1, nt.NumNodes(1) - 1), kArcTf);
  EXPECT_NEAR(rm.segments_per_phase[0] + rm.segments_per_phase[1], 60, 1);
  // Continuity at the boundary holds in the re-interpolated guess (both sides evaluate the
  // same old polynomials at the same time), and the new mesh solves.
  EXPECT_LT(
      (nt.state(rm.guess, 0, nt.NumNodes(0) - 1) - nt.state(rm.guess, 1, 0)).cwiseAbs().maxCoeff(),
      1e-12);
  Eigen::VectorXd X2 = rm.guess;
  EXPECT_TRUE(SolveTight(nt, &X2).converged());
}

// ResampleSolution onto the mesh the solution was solved on gives the solution back: the
// Hermite polynomials interpolate the nodes and the internal points exactly (to rounding);
// onto a different mesh it keeps the values at the shared times and re-solves there, and a
// transcription with other phases is refused.
TEST(MeshRefiner, ResampleOntoTheSameMeshIsTheIdentity) {
  Transcription tr(BallisticSpec({Linspace(0.0, 0.9, 25), Linspace(0.9, kArcTf, 25)}));
  Eigen::VectorXd X = tr.InitialGuess(DenseStateFunction(Propagate(EarthArcX0(), kArcTf, 1e-8)));
  ASSERT_TRUE(SolveTight(tr, &X).converged());
  const Eigen::VectorXd same = ResampleSolution(tr, X, tr);
  ASSERT_EQ(same.size(), X.size());
  EXPECT_LE((same - X).cwiseAbs().maxCoeff(), 1e-12 * X.cwiseAbs().maxCoeff());
  Transcription other(BallisticSpec({Linspace(0.0, 0.9, 31), Linspace(0.9, kArcTf, 19)}));
  Eigen::VectorXd moved = ResampleSolution(tr, X, other);
  // The new nodes carry the old polynomials: equal at the shared times (start, boundary, end).
  EXPECT_LE((other.state(moved, 0, 0) - tr.state(X, 0, 0)).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LE((other.state(moved, 1, 0) - tr.state(X, 1, 0)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((other.state(moved, 1, 18) - tr.state(X, 1, 24)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(SolveTight(other, &moved).converged());
  Transcription one_phase(BallisticSpec({Linspace(0.0, kArcTf, 49)}));
  EXPECT_THROW(ResampleSolution(tr, X, one_phase), std::invalid_argument);
}

}  // namespace
}  // namespace sailtraj
