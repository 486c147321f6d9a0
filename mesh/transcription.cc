#include "sailtraj/mesh/transcription.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/validation.h"
#include "sailtraj/mesh/gauss_lobatto7.h"

namespace sailtraj {
namespace {

using internal::Sqrt;

template <typename T>
T Dot3(const Vec3<T>& a, const Vec3<T>& b) {
  return a(0) * b(0) + a(1) * b(1) + a(2) * b(2);
}

// Eq. 31: the semilinear normalised control, (u + s udot) / |u + s udot|, s = t - t_i.
template <typename T>
Vec3<T> Semilinear(const Vec3<T>& u, const Vec3<T>& udot, const T& s) {
  const Vec3<T> w = u + T(s) * udot;
  return w / Sqrt(Dot3(w, w));
}

Vec3d Normalized(const Vec3d& v) {
  const double n = v.norm();
  return n > 0 ? Vec3d(v / n) : v;
}

std::string PhaseName(const TranscriptionSpec& spec, int p) {
  std::ostringstream os;
  os << "phase " << p;
  if (!spec.phases[p].name.empty()) os << " '" << spec.phases[p].name << "'";
  return os.str();
}

}  // namespace

std::string ToString(ControlMode mode) {
  switch (mode) {
    case ControlMode::kNone:
      return "none";
    case ControlMode::kFixed:
      return "fixed";
    case ControlMode::kFree:
      return "free";
  }
  return "unknown";
}

bool FromString(std::string_view text, ControlMode* mode) {
  if (text == "none")
    *mode = ControlMode::kNone;
  else if (text == "fixed")
    *mode = ControlMode::kFixed;
  else if (text == "free")
    *mode = ControlMode::kFree;
  else
    return false;
  return true;
}

std::string ToString(BlockKind kind) {
  switch (kind) {
    case BlockKind::kDefect:
      return "defect";
    case BlockKind::kCone:
      return "cone";
    case BlockKind::kUnitNorm:
      return "unit_norm";
    case BlockKind::kContinuity:
      return "control_continuity";
    case BlockKind::kEarthAltitude:
      return "earth_altitude";
    case BlockKind::kMoonAltitude:
      return "moon_altitude";
    case BlockKind::kRotationRate:
      return "rotation_rate";
    case BlockKind::kPoint:
      return "point";
    case BlockKind::kPhaseLink:
      return "phase_link";
  }
  return "unknown";
}

PathConstraintOptions PathConstraintOptions::None() {
  PathConstraintOptions o;
  o.cone = o.unit_norm = o.control_continuity = false;
  o.earth_altitude = o.moon_altitude = o.rotation_rate = false;
  return o;
}

bool PathConstraintOptions::Validate(std::string* message) const {
  std::ostringstream os;
  if (!std::isfinite(min_earth_altitude_km) || min_earth_altitude_km <= -kEarthRadiusKm)
    os << "min_earth_altitude_km = " << min_earth_altitude_km << " must be finite and > -R_E";
  else if (!std::isfinite(min_moon_altitude_km) || min_moon_altitude_km <= -kMoonRadiusKm)
    os << "min_moon_altitude_km = " << min_moon_altitude_km << " must be finite and > -R_M";
  else if (!std::isfinite(max_rotation_rate_deg_per_day) || max_rotation_rate_deg_per_day <= 0)
    os << "max_rotation_rate_deg_per_day = " << max_rotation_rate_deg_per_day
       << " must be finite and positive";
  else if (!std::isfinite(rotation_rate_scale) || rotation_rate_scale <= 0)
    os << "rotation_rate_scale = " << rotation_rate_scale << " must be finite and positive";
  return ValidIfEmpty(os.str(), message);
}

Transcription::Transcription(TranscriptionSpec spec) : spec_(std::move(spec)) {
  BuildLayout();
  BuildTimeMap();
  BuildBlocks();
}

void Transcription::BuildLayout() {
  if (spec_.phases.empty()) throw std::invalid_argument("transcription: no phases");
  const auto& g = GaussLobatto7Constants();
  layout_.assign(spec_.phases.size(), PhaseLayout{});
  int offset = 0;
  for (int p = 0; p < NumPhases(); ++p) {
    const PhaseSpec& ph = spec_.phases[p];
    const std::string who = PhaseName(spec_, p);
    if (ph.t.size() < 2)
      throw std::invalid_argument(who + ": needs at least 2 node times, got " +
                                  std::to_string(ph.t.size()));
    for (size_t i = 0; i < ph.t.size(); ++i) {
      if (!std::isfinite(ph.t[i]))
        throw std::invalid_argument(who + ": node time " + std::to_string(i) + " not finite");
      if (i > 0 && !(ph.t[i] > ph.t[i - 1])) {
        std::ostringstream os;
        os.precision(17);
        os << who << ": node times must increase strictly; t[" << i << "] = " << ph.t[i] << " <= t["
           << i - 1 << "] = " << ph.t[i - 1];
        throw std::invalid_argument(os.str());
      }
    }
    if (p > 0) {
      const double prev = spec_.phases[p - 1].t.back();
      if (std::abs(ph.t.front() - prev) > 1e-12 * std::max(1.0, std::abs(prev))) {
        std::ostringstream os;
        os.precision(17);
        os << who << ": starts at t = " << ph.t.front() << " but the previous phase ends at "
           << prev << " (phases must be consecutive)";
        throw std::invalid_argument(os.str());
      }
    }
    if (std::string why; !ph.path.Validate(&why))
      throw std::invalid_argument(who + ": path." + why);
    if (ph.control == ControlMode::kFixed && !ph.fixed_control)
      throw std::invalid_argument(who + ": control 'fixed' needs a fixed_control law");

    PhaseLayout& L = layout_[p];
    L.offset = offset;
    L.free = ph.control == ControlMode::kFree;
    int ns = 0;
    const bool slacks = ph.path.slack_form;
    if (slacks && L.free && ph.path.cone) L.slack_cone = ns++;
    if (slacks && ph.path.earth_altitude) L.slack_earth = ns++;
    if (slacks && ph.path.moon_altitude) L.slack_moon = ns++;
    if (slacks && L.free && ph.path.rotation_rate) L.slack_rate = ns++;
    L.num_slacks = ns;
    L.per_segment = 6 + (L.free ? 6 : 0) + 12 + ns;  // Eq. 48
    const int n = static_cast<int>(ph.t.size());
    offset += (n - 1) * L.per_segment + 6 + (L.free ? 3 : 0);  // Eq. 50
    if (ph.control == ControlMode::kFixed) {
      L.fixed_u.resize(n - 1);
      for (int i = 0; i < n - 1; ++i) {
        const double dt = ph.t[i + 1] - ph.t[i];
        for (int k = 0; k < 7; ++k) {
          const double tk = ph.t[i] + g.tau[k] * dt;
          const Vec3d u = ph.fixed_control(tk);
          if (!u.allFinite() || u.norm() == 0)
            throw std::invalid_argument(who +
                                        ": fixed_control is not a finite non-zero "
                                        "vector at t = " +
                                        std::to_string(tk));
          L.fixed_u[i][k] = Normalized(u);
        }
      }
    }
  }
  num_variables_ = offset;
  UpdateFrames();
}

void Transcription::UpdateFrames() const {
  const auto& g = GaussLobatto7Constants();
  for (int p = 0; p < NumPhases(); ++p) {
    const PhaseSpec& ph = spec_.phases[p];
    PhaseLayout& L = layout_[p];
    L.frames.clear();
    if (!ph.sail_on()) continue;
    L.frames.resize(ph.t.size() - 1);
    for (size_t i = 0; i + 1 < ph.t.size(); ++i)
      for (int k = 0; k < 7; ++k)
        L.frames[i][k] =
            SunSailFrame<double>(spec_.model, ph.t[i] + g.tau[k] * (ph.t[i + 1] - ph.t[i]));
  }
}

void Transcription::set_model(const SailModel& model) {
  spec_.model = model;
  UpdateFrames();
}

int Transcription::ResolveNode(const NodeRef& ref) const {
  if (ref.phase < 0 || ref.phase >= NumPhases())
    throw std::invalid_argument("node reference: phase " + std::to_string(ref.phase) +
                                " does not exist (" + std::to_string(NumPhases()) + " phases)");
  const int n = NumNodes(ref.phase);
  const int node = ref.node < 0 ? n + ref.node : ref.node;
  if (node < 0 || node >= n)
    throw std::invalid_argument("node reference: node " + std::to_string(ref.node) +
                                " is outside phase " + std::to_string(ref.phase) + " (" +
                                std::to_string(n) + " nodes)");
  return node;
}

int Transcription::StateIndex(int phase, int node) const {
  return layout_[phase].offset + node * layout_[phase].per_segment;
}
int Transcription::ControlIndex(int phase, int node) const {
  if (!layout_[phase].free) return -1;
  return StateIndex(phase, node) + 6;
}
int Transcription::ControlRateIndex(int phase, int segment) const {
  if (!layout_[phase].free) return -1;
  return StateIndex(phase, segment) + 9;
}
int Transcription::InternalStateIndex(int phase, int segment, int k) const {
  return StateIndex(phase, segment) + 6 + (layout_[phase].free ? 6 : 0) + 6 * k;
}
int Transcription::SlackIndex(int phase, int segment) const {
  if (layout_[phase].num_slacks == 0) return -1;
  return StateIndex(phase, segment) + 18 + (layout_[phase].free ? 6 : 0);
}

void Transcription::AddBlock(BlockInfo block) {
  block.row0 = num_constraints_;
  num_constraints_ += block.rows;
  if (block.mask.empty()) block.mask.assign(block.rows * block.cols.size(), 1);
  blocks_.push_back(std::move(block));
}

namespace {

void AppendRange(int start, int count, std::vector<int>* cols) {
  for (int j = 0; j < count; ++j) cols->push_back(start + j);
}

}  // namespace

std::vector<std::vector<std::vector<int>>> Transcription::PointConstraintsByNode() const {
  std::vector<std::vector<std::vector<int>>> points(NumPhases());
  for (int p = 0; p < NumPhases(); ++p) points[p].resize(NumNodes(p));
  for (size_t k = 0; k < spec_.point_constraints.size(); ++k) {
    const auto& pc = spec_.point_constraints[k];
    if (!pc.constraint)
      throw std::invalid_argument("point constraint " + std::to_string(k) + " is null");
    const int node = ResolveNode(pc.where);
    if (pc.constraint->UsesControl() && !layout_[pc.where.phase].free)
      throw std::invalid_argument("point constraint " + std::to_string(k) + " (" +
                                  pc.constraint->Name() + ") uses the control but " +
                                  PhaseName(spec_, pc.where.phase) +
                                  " has no control variables (control '" +
                                  ToString(spec_.phases[pc.where.phase].control) + "')");
    points[pc.where.phase][node].push_back(static_cast<int>(k));
  }
  return points;
}

BlockInfo Transcription::NewBlock(BlockKind kind, int phase, int index, int rows) {
  BlockInfo b;
  b.kind = kind;
  b.phase = phase;
  b.index = index;
  b.rows = rows;
  return b;
}

void Transcription::AddPointBlock(int p, int i, int k) {
  const PointConstraint& c = *spec_.point_constraints[k].constraint;
  BlockInfo b = NewBlock(BlockKind::kPoint, p, i, c.Size());
  b.point = k;
  AppendRange(StateIndex(p, i), 6, &b.cols);
  if (c.UsesControl()) AppendRange(ControlIndex(p, i), 3, &b.cols);
  if (c.UsesTime()) AddTimeColumns(&b);
  AddBlock(std::move(b));
}

void Transcription::AddDefectBlock(int p, int i) {
  BlockInfo b = NewBlock(BlockKind::kDefect, p, i, 18);
  AppendRange(StateIndex(p, i), 6, &b.cols);
  if (layout_[p].free) AppendRange(ControlIndex(p, i), 6, &b.cols);  // u_i, udot_i
  AppendRange(InternalStateIndex(p, i, 0), 12, &b.cols);
  AppendRange(StateIndex(p, i + 1), 6, &b.cols);
  AddTimeColumns(&b);
  AddBlock(std::move(b));
}

void Transcription::AddPathBlock(BlockKind kind, int p, int i, int first, int count, int slack) {
  BlockInfo b = NewBlock(kind, p, i, 1);
  AppendRange(first, count, &b.cols);
  if (slack >= 0) b.cols.push_back(SlackIndex(p, i) + slack);
  AddBlock(std::move(b));
}

void Transcription::AddContinuityBlock(int p, int i) {
  BlockInfo b = NewBlock(BlockKind::kContinuity, p, i, 3);
  AppendRange(ControlIndex(p, i), 6, &b.cols);
  AppendRange(ControlIndex(p, i + 1), 3, &b.cols);
  AddTimeColumns(&b);
  const int nc = static_cast<int>(b.cols.size());
  b.mask.assign(3 * nc, 0);
  for (int c = 0; c < 3; ++c) {
    for (int j : {c, 3 + c, 6 + c}) b.mask[c * nc + j] = 1;
    for (int j = 9; j < nc; ++j) b.mask[c * nc + j] = 1;  // d t_i, d t_i+1 (Delta_t)
  }
  AddBlock(std::move(b));
}

void Transcription::AddSegmentBlocks(int p, int i) {
  const PhaseLayout& L = layout_[p];
  const PathConstraintOptions& path = spec_.phases[p].path;
  AddDefectBlock(p, i);     // Eqs. 35-37
  if (L.free && path.cone)  // Eq. 38
    AddPathBlock(BlockKind::kCone, p, i, ControlIndex(p, i), 1, L.slack_cone);
  if (L.free && path.unit_norm)  // Eq. 39
    AddPathBlock(BlockKind::kUnitNorm, p, i, ControlIndex(p, i), 3, -1);
  if (L.free && path.control_continuity) AddContinuityBlock(p, i);  // Eqs. 40-42
  if (path.earth_altitude)                                          // Eq. 43
    AddPathBlock(BlockKind::kEarthAltitude, p, i, StateIndex(p, i), 3, L.slack_earth);
  if (path.moon_altitude)  // Eq. 44
    AddPathBlock(BlockKind::kMoonAltitude, p, i, StateIndex(p, i), 3, L.slack_moon);
  if (L.free && path.rotation_rate)  // Eq. 45
    AddPathBlock(BlockKind::kRotationRate, p, i, ControlRateIndex(p, i), 3, L.slack_rate);
}

// State continuity across the boundary after phase p; between two free-control phases also
// the sail normal (the attitude cannot jump).
void Transcription::AddPhaseLinkBlock(int p) {
  const int n = NumNodes(p);
  const bool link_control = layout_[p].free && layout_[p + 1].free;
  BlockInfo b = NewBlock(BlockKind::kPhaseLink, p, p, link_control ? 9 : 6);
  AppendRange(StateIndex(p, n - 1), 6, &b.cols);
  AppendRange(StateIndex(p + 1, 0), 6, &b.cols);
  if (link_control) {
    AppendRange(ControlIndex(p, n - 1), 3, &b.cols);
    AppendRange(ControlIndex(p + 1, 0), 3, &b.cols);
  }
  const int nc = static_cast<int>(b.cols.size());
  b.mask.assign(b.rows * nc, 0);
  for (int c = 0; c < 6; ++c) b.mask[c * nc + c] = b.mask[c * nc + 6 + c] = 1;
  for (int c = 0; link_control && c < 3; ++c)
    b.mask[(6 + c) * nc + 12 + c] = b.mask[(6 + c) * nc + 15 + c] = 1;
  AddBlock(std::move(b));
}

// Pattern from the declared masks, then each mask entry's slot in the value array.
void Transcription::BuildPatternAndSlots() {
  std::vector<Eigen::Triplet<double, int>> triplets;
  for (const BlockInfo& b : blocks_) {
    const int nc = static_cast<int>(b.cols.size());
    for (int r = 0; r < b.rows; ++r)
      for (int c = 0; c < nc; ++c)
        if (b.mask[r * nc + c]) triplets.emplace_back(b.row0 + r, b.cols[c], 1.0);
  }
  pattern_.resize(num_constraints_, num_variables_);
  pattern_.setFromTriplets(triplets.begin(), triplets.end());
  pattern_.makeCompressed();
  const int* outer = pattern_.outerIndexPtr();
  const int* inner = pattern_.innerIndexPtr();
  for (BlockInfo& b : blocks_) {
    const int nc = static_cast<int>(b.cols.size());
    b.slots.assign(b.rows * nc, -1);
    for (int r = 0; r < b.rows; ++r)
      for (int c = 0; c < nc; ++c) {
        if (!b.mask[r * nc + c]) continue;
        const int col = b.cols[c], row = b.row0 + r;
        const int* it = std::lower_bound(inner + outer[col], inner + outer[col + 1], row);
        b.slots[r * nc + c] = static_cast<int>(it - inner);
      }
  }
}

void Transcription::BuildBlocks() {
  blocks_.clear();
  num_constraints_ = 0;
  const std::vector<std::vector<std::vector<int>>> points = PointConstraintsByNode();
  for (int p = 0; p < NumPhases(); ++p) {
    const int n = NumNodes(p);
    for (int i = 0; i < n; ++i) {
      // Eqs. 46-47 (c_1 before F_1, c_n after F_n-1: Eq. 51)
      for (int k : points[p][i]) AddPointBlock(p, i, k);
      if (i < n - 1) AddSegmentBlocks(p, i);
    }
    if (p + 1 < NumPhases()) AddPhaseLinkBlock(p);
  }
  BuildPatternAndSlots();
}

void Transcription::SetPathBounds(int phase, double min_earth_altitude_km,
                                  double min_moon_altitude_km,
                                  double max_rotation_rate_deg_per_day) {
  if (phase < 0 || phase >= NumPhases())
    throw std::invalid_argument("SetPathBounds: phase " + std::to_string(phase) +
                                " does not exist");
  PathConstraintOptions o = spec_.phases[phase].path;
  o.min_earth_altitude_km = min_earth_altitude_km;
  o.min_moon_altitude_km = min_moon_altitude_km;
  o.max_rotation_rate_deg_per_day = max_rotation_rate_deg_per_day;
  if (std::string why; !o.Validate(&why)) throw std::invalid_argument("SetPathBounds: " + why);
  spec_.phases[phase].path = o;
}

Vec3d Transcription::NodeControlConstant(int phase, int node) const {
  const PhaseSpec& ph = spec_.phases[phase];
  if (ph.control == ControlMode::kFixed) return Normalized(ph.fixed_control(ph.t[node]));
  return Vec3d::Zero();
}

template <typename T>
void Transcription::EvalDefect(const BlockInfo& b, const T* in, T* out,
                               const std::array<State<T>, 4>* reuse, int changed,
                               std::array<State<T>, 4>* fs_out,
                               const SegmentClock<T>* clock) const {
  const auto& g = GaussLobatto7Constants();
  const PhaseSpec& ph = spec_.phases[b.phase];
  const PhaseLayout& L = layout_[b.phase];
  const int seg = b.index;
  // The segment's times: the mesh's, or (free times) complex-stepped ones with their frames.
  const T t0 = clock ? clock->t0 : T(ph.t[seg]);
  const T dt = clock ? clock->dt : T(ph.t[seg + 1] - ph.t[seg]);
  const bool sail = ph.sail_on();
  // Inputs: x_i, [u_i, udot_i], x_i2, x_i3, x_i+1.
  const int xs_off[4] = {0, L.free ? 12 : 6, L.free ? 18 : 12, L.free ? 24 : 18};
  std::array<State<T>, 4> xs;
  for (int j = 0; j < 4; ++j)
    for (int c = 0; c < 6; ++c) xs[j](c) = in[xs_off[j] + c];
  Vec3<T> u0, udot;
  if (L.free) {
    u0 << in[6], in[7], in[8];
    udot << in[9], in[10], in[11];
  }
  auto control_at = [&](int k) -> Vec3<T> {
    if (L.free) return Semilinear<T>(u0, udot, T(g.tau[k]) * dt);  // Eq. 31
    if (ph.control == ControlMode::kFixed) return L.fixed_u[seg][k].template cast<T>();
    return Vec3<T>::Zero();
  };
  // f at point k. The node times are constants, so the Sun-sail frame is evaluated in double
  // once per mesh and model (UpdateFrames) and the sail term of Eq. 10, a0 (n_x)^2 R n, is added
  // here (the same expression as lib's SailAcceleration); this avoids complex cos/sin in the
  // complex step.
  const std::array<Mat3d, 7>* frame = sail ? &L.frames[seg] : nullptr;
  auto dynamics = [&](int k, const State<T>& x) -> State<T> {
    State<T> f = SailDynamics<T>(spec_.model, T(t0 + g.tau[k] * dt), x, Vec3<T>::Zero(), false);
    if (sail && spec_.model.a0 != 0.0) {
      const Vec3<T> n = control_at(k);
      const Vec3<T> n_syn = clock ? Vec3<T>(clock->frames[k] * n) : Vec3<T>((*frame)[k] * n);
      f.template tail<3>() += (T(spec_.model.a0) * n(0) * n(0)) * n_syn;
    }
    return f;
  };
  // Dynamics at the state points, then the states and defects at the defect points.
  std::array<State<T>, 4> fs;
  for (int j = 0; j < 4; ++j)
    fs[j] = (reuse && j != changed) ? (*reuse)[j] : dynamics(GaussLobatto7::kStatePoint[j], xs[j]);
  if (fs_out) *fs_out = fs;
  for (int d = 0; d < 3; ++d) {
    const int k = GaussLobatto7::kDefectPoint[d];
    State<T> xd = State<T>::Zero();  // Eqs. 32-34
    State<T> zeta = State<T>::Zero();
    State<T> fsum = State<T>::Zero();
    for (int j = 0; j < 4; ++j) {
      xd += g.a[d][j] * xs[j];
      fsum += g.v[d][j] * fs[j];
    }
    xd += dt * fsum;
    const State<T> fd = dynamics(k, xd);
    State<T> wsum = g.w_self[d] * fd;  // Eqs. 35-37
    for (int j = 0; j < 4; ++j) {
      zeta += g.b[d][j] * xs[j];
      wsum += g.w[d][j] * fs[j];
    }
    zeta += dt * wsum;
    for (int c = 0; c < 6; ++c) out[6 * d + c] = zeta(c);
  }
}

template <typename T>
void Transcription::EvalBlock(const BlockInfo& b, const T* in, T* out) const {
  const PhaseSpec& ph = spec_.phases[b.phase];
  const double mu = spec_.model.mu;
  switch (b.kind) {
    case BlockKind::kDefect:
      EvalDefect<T>(b, in, out);
      return;
    case BlockKind::kCone:  // Eq. 38 (without the slack: u_x >= 0)
      out[0] = b.cols.size() > 1 ? in[0] - in[1] * in[1] : in[0];
      return;
    case BlockKind::kUnitNorm:  // Eq. 39
      out[0] = T(1) - Sqrt(in[0] * in[0] + in[1] * in[1] + in[2] * in[2]);
      return;
    case BlockKind::kContinuity: {  // Eqs. 40-42
      const T dt(time_step(b.phase, b.index));
      for (int c = 0; c < 3; ++c) out[c] = in[c] + in[3 + c] * dt - in[6 + c];
      return;
    }
    case BlockKind::kEarthAltitude: {  // Eq. 43
      const Vec3<T> r(in[0], in[1], in[2]);
      out[0] = T(KmToDu(kEarthRadiusKm + ph.path.min_earth_altitude_km)) - EarthDistance<T>(mu, r);
      if (ph.path.slack_form) out[0] += in[3] * in[3];  // else <= 0
      return;
    }
    case BlockKind::kMoonAltitude: {  // Eq. 44
      const Vec3<T> r(in[0], in[1], in[2]);
      out[0] = T(KmToDu(kMoonRadiusKm + ph.path.min_moon_altitude_km)) - MoonDistance<T>(mu, r);
      if (ph.path.slack_form) out[0] += in[3] * in[3];  // else <= 0
      return;
    }
    case BlockKind::kRotationRate: {  // Eq. 45
      const T rate2 = in[0] * in[0] + in[1] * in[1] + in[2] * in[2];
      const T rmax(DegPerDayToRadPerTu(ph.path.max_rotation_rate_deg_per_day));
      if (!ph.path.slack_form) {
        // The NLP's inequality >= 0 on |udot|^2 (D131): the same set, smooth at udot = 0 where
        // |udot| is not, scaled to the same slope at the bound.
        out[0] = T(ph.path.rotation_rate_scale) * (rmax * rmax - rate2) / (T(2) * rmax);
        return;
      }
      out[0] = T(ph.path.rotation_rate_scale) * (rmax - Sqrt(rate2));
      out[0] -= T(ph.path.rotation_rate_scale) * in[3] * in[3];
      return;
    }
    case BlockKind::kPoint: {
      const PointConstraint& pc = *spec_.point_constraints[b.point].constraint;
      State<T> x;
      for (int c = 0; c < 6; ++c) x(c) = in[c];
      Vec3<T> u;
      if (pc.UsesControl())
        u << in[6], in[7], in[8];
      else
        u = NodeControlConstant(b.phase, b.index).template cast<T>();
      pc.Evaluate(spec_.model, T(ph.t[b.index]), x, u, out);
      return;
    }
    case BlockKind::kPhaseLink:
      for (int c = 0; c < 6; ++c) out[c] = in[c] - in[6 + c];
      for (int c = 0; c < b.rows - 6; ++c) out[6 + c] = in[12 + c] - in[15 + c];
      return;
  }
}

bool Transcription::EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* residual) const {
  residual->resize(num_constraints_);
  if (!SyncTimes(x)) {
    residual->setConstant(std::numeric_limits<double>::quiet_NaN());
    return false;
  }
  std::vector<double> in, out;
  for (const BlockInfo& b : blocks_) {
    in.resize(b.cols.size());
    out.resize(b.rows);
    for (size_t c = 0; c < b.cols.size(); ++c) in[c] = x[b.cols[c]];
    EvalBlock<double>(b, in.data(), out.data());
    for (int r = 0; r < b.rows; ++r) (*residual)[b.row0 + r] = out[r];
  }
  return residual->allFinite();
}

