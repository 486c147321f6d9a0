#include "sailtraj/mesh/solution_export.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/validation.h"
#include "sailtraj/mesh/gauss_lobatto7.h"

namespace sailtraj {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The segment of a phase holding t: largest i with t_i <= t, clamped to [0, n - 2]
// (Transcription::InterpolateState's choice).
int SegmentOf(const std::vector<double>& t, double time) {
  const int n = static_cast<int>(t.size());
  const int i = static_cast<int>(std::upper_bound(t.begin(), t.end(), time) - t.begin()) - 1;
  return std::clamp(i, 0, n - 2);
}

// Eq. 31: (u + s udot) / |u + s udot|.
Vec3d Semilinear(const Vec3d& u, const Vec3d& udot, double s) {
  return (u + s * udot).normalized();
}

void CheckPhase(const Solution& solution, int phase) {
  if (phase < 0 || phase >= static_cast<int>(solution.phases.size()))
    throw std::invalid_argument("phase " + std::to_string(phase) +
                                " out of range (the solution has " +
                                std::to_string(solution.phases.size()) + " phases)");
}

}  // namespace

std::string ToString(ExportFrame frame) { return frame == ExportFrame::kEci ? "eci" : "synodic"; }

bool FromString(std::string_view text, ExportFrame* frame) {
  if (text == "synodic") {
    *frame = ExportFrame::kSynodic;
  } else if (text == "eci") {
    *frame = ExportFrame::kEci;
  } else {
    return false;
  }
  return true;
}

bool ExportOptions::Validate(std::string* message) const {
  std::ostringstream os;
  if (!(step_tu >= 0.0) || !std::isfinite(step_tu))
    os << "step_tu: value " << step_tu << " must be finite and >= 0 (0 = the nodes)";
  else if (!(merge_tu >= 0.0) || !std::isfinite(merge_tu))
    os << "merge_tu: value " << merge_tu << " must be finite and >= 0";
  else if (max_rows < 1)
    os << "max_rows: value " << max_rows << " must be >= 1";
  return ValidIfEmpty(os.str(), message);
}

State6d SolutionStateAt(const Solution& solution, int phase, double t) {
  CheckPhase(solution, phase);
  const PhaseValues& ph = solution.phases[phase];
  const int seg = SegmentOf(ph.t, t);
  if (t == ph.t[seg]) return ph.x[seg];
  if (t == ph.t[seg + 1]) return ph.x[seg + 1];
  const GaussLobatto7& g = GaussLobatto7Constants();
  const double t0 = ph.t[seg], dt = ph.t[seg + 1] - t0;
  // Hermite data of the segment (Transcription::SegmentData): values at tau = 0, tau_i2,
  // tau_i3, 1 and slopes Delta_t f with the segment's own control at those points (D29).
  const std::array<State6d, 4> values = {ph.x[seg], ph.x_internal[seg][0], ph.x_internal[seg][1],
                                         ph.x[seg + 1]};
  State6d x = State6d::Zero();
  std::array<double, 4> hv, hs;
  g.Basis((t - t0) / dt, &hv, &hs);
  for (int j = 0; j < 4; ++j) {
    const double s = g.tau[GaussLobatto7::kStatePoint[j]] * dt;
    const Vec3d u = ph.sail_on() ? Semilinear(ph.u[seg], ph.udot[seg], s) : Vec3d::Zero();
    const State6d slope =
        dt * SailDynamics<double>(solution.model, t0 + s, values[j], u, ph.sail_on());
    x += hv[j] * values[j] + hs[j] * slope;  // Eq. 28 in the Hermite basis
  }
  return x;
}

Vec3d SolutionControlAt(const Solution& solution, int phase, double t) {
  CheckPhase(solution, phase);
  const PhaseValues& ph = solution.phases[phase];
  if (!ph.sail_on()) return Vec3d::Zero();
  const int seg = SegmentOf(ph.t, t);
  if (t == ph.t[seg + 1]) return ph.u[seg + 1].normalized();
  return Semilinear(ph.u[seg], ph.udot[seg], t - ph.t[seg]);
}

