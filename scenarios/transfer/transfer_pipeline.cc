#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

#include <utility>

#include "sailtraj/lib/frames.h"

namespace sailtraj {

namespace {

constexpr std::pair<TransferStage, const char*> kTransferStageNames[] = {
    {TransferStage::kNone, "none"}, {TransferStage::kGuess, "guess"},
    {TransferStage::kGeo, "geo"},   {TransferStage::kPerigee, "perigee"},
    {TransferStage::kHeo, "heo"},   {TransferStage::kPair, "pair"},
};

}  // namespace

std::string ToString(TransferStage stage) {
  for (const auto& [value, text] : kTransferStageNames)
    if (value == stage) return text;
  return "unknown";
}

bool FromString(std::string_view text, TransferStage* stage) {
  for (const auto& [value, name] : kTransferStageNames) {
    if (text == name) {
      *stage = value;
      return true;
    }
  }
  return false;
}

KeplerElements DepartureElements(const Solution& s, double earth_gm_km3_s2) {
  const PhaseValues& first = s.phases.front();
  return CartesianToElements(
      SynodicToEci(s.model.mu, first.t.front(), s.phi20_deg * kDegToRad, first.x.front()),
      earth_gm_km3_s2);
}

double TransferDays(const Solution& s) {
  return TuToDays(s.phases.back().t.back() - s.phases.front().t.front());
}

}  // namespace sailtraj
