// Free times of the transcription (D72, TranscriptionSpec::free_time): the affine map
// from the start and end time variables to every node time, the synchronisation of the node
// times and Sun-sail frames with X, the Jacobian columns of the time variables and the sides
// of the constraint rows for an NLP solver.
//
// The time columns: a defect or control-continuity block depends on its segment's two node
// times, a time-dependent point constraint on its node's time. Their partial derivatives are
// taken by complex step in the times themselves (the Sun-sail frames recomputed in complex
// arithmetic) or in closed form (continuity), then chained with d t / d (start, end).
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sailtraj/mesh/gauss_lobatto7.h"
#include "sailtraj/mesh/transcription.h"

namespace sailtraj {

void Transcription::BuildTimeMap() {
  const FreeTimeSpec& ft = spec_.free_time;
  time_coef_.clear();
  start_time_index_ = end_time_index_ = -1;
  start_ref_ = spec_.phases.front().t.front();
  end_ref_ = spec_.phases.back().t.back();
  if (!ft.any()) return;
  const int np = NumPhases();
  std::vector<char> fixed(np, 0);
  for (int p : ft.fixed_duration) {
    if (p < 0 || p >= np)
      throw std::invalid_argument("free_time.fixed_duration: phase " + std::to_string(p) +
                                  " does not exist (" + std::to_string(np) + " phases)");
    fixed[p] = 1;
  }
  double fixed_total = 0, scaled_total = 0;
  for (int p = 0; p < np; ++p) {
    if (spec_.phases[p].control == ControlMode::kFixed)
      throw std::invalid_argument("free_time: phase " + std::to_string(p) + " '" +
                                  spec_.phases[p].name +
                                  "' has control 'fixed', which free times do not support");
    const double d = spec_.phases[p].t.back() - spec_.phases[p].t.front();
    (fixed[p] ? fixed_total : scaled_total) += d;
  }
  if (!(scaled_total > 0))
    throw std::invalid_argument(
        "free_time.fixed_duration: every phase has a fixed duration, so the times cannot move");
  // t = start + A + S (end - start - F) / S_ref, with A the fixed and S the scaled time before
  // the node (module comment of transcription.h).
  double fixed_before = 0, scaled_before = 0;
  time_coef_.resize(np);
  for (int p = 0; p < np; ++p) {
    const std::vector<double>& t = spec_.phases[p].t;
    const double d = t.back() - t.front();
    time_coef_[p].resize(t.size());
    for (size_t i = 0; i < t.size(); ++i) {
      const double sigma = (t[i] - t.front()) / d;
      const double A = fixed_before + (fixed[p] ? sigma * d : 0.0);
      const double S = scaled_before + (fixed[p] ? 0.0 : sigma * d);
      time_coef_[p][i] = {A - S * fixed_total / scaled_total, 1.0 - S / scaled_total,
                          S / scaled_total};
    }
    (fixed[p] ? fixed_before : scaled_before) += d;
  }
  fixed_total_ = fixed_total;
  if (ft.start) start_time_index_ = num_variables_++;
  if (ft.end) end_time_index_ = num_variables_++;
  synced_start_ = start_ref_;
  synced_end_ = end_ref_;
}

std::array<double, 2> Transcription::TimeSensitivity(int phase, int node) const {
  if (!HasFreeTimes()) return {0.0, 0.0};
  const auto& c = time_coef_[phase][node];
  return {start_time_index_ >= 0 ? c[1] : 0.0, end_time_index_ >= 0 ? c[2] : 0.0};
}

bool Transcription::SyncTimes(const Eigen::VectorXd& X) const {
  if (!HasFreeTimes()) return true;
  const double start = start_time_index_ >= 0 ? X[start_time_index_] : start_ref_;
  const double end = end_time_index_ >= 0 ? X[end_time_index_] : end_ref_;
  if (start == synced_start_ && end == synced_end_) return true;
  if (!std::isfinite(start) || !std::isfinite(end)) return false;
  // Every scaled phase shrinks or grows by the same factor; it must stay positive.
  if (!(end - start - fixed_total_ > 0)) return false;
  for (int p = 0; p < NumPhases(); ++p) {
    std::vector<double>& t = spec_.phases[p].t;
    for (size_t i = 0; i < t.size(); ++i) {
      const auto& c = time_coef_[p][i];
      t[i] = c[0] + c[1] * start + c[2] * end;
    }
  }
  synced_start_ = start;
  synced_end_ = end;
  UpdateFrames();
  return true;
}

void Transcription::AddTimeColumns(BlockInfo* block) const {
  if (start_time_index_ >= 0) block->cols.push_back(start_time_index_), ++block->time_cols;
  if (end_time_index_ >= 0) block->cols.push_back(end_time_index_), ++block->time_cols;
}

bool Transcription::FillTimeColumns(const BlockInfo& b, const double* in, double* values) const {
  const int nc = static_cast<int>(b.cols.size());
  const double h = kComplexStep;
  const PhaseSpec& ph = spec_.phases[b.phase];
  // d residual / d t_a and (segments) d residual / d t_b, t_a = the block's node (point) or its
  // segment's first node, t_b = the segment's last node.
  std::vector<double> da(b.rows, 0.0), db(b.rows, 0.0);
  int node_a = b.index, node_b = -1;
  if (b.kind == BlockKind::kDefect) {
    node_b = b.index + 1;
    const auto& g = GaussLobatto7Constants();
    std::vector<Complex> inc(in, in + nc), outc(b.rows);
    const double t0 = ph.t[b.index], dt = ph.t[b.index + 1] - t0;
    for (int which = 0; which < 2; ++which) {
      SegmentClock<Complex> clock;
      // t_a + ih moves the start and shortens the segment; t_b + ih lengthens it.
      clock.t0 = which == 0 ? Complex(t0, h) : Complex(t0, 0.0);
      clock.dt = which == 0 ? Complex(dt, -h) : Complex(dt, h);
      if (ph.sail_on())
        for (int k = 0; k < 7; ++k)
          clock.frames[k] = SunSailFrame<Complex>(spec_.model, clock.t0 + g.tau[k] * clock.dt);
      EvalDefect<Complex>(b, inc.data(), outc.data(), nullptr, -1, nullptr, &clock);
      for (int r = 0; r < b.rows; ++r) (which == 0 ? da : db)[r] = outc[r].imag() / h;
    }
  } else if (b.kind == BlockKind::kContinuity) {  // u_i + udot_i (t_b - t_a) - u_i+1
    node_b = b.index + 1;
    for (int r = 0; r < 3; ++r) {
      da[r] = -in[3 + r];
      db[r] = in[3 + r];
    }
  } else if (b.kind == BlockKind::kPoint) {
    const PointConstraint& pc = *spec_.point_constraints[b.point].constraint;
    State<Complex> x;
    for (int c = 0; c < 6; ++c) x(c) = in[c];
    Vec3<Complex> u = Vec3<Complex>::Zero();
    if (pc.UsesControl()) u << in[6], in[7], in[8];
    std::vector<Complex> outc(b.rows);
    pc.Evaluate(spec_.model, Complex(ph.t[b.index], h), x, u, outc.data());
    for (int r = 0; r < b.rows; ++r) da[r] = outc[r].imag() / h;
  } else {
    return true;
  }
  const std::array<double, 2> sa = TimeSensitivity(b.phase, node_a);
  const std::array<double, 2> sb =
      node_b >= 0 ? TimeSensitivity(b.phase, node_b) : std::array<double, 2>{0.0, 0.0};
  bool finite = true;
  for (int k = 0; k < b.time_cols; ++k) {
    const int c = nc - b.time_cols + k;
    const int which = b.cols[c] == start_time_index_ ? 0 : 1;
    for (int r = 0; r < b.rows; ++r) {
      const int slot = b.slots[r * nc + c];
      if (slot < 0) continue;
      const double d = da[r] * sa[which] + db[r] * sb[which];
      values[slot] = d;
      finite &= std::isfinite(d);
    }
  }
  return finite;
}

void Transcription::ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const {
  const double inf = std::numeric_limits<double>::infinity();
  lower->setZero(num_constraints_);
  upper->setZero(num_constraints_);
  for (const BlockInfo& b : blocks_) {
    if (spec_.phases[b.phase].path.slack_form) continue;
    switch (b.kind) {
      case BlockKind::kCone:          // u_x >= 0
      case BlockKind::kRotationRate:  // (udot_max^2 - |udot|^2) / (2 udot_max) >= 0 (D131)
        (*upper)[b.row0] = inf;
        break;
      case BlockKind::kEarthAltitude:  // R + h - r <= 0
      case BlockKind::kMoonAltitude:
        (*lower)[b.row0] = -inf;
        break;
      default:
        break;
    }
  }
}

}  // namespace sailtraj
