#include "sailtraj/scenarios/transfer/secant_predictor.h"

#include "sailtraj/lib/continuation_step.h"
#include "sailtraj/mesh/mesh_refiner.h"

namespace sailtraj {

Eigen::VectorXd SecantPrediction(const Transcription& before, const Eigen::VectorXd& X_before,
                                 double done_before, const Transcription& mesh,
                                 const Eigen::VectorXd& X, double done, double next) {
  if (!(done != done_before)) return X;
  const Eigen::VectorXd x_before = ResampleSolution(before, X_before, mesh);
  return SecantExtrapolate<Eigen::VectorXd>(x_before, done_before, X, done, next);
}

}  // namespace sailtraj
