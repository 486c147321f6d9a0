#include "sailtraj/scenarios/transfer/altitude_backoff.h"

#include <chrono>

#include "sailtraj/scenarios/transfer/verify.h"

namespace sailtraj {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

bool BackOffAltitudes(const OrbitTable& sso, const TransferOptions& o, double target_time_offset,
                      double phi20_deg, Transcription* tr, Eigen::VectorXd* X,
                      GaussNewtonSummary* summary, StepStage stage, int* step,
                      std::vector<TransferStepRecord>* records, const TransferProgress& progress,
                      double* check_s) {
  VerifyOptions vo;
  vo.rate_limit = false;  // only the altitudes are used
  vo.min_earth_altitude_km = o.min_earth_altitude_km;
  vo.min_moon_altitude_km = o.min_moon_altitude_km;
  vo.target_time_offset = target_time_offset;
  vo.expect_heo = false;
  vo.earth_gm_km3_s2 = o.earth_gm_km3_s2;
  const double tol = vo.altitude_tolerance_km;
  double earth_km = o.min_earth_altitude_km, moon_km = o.min_moon_altitude_km;
  for (int round = 0; round < o.altitude_backoff_rounds; ++round) {
    const auto t_check = Clock::now();
    const VerificationReport v = VerifyTransfer(MakeSolution(*tr, *X, phi20_deg), sso, vo);
    if (check_s != nullptr) *check_s += Seconds(t_check);
    const double earth_dip = o.min_earth_altitude_km - v.min_earth_altitude_km;
    const double moon_dip = o.min_moon_altitude_km - v.min_moon_altitude_km;
    if (!(earth_dip > tol || moon_dip > tol)) return true;
    double raised = 0;  // the bound raised in this round (recorded as the step's target)
    if (earth_dip > tol) raised = earth_km += earth_dip + o.altitude_backoff_margin_km;
    if (moon_dip > tol) raised = moon_km += moon_dip + o.altitude_backoff_margin_km;
    for (int p = 0; p < tr->NumPhases(); ++p)
      tr->SetPathBounds(p, earth_km, moon_km,
                        tr->spec().phases[p].path.max_rotation_rate_deg_per_day);
    Eigen::VectorXd X_try = *X;
    const GaussNewtonSummary s = SolveTransferStep(o.UnretriedSolverOptions(), *tr, &X_try, stage,
                                                   ++*step, raised, records, progress);
    if (!s.converged()) return false;
    *X = std::move(X_try);
    *summary = s;
  }
  return true;
}

}  // namespace sailtraj
