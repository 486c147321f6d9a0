#include "sailtraj/scenarios/transfer/transfer_outcome.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sailtraj/lib/constants.h"

namespace sailtraj {

std::string FailedStage(const TransferResult& r) {
  switch (r.stage) {
    case TransferStage::kNone:
      return "guess";
    case TransferStage::kGuess:
      // The rate stage, when it runs, comes first and ends a failing guess at kGuess.
      return !r.steps.empty() && r.steps.back().stage == StepStage::kRate ? "rate" : "geo";
    case TransferStage::kGeo:
      return "perigee";
    case TransferStage::kPerigee:
      return "heo";
    default:
      return "";
  }
}

namespace {

// The failed stage's last converged step and the stage's final target (its unit as HowClose
// prints it); step is null when no step of the stage converged.
struct StageProgress {
  std::string stage;
  const TransferStepRecord* step = nullptr;
  double final_target = 1.0;  // heo, pair: the fraction of the way
};

StageProgress ProgressOf(const TransferResult& r, const TransferOptions& o) {
  StageProgress p;
  p.stage = FailedStage(r);
  p.final_target = p.stage == "perigee" ? o.perigee_altitude_km
                   : p.stage == "geo"   ? kGeoAltitudeKm
                   : p.stage == "rate"  ? o.max_rotation_rate_deg_per_day
                                        : 1.0;
  for (auto it = r.steps.rbegin(); it != r.steps.rend(); ++it) {
    if (ToString(it->stage) == p.stage && it->converged) {
      p.step = &*it;
      break;
    }
  }
  return p;
}

}  // namespace

std::string HowClose(const TransferResult& r, const TransferOptions& o) {
  const StageProgress p = ProgressOf(r, o);
  if (!p.step)
    return "no step of the " + (p.stage.empty() ? std::string("next") : p.stage) +
           " stage converged";
  std::ostringstream os;
  os.precision(6);
  if (p.stage == "perigee")
    os << "perigee altitude reached " << p.step->target << " km of " << p.final_target << " km";
  else if (p.stage == "geo")
    os << "departure altitude reached " << p.step->target << " km of " << p.final_target << " km";
  else if (p.stage == "rate")
    os << "rotation-rate bound reached " << p.step->target << " deg/day of " << p.final_target
       << " deg/day";
  else
    os << "HEO continuation reached " << p.step->target << " of 1";
  return os.str();
}

bool HowCloseReachedTarget(const TransferResult& r, const TransferOptions& o) {
  const StageProgress p = ProgressOf(r, o);
  return p.step && std::abs(p.step->target - p.final_target) <=
                       1e-9 * std::max(1.0, std::abs(p.final_target));
}

}  // namespace sailtraj
