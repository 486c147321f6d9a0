// Tests of solver/sparse_linear_solver.h and solver/normal_matrix.h: every backend's step is
// the pseudo-inverse solution (Eigen's CompleteOrthogonalDecomposition), the symbolic
// analysis is reused while the pattern holds, and rank deficiency is a status.
#include "sailtraj/solver/sparse_linear_solver.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "sailtraj/solver/internal/normal_matrix.h"
#include "support/synthetic_jacobian.h"

namespace sailtraj {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::VectorXd RandomVector(int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = u(rng);
  return v;
}

// Same pattern, new values.
SparseMatrixd Revalue(const SparseMatrixd& j, unsigned seed) {
  SparseMatrixd out = j;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int p = 0; p < out.nonZeros(); ++p) out.valuePtr()[p] += 0.5 * u(rng);
  return out;
}

// The reference: minimum-norm solution of J dx = -f by complete orthogonal decomposition.
Eigen::VectorXd PseudoInverseStep(const SparseMatrixd& j, const Eigen::VectorXd& f) {
  const Eigen::MatrixXd dense(j);
  return dense.completeOrthogonalDecomposition().solve(-f);
}

double Condition(const SparseMatrixd& j) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd{Eigen::MatrixXd(j)};
  const Eigen::VectorXd s = svd.singularValues();
  return s[0] / s[s.size() - 1];
}