bool Transcription::EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                                     SparseMatrixd* jacobian) const {
  return FillJacobian(x, true, residual, jacobian);
}

bool Transcription::EvaluateJacobianByComplexStep(const Eigen::VectorXd& x,
                                                  Eigen::VectorXd* residual,
                                                  SparseMatrixd* jacobian) const {
  return FillJacobian(x, false, residual, jacobian);
}

bool Transcription::FillJacobian(const Eigen::VectorXd& x, bool closed_form_defects,
                                 Eigen::VectorXd* residual, SparseMatrixd* jacobian) const {
  residual->resize(num_constraints_);
  if (!SyncTimes(x)) {
    residual->setConstant(std::numeric_limits<double>::quiet_NaN());
    return false;
  }
  double* values = jacobian->valuePtr();
  std::vector<double> in, out, dense;
  std::vector<Complex> inc, outc;
  const double h = kComplexStep;
  bool finite = true;
  for (const BlockInfo& b : blocks_) {
    const int nc = static_cast<int>(b.cols.size());
    in.resize(nc);
    out.resize(b.rows);
    for (int c = 0; c < nc; ++c) in[c] = x[b.cols[c]];
    if (closed_form_defects && b.kind == BlockKind::kDefect) {
      dense.resize(b.rows * nc);
      DefectJacobian(b, in.data(), out.data(), dense.data());
      for (int r = 0; r < b.rows; ++r) (*residual)[b.row0 + r] = out[r];
      for (int e = 0; e < b.rows * nc; ++e) {
        const int slot = b.slots[e];
        if (slot < 0) continue;
        values[slot] = dense[e];
        if (!std::isfinite(dense[e])) finite = false;
      }
      if (b.time_cols) finite &= FillTimeColumns(b, in.data(), values);
      continue;
    }
    inc.resize(nc);
    outc.resize(b.rows);
    EvalBlock<double>(b, in.data(), out.data());
    for (int r = 0; r < b.rows; ++r) (*residual)[b.row0 + r] = out[r];
    for (int c = 0; c < nc; ++c) inc[c] = Complex(in[c], 0.0);
    // Defects: a state column changes f at its own state point only, so the other three are
    // reused from the unperturbed evaluation (the defect points are always re-evaluated).
    std::array<State<Complex>, 4> base_fs;
    const bool defect = b.kind == BlockKind::kDefect;
    const bool free = defect && layout_[b.phase].free;
    if (defect) EvalDefect<Complex>(b, inc.data(), outc.data(), nullptr, -1, &base_fs);
    for (int c = 0; c < nc - b.time_cols; ++c) {
      inc[c] = Complex(in[c], h);
      if (defect) {
        // Inputs: x_i [0, 6), (u_i, udot_i) [6, 12) when free, x_i2, x_i3, x_i+1.
        int point = c / 6;
        if (free) point = c < 6 ? 0 : (c < 12 ? -1 : c / 6 - 1);
        EvalDefect<Complex>(b, inc.data(), outc.data(), point >= 0 ? &base_fs : nullptr, point);
      } else {
        EvalBlock<Complex>(b, inc.data(), outc.data());
      }
      inc[c] = Complex(in[c], 0.0);
      for (int r = 0; r < b.rows; ++r) {
        const int slot = b.slots[r * nc + c];
        if (slot < 0) continue;
        const double d = outc[r].imag() / h;
        values[slot] = d;
        if (!std::isfinite(d)) finite = false;
      }
    }
    if (b.time_cols) finite &= FillTimeColumns(b, in.data(), values);
  }
  return finite && residual->allFinite();
}

