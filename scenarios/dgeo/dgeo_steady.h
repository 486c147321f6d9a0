// Maintaining an out-of-plane displaced GEO (thesis Ch. 3, Secs. 3.3-3.4): the Type I orbit's
// constant acceleration (Eq. 3.2) supplied by SEP alone or by a hybrid sail whose attitude is
// optimal at every instant (scenarios/dgeo/hybrid_steering.h), the mass marched by Eq. 3.29 with
// a constant thrust over each interval Delta t, the Sun elevation by Eq. 3.14, optionally with
// the instantaneous north-south seasonal switch (north while psi >= 0, i.e. from the autumn to
// the spring equinox; south otherwise). The mission starts at the northern winter solstice.
// The SEP lifetime of Eq. 3.11 in closed form, the hybrid lifetime by marching, the maximum
// initial mass for a thrust limit (Fig. 3.15) from the march's scale invariance: m(t)/m0 does not
// depend on m0, so the peak thrust is m0 times the peak of (m/m0) |a_SEP|.
// Units: km, kg, N, days, deg in options and results.
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/displaced_geo.h"
#include "sailtraj/lib/outcome.h"

namespace sailtraj {

struct DgeoSteadyOptions {
  double h_km = 35.0;             // displacement above (or below) the equatorial plane [km]
  bool south = false;             // start below the equator (the orbit at -h)
  bool seasonal_switch = false;   // north while psi >= 0, south while psi < 0
  double beta0 = 0.05;            // lightness number at m0 (0: pure SEP) [-]
  double m0_kg = 1500.0;          // initial mass [kg]
  double isp_s = 3200.0;          // SEP specific impulse [s]
  double days = kJulianYearDays;  // mission duration [days]
  double dt_days = 0.005;         // Delta t of Eq. 3.29 [days]
  double start_day = 0.0;         // days after the northern winter solstice at t = 0
  double obliquity_deg = kThesisObliquityDeg;  // i_obl of Eq. 3.14 [deg]
  double year_days = kJulianYearDays;          // chi = 2 pi t / year [days]
  bool keep_history = true;                    // the per-node arrays of DgeoSteadyResult
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

struct DgeoSteadyResult : Outcome {
  DgeoSteadyOptions options;
  double a_required_mm_s2 = 0;  // Type I acceleration mu h / r_GEO^3 [mm/s^2]
  // Per node i = 0..N (t_i = i dt); the thrust of node i acts over [t_i, t_i+1).
  std::vector<double> t_days, chi_deg, psi_deg, sail_pitch_deg, sail_cone_deg, sep_pitch_deg,
      sep_acceleration_mm_s2, thrust_n, mass_kg;
  std::vector<int> side;              // +1 above the equator, -1 below
  double final_mass_kg = 0;           // m_N [kg]
  double propellant_kg = 0;           // m0 - m_N [kg]
  double max_thrust_n = 0;            // over the nodes [N]
  double max_thrust_day = 0;          // when [days]
  double cone_at_max_thrust_deg = 0;  // gamma_SEP,max: the sail's cone angle then [deg]
  // The largest change of the sail pitch within any half year (Fig. 3.10's "turn rate"), not
  // counting the flips of the seasonal switch [deg].
  double max_pitch_change_per_half_year_deg = 0;
  int scans = 0;  // instants that needed the global attitude search
  int nodes = 0;  // N + 1
};

// The march (status kInvalidInput with the message of Validate() on bad options).
DgeoSteadyResult MaintainDisplacedGeo(const DgeoSteadyOptions& options);

// Eq. 3.11: the SEP lifetime L = ln(m0 / m_f) Isp g0 / a for the Type I orbit [years of 365.25
// days]; mass_fraction = m_f / m0 in (0, 1).
double SepLifetimeYears(double h_km, double mass_fraction, double isp_s);

// The time at which m / m0 first reaches mass_fraction with the steering of options (its days
// and m0 ignored: marched up to max_years) [years]; -1 when not reached by then.
double DisplacedGeoLifetimeYears(const DgeoSteadyOptions& options, double mass_fraction,
                                 double max_years);

// The largest m0 [kg] whose thrust stays within t_max_n [N] over options.days (m0 ignored).
double MaxInitialMassKg(const DgeoSteadyOptions& options, double t_max_n);

// Table 3.1's row for h: the minimum-acceleration (Type III at omega_GEO) orbit and the Type I
// acceleration that the analyses use.
struct DisplacedGeoOrbit {
  double h_km = 0;
  double rho_km = 0;              // projected radius of the minimum-acceleration orbit (Eq. 3.1)
  double pitch_deg = 0;           // its thrust pitch (Eq. 2.10), magnitude [deg]
  double acceleration_mm_s2 = 0;  // its acceleration (Eq. 2.11) [mm/s^2]
  double type_i_acceleration_mm_s2 = 0;  // Eq. 3.2 [mm/s^2]
  double type_i_excess_percent = 0;      // (Type I - minimum) / minimum [%]
};
DisplacedGeoOrbit DisplacedGeoOrbitFor(double h_km);

// What a steady-state run reports beside its march: the SEP reference over the same days, the
// lifetime to a mass fraction, the maximum m0 for a thrust limit.
struct DgeoSteadyReport {
  DgeoSteadyResult march;
  DgeoSteadyResult sep;  // the same march with beta0 = 0
  DisplacedGeoOrbit orbit;
  double mass_fraction = 0.5;     // m_f / m0 of the lifetimes
  double sep_lifetime_years = 0;  // Eq. 3.11
  double lifetime_years = -1;     // marched (hybrid); -1 beyond max_lifetime_years
  double max_lifetime_years = 50;
  double t_max_n = 0.2;
  double max_m0_kg = 0;      // the largest m0 whose thrust stays within t_max_n
  double sep_max_m0_kg = 0;  // the same for SEP alone (t_max / a)
};
// The march, its SEP reference, the lifetimes and the maximum m0; status of the march.
DgeoSteadyReport ReportDisplacedGeo(const DgeoSteadyOptions& options, double mass_fraction,
                                    double t_max_n, double max_lifetime_years = 50);

}  // namespace sailtraj