TEST(NormalMatrixTest, LowerAndFullMatchEigenProduct) {
  const SparseMatrixd j = MakeSyntheticTranscriptionJacobian(4, 0.57, 11);
  const Eigen::MatrixXd reference = Eigen::MatrixXd(j) * Eigen::MatrixXd(j).transpose();
  for (auto storage : {NormalMatrixBuilder::Storage::kLower, NormalMatrixBuilder::Storage::kFull}) {
    NormalMatrixBuilder builder;
    builder.Analyze(j, storage);
    builder.Compute(j);
    Eigen::MatrixXd built = Eigen::MatrixXd(builder.ToSparse());
    Eigen::MatrixXd expected = reference;
    if (storage == NormalMatrixBuilder::Storage::kLower) {
      expected = reference.triangularView<Eigen::Lower>();
    }
    // Same products summed in a different order: rounding of ~37 terms of size <= 9.
    EXPECT_LE((built - expected).cwiseAbs().maxCoeff(), 1e-13);
    // Refill with new values on the same pattern (no new Analyze).
    const SparseMatrixd j2 = Revalue(j, 5);
    builder.Compute(j2);
    Eigen::MatrixXd expected2 = Eigen::MatrixXd(j2) * Eigen::MatrixXd(j2).transpose();
    if (storage == NormalMatrixBuilder::Storage::kLower) {
      expected2 = Eigen::MatrixXd(expected2.triangularView<Eigen::Lower>());
    }
    EXPECT_LE((Eigen::MatrixXd(builder.ToSparse()) - expected2).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(NormalMatrixTest, FullPatternIsSymmetricAndSorted) {
  const SparseMatrixd j = MakeSyntheticTranscriptionJacobian(3, 0.3, 2);
  NormalMatrixBuilder builder;
  builder.Analyze(j, NormalMatrixBuilder::Storage::kFull);
  for (int c = 0; c < builder.size(); ++c) {
    for (int p = builder.col_ptr()[c] + 1; p < builder.col_ptr()[c + 1]; ++p) {
      ASSERT_LT(builder.row_index()[p - 1], builder.row_index()[p]) << "column " << c;
    }
  }
  builder.Compute(j);
  const Eigen::MatrixXd a = Eigen::MatrixXd(builder.ToSparse());
  EXPECT_EQ((a - a.transpose()).cwiseAbs().maxCoeff(), 0.0);  // mirrored copies, bit equal
}

class BackendTest : public ::testing::TestWithParam<LinearSolverType> {};

TEST_P(BackendTest, StepIsPseudoInverseSolution) {
  const SparseMatrixd j = MakeSyntheticTranscriptionJacobian(3, 0.57, 7);
  ASSERT_LT(j.rows(), j.cols());
  const Eigen::VectorXd f = RandomVector(static_cast<int>(j.rows()), 3);
  auto solver = CreateMinNormLinearSolver(GetParam());
  ASSERT_NE(solver, nullptr);
  EXPECT_EQ(solver->type(), GetParam());
  std::string message;
  ASSERT_EQ(solver->Analyze(j, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
  Eigen::VectorXd dx;
  ASSERT_EQ(solver->Solve(f, &dx, &message), LinearSolverStatus::kSuccess) << message;
  const Eigen::VectorXd expected = PseudoInverseStep(j, f);
  // Normal equations lose cond(J)^2 * eps; the factor 100 covers the size-dependent constants.
  const double cond = Condition(j);
  const double tolerance = 100.0 * cond * cond * kEps;
  ASSERT_LT(tolerance, 1e-8) << "test matrix too ill-conditioned: cond " << cond;
  EXPECT_LE((dx - expected).norm() / expected.norm(), tolerance);
  // J dx = -f to the same accuracy (the defining equation, Eq. 52).
  EXPECT_LE((j * dx + f).norm() / f.norm(), tolerance);
}

TEST_P(BackendTest, AllBackendsAgreeOnLargerTranscriptionShape) {
  const SparseMatrixd j = MakeSyntheticTranscriptionJacobian(20, 0.57, 21);
  const Eigen::VectorXd f = RandomVector(static_cast<int>(j.rows()), 4);
  auto solver = CreateMinNormLinearSolver(GetParam());
  auto reference = CreateMinNormLinearSolver(LinearSolverType::kDense);
  std::string message;
  Eigen::VectorXd dx;
  Eigen::VectorXd dx_reference;
  ASSERT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Solve(f, &dx, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(reference->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(reference->Solve(f, &dx_reference, &message), LinearSolverStatus::kSuccess);
  const double cond = Condition(j);
  EXPECT_LE((dx - dx_reference).norm() / dx_reference.norm(), 100.0 * cond * cond * kEps);
}

TEST_P(BackendTest, SecondFactorizeReusesAnalysis) {
  const SparseMatrixd j1 = MakeSyntheticTranscriptionJacobian(4, 0.57, 8);
  const SparseMatrixd j2 = Revalue(j1, 9);
  const Eigen::VectorXd f = RandomVector(static_cast<int>(j1.rows()), 10);
  auto solver = CreateMinNormLinearSolver(GetParam());
  std::string message;
  Eigen::VectorXd dx;
  ASSERT_EQ(solver->Analyze(j1, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Factorize(j1, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Analyze(j2, &message), LinearSolverStatus::kSuccess);  // same pattern
  ASSERT_EQ(solver->Factorize(j2, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Solve(f, &dx, &message), LinearSolverStatus::kSuccess) << message;
  EXPECT_EQ(solver->statistics().num_analyses, 1);
  EXPECT_EQ(solver->statistics().num_factorizations, 2);
  const double cond = Condition(j2);
  const Eigen::VectorXd expected = PseudoInverseStep(j2, f);
  EXPECT_LE((dx - expected).norm() / expected.norm(), 100.0 * cond * cond * kEps);

  // A different pattern (one more segment) is re-analysed automatically.
  const SparseMatrixd j3 = MakeSyntheticTranscriptionJacobian(5, 0.57, 12);
  const Eigen::VectorXd f3 = RandomVector(static_cast<int>(j3.rows()), 13);
  ASSERT_EQ(solver->Factorize(j3, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Solve(f3, &dx, &message), LinearSolverStatus::kSuccess) << message;
  EXPECT_EQ(solver->statistics().num_analyses, 2);
  const double cond3 = Condition(j3);
  const Eigen::VectorXd expected3 = PseudoInverseStep(j3, f3);
  EXPECT_LE((dx - expected3).norm() / expected3.norm(), 100.0 * cond3 * cond3 * kEps);
}

TEST_P(BackendTest, RowScalingDoesNotChangeTheStep) {
  // Constraints in wildly different units: rows scaled by 1e-6 .. 1e6 (J J^T spans 1e24).
  const SparseMatrixd j = MakeSyntheticTranscriptionJacobian(3, 0.57, 18);
  const Eigen::VectorXd f = RandomVector(static_cast<int>(j.rows()), 19);
  Eigen::VectorXd scale(j.rows());
  for (int i = 0; i < j.rows(); ++i) scale[i] = std::pow(10.0, (i % 13) - 6.0);
  const SparseMatrixd scaled_j = scale.asDiagonal() * j;
  const Eigen::VectorXd scaled_f = scale.cwiseProduct(f);
  auto solver = CreateMinNormLinearSolver(GetParam());
  std::string message;
  Eigen::VectorXd dx;
  ASSERT_EQ(solver->Factorize(scaled_j, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Solve(scaled_f, &dx, &message), LinearSolverStatus::kSuccess) << message;
  // The minimum-norm solution of D J dx = -D f is that of J dx = -f; equilibration recovers
  // the unscaled problem up to the rounding of the scaling (powers of ten: ~1 ulp per entry).
  const Eigen::VectorXd expected = PseudoInverseStep(j, f);
  const double cond = Condition(j);
  EXPECT_LE((dx - expected).norm() / expected.norm(), 100.0 * cond * cond * kEps);
}

TEST_P(BackendTest, DuplicateRowIsSingular) {
  SparseMatrixd j = MakeSyntheticTranscriptionJacobian(3, 0.57, 14);
  // Make row 1 a copy of row 0: J rank deficient, J J^T exactly singular.
  Eigen::MatrixXd dense(j);
  dense.row(1) = dense.row(0);
  j = dense.sparseView();
  j.makeCompressed();
  auto solver = CreateMinNormLinearSolver(GetParam());
  std::string message;
  EXPECT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kSingular) << message;
  EXPECT_FALSE(message.empty());
  Eigen::VectorXd dx;
  EXPECT_EQ(solver->Solve(Eigen::VectorXd::Ones(j.rows()), &dx, &message),
            LinearSolverStatus::kInvalidInput);  // no valid factorization to solve with
}

TEST_P(BackendTest, EmptyRowIsSingular) {
  Eigen::MatrixXd dense = Eigen::MatrixXd(MakeSyntheticTranscriptionJacobian(3, 0.57, 15));
  dense.row(5).setZero();
  SparseMatrixd j = dense.sparseView();
  j.makeCompressed();
  auto solver = CreateMinNormLinearSolver(GetParam());
  std::string message;
  EXPECT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kSingular) << message;
}

TEST_P(BackendTest, BadInputIsAStatus) {
  auto solver = CreateMinNormLinearSolver(GetParam());
  std::string message;
  // More rows than columns: no minimum-norm step.
  const SparseMatrixd tall = MakeSyntheticTranscriptionJacobian(3, 0.57, 16).transpose();
  EXPECT_EQ(solver->Analyze(SparseMatrixd(tall), &message), LinearSolverStatus::kInvalidInput);
  EXPECT_NE(message.find("rows <= columns"), std::string::npos) << message;
  // Solve before any Factorize.
  Eigen::VectorXd dx;
  EXPECT_EQ(solver->Solve(Eigen::VectorXd::Ones(3), &dx, &message),
            LinearSolverStatus::kInvalidInput);
  // NaN in the Jacobian values.
  SparseMatrixd j = MakeSyntheticTranscriptionJacobian(3, 0.57, 17);
  j.valuePtr()[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kNonFinite);
  // Wrong right-hand side length after a good factorization.
  j.valuePtr()[7] = 0.5;
  ASSERT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
  EXPECT_EQ(solver->Solve(Eigen::VectorXd::Ones(j.rows() + 1), &dx, &message),
            LinearSolverStatus::kInvalidInput);
}

INSTANTIATE_TEST_SUITE_P(AllBackends, BackendTest,
                         ::testing::Values(LinearSolverType::kUmfpack, LinearSolverType::kCholmod,
                                           LinearSolverType::kSpqr, LinearSolverType::kDense,
                                           LinearSolverType::kEnvelope),
                         [](const ::testing::TestParamInfo<LinearSolverType>& info) {
                           return ToString(info.param);
                         });

// SPQR's semi-normal step (R only, one refinement step) gives the QR step: on the synthetic
// transcription shape and on a row-scaled copy with cond(J) ~ 1e5, where the plain
// semi-normal equations (cond^2 eps ~ 2e-6) would not, both steps agree with the
// pseudo-inverse to 100 cond eps.
TEST(SpqrSemiNormalTest, RefinedSemiNormalStepMatchesTheQrStep) {
  SparseMatrixd j = MakeSyntheticTranscriptionJacobian(6, 0.57, 5);
  for (int pass = 0; pass < 2; ++pass) {
    if (pass == 1) {
      // Columns scaled over five decades: J's conditioning without a dependent row.
      for (int c = 0; c < j.cols(); ++c)
        for (SparseMatrixd::InnerIterator it(j, c); it; ++it)
          it.valueRef() *= std::pow(10.0, -5.0 * c / (j.cols() - 1));
    }
    const Eigen::VectorXd f = RandomVector(static_cast<int>(j.rows()), 8);
    const Eigen::VectorXd expected = PseudoInverseStep(j, f);
    const double cond = Condition(j);
    LinearSolverOptions options;
    options.equilibrate_rows = false;  // keep the conditioning the test built
    options.spqr_semi_normal = true;
    auto csne = CreateMinNormLinearSolver(LinearSolverType::kSpqr, options);
    options.spqr_semi_normal = false;
    auto qr = CreateMinNormLinearSolver(LinearSolverType::kSpqr, options);
    std::string message;
    Eigen::VectorXd dx_csne, dx_qr;
    ASSERT_EQ(csne->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
    ASSERT_EQ(csne->Solve(f, &dx_csne, &message), LinearSolverStatus::kSuccess) << message;
    ASSERT_EQ(qr->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
    ASSERT_EQ(qr->Solve(f, &dx_qr, &message), LinearSolverStatus::kSuccess) << message;
    const double tolerance = 100.0 * cond * kEps;
    EXPECT_LE((dx_qr - expected).norm() / expected.norm(), tolerance) << "cond " << cond;
    EXPECT_LE((dx_csne - expected).norm() / expected.norm(), tolerance) << "cond " << cond;
    EXPECT_LE((j * dx_csne + f).norm() / f.norm(), tolerance) << "cond " << cond;
    if (pass == 1) {
      EXPECT_GT(cond, 1e4);  // the hard case is hard
    }
  }
}

// The envelope Cholesky's refined semi-normal step is as accurate as QR's: on the column-scaled
// transcription shape (cond(J) > 1e4, where one semi-normal solve alone loses cond^2 eps ~ 1e-7)
// it matches the pseudo-inverse to 100 cond eps, without falling back to SPQR.
TEST(EnvelopeSolverTest, RefinedStepMatchesThePseudoInverseWithoutFallback) {
  SparseMatrixd j = MakeSyntheticTranscriptionJacobian(12, 0.57, 6);
  for (int c = 0; c < j.cols(); ++c)
    for (SparseMatrixd::InnerIterator it(j, c); it; ++it)
      it.valueRef() *= std::pow(10.0, -5.0 * c / (j.cols() - 1));
  const Eigen::VectorXd f = RandomVector(static_cast<int>(j.rows()), 9);
  const double cond = Condition(j);
  ASSERT_GT(cond, 1e4);
  LinearSolverOptions options;
  options.equilibrate_rows = false;
  auto solver = CreateMinNormLinearSolver(LinearSolverType::kEnvelope, options);
  std::string message;
  Eigen::VectorXd dx;
  ASSERT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Solve(f, &dx, &message), LinearSolverStatus::kSuccess) << message;
  const Eigen::VectorXd expected = PseudoInverseStep(j, f);
  EXPECT_LE((dx - expected).norm() / expected.norm(), 100.0 * cond * kEps) << "cond " << cond;
  EXPECT_EQ(solver->statistics().num_fallbacks, 0);
}

// refinement_tolerance: the first semi-normal step leaves ||J dx + f|| below 1e-8 ||f|| both on
// the well-conditioned transcription shape and with its columns scaled over five decades
// (cond(J) 8.5e5: the first step's error lies along J^+ r, not in the residual), so at 1e-8
// the refinement is skipped (which shows in the last bits of dx) and the step still matches
// the pseudo-inverse to 100 cond eps; with a tolerance below that residual the step is
// refined, bit for bit the step with the refinement always on.
TEST(SemiNormalRefinementTest, SkippedOnlyWhereTheFirstStepIsAccurate) {
  for (int pass = 0; pass < 2; ++pass) {
    SparseMatrixd j = MakeSyntheticTranscriptionJacobian(12, 0.57, 6);
    if (pass == 1) {
      for (int c = 0; c < j.cols(); ++c)
        for (SparseMatrixd::InnerIterator it(j, c); it; ++it)
          it.valueRef() *= std::pow(10.0, -5.0 * c / (j.cols() - 1));
    }
    const Eigen::VectorXd f = RandomVector(static_cast<int>(j.rows()), 9);
    const double cond = Condition(j);
    ASSERT_TRUE(pass == 0 ? cond < 1e3 : cond > 1e5) << cond;
    const Eigen::VectorXd expected = PseudoInverseStep(j, f);
    for (LinearSolverType type : {LinearSolverType::kEnvelope, LinearSolverType::kSpqr}) {
      auto step = [&](double tolerance) {
        LinearSolverOptions options;
        options.equilibrate_rows = false;
        options.refinement_tolerance = tolerance;
        auto solver = CreateMinNormLinearSolver(type, options);
        std::string message;
        Eigen::VectorXd dx;
        EXPECT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
        EXPECT_EQ(solver->Solve(f, &dx, &message), LinearSolverStatus::kSuccess) << message;
        return dx;
      };
      const Eigen::VectorXd always = step(0.0), skipped = step(1e-8), refined = step(1e-15);
      const std::string what = ToString(type) + " at cond " + std::to_string(cond);
      EXPECT_LE((j * skipped + f).norm() / f.norm(), 1e-8) << what;
      EXPECT_LE((skipped - expected).norm() / expected.norm(), 100.0 * cond * kEps) << what;
      EXPECT_NE((skipped - always).norm(), 0.0) << what << ": not skipped";
      EXPECT_EQ(refined, always) << what;
      EXPECT_LE((always - expected).norm() / expected.norm(), 100.0 * cond * kEps) << what;
    }
  }
}

// The envelope backend's step and the dense backend's for J dx = -f.
struct EnvelopeAndDenseSteps {
  bool ok = false;
  std::string message;
  Eigen::VectorXd dx, dx_dense;
  int num_fallbacks = 0;
};
EnvelopeAndDenseSteps StepsOfEnvelopeAndDense(const SparseMatrixd& j, const Eigen::VectorXd& f) {
  EnvelopeAndDenseSteps r;
  auto envelope = CreateMinNormLinearSolver(LinearSolverType::kEnvelope);
  auto dense = CreateMinNormLinearSolver(LinearSolverType::kDense);
  r.ok = envelope->Factorize(j, &r.message) == LinearSolverStatus::kSuccess &&
         envelope->Solve(f, &r.dx, &r.message) == LinearSolverStatus::kSuccess &&
         dense->Factorize(j, &r.message) == LinearSolverStatus::kSuccess &&
         dense->Solve(f, &r.dx_dense, &r.message) == LinearSolverStatus::kSuccess;
  r.num_fallbacks = envelope->statistics().num_fallbacks;
  return r;
}

// The factorization takes the rows of a group (the same first column of the envelope)
// together, kRowBlock at a time: groups of 1 to 9 rows, with neighbouring groups sharing
// columns, give the same step as the dense backend and the pseudo-inverse.
TEST(EnvelopeSolverTest, RowGroupsOfEveryLengthGiveThePseudoInverseStep) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  int rows = 0, first_column = 0;
  for (int group = 0; group < 18; ++group) {
    const int size = 1 + group % 9;
    const int width = size + 4;  // more columns than rows in every group: full row rank
    for (int r = 0; r < size; ++r, ++rows)
      for (int c = 0; c < width; ++c) entries.emplace_back(rows, first_column + c, u(rng));
    first_column += width - 2;  // two columns shared with the next group
  }
  const int cols = first_column + 2;
  SparseMatrixd j(rows, cols);
  j.setFromTriplets(entries.begin(), entries.end());
  j.makeCompressed();
  const Eigen::VectorXd f = RandomVector(rows, 32);
  const EnvelopeAndDenseSteps r = StepsOfEnvelopeAndDense(j, f);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.num_fallbacks, 0);
  const double tolerance = 100.0 * Condition(j) * kEps;
  EXPECT_LE((r.dx - PseudoInverseStep(j, f)).norm() / r.dx.norm(), tolerance);
  EXPECT_LE((r.dx - r.dx_dense).norm() / r.dx.norm(), tolerance);
}

// Two rows 1e-9 apart: the Cholesky pivot of the second (~1e-18) is below kMinPivot, so SPQR
// takes the step (it still has full rank at QR's tolerance) and solves J dx = -f.
TEST(EnvelopeSolverTest, NearlyDependentRowsFallBackToQr) {
  Eigen::MatrixXd dense(MakeSyntheticTranscriptionJacobian(4, 0.57, 22));
  const Eigen::VectorXd bump = RandomVector(static_cast<int>(dense.cols()), 23);
  dense.row(1) = dense.row(0);
  for (int c = 0; c < dense.cols(); ++c)
    if (dense(0, c) != 0.0) dense(1, c) += 1e-9 * bump[c];
  SparseMatrixd j = dense.sparseView();
  j.makeCompressed();
  const Eigen::VectorXd f = RandomVector(static_cast<int>(j.rows()), 24);
  auto solver = CreateMinNormLinearSolver(LinearSolverType::kEnvelope);
  std::string message;
  Eigen::VectorXd dx;
  ASSERT_EQ(solver->Factorize(j, &message), LinearSolverStatus::kSuccess) << message;
  ASSERT_EQ(solver->Solve(f, &dx, &message), LinearSolverStatus::kSuccess) << message;
  EXPECT_EQ(solver->statistics().num_fallbacks, 1);
  EXPECT_LE((j * dx + f).norm() / f.norm(), 1e-6);
}

// A dense column (a free time touches every defect) makes the envelope the whole triangle:
// the pattern goes to SPQR, with the same step as the dense backend's.
TEST(EnvelopeSolverTest, DenseColumnGoesToQr) {
  const SparseMatrixd sparse = MakeSyntheticTranscriptionJacobian(20, 0.57, 25);
  Eigen::MatrixXd dense(sparse.rows(), sparse.cols() + 1);
  dense.leftCols(sparse.cols()) = Eigen::MatrixXd(sparse);
  dense.col(sparse.cols()) = RandomVector(static_cast<int>(sparse.rows()), 26);
  SparseMatrixd j = dense.sparseView();
  j.makeCompressed();
  const Eigen::VectorXd f = RandomVector(static_cast<int>(j.rows()), 27);
  const EnvelopeAndDenseSteps r = StepsOfEnvelopeAndDense(j, f);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.num_fallbacks, 1);
  const double cond = Condition(j);
  EXPECT_LE((r.dx - r.dx_dense).norm() / r.dx_dense.norm(), 100.0 * cond * cond * kEps);
}

TEST(LinearSolverEnumTest, RoundTrip) {
  for (LinearSolverType type :
       {LinearSolverType::kUmfpack, LinearSolverType::kCholmod, LinearSolverType::kSpqr,
        LinearSolverType::kDense, LinearSolverType::kEnvelope}) {
    LinearSolverType parsed = LinearSolverType::kDense;
    ASSERT_TRUE(FromString(ToString(type), &parsed)) << ToString(type);
    EXPECT_EQ(parsed, type);
  }
  for (LinearSolverStatus status :
       {LinearSolverStatus::kSuccess, LinearSolverStatus::kSingular, LinearSolverStatus::kNonFinite,
        LinearSolverStatus::kInvalidInput, LinearSolverStatus::kOutOfMemory,
        LinearSolverStatus::kFailure}) {
    LinearSolverStatus parsed = LinearSolverStatus::kFailure;
    ASSERT_TRUE(FromString(ToString(status), &parsed)) << ToString(status);
    EXPECT_EQ(parsed, status);
  }
  LinearSolverType type = LinearSolverType::kDense;
  EXPECT_TRUE(FromString("UMFPACK", &type));
  EXPECT_EQ(type, LinearSolverType::kUmfpack);
  EXPECT_FALSE(FromString("superlu", &type));
  EXPECT_EQ(type, LinearSolverType::kUmfpack);  // unchanged on failure
}

TEST(LinearSolverOptionsTest, ValidateNamesFieldAndValue) {
  LinearSolverOptions options;
  std::string message;
  EXPECT_TRUE(options.Validate(&message));
  options.min_reciprocal_condition = -1.0;
  EXPECT_FALSE(options.Validate(&message));
  EXPECT_NE(message.find("min_reciprocal_condition"), std::string::npos) << message;
  EXPECT_NE(message.find("-1"), std::string::npos) << message;
  options.min_reciprocal_condition = 1e-15;
  options.refinement_tolerance = 1.5;
  EXPECT_FALSE(options.Validate(&message));
  EXPECT_NE(message.find("refinement_tolerance"), std::string::npos) << message;
  EXPECT_NE(message.find("1.5"), std::string::npos) << message;
}

}  // namespace
}  // namespace sailtraj