// --- Accessors ---------------------------------------------------------------------------

State6d Transcription::state(const Eigen::VectorXd& X, int phase, int node) const {
  return X.segment<6>(StateIndex(phase, node));
}

Vec3d Transcription::control(const Eigen::VectorXd& X, int phase, int node) const {
  if (layout_[phase].free) return X.segment<3>(ControlIndex(phase, node));
  return NodeControlConstant(phase, node);
}

Vec3d Transcription::control_rate(const Eigen::VectorXd& X, int phase, int segment) const {
  if (layout_[phase].free) return X.segment<3>(ControlRateIndex(phase, segment));
  if (spec_.phases[phase].control == ControlMode::kFixed)
    return (NodeControlConstant(phase, segment + 1) - NodeControlConstant(phase, segment)) /
           time_step(phase, segment);
  return Vec3d::Zero();
}

State6d Transcription::internal_state(const Eigen::VectorXd& X, int phase, int segment,
                                      int k) const {
  return X.segment<6>(InternalStateIndex(phase, segment, k));
}

Eigen::VectorXd Transcription::slack(const Eigen::VectorXd& X, int phase, int segment) const {
  const int ns = layout_[phase].num_slacks;
  if (ns == 0) return Eigen::VectorXd();
  return X.segment(SlackIndex(phase, segment), ns);
}

