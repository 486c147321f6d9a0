// sailtraj elements: osculating Earth-centred Keplerian elements of a synodic state,
// through SYN -> ECL -> ECI (paper Eqs. 14-18, lib/frames.h) and lib/kepler_elements.h,
// printed as one JSON object.
#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"

namespace sailtraj::cli {
namespace {

struct ElementsArgs {
  std::string state, t = "0", phi20 = "0";
};

int RunElements(const ElementsArgs& a) {
  const std::vector<double> s = ParseNumberList("--state", a.state, 6);
  const double t = ParseNumber("--t", a.t);
  const double phi20_deg = ParseNumber("--phi20", a.phi20);
  State6d x;
  for (int i = 0; i < 6; ++i) x(i) = s[i];
  if (EarthDistance<double>(kMuEarthMoon, x.head<3>()) == 0.0)
    throw InputError("--state: '" + a.state + "' is at the Earth's centre (x = -mu)");
  const CartesianKm eci = SynodicToEci(kMuEarthMoon, t, phi20_deg * kDegToRad, x);
  if (eci.r_km.cross(eci.v_kms).norm() == 0.0)
    throw InputError("--state: '" + a.state +
                     "' has a rectilinear Earth-relative motion "
                     "(zero angular momentum): elements undefined");
  const KeplerElements k = CartesianToElements(eci);
  nlohmann::json j;
  j["a_km"] = k.a_km;
  j["e"] = k.e;
  j["i_deg"] = k.i * kRadToDeg;
  j["raan_deg"] = k.raan * kRadToDeg;
  j["argp_deg"] = k.argp * kRadToDeg;
  j["ta_deg"] = k.ta * kRadToDeg;
  j["perigee_alt_km"] = k.PerigeeRadiusKm() - kEarthRadiusKm;
  const double apogee = k.ApogeeRadiusKm();
  if (std::isfinite(apogee)) {
    j["apogee_alt_km"] = apogee - kEarthRadiusKm;
  } else {
    j["apogee_alt_km"] = nullptr;  // unbound orbit (e >= 1)
  }
  j["r_eci_km"] = {eci.r_km(0), eci.r_km(1), eci.r_km(2)};
  j["v_eci_kms"] = {eci.v_kms(0), eci.v_kms(1), eci.v_kms(2)};
  std::cout << j.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

void RegisterElementsCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<ElementsArgs>();
  auto* sub = app.add_subcommand(
      "elements",
      "Osculating Earth-centred Keplerian elements (equatorial ECI frame, obliquity "
      "23.44 deg) of a synodic state, printed as one JSON object: a_km (negative if "
      "hyperbolic), e, i_deg, raan_deg, argp_deg, ta_deg, perigee_alt_km, apogee_alt_km "
      "(null if e >= 1), r_eci_km [3], v_eci_kms [3]. Altitudes above the Earth radius "
      "6378.137 km; two-body GM = (1 - mu) DU^3/TU^2 = 393,737.9 km^3/s^2 (the CR3BP's own). "
      "Degenerate orbits: equatorial -> raan = 0, circular -> argp = 0 (ta from the node).");
  sub->add_option("--state", args->state,
                  "synodic state x,y,z,vx,vy,vz [DU, DU/TU], six comma-separated numbers")
      ->required();
  sub->add_option("--t", args->t, "time of the state [TU]; default 0")->capture_default_str();
  sub->add_option("--phi20", args->phi20,
                  "ecliptic longitude of the Moon at t = 0 [deg] (paper Eq. 16); default 0")
      ->capture_default_str();
  sub->callback([args, exit_code] { *exit_code = RunElements(*args); });
}

}  // namespace sailtraj::cli