std::vector<ExportRow> SampleSolution(const Solution& solution, const ExportOptions& options) {
  if (std::string e; !options.Validate(&e)) throw std::invalid_argument(e);
  ValidateSolution(solution);
  const int num_phases = static_cast<int>(solution.phases.size());
  const double t_begin = solution.phases.front().t.front();
  const double t_end = solution.phases.back().t.back();

  // (t, phase) in increasing t: a boundary time belongs to the phase that starts there.
  std::vector<std::pair<double, int>> samples;
  std::vector<char> is_node;
  if (options.step_tu == 0.0) {
    for (int p = 0; p < num_phases; ++p) {
      const std::vector<double>& t = solution.phases[p].t;
      const size_t n = p + 1 < num_phases ? t.size() - 1 : t.size();
      for (size_t i = 0; i < n; ++i) samples.emplace_back(t[i], p), is_node.push_back(1);
    }
  } else {
    const double span_rows = (t_end - t_begin) / options.step_tu;
    if (!(span_rows + num_phases + 1 <= options.max_rows)) {
      std::ostringstream os;
      os << "step_tu: value " << options.step_tu << " TU gives " << span_rows
         << " rows over the solution's " << t_end - t_begin << " TU, more than max_rows "
         << options.max_rows;
      throw std::invalid_argument(os.str());
    }
    std::vector<double> ends;  // every phase's first time, and the last time
    for (const PhaseValues& ph : solution.phases) ends.push_back(ph.t.front());
    ends.push_back(t_end);
    std::vector<double> times = ends;
    for (long k = 1;; ++k) {
      const double t = t_begin + static_cast<double>(k) * options.step_tu;
      if (t >= t_end) break;
      const auto it = std::lower_bound(ends.begin(), ends.end(), t);
      const bool near_end = (it != ends.end() && *it - t <= options.merge_tu) ||
                            (it != ends.begin() && t - *(it - 1) <= options.merge_tu);
      if (!near_end) times.push_back(t);
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    int p = 0;
    for (double t : times) {
      while (p + 1 < num_phases && t >= solution.phases[p + 1].t.front()) ++p;
      const std::vector<double>& pt = solution.phases[p].t;
      samples.emplace_back(t, p);
      is_node.push_back(std::binary_search(pt.begin(), pt.end(), t) ? 1 : 0);
    }
  }

  const double mu = solution.model.mu;
  const double phi20 = solution.phi20_deg * kDegToRad;
  std::vector<ExportRow> rows;
  rows.reserve(samples.size());
  for (size_t k = 0; k < samples.size(); ++k) {
    const auto [t, p] = samples[k];
    ExportRow r;
    r.t = t;
    r.phase = p;
    r.sail_on = solution.phases[p].sail_on();
    r.node = is_node[k] != 0;
    r.x_syn = SolutionStateAt(solution, p, t);
    r.earth_altitude_km =
        EarthDistance<double>(mu, r.x_syn.head<3>()) * kLengthUnitKm - kEarthRadiusKm;
    r.moon_altitude_km =
        MoonDistance<double>(mu, r.x_syn.head<3>()) * kLengthUnitKm - kMoonRadiusKm;
    Vec3d n_syn = Vec3d::Constant(kNaN);
    r.cone_deg = r.clock_deg = kNaN;
    if (r.sail_on) {
      const Vec3d n_ssf = SolutionControlAt(solution, p, t);
      const ConeClock cc = SsfToConeClock(n_ssf);
      r.cone_deg = cc.cone * kRadToDeg;
      r.clock_deg = cc.clock * kRadToDeg;
      n_syn = SunSailFrame<double>(solution.model, t) * n_ssf;
    }
    if (options.frame == ExportFrame::kSynodic) {
      r.r_km = r.x_syn.head<3>() * kLengthUnitKm;
      r.v_kms = r.x_syn.tail<3>() * kVelocityUnitKmS;
      r.normal = n_syn;
    } else {
      const CartesianKm eci = SynodicToEci(mu, t, phi20, r.x_syn);
      r.r_km = eci.r_km;
      r.v_kms = eci.v_kms;
      // A direction: the rotation of SynodicToEci without the origin shift and w x r.
      r.normal = EclipticToEquatorialRotation<double>() * RotationZ<double>(phi20 + t) * n_syn;
    }
    rows.push_back(r);
  }
  return rows;
}

}  // namespace sailtraj
