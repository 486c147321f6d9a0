// The sail transcription's exact Hessian (mesh/transcription_hessian.cc, D131) against central
// differences of its exact Jacobian, with fixed and free times, in both path-constraint forms,
// and the objective's against differences of its exact gradient.
#include <gtest/gtest.h>

#include <random>

#include "sailtraj/mesh/transcription.h"
#include "sailtraj/mesh/transcription_objective.h"
#include "support/hessian_check.h"
#include "support/sail_transcription_problem.h"

namespace sailtraj {
namespace {

using testing::HessianByCentralDifferences;
using testing::Make;
using testing::Problem;
using testing::Symmetric;

Eigen::VectorXd RandomMultipliers(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  Eigen::VectorXd lambda(n);
  for (int i = 0; i < n; ++i) lambda[i] = U(rng);
  return lambda;
}

TEST(TranscriptionHessian, MatchesDifferencesOfTheExactJacobian) {
  for (const auto& [start, end, slack] : {std::tuple{false, false, true},
                                          {true, false, false},
                                          {true, true, false},
                                          {false, true, true}}) {
    const Problem pb = Make(start, end, slack);
    const Transcription& tr = *pb.tr;
    ASSERT_NE(tr.LagrangianHessianPattern(), nullptr);
    const Eigen::VectorXd lambda = RandomMultipliers(tr.NumConstraints(), 11);
    SparseMatrixd H = *tr.LagrangianHessianPattern();
    ASSERT_TRUE(tr.EvaluateLagrangianHessian(pb.x, lambda, &H));
    SparseMatrixd J = tr.JacobianPattern();
    const Eigen::MatrixXd reference =
        HessianByCentralDifferences(pb.x, [&](const Eigen::VectorXd& x) {
          Eigen::VectorXd F;
          EXPECT_TRUE(tr.EvaluateJacobian(x, &F, &J));
          return Eigen::VectorXd(J.transpose() * lambda);
        });
    const Eigen::MatrixXd exact = Symmetric(H);
    const double scale = std::max(1.0, reference.cwiseAbs().maxCoeff());
    // The differences' error is O(h^2 f''' + eps |g| / h) ~ 1e-9 of the scale (h = 1e-5);
    // entries outside the pattern are zero in the reference to that noise.
    Eigen::Index r, c;
    const double worst = (exact - reference).cwiseAbs().maxCoeff(&r, &c) / scale;
    EXPECT_LT(worst, 1e-7) << "start " << start << ", end " << end << ", slack " << slack
                           << ": worst at (" << r << ", " << c << "), exact " << exact(r, c)
                           << ", differences " << reference(r, c) << ", scale " << scale;
    // Not trivially zero: the defects' curvature is there.
    EXPECT_GT(exact.cwiseAbs().maxCoeff(), 1e-3 * scale);
  }
}

TEST(TranscriptionHessian, ZeroMultipliersGiveZero) {
  const Problem pb = Make(true, false, false);
  SparseMatrixd H = *pb.tr->LagrangianHessianPattern();
  ASSERT_TRUE(
      pb.tr->EvaluateLagrangianHessian(pb.x, Eigen::VectorXd::Zero(pb.tr->NumConstraints()), &H));
  EXPECT_EQ(Eigen::MatrixXd(H).cwiseAbs().maxCoeff(), 0.0);
}

TEST(TranscriptionObjectiveHessian, MatchesDifferencesOfTheExactGradient) {
  const Problem pb = Make(true, true, false);
  const Transcription& tr = *pb.tr;
  TranscriptionObjective objective(tr);
  objective.AddDuration(1.0);
  objective.AddControlRateSquares(0.3);
  objective.AddControlRateIntegral(0.2);
  objective.AddNodeFunction({0, 0}, std::make_shared<ApogeeAltitudeConstraint>(0.0, 0.7), 2.0);
  objective.AddNodeFunction({0, 0}, std::make_shared<InclinationConstraint>(0.1, 0.7), 0.5);
  ASSERT_TRUE(objective.HasHessian());
  const int n = tr.NumVariables();
  Eigen::MatrixXd lower = Eigen::MatrixXd::Zero(n, n);
  bool above_diagonal = false;
  ASSERT_TRUE(objective.AddHessian(pb.x, 3.0, [&](int r, int c, double v) {
    above_diagonal |= r < c;
    lower(r, c) += v;
  }));
  EXPECT_FALSE(above_diagonal);
  Eigen::MatrixXd exact = lower + lower.transpose();
  exact.diagonal() = lower.diagonal();
  const Eigen::MatrixXd reference =
      HessianByCentralDifferences(pb.x, [&](const Eigen::VectorXd& x) {
        double v;
        Eigen::VectorXd g;
        EXPECT_TRUE(objective.Evaluate(x, &v, &g));
        return Eigen::VectorXd(3.0 * g);
      });
  const double scale = std::max(1.0, reference.cwiseAbs().maxCoeff());
  EXPECT_LT((exact - reference).cwiseAbs().maxCoeff() / scale, 1e-7);
  EXPECT_GT(exact.cwiseAbs().maxCoeff(), 1e-3 * scale);
}

}  // namespace
}  // namespace sailtraj