void Transcription::SegmentData(const Eigen::VectorXd& X, int phase, int segment,
                                std::array<State6d, 4>* values,
                                std::array<State6d, 4>* slopes) const {
  const auto& g = GaussLobatto7Constants();
  const PhaseSpec& ph = spec_.phases[phase];
  const PhaseLayout& L = layout_[phase];
  const double t0 = ph.t[segment], dt = time_step(phase, segment);
  (*values)[0] = state(X, phase, segment);
  (*values)[1] = internal_state(X, phase, segment, 0);
  (*values)[2] = internal_state(X, phase, segment, 1);
  (*values)[3] = state(X, phase, segment + 1);
  for (int j = 0; j < 4; ++j) {
    const int k = GaussLobatto7::kStatePoint[j];
    Vec3d u = Vec3d::Zero();
    if (L.free)
      u = Semilinear<double>(X.segment<3>(ControlIndex(phase, segment)),
                             X.segment<3>(ControlRateIndex(phase, segment)), g.tau[k] * dt);
    else if (ph.control == ControlMode::kFixed)
      u = L.fixed_u[segment][k];
    (*slopes)[j] =
        dt * SailDynamics<double>(spec_.model, t0 + g.tau[k] * dt, (*values)[j], u, ph.sail_on());
  }
}

