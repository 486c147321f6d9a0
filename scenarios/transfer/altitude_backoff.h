// The altitude back-off of the design process: the path constraints hold at the nodes only, so a
// converged solution's arcs are re-propagated and the node bounds raised while they dip below
// the minimum altitudes between the nodes.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "sailtraj/mesh/transcription.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"
#include "sailtraj/scenarios/transfer/transfer_options.h"
#include "sailtraj/scenarios/transfer/transfer_step.h"
#include "sailtraj/solver/gauss_newton.h"

namespace sailtraj {

// The altitude back-off of TransferOptions on a converged solution (*X on *transcription): the
// arcs re-propagated as `verify` does (target orbit sampled at t_f + target_time_offset), the
// node bounds raised and the problem re-solved while they dip. *X and *summary change only on a
// converged re-solve. False when a re-solve did not converge.
// `check_s` (may be null) accumulates the time of the re-propagations [s].
bool BackOffAltitudes(const OrbitTable& sso, const TransferOptions& options,
                      double target_time_offset, double phi20_deg, Transcription* transcription,
                      Eigen::VectorXd* X, GaussNewtonSummary* summary, StepStage stage, int* step,
                      std::vector<TransferStepRecord>* records, const TransferProgress& progress,
                      double* check_s = nullptr);

}  // namespace sailtraj
