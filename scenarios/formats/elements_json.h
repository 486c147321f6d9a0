// Osculating Keplerian elements as JSON, one set of keys for every output that carries them
// (`sailtraj elements`, the design block of a solution file, the batch results, the Python
// dicts): a_km, e, i_deg, raan_deg, argp_deg, ta_deg, perigee_altitude_km,
// apogee_altitude_km (null for an unbound orbit, e >= 1). Altitudes are above the Earth's
// equatorial radius (lib/constants.h).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sailtraj/lib/kepler_elements.h"

namespace sailtraj {

nlohmann::json ElementsToJson(const KeplerElements& elements);
// Reads the six elements (a_km, e and the four angles in degrees); the altitudes are derived
// and ignored on input. MissionFormatError naming `where`.<key> when one is missing or not a
// number.
KeplerElements ElementsFromJson(const nlohmann::json& json, const std::string& where);

}  // namespace sailtraj