namespace {
int FindSegment(const std::vector<double>& t, double time) {
  const int n = static_cast<int>(t.size());
  int i = static_cast<int>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
  return std::clamp(i, 0, n - 2);
}
}  // namespace

State6d Transcription::InterpolateState(const Eigen::VectorXd& X, int phase, double t) const {
  const auto& g = GaussLobatto7Constants();
  const int seg = FindSegment(spec_.phases[phase].t, t);
  std::array<State6d, 4> v, s;
  SegmentData(X, phase, seg, &v, &s);
  std::array<double, 4> hv, hs;
  g.Basis((t - time(phase, seg)) / time_step(phase, seg), &hv, &hs);
  State6d x = State6d::Zero();  // Eq. 28 in the Hermite basis
  for (int j = 0; j < 4; ++j) x += hv[j] * v[j] + hs[j] * s[j];
  return x;
}

Vec3d Transcription::InterpolateControl(const Eigen::VectorXd& X, int phase, double t) const {
  const PhaseSpec& ph = spec_.phases[phase];
  if (ph.control == ControlMode::kNone) return Vec3d::Zero();
  if (ph.control == ControlMode::kFixed) return Normalized(ph.fixed_control(t));
  const int seg = FindSegment(ph.t, t);
  return Semilinear<double>(X.segment<3>(ControlIndex(phase, seg)),
                            X.segment<3>(ControlRateIndex(phase, seg)), t - ph.t[seg]);
}

