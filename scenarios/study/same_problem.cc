#include "sailtraj/scenarios/study/same_problem.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>

#include "sailtraj/lib/thread_pool.h"
#include "sailtraj/scenarios/transfer/transfer_pipeline.h"

namespace sailtraj {
namespace {

void Append(std::string* key, const double* values, size_t n) {
  const size_t at = key->size();
  key->resize(at + n * sizeof(double));
  std::memcpy(key->data() + at, values, n * sizeof(double));
}

}  // namespace

std::string GuessProblemKey(const OrbitTable& target, const Mission& mission, int id) {
  const auto [phase, window] = mission.transfer.Guess(id);
  const TransferGuess g = BuildTransferGuess(target, phase, window, mission.transfer);
  if (!g.ok()) return "";
  std::string key;
  const double head[2] = {phase, g.cutoff_distance_km};
  Append(&key, head, 2);
  for (const PhaseSpec& p : g.spec.phases) {
    const double n = static_cast<double>(p.t.size());
    Append(&key, &n, 1);
    Append(&key, p.t.data(), p.t.size());
  }
  Append(&key, g.X.data(), static_cast<size_t>(g.X.size()));
  return key;
}

std::vector<int> SameProblemRepresentatives(const OrbitTable& target, const Mission& mission,
                                            const std::vector<int>& ids, int threads) {
  for (int id : ids) mission.transfer.Guess(id);  // throws here, not in a worker thread
  std::vector<std::string> keys(ids.size());
  const int n = std::max(1, std::min<int>(threads, static_cast<int>(ids.size())));
  ParallelFor(static_cast<int>(ids.size()), n,
              [&](int k) { keys[k] = GuessProblemKey(target, mission, ids[k]); });
  std::vector<int> rep(ids.size());
  std::map<std::string, int> first;
  for (size_t k = 0; k < ids.size(); ++k) {
    rep[k] = ids[k];
    if (keys[k].empty()) continue;
    const auto [it, inserted] = first.emplace(std::move(keys[k]), ids[k]);
    if (!inserted) rep[k] = it->second;
  }
  return rep;
}

SharedDesigns::SharedDesigns(const std::vector<int>& ids, const std::vector<int>& representatives) {
  if (ids.size() != representatives.size())
    throw std::invalid_argument("representatives: " + std::to_string(representatives.size()) +
                                " for " + std::to_string(ids.size()) + " ids");
  for (size_t k = 0; k < ids.size(); ++k) {
    if (representatives[k] == ids[k]) {
      firsts_.push_back(ids[k]);
    } else {
      repeats_.push_back(ids[k]);
      first_of_[ids[k]] = representatives[k];
      ++waiting_[representatives[k]];
    }
  }
}

std::vector<int> SharedDesigns::Order() const {
  std::vector<int> order = firsts_;
  order.insert(order.end(), repeats_.begin(), repeats_.end());
  return order;
}

std::shared_ptr<const GuessDesign> SharedDesigns::Take(int id) {
  const auto first = first_of_.find(id);
  if (first == first_of_.end()) return nullptr;
  const int f = first->second;
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return published_.count(f) > 0; });
  std::shared_ptr<const GuessDesign> design = designs_[f];
  if (--waiting_[f] == 0) designs_.erase(f);  // the last repeat releases it
  return design;
}

void SharedDesigns::Publish(int id, std::shared_ptr<const GuessDesign> design) {
  std::lock_guard<std::mutex> lock(mu_);
  if (waiting_.count(id) == 0 || published_.count(id)) return;
  designs_[id] = std::move(design);
  published_.insert(id);
  cv_.notify_all();
}

}  // namespace sailtraj
