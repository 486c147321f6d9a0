#include "sailtraj/scenarios/analysis/losl_map.h"

#include <chrono>
#include <cmath>
#include <future>
#include <mutex>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/steering_law.h"
#include "sailtraj/lib/text_file.h"
#include "sailtraj/lib/thread_pool.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"

namespace sailtraj {
namespace {

double EarthDistanceKm(double mu, const State6d& x) {
  return EarthDistance<double>(mu, x.head<3>()) * kLengthUnitKm;
}

// d(r^2)/dt / 2 = r13 . v: negative while approaching the Earth.
double RadialRate(double mu, const State6d& x) {
  return (x(0) + mu) * x(3) + x(1) * x(4) + x(2) * x(5);
}

struct DistanceMinimum {
  double t;
  double r_km;
};

// Local minima of the Earth distance strictly inside the recorded steps of a backward arc,
// located on the dense output by bisection on r13 . v to 1e-13 TU.
std::vector<DistanceMinimum> LocalMinima(double mu, const SailTrajectory& tr) {
  std::vector<DistanceMinimum> out;
  for (size_t k = 0; k + 1 < tr.t.size() && k < tr.dense.size(); ++k) {
    // Step k runs backward from t[k] to t[k+1] < t[k]. Forward in time (t[k+1] -> t[k]) a
    // minimum is a sign change of r.v from - to +.
    const double g_late = RadialRate(mu, tr.x[k]), g_early = RadialRate(mu, tr.x[k + 1]);
    if (!(g_late > 0 && g_early <= 0)) continue;
    const DenseStep& d = tr.dense[k];
    double lo = tr.t[k + 1], hi = tr.t[k];  // g(lo) <= 0 < g(hi)
    for (int it = 0; it < 100 && hi - lo > 1e-13; ++it) {
      const double mid = 0.5 * (lo + hi);
      (RadialRate(mu, d.Evaluate(mid).head<6>()) <= 0 ? lo : hi) = mid;
    }
    const double tm = 0.5 * (lo + hi);
    out.push_back({tm, EarthDistanceKm(mu, d.Evaluate(tm).head<6>())});
  }
  return out;
}

std::string WindowLabel(double window_tu) {
  const double k = window_tu / std::numbers::pi;
  std::ostringstream os;
  if (std::abs(k - std::round(k)) < 1e-9)
    os << static_cast<long>(std::round(k)) << "pi";
  else
    os << k << "pi";
  return os.str();
}

}  // namespace

bool LoslMapOptions::Validate(std::string* message) const {
  const std::string why = [this]() -> std::string {
    auto bad = [](const std::string& field, double v, const std::string& rule) {
      return "LoslMapOptions." + field + " = " + RoundTripText(v) + " " + rule;
    };
    if (samples < 1) return bad("samples", samples, "must be >= 1");
    if (!(std::isfinite(max_days) && max_days > 0)) return bad("max_days", max_days, "must be > 0");
    if (jobs < 1) return bad("jobs", jobs, "must be >= 1");
    if (!(std::isfinite(stop_earth_altitude_km) && stop_earth_altitude_km > -kEarthRadiusKm))
      return bad("stop_earth_altitude_km", stop_earth_altitude_km, "must be above -R_E");
    if (!(std::isfinite(max_earth_distance_du) && max_earth_distance_du > 0))
      return bad("max_earth_distance_du", max_earth_distance_du, "must be > 0");
    if (!(std::isfinite(stop_moon_altitude_km) && stop_moon_altitude_km > -kMoonRadiusKm))
      return bad("stop_moon_altitude_km", stop_moon_altitude_km, "must be above -R_M");
    if (!std::isfinite(transfer_a0)) return bad("transfer_a0", transfer_a0, "must be finite");
    for (size_t i = 0; i < cutoff_windows_tu.size(); ++i)
      if (!(std::isfinite(cutoff_windows_tu[i]) && cutoff_windows_tu[i] > 0))
        return bad("cutoff_windows_tu[" + std::to_string(i) + "]", cutoff_windows_tu[i],
                   "must be > 0");
    if (!(std::isfinite(distance_interval_days) && distance_interval_days > 0))
      return bad("distance_interval_days", distance_interval_days, "must be > 0");
    if (const std::string p = propagator.Validate(); !p.empty())
      return "LoslMapOptions.propagator: " + p;
    return "";
  }();
  if (message) *message = why;
  return why.empty();
}

std::string ToString(LoslStop stop) {
  switch (stop) {
    case LoslStop::kEarthAltitude:
      return "earth-altitude";
    case LoslStop::kEarthDistance:
      return "earth-distance";
    case LoslStop::kMoonImpact:
      return "moon-impact";
    case LoslStop::kTimeLimit:
      return "time-limit";
    case LoslStop::kFailed:
      return "failed";
  }
  return "failed";
}

LoslStop LoslStopFromString(const std::string& text) {
  for (LoslStop s : {LoslStop::kEarthAltitude, LoslStop::kEarthDistance, LoslStop::kMoonImpact,
                     LoslStop::kTimeLimit, LoslStop::kFailed})
    if (ToString(s) == text) return s;
  throw std::invalid_argument("unknown LOSL stop reason '" + text + "'");
}

LoslMapSample ComputeLoslMapSample(const OrbitTable& orbit, int index,
                                   const LoslMapOptions& options) {
  LoslMapSample s;
  s.index = index;
  s.arrival_phase = static_cast<double>(index) / options.samples;
  s.t_arrival = s.arrival_phase * orbit.period;
  s.t_stop = s.t_arrival;
  s.cutoffs.resize(options.cutoff_windows_tu.size());

  const OrbitStateResult arrival = OrbitStateAt(orbit, s.t_arrival, options.propagator);
  if (!arrival.ok()) {
    s.failure = "arrival state on the orbit: " + ToString(arrival.status);
    return s;
  }
  SailModel model = orbit.model;
  if (options.transfer_a0 >= 0) model.a0 = options.transfer_a0;
  const double mu = model.mu;

  // Event order fixes the event_index mapping below.
  const std::vector<StopEvent> events = {
      {StopEventKind::kEarthAltitudeBelow, options.stop_earth_altitude_km},
      {StopEventKind::kEarthDistanceAbove, options.max_earth_distance_du},
      {StopEventKind::kMoonAltitudeBelow, options.stop_moon_altitude_km}};
  PropagatorOptions prop = options.propagator;
  prop.record_steps = true;  // dense output for the daily samples and the minima
  const double t_limit = s.t_arrival - DaysToTu(options.max_days);
  const SailTrajectory tr =
      PropagateSail(model, LoslSteering(), s.t_arrival, arrival.x, t_limit, events, prop);
  s.steps = tr.accepted_steps;
  if (tr.t.empty()) {
    s.failure = "propagation returned no states (" + ToString(tr.status) + ")";
    return s;
  }
  s.t_stop = tr.t.back();
  s.x_stop = tr.x.back();
  s.stop_days = TuToDays(s.t_arrival - s.t_stop);
  switch (tr.status) {
    case PropagationStatus::kReachedFinalTime:
      s.stop = LoslStop::kTimeLimit;
      break;
    case PropagationStatus::kEvent: {
      static const LoslStop kByEvent[] = {LoslStop::kEarthAltitude, LoslStop::kEarthDistance,
                                          LoslStop::kMoonImpact};
      if (tr.event_index < 0 || tr.event_index > 2) {
        s.failure = "unknown event index " + std::to_string(tr.event_index);
        return s;
      }
      s.stop = kByEvent[tr.event_index];
      break;
    }
    default:
      s.stop = LoslStop::kFailed;
      s.failure =
          "propagation: " + ToString(tr.status) + " at t = " + RoundTripText(s.t_stop) + " TU";
      break;
  }

  // Minimum Earth altitude: recorded points plus the refined minima inside steps.
  const std::vector<DistanceMinimum> minima = LocalMinima(mu, tr);
  double r_min = 1e300, t_min = s.t_arrival;
  for (size_t k = 0; k < tr.x.size(); ++k) {
    const double r = EarthDistanceKm(mu, tr.x[k]);
    if (r < r_min) r_min = r, t_min = tr.t[k];
  }
  for (const auto& m : minima)
    if (m.r_km < r_min) r_min = m.r_km, t_min = m.t;
  s.min_earth_altitude_km = r_min - kEarthRadiusKm;
  s.min_altitude_days = TuToDays(s.t_arrival - t_min);

  // Earth distance every distance_interval_days of transfer time, on the dense output.
  const double dt = DaysToTu(options.distance_interval_days);
  size_t k = 0;
  for (int d = 0;; ++d) {
    const double t = s.t_arrival - d * dt;
    if (t < s.t_stop) break;
    if (d == 0) {
      s.earth_distance_km.push_back(EarthDistanceKm(mu, tr.x[0]));
      continue;
    }
    while (k + 1 < tr.dense.size() && tr.t[k + 1] > t) ++k;
    if (k >= tr.dense.size()) break;
    s.earth_distance_km.push_back(EarthDistanceKm(mu, tr.dense[k].Evaluate(t).head<6>()));
  }

  // Cut-off per window (paper Secs. 7.1, 9.1): the flyby (local distance minimum) closest to
  // the GEO radius with transfer time <= window; with no flyby in the window, the recorded
  // point of the window closest to the GEO radius.
  for (size_t w = 0; w < options.cutoff_windows_tu.size(); ++w) {
    const double t_earliest = s.t_arrival - options.cutoff_windows_tu[w];
    LoslCutoffPoint best;
    double best_miss = 1e300;
    for (const auto& m : minima) {
      if (m.t < t_earliest) continue;
      const double miss = std::abs(m.r_km - kGeoRadiusKm);
      if (miss < best_miss) best_miss = miss, best = {true, 0, m.t, m.r_km, true};
    }
    if (!best.found)
      for (size_t i = 1; i < tr.t.size() && tr.t[i] >= t_earliest; ++i) {
        const double r = EarthDistanceKm(mu, tr.x[i]);
        const double miss = std::abs(r - kGeoRadiusKm);
        if (miss < best_miss) best_miss = miss, best = {true, 0, tr.t[i], r, false};
      }
    if (best.found) best.transfer_days = TuToDays(s.t_arrival - best.t);
    s.cutoffs[w] = best;
  }
  return s;
}

LoslMapResult ComputeLoslMap(const OrbitTable& orbit, const LoslMapOptions& options,
                             const LoslMapProgress& progress) {
  if (std::string m; !options.Validate(&m)) throw std::invalid_argument(m);
  ValidateOrbitTable(orbit, "LOSL map target orbit");
  const auto start = std::chrono::steady_clock::now();
  LoslMapResult result;
  result.options = options;
  if (result.options.transfer_a0 < 0) result.options.transfer_a0 = orbit.model.a0;
  result.options.should_abort = nullptr;  // the caller's, valid during the call only
  const int n = options.samples;
  result.samples.resize(n);
  // A sample never computed (an exception, or the map stopped before it started).
  auto unfinished = [&](int i, const std::string& why) {
    LoslMapSample s;
    s.index = i;
    s.arrival_phase = static_cast<double>(i) / n;
    s.t_arrival = s.arrival_phase * orbit.period;
    s.failure = why;
    s.cutoffs.resize(options.cutoff_windows_tu.size());
    return s;
  };
  std::mutex progress_mutex;
  int done = 0;
  auto job = [&](int i) {
    try {
      result.samples[i] = ComputeLoslMapSample(orbit, i, result.options);
    } catch (const std::exception& e) {  // e.g. std::bad_alloc: a failed sample, not a crash
      result.samples[i] = unfinished(i, e.what());
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (progress) progress(done, n);
  };
  // ParallelFor's pool, with the calling thread polling should_abort while it waits.
  bool stopped = false;
  {
    ThreadPool pool(std::min(options.jobs, n));
    std::vector<std::future<void>> futures;
    futures.reserve(n);
    for (int i = 0; i < n; ++i) futures.push_back(pool.Submit([&job, i] { job(i); }));
    std::exception_ptr first;
    for (int i = 0; i < n; ++i) {
      if (options.should_abort)
        while (futures[i].wait_for(std::chrono::milliseconds(20)) != std::future_status::ready)
          if (!stopped && options.should_abort()) {
            stopped = true;
            pool.Cancel();
          }
      try {
        futures[i].get();
      } catch (const JobCancelled&) {
        result.samples[i] = unfinished(i, "not computed: the map was stopped");
      } catch (...) {
        if (!first) first = std::current_exception();
      }
    }
    if (first) std::rethrow_exception(first);
  }
  if (stopped) {
    result.status = Status::kAborted;
    result.message = "stopped by the caller after " + std::to_string(done) + " of " +
                     std::to_string(n) + " samples";
  } else {
    result.status = Status::kOk;
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

LoslMapSummary SummarizeLoslMap(const LoslMapResult& map) {
  LoslMapSummary s;
  auto add_run = [](std::vector<PhaseRange>* ranges, const LoslMapSample& x, bool continues) {
    if (continues) {
      ranges->back().last = x.arrival_phase;
      ++ranges->back().count;
    } else {
      ranges->push_back({x.arrival_phase, x.arrival_phase, 1});
    }
  };
  for (size_t i = 0; i < map.samples.size(); ++i) {
    const LoslMapSample& x = map.samples[i];
    ++s.counts[static_cast<int>(x.stop)];
    const bool prev_same = i > 0 && map.samples[i - 1].stop == x.stop;
    if (x.stop == LoslStop::kEarthDistance) add_run(&s.escape_ranges, x, prev_same);
    if (x.stop == LoslStop::kMoonImpact) add_run(&s.moon_impact_ranges, x, prev_same);
    if (x.stop == LoslStop::kEarthAltitude &&
        (s.quickest_altitude_index < 0 || x.stop_days < s.quickest_altitude_days)) {
      s.quickest_altitude_index = x.index;
      s.quickest_altitude_phase = x.arrival_phase;
      s.quickest_altitude_days = x.stop_days;
    }
  }
  return s;
}

void WriteLoslMapCsv(const LoslMapResult& map, std::ostream& out) {
  const auto old_precision = out.precision(12);
  out << "sample,arrival_phase,t_arrival_tu,stop_reason,stop_days,min_earth_altitude_km,"
         "min_altitude_days,steps";
  for (double w : map.options.cutoff_windows_tu) {
    const std::string l = WindowLabel(w);
    out << ",cutoff_" << l << "_days,cutoff_" << l << "_earth_distance_km,cutoff_" << l << "_flyby";
  }
  out << "\n";
  for (const LoslMapSample& s : map.samples) {
    out << s.index << "," << s.arrival_phase << "," << s.t_arrival << "," << ToString(s.stop) << ","
        << s.stop_days << "," << s.min_earth_altitude_km << "," << s.min_altitude_days << ","
        << s.steps;
    for (const LoslCutoffPoint& c : s.cutoffs) {
      if (c.found)
        out << "," << c.transfer_days << "," << c.earth_distance_km << "," << (c.at_flyby ? 1 : 0);
      else
        out << ",nan,nan,0";
    }
    out << "\n";
  }
  out.precision(old_precision);
}

void WriteLoslDistanceCsv(const LoslMapResult& map, std::ostream& out) {
  const auto old_precision = out.precision(10);
  out << "sample,day,earth_distance_km\n";
  for (const LoslMapSample& s : map.samples)
    for (size_t d = 0; d < s.earth_distance_km.size(); ++d)
      out << s.index << "," << d * map.options.distance_interval_days << ","
          << s.earth_distance_km[d] << "\n";
  out.precision(old_precision);
}

}  // namespace sailtraj