std::vector<PhaseValues> Transcription::Unpack(const Eigen::VectorXd& X) const {
  if (!SyncTimes(X)) throw std::invalid_argument("Unpack: the time variables do not increase");
  std::vector<PhaseValues> out(NumPhases());
  for (int p = 0; p < NumPhases(); ++p) {
    PhaseValues& v = out[p];
    const PhaseSpec& ph = spec_.phases[p];
    v.name = ph.name;
    v.control = ph.control;
    v.t = ph.t;
    const int n = NumNodes(p);
    for (int i = 0; i < n; ++i) {
      v.x.push_back(state(X, p, i));
      v.u.push_back(control(X, p, i));
      if (i == n - 1) break;
      v.udot.push_back(control_rate(X, p, i));
      v.x_internal.push_back({internal_state(X, p, i, 0), internal_state(X, p, i, 1)});
      v.slack.push_back(slack(X, p, i));
    }
  }
  return out;
}

Eigen::VectorXd Transcription::Pack(const std::vector<PhaseValues>& values) const {
  if (static_cast<int>(values.size()) != NumPhases())
    throw std::invalid_argument("Pack: " + std::to_string(values.size()) +
                                " phases given, the transcription has " +
                                std::to_string(NumPhases()));
  Eigen::VectorXd X = Eigen::VectorXd::Zero(num_variables_);
  if (HasFreeTimes()) {  // the time variables from the values' first and last node times
    if (values.front().t.empty() || values.back().t.empty())
      throw std::invalid_argument("Pack: a phase has no node times");
    if (start_time_index_ >= 0) X[start_time_index_] = values.front().t.front();
    if (end_time_index_ >= 0) X[end_time_index_] = values.back().t.back();
    if (!SyncTimes(X)) throw std::invalid_argument("Pack: the free times do not increase");
  }
  bool need_slacks = false;
  for (int p = 0; p < NumPhases(); ++p) {
    const PhaseValues& v = values[p];
    const int n = NumNodes(p);
    const std::string who = "Pack: " + PhaseName(spec_, p);
    auto need = [&](const char* field, size_t got, size_t want) {
      if (got != want)
        throw std::invalid_argument(who + ": " + field + " has " + std::to_string(got) +
                                    " entries, expected " + std::to_string(want));
    };
    need("t", v.t.size(), n);
    need("x", v.x.size(), n);
    need("x_internal", v.x_internal.size(), n - 1);
    for (int i = 0; i < n; ++i)
      if (std::abs(v.t[i] - time(p, i)) > 1e-11 * std::max(1.0, std::abs(time(p, i))))
        throw std::invalid_argument(who + ": t[" + std::to_string(i) +
                                    "] = " + std::to_string(v.t[i]) + " differs from the mesh");
    if (layout_[p].free) {
      need("u", v.u.size(), n);
      need("udot", v.udot.size(), n - 1);
    }
    const int ns = layout_[p].num_slacks;
    const bool slacks_given = !v.slack.empty();
    if (slacks_given)
      need("slack", v.slack.size(), n - 1);
    else if (ns > 0)
      need_slacks = true;
    for (int i = 0; i < n; ++i) {
      X.segment<6>(StateIndex(p, i)) = v.x[i];
      if (layout_[p].free) X.segment<3>(ControlIndex(p, i)) = v.u[i];
      if (i == n - 1) break;
      if (layout_[p].free) X.segment<3>(ControlRateIndex(p, i)) = v.udot[i];
      X.segment<6>(InternalStateIndex(p, i, 0)) = v.x_internal[i][0];
      X.segment<6>(InternalStateIndex(p, i, 1)) = v.x_internal[i][1];
      if (slacks_given) {
        if (v.slack[i].size() != ns)
          throw std::invalid_argument(who + ": slack[" + std::to_string(i) + "] has " +
                                      std::to_string(v.slack[i].size()) + " entries, expected " +
                                      std::to_string(ns));
        if (ns > 0) X.segment(SlackIndex(p, i), ns) = v.slack[i];
      }
    }
  }
  if (need_slacks) ComputeSlacks(&X);
  return X;
}

