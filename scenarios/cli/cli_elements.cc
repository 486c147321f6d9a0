// sailtraj elements: osculating Earth-centred Keplerian elements of a synodic state,
// through SYN -> ECL -> ECI (paper Eqs. 14-18, lib/frames.h) and lib/kepler_elements.h,
// printed as one JSON object.
#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/kepler_elements.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_orbit_start.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/formats/elements_json.h"

namespace sailtraj::cli {
namespace {

struct ElementsArgs {
  std::string state, t = "0", phi20 = "0";
  std::string from_orbit, phase;  // --from-orbit FILE --phase F instead of --state
  bool t_given = false;
};

int RunElements(const ElementsArgs& a) {
  const std::optional<OrbitStart> start = ReadOrbitStart(a.state, a.from_orbit, a.phase);
  const std::vector<double> s = start ? std::vector<double>(start->x.data(), start->x.data() + 6)
                                      : ParseNumberList("--state", a.state, 6);
  const double t =
      start && !a.t_given ? start->t : FlagField(Field("elements.t"), a.t).get<double>();
  const double mu = start ? start->orbit.model.mu : kMuEarthMoon;
  const std::string state_flag =
      start ? "--from-orbit '" + a.from_orbit + "' at --phase " + std::to_string(start->phase)
            : "--state '" + a.state + "'";
  const double phi20_deg = FlagField(Field("elements.phi20_deg"), a.phi20).get<double>();
  State6d x;
  for (int i = 0; i < 6; ++i) x(i) = s[i];
  if (EarthDistance<double>(mu, x.head<3>()) == 0.0)
    throw InputError(state_flag + ": the state is at the Earth's centre (x = -mu)");
  const CartesianKm eci = SynodicToEci(mu, t, phi20_deg * kDegToRad, x);
  if (eci.r_km.cross(eci.v_kms).norm() == 0.0)
    throw InputError(state_flag +
                     ": the state has a rectilinear Earth-relative motion "
                     "(zero angular momentum): elements undefined");
  const KeplerElements k = CartesianToElements(eci);
  nlohmann::json j = ElementsToJson(k);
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
      "hyperbolic), e, i_deg, raan_deg, argp_deg, ta_deg, perigee_altitude_km, apogee_altitude_km "
      "(null if e >= 1), r_eci_km [3], v_eci_kms [3]. Altitudes above the Earth radius "
      "6378.137 km; two-body GM = (1 - mu) DU^3/TU^2 = 393,737.9 km^3/s^2 (the CR3BP's own). "
      "Degenerate orbits: equatorial -> raan = 0, circular -> argp = 0 (ta from the node).");
  sub->add_option("--state", args->state,
                  "synodic state x,y,z,vx,vy,vz [DU, DU/TU], six comma-separated numbers; or "
                  "--from-orbit")
      ->type_name("X,Y,Z,VX,VY,VZ");
  sub->add_option("--t", args->t, "time of the state [TU]; default 0")
      ->capture_default_str()
      ->type_name("TU");
  sub->add_option("--phi20", args->phi20,
                  "ecliptic longitude of the Moon at t = 0 [deg] (paper Eq. 16); default 0")
      ->capture_default_str()
      ->type_name("DEG");
  sub->add_option("--from-orbit", args->from_orbit,
                  "instead of --state: the state of a periodic orbit file (sailtraj.orbit.v1) at "
                  "--phase, with the orbit's mu; --t then defaults to PHASE * period (the "
                  "orbit's clock, the time origin of solution files)")
      ->type_name("FILE");
  sub->add_option("--phase", args->phase,
                  "with --from-orbit: the state's place as a fraction of the orbit period, in "
                  "[0, 1); default 0 (the orbit file's first state)")
      ->type_name("FRACTION");
  sub->callback([args, exit_code, sub] {
    args->t_given = sub->count("--t") > 0;
    *exit_code = RunElements(*args);
  });
}

}  // namespace sailtraj::cli
