// Independent verification of a transfer solution (paper Secs. 5.3-5.4 and 7): every segment
// is re-propagated with DOP853 under the solution's own semilinear control (Eq. 31) and the
// constraints of Eqs. 38-47 are re-evaluated on the propagated arcs, not on the collocation.
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/check.h"
#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/lib/outcome.h"
#include "sailtraj/mesh/solution_io.h"
#include "sailtraj/scenarios/orbits/orbit_table.h"

namespace sailtraj {

struct VerifyOptions {
  double rtol = 1e-12;  // re-propagation relative (and absolute) tolerance
  // Max |x_prop - x_next| per component at the end of every segment [DU, DU/TU]: 1e-8 DU
  // (3.8 m, 8.8 um/s). The design's solutions, every stage's, sit at 1e-12..1e-10 (D62; the
  // perigee-stage files reached 2e-7 before the trim kept the refined mesh).
  double propagation_tolerance = 1e-8;
  double min_earth_altitude_km = kMinEarthAltitudeKm;  // Eq. 43 bound [km]
  double min_moon_altitude_km = kMinMoonAltitudeKm;    // Eq. 44 bound [km]
  // The path constraints hold only at the nodes; between them the dense arc may dip this far
  // below the bound [km].
  double altitude_tolerance_km = 1.0;
  bool rate_limit = true;                                        // check Eq. 45
  double max_rotation_rate_deg_per_day = kMaxSailRateDegPerDay;  // Eq. 45 bound [deg/day]
  double rate_tolerance_deg_per_day = 1e-6;                      // slack on Eq. 45 [deg/day]
  double cone_tolerance_deg = 1e-6;                              // cone <= 90 deg + this [deg]
  double unit_norm_tolerance = 1e-8;                             // | |u_i| - 1 | (Eq. 39) [-]
  double control_continuity_tolerance = 1e-8;  // |u_i + dt udot_i - u_i+1| (Eq. 40-42)
  double continuity_tolerance = 1e-10;         // phase boundaries: max |x_last - x_first|, |dt|
  // Arrival (Eq. 46): max |x_f - x_SSO(t_f + offset)| [DU, DU/TU] and max |u_f - u_SSO|.
  double arrival_state_tolerance = 1e-8;
  double arrival_control_tolerance = 1e-8;
  double target_time_offset = 0.0;  // the target orbit is sampled at t_f + this [TU]
  // Departure (Eq. 47 and Sec. 7.3).
  double geo_altitude_km = kGeoAltitudeKm;  // departure altitude [km]
  double departure_altitude_tolerance_km = 1.0;
  bool expect_heo = true;  // also check the Soyuz HEO elements (HEO-stage solutions)
  double perigee_altitude_km = kHeoPerigeeAltitudeKm;  // [km]
  double perigee_tolerance_km = 1.0;
  double inclination_deg = kHeoInclinationDeg;  // ECI [deg]
  double argp_deg = kHeoArgPerigeeDeg;          // ECI [deg]
  double angle_tolerance_deg = 0.01;
  // Earth GM of the departure's osculating elements [km^3/s^2] (TransferOptions's).
  double earth_gm_km3_s2 = kMuEarthCr3bpKm3S2;
  // True when valid; else false with *message (may be null) naming the field and its value.
  bool Validate(std::string* message) const;
};

// One verified condition. relation "<=": pass when value <= bound + tolerance; ">=": value >=
// bound - tolerance; "=": |value - bound| <= tolerance (angles: wrapped difference); "info":
// a figure without a bound (always passes). A non-finite value never passes.
using VerifyCheck = Check;  // the one check type (lib/check.h)

// Outcome (lib/outcome.h): kOk when every check passed (and there are checks and no
// propagation failure), else kFailed with the message naming the propagation failure or the
// failed checks; wall_s is the verification's time.
struct VerificationReport : Outcome {
  std::vector<VerifyCheck> checks;
  // Figures (also in checks where bounded).
  double transfer_days = 0;
  double max_mismatch_du = 0;  // worst max-abs component at a next node [DU, DU/TU]
  double max_position_mismatch_km = 0;
  double max_velocity_mismatch_m_s = 0;
  double min_earth_altitude_km = 0;  // along the dense re-propagated arcs
  double min_moon_altitude_km = 0;
  double max_rate_deg_per_day = 0;  // max |udot_i| over free segments (Eq. 45)
  double max_cone_deg = 0;
  double arrival_state_error = 0;    // max-abs [DU, DU/TU]
  double arrival_control_error = 0;  // max-abs [-]
  KeplerElements departure;          // ECI osculating elements at the first node
  double departure_altitude_km = 0;
  double perigee_altitude_km = 0, apogee_altitude_km = 0;
  int segments = 0;     // segments re-propagated
  std::string failure;  // a propagation failure (empty when none)
  const VerifyCheck* Find(const std::string& name) const;  // nullptr when absent
};

// Verifies the solution against the target orbit. Never throws on numerical failure (a
// failed propagation is a failed check); throws std::invalid_argument on invalid options.
VerificationReport VerifyTransfer(const Solution& solution, const OrbitTable& target,
                                  const VerifyOptions& options = VerifyOptions());

// Per phase and segment, how far the re-propagated arc (verify's propagation and its dense
// minimum search) stays above the altitude bounds: min over the arc of the Earth altitude minus
// min_earth_altitude_km and of the Moon altitude minus min_moon_altitude_km [km]; negative where
// the arc dips below a bound, -infinity where the propagation fails. `optimize` prints the least
// of them for each mesh's optimum.
std::vector<std::vector<double>> SegmentAltitudeMargins(const Solution& solution,
                                                        const VerifyOptions& options);

}  // namespace sailtraj