Eigen::VectorXd Transcription::InitialGuess(
    const std::function<State6d(double)>& state_of_t,
    const std::function<Vec3d(double)>& control_of_t) const {
  const auto& g = GaussLobatto7Constants();
  Eigen::VectorXd X = Eigen::VectorXd::Zero(num_variables_);
  if (start_time_index_ >= 0) X[start_time_index_] = spec_.phases.front().t.front();
  if (end_time_index_ >= 0) X[end_time_index_] = spec_.phases.back().t.back();
  for (int p = 0; p < NumPhases(); ++p) {
    const PhaseSpec& ph = spec_.phases[p];
    const bool free = layout_[p].free;
    if (free && !control_of_t)
      throw std::invalid_argument("InitialGuess: " + PhaseName(spec_, p) +
                                  " has free control but no control function was given");
    const int n = NumNodes(p);
    for (int i = 0; i < n; ++i) {
      X.segment<6>(StateIndex(p, i)) = state_of_t(ph.t[i]);
      if (free) X.segment<3>(ControlIndex(p, i)) = Normalized(control_of_t(ph.t[i]));
      if (i == n - 1) break;
      const double dt = time_step(p, i);
      X.segment<6>(InternalStateIndex(p, i, 0)) = state_of_t(ph.t[i] + g.tau[2] * dt);
      X.segment<6>(InternalStateIndex(p, i, 1)) = state_of_t(ph.t[i] + g.tau[4] * dt);
    }
    if (free)
      for (int i = 0; i + 1 < n; ++i)
        X.segment<3>(ControlRateIndex(p, i)) =
            (X.segment<3>(ControlIndex(p, i + 1)) - X.segment<3>(ControlIndex(p, i))) /
            time_step(p, i);
  }
  ComputeSlacks(&X);
  return X;
}

