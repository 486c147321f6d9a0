#include "sailtraj/scenarios/dgeo/dgeo_steady.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "sailtraj/lib/validation.h"
#include "sailtraj/scenarios/dgeo/hybrid_steering.h"

namespace sailtraj {
namespace {

constexpr double kPi = std::numbers::pi;

// The march in units of m0 = 1; calls node(i, t_days, mu, steering, side) at every node and stops
// early when stop(mu) says so. Returns the mass ratio at the last node marched.
template <typename Node, typename Stop>
double March(const DgeoSteadyOptions& o, long nodes, Node&& node, Stop&& stop, int* scans) {
  const double a_geo = TypeIDisplacedGeoAccelerationKmS2(o.h_km);
  const double obliquity = o.obliquity_deg * kDegToRad;
  const double c = o.isp_s * kStandardGravityMS2 * 1e-3;  // exhaust speed [km/s]
  const double dt_s = o.dt_days * kSecondsPerDay;
  double mu = 1.0;
  double warm = 0;
  int warm_side = 0;
  for (long i = 0; i < nodes; ++i) {
    const double t = i * o.dt_days;
    const double chi = 2.0 * kPi * (t + o.start_day) / o.year_days;
    const double psi = SeasonalSunElevation(chi, obliquity);
    const int side = o.seasonal_switch ? (psi >= 0 ? 1 : -1) : (o.south ? -1 : 1);
    const double g = o.beta0 / mu * kSunGravityAt1AuKmS2;
    const HybridSteering s =
        OptimalHybridSteering(psi, g, side * a_geo, warm_side == side ? &warm : nullptr);
    if (!s.warm) ++*scans;
    warm = s.alpha_s, warm_side = side;
    node(i, t, mu, psi, chi, s, side);
    if (stop(mu)) return mu;
    if (i + 1 < nodes) mu -= mu * s.a_sep * dt_s / c;  // Eq. 3.29, divided by m0
  }
  return mu;
}

}  // namespace

bool DgeoSteadyOptions::Validate(std::string* message) const {
  std::ostringstream os;
  if (!(h_km > 0 && h_km <= 10000))
    os << "h_km: value " << h_km
       << " is outside (0, 10000] km (the side is set by south / seasonal_switch)";
  else if (!(beta0 >= 0 && beta0 <= 1))
    os << "beta0: value " << beta0 << " is outside [0, 1]";
  else if (!(m0_kg > 0 && std::isfinite(m0_kg)))
    os << "m0_kg: value " << m0_kg << " must be finite and > 0 kg";
  else if (!(isp_s > 0 && std::isfinite(isp_s)))
    os << "isp_s: value " << isp_s << " must be finite and > 0 s";
  else if (!(dt_days > 0 && dt_days <= 1))
    os << "dt_days: value " << dt_days << " is outside (0, 1] days";
  else if (!(days >= dt_days && days <= 100 * kJulianYearDays))
    os << "days: value " << days << " is outside [dt_days, 36525] days";
  else if (!std::isfinite(start_day))
    os << "start_day: value " << start_day << " is not finite";
  else if (!(obliquity_deg >= 0 && obliquity_deg < 90))
    os << "obliquity_deg: value " << obliquity_deg << " is outside [0, 90) deg";
  else if (!(year_days > 0 && std::isfinite(year_days)))
    os << "year_days: value " << year_days << " must be finite and > 0 days";
  return ValidIfEmpty(os.str(), message);
}

DgeoSteadyResult MaintainDisplacedGeo(const DgeoSteadyOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  DgeoSteadyResult r;
  r.options = o;
  if (std::string why; !o.Validate(&why)) {
    r.status = Status::kInvalidInput;
    r.message = why;
    return r;
  }
  const long nodes = std::lround(o.days / o.dt_days) + 1;
  r.nodes = static_cast<int>(nodes);
  r.a_required_mm_s2 = TypeIDisplacedGeoAccelerationKmS2(o.h_km) * 1e6;
  if (o.keep_history) {
    for (auto* v : {&r.t_days, &r.chi_deg, &r.psi_deg, &r.sail_pitch_deg, &r.sail_cone_deg,
                    &r.sep_pitch_deg, &r.sep_acceleration_mm_s2, &r.thrust_n, &r.mass_kg})
      v->reserve(nodes);
    r.side.reserve(nodes);
  }
  // The sail pitch range per half year, reset at the seasonal flips.
  const double half_year = 0.5 * o.year_days;
  double lo = 0, hi = 0;
  int window = -1, last_side = 0;
  auto on_node = [&](long i, double t, double mu, double psi, double chi, const HybridSteering& s,
                     int side) {
    const double m = mu * o.m0_kg;
    const double thrust = m * s.a_sep * 1e3;  // [N]
    if (thrust > r.max_thrust_n || i == 0) {
      r.max_thrust_n = thrust;
      r.max_thrust_day = t;
      r.cone_at_max_thrust_deg = s.cone * kRadToDeg;
    }
    const double pitch = s.alpha_s * kRadToDeg;
    const int w = static_cast<int>(std::floor(t / half_year));
    if (w != window || side != last_side) {
      window = w, last_side = side;
      lo = hi = pitch;
    }
    lo = std::min(lo, pitch), hi = std::max(hi, pitch);
    r.max_pitch_change_per_half_year_deg = std::max(r.max_pitch_change_per_half_year_deg, hi - lo);
    if (o.keep_history) {
      r.t_days.push_back(t);
      r.chi_deg.push_back(chi * kRadToDeg);
      r.psi_deg.push_back(psi * kRadToDeg);
      r.sail_pitch_deg.push_back(pitch);
      r.sail_cone_deg.push_back(s.cone * kRadToDeg);
      r.sep_pitch_deg.push_back(s.alpha_sep * kRadToDeg);
      r.sep_acceleration_mm_s2.push_back(s.a_sep * 1e6);
      r.thrust_n.push_back(thrust);
      r.mass_kg.push_back(m);
      r.side.push_back(side);
    }
  };
  const double mu_end = March(
      o, nodes, on_node, [](double) { return false; }, &r.scans);
  r.final_mass_kg = mu_end * o.m0_kg;
  r.propellant_kg = o.m0_kg - r.final_mass_kg;
  r.status = Status::kOk;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

double SepLifetimeYears(double h_km, double mass_fraction, double isp_s) {
  const double a_m_s2 = TypeIDisplacedGeoAccelerationKmS2(h_km) * 1e3;
  return std::log(1.0 / mass_fraction) * isp_s * kStandardGravityMS2 / a_m_s2 /
         (kJulianYearDays * kSecondsPerDay);
}

double DisplacedGeoLifetimeYears(const DgeoSteadyOptions& options, double mass_fraction,
                                 double max_years) {
  DgeoSteadyOptions o = options;
  o.keep_history = false;
  const long nodes = std::lround(max_years * kJulianYearDays / o.dt_days) + 1;
  double t_hit = -1, mu_prev = 1, t_prev = 0;
  int scans = 0;
  March(
      o, nodes,
      [&](long, double t, double mu, double, double, const HybridSteering&, int) {
        if (mu <= mass_fraction && t_hit < 0)  // linear in the step that crosses the fraction
          t_hit = t_prev + (t - t_prev) * (mu_prev - mass_fraction) / (mu_prev - mu);
        mu_prev = mu, t_prev = t;
      },
      [&](double) { return t_hit >= 0; }, &scans);
  return t_hit < 0 ? -1.0 : t_hit / kJulianYearDays;
}

double MaxInitialMassKg(const DgeoSteadyOptions& options, double t_max_n) {
  DgeoSteadyOptions o = options;
  o.keep_history = false;
  const long nodes = std::lround(o.days / o.dt_days) + 1;
  double peak = 0;  // max of (m / m0) |a_SEP| [km/s^2]
  int scans = 0;
  March(
      o, nodes,
      [&](long, double, double mu, double, double, const HybridSteering& s, int) {
        peak = std::max(peak, mu * s.a_sep);
      },
      [](double) { return false; }, &scans);
  return t_max_n / (peak * 1e3);
}

DisplacedGeoOrbit DisplacedGeoOrbitFor(double h_km) {
  DisplacedGeoOrbit o;
  o.h_km = h_km;
  o.rho_km = OptimalDisplacedGeoRadiusKm(h_km);
  const double omega = GeoAngularVelocity();
  o.pitch_deg =
      std::abs(DisplacedOrbitPitch(o.rho_km, h_km, omega, kMuEarthStandardKm3S2)) * kRadToDeg;
  o.acceleration_mm_s2 =
      DisplacedOrbitAcceleration(o.rho_km, h_km, omega, kMuEarthStandardKm3S2) * 1e6;
  o.type_i_acceleration_mm_s2 = TypeIDisplacedGeoAccelerationKmS2(h_km) * 1e6;
  o.type_i_excess_percent =
      100.0 * (o.type_i_acceleration_mm_s2 - o.acceleration_mm_s2) / o.acceleration_mm_s2;
  return o;
}

DgeoSteadyReport ReportDisplacedGeo(const DgeoSteadyOptions& options, double mass_fraction,
                                    double t_max_n, double max_lifetime_years) {
  DgeoSteadyReport r;
  r.mass_fraction = mass_fraction;
  r.t_max_n = t_max_n;
  r.max_lifetime_years = max_lifetime_years;
  r.march = MaintainDisplacedGeo(options);
  if (!r.march.ok()) return r;
  DgeoSteadyOptions sep = options;
  sep.beta0 = 0;
  r.sep = MaintainDisplacedGeo(sep);
  r.orbit = DisplacedGeoOrbitFor(options.h_km);
  r.sep_lifetime_years = SepLifetimeYears(options.h_km, mass_fraction, options.isp_s);
  r.lifetime_years = DisplacedGeoLifetimeYears(options, mass_fraction, max_lifetime_years);
  r.max_m0_kg = MaxInitialMassKg(options, t_max_n);
  r.sep_max_m0_kg = MaxInitialMassKg(sep, t_max_n);
  return r;
}

}  // namespace sailtraj
