// How far a transfer design got, in words for progress lines and records: the stage it
// stopped in and how close its last converged step came to that stage's target.
#pragma once

#include <string>

#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj {

// The stage a design stopped in: the stage of its last step when that step failed (rate, geo,
// perigee, heo), else the stage after the last one completed; "" when it completed.
std::string FailedStage(const TransferResult& r);
// How far the failed stage got: its last converged step's target ("perigee altitude reached
// 1804 km of 250 km"), or "no step of the perigee stage converged".
std::string HowClose(const TransferResult& r, const TransferOptions& o);
// True when the failed stage's last converged step reached the stage's final target (the
// design then stopped for another reason, in TransferResult::reason: a trim of the start, a
// solve after the last step), so that "reached 35786 km of 35786 km" is not the whole story.
bool HowCloseReachedTarget(const TransferResult& r, const TransferOptions& o);

}  // namespace sailtraj
