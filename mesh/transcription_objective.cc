#include "sailtraj/mesh/transcription_objective.h"

#include <cmath>
#include <stdexcept>

#include "sailtraj/mesh/internal/lobatto_hessian.h"

namespace sailtraj {

void TranscriptionObjective::AddStartTime(double weight) {
  if (transcription_.StartTimeIndex() < 0)
    throw std::invalid_argument("objective: the start time is not free (free_time.start)");
  linear_.emplace_back(transcription_.StartTimeIndex(), weight);
}

void TranscriptionObjective::AddEndTime(double weight) {
  if (transcription_.EndTimeIndex() < 0)
    throw std::invalid_argument("objective: the end time is not free (free_time.end)");
  linear_.emplace_back(transcription_.EndTimeIndex(), weight);
}

void TranscriptionObjective::AddDuration(double weight) {
  if (!transcription_.HasFreeTimes())
    throw std::invalid_argument("objective: the transfer time needs a free start or end time");
  if (transcription_.StartTimeIndex() >= 0)
    AddStartTime(-weight);
  else
    constant_ -= weight * transcription_.time(0, 0);  // a fixed start
  if (transcription_.EndTimeIndex() >= 0)
    AddEndTime(weight);
  else
    constant_ +=
        weight * transcription_.time(transcription_.NumPhases() - 1,
                                     transcription_.NumNodes(transcription_.NumPhases() - 1) - 1);
}

void TranscriptionObjective::AddNodeFunction(NodeRef where,
                                             std::shared_ptr<const PointConstraint> f,
                                             double weight) {
  if (!f || f->Size() != 1)
    throw std::invalid_argument("objective: a node function must be a scalar (Size() 1)");
  const int node = transcription_.ResolveNode(where);
  if (f->UsesControl() && !transcription_.HasControlVariables(where.phase))
    throw std::invalid_argument("objective: " + f->Name() +
                                " uses the control but the phase has no control variables");
  nodes_.push_back({where.phase, node, std::move(f), weight});
}

void TranscriptionObjective::AddControlRateSquares(double weight) {
  AddRateTerms(weight, /*by_duration=*/false);
}

void TranscriptionObjective::AddControlRateIntegral(double weight) {
  AddRateTerms(weight, /*by_duration=*/true);
}

void TranscriptionObjective::AddRateTerms(double weight, bool by_duration) {
  const Transcription& tr = transcription_;
  const bool first = rate_terms_.empty();  // later calls add to the same terms, in order
  size_t n = 0;
  for (int p = 0; p < tr.NumPhases(); ++p) {
    if (!tr.HasControlVariables(p)) continue;
    for (int i = 0; i < tr.NumSegments(p); ++i, ++n) {
      const double w = by_duration ? weight * (tr.time(p, i + 1) - tr.time(p, i)) : weight;
      if (first)
        rate_terms_.push_back({tr.ControlRateIndex(p, i), w});
      else
        rate_terms_[n].weight += w;
    }
  }
}

bool TranscriptionObjective::Evaluate(const Eigen::VectorXd& x, double* value,
                                      Eigen::VectorXd* gradient) const {
  const Transcription& tr = transcription_;
  if (!tr.SyncTimes(x)) return false;
  double v = constant_;
  if (gradient) gradient->setZero(x.size());
  for (const auto& [index, w] : linear_) {
    v += w * x[index];
    if (gradient) (*gradient)[index] += w;
  }
  for (const RateTerm& term : rate_terms_) {
    const Eigen::Vector3d w = x.segment<3>(term.index);
    v += term.weight * w.squaredNorm();
    if (gradient) gradient->segment<3>(term.index) += (2.0 * term.weight) * w;
  }
  const double h = Transcription::kComplexStep;
  for (const NodeTerm& term : nodes_) {
    const int xi = tr.StateIndex(term.phase, term.node);
    const int ui = term.f->UsesControl() ? tr.ControlIndex(term.phase, term.node) : -1;
    const double t = tr.time(term.phase, term.node);
    State<Complex> xs;
    Vec3<Complex> us = Vec3<Complex>::Zero();
    for (int c = 0; c < 6; ++c) xs(c) = x[xi + c];
    if (ui >= 0)
      for (int c = 0; c < 3; ++c) us(c) = x[ui + c];
    else
      us = tr.control(x, term.phase, term.node).cast<Complex>();
    Complex out;
    term.f->Evaluate(tr.model(), Complex(t), xs, us, &out);
    v += term.weight * out.real();
    if (!gradient) continue;
    auto derivative = [&](Complex* slot, Complex tc) {
      const Complex saved = *slot;
      *slot += Complex(0.0, h);
      term.f->Evaluate(tr.model(), tc, xs, us, &out);
      *slot = saved;
      return term.weight * out.imag() / h;
    };
    for (int c = 0; c < 6; ++c) (*gradient)[xi + c] += derivative(&xs(c), Complex(t));
    for (int c = 0; ui >= 0 && c < 3; ++c) (*gradient)[ui + c] += derivative(&us(c), Complex(t));
    if (term.f->UsesTime() && tr.HasFreeTimes()) {
      term.f->Evaluate(tr.model(), Complex(t, h), xs, us, &out);
      const double dt = term.weight * out.imag() / h;
      const auto s = tr.TimeSensitivity(term.phase, term.node);
      if (tr.StartTimeIndex() >= 0) (*gradient)[tr.StartTimeIndex()] += dt * s[0];
      if (tr.EndTimeIndex() >= 0) (*gradient)[tr.EndTimeIndex()] += dt * s[1];
    }
  }
  *value = v;
  return std::isfinite(v) && (!gradient || gradient->allFinite());
}

std::vector<std::vector<int>> TranscriptionObjective::HessianGroups(int) const {
  std::vector<std::vector<int>> groups;
  for (const NodeTerm& term : nodes_) {
    std::vector<int> g;
    const int xi = transcription_.StateIndex(term.phase, term.node);
    for (int c = 0; c < 6; ++c) g.push_back(xi + c);
    if (term.f->UsesControl())
      for (int c = 0; c < 3; ++c)
        g.push_back(transcription_.ControlIndex(term.phase, term.node) + c);
    if (transcription_.StartTimeIndex() >= 0) g.push_back(transcription_.StartTimeIndex());
    if (transcription_.EndTimeIndex() >= 0) g.push_back(transcription_.EndTimeIndex());
    groups.push_back(g);
  }
  for (const RateTerm& term : rate_terms_)
    groups.push_back({term.index, term.index + 1, term.index + 2});
  return groups;  // the linear terms add nothing
}

bool TranscriptionObjective::AddHessian(const Eigen::VectorXd& x, double factor,
                                        const HessianSink& add) const {
  const Transcription& tr = transcription_;
  if (!tr.SyncTimes(x)) return false;
  for (const RateTerm& term : rate_terms_)
    for (int c = 0; c < 3; ++c) add(term.index + c, term.index + c, 2.0 * term.weight * factor);
  bool finite = true;
  for (const NodeTerm& term : nodes_) {
    // The term's inputs: x (6), u (3, when it uses the control), the free time variables.
    std::vector<int> cols;
    const int xi = tr.StateIndex(term.phase, term.node);
    for (int c = 0; c < 6; ++c) cols.push_back(xi + c);
    const bool uses_u = term.f->UsesControl();
    if (uses_u)
      for (int c = 0; c < 3; ++c) cols.push_back(tr.ControlIndex(term.phase, term.node) + c);
    const auto s = tr.TimeSensitivity(term.phase, term.node);
    std::vector<double> slope;
    if (term.f->UsesTime() && tr.HasFreeTimes()) {
      if (tr.StartTimeIndex() >= 0) cols.push_back(tr.StartTimeIndex()), slope.push_back(s[0]);
      if (tr.EndTimeIndex() >= 0) cols.push_back(tr.EndTimeIndex()), slope.push_back(s[1]);
    }
    const int nx = uses_u ? 9 : 6, k = static_cast<int>(cols.size());
    std::vector<HyperDual> in(k);
    for (int c = 0; c < k; ++c) in[c] = HyperDual(x[cols[c]]);
    const Vec3d u_fixed = tr.control(x, term.phase, term.node);
    internal::ForEachPair(&in, [&](int a, int c) {
      State<HyperDual> xs;
      for (int r = 0; r < 6; ++r) xs(r) = in[r];
      Vec3<HyperDual> us =
          uses_u ? Vec3<HyperDual>(in[6], in[7], in[8]) : u_fixed.cast<HyperDual>();
      HyperDual t(tr.time(term.phase, term.node));
      for (int v = nx; v < k; ++v) t += slope[v - nx] * (in[v] - HyperDual(in[v].a));
      HyperDual out;
      term.f->Evaluate(tr.model(), t, xs, us, &out);
      const double value = factor * term.weight * out.d;
      finite &= std::isfinite(value);
      if (value != 0.0) add(std::max(cols[a], cols[c]), std::min(cols[a], cols[c]), value);
    });
  }
  return finite;
}

}  // namespace sailtraj