void Transcription::ComputeSlacks(Eigen::VectorXd* X) const {
  const double mu = spec_.model.mu;
  for (int p = 0; p < NumPhases(); ++p) {
    const PhaseLayout& L = layout_[p];
    if (L.num_slacks == 0) continue;
    const PathConstraintOptions& path = spec_.phases[p].path;
    for (int i = 0; i + 1 < NumNodes(p); ++i) {
      const int s0 = SlackIndex(p, i);
      const Vec3d r = X->segment<3>(StateIndex(p, i));
      auto root = [](double margin) { return std::sqrt(std::max(0.0, margin)); };
      if (L.slack_cone >= 0) (*X)[s0 + L.slack_cone] = root((*X)[ControlIndex(p, i)]);
      if (L.slack_earth >= 0)
        (*X)[s0 + L.slack_earth] = root(EarthDistance<double>(mu, r) -
                                        KmToDu(kEarthRadiusKm + path.min_earth_altitude_km));
      if (L.slack_moon >= 0)
        (*X)[s0 + L.slack_moon] =
            root(MoonDistance<double>(mu, r) - KmToDu(kMoonRadiusKm + path.min_moon_altitude_km));
      if (L.slack_rate >= 0)
        (*X)[s0 + L.slack_rate] = root(DegPerDayToRadPerTu(path.max_rotation_rate_deg_per_day) -
                                       X->segment<3>(ControlRateIndex(p, i)).norm());
    }
  }
}

std::string Transcription::RowLabel(int row) const {
  if (row < 0 || row >= num_constraints_) return "row " + std::to_string(row) + " (none)";
  auto it = std::upper_bound(blocks_.begin(), blocks_.end(), row,
                             [](int r, const BlockInfo& b) { return r < b.row0; });
  const BlockInfo& b = *(it - 1);
  const int local = row - b.row0;
  std::ostringstream os;
  os << PhaseName(spec_, b.phase) << " ";
  switch (b.kind) {
    case BlockKind::kDefect: {
      static const char* names[3] = {"zeta_i1", "zeta_ic", "zeta_i4"};
      os << "segment " << b.index << " defect " << names[local / 6] << "[" << local % 6 << "]";
      break;
    }
    case BlockKind::kPoint:
      os << "node " << b.index << " point constraint " << b.point << " ("
         << spec_.point_constraints[b.point].constraint->Name() << ")[" << local << "]";
      break;
    case BlockKind::kPhaseLink:
      if (local < 6)
        os << "boundary to phase " << b.phase + 1 << " state continuity[" << local << "]";
      else
        os << "boundary to phase " << b.phase + 1 << " control continuity[" << local - 6 << "]";
      break;
    default:
      os << "segment " << b.index << " " << ToString(b.kind) << "[" << local << "]";
  }
  return os.str();
}

// mesh/transcription_hessian.cc evaluates the path and point blocks on hyper-dual numbers.
template void Transcription::EvalBlock<HyperDual>(const BlockInfo&, const HyperDual*,
                                                  HyperDual*) const;
// mesh/free_time.cc evaluates the defects with complex times.
template void Transcription::EvalDefect<Complex>(const BlockInfo&, const Complex*, Complex*,
                                                 const std::array<State<Complex>, 4>*, int,
                                                 std::array<State<Complex>, 4>*,
                                                 const SegmentClock<Complex>*) const;

}  // namespace sailtraj
