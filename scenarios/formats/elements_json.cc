#include "sailtraj/scenarios/formats/elements_json.h"

#include <cmath>

#include "sailtraj/lib/constants.h"
#include "sailtraj/scenarios/formats/mission.h"

namespace sailtraj {

nlohmann::json ElementsToJson(const KeplerElements& e) {
  const double apogee_km = e.ApogeeRadiusKm();
  nlohmann::json j = {{"a_km", e.a_km},
                      {"e", e.e},
                      {"i_deg", e.i * kRadToDeg},
                      {"raan_deg", e.raan * kRadToDeg},
                      {"argp_deg", e.argp * kRadToDeg},
                      {"ta_deg", e.ta * kRadToDeg},
                      {"perigee_altitude_km", e.PerigeeRadiusKm() - kEarthRadiusKm}};
  if (std::isfinite(apogee_km) && e.e < 1)
    j["apogee_altitude_km"] = apogee_km - kEarthRadiusKm;
  else
    j["apogee_altitude_km"] = nullptr;
  return j;
}

KeplerElements ElementsFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw MissionFormatError(where + ": expected an object of elements");
  auto number = [&](const char* key) {
    const auto it = j.find(key);
    if (it == j.end() || !it->is_number() || !std::isfinite(it->get<double>()))
      throw MissionFormatError(where + "." + key + ": missing or not a finite number");
    return it->get<double>();
  };
  KeplerElements k;
  k.a_km = number("a_km");
  k.e = number("e");
  k.i = number("i_deg") * kDegToRad;
  k.raan = number("raan_deg") * kDegToRad;
  k.argp = number("argp_deg") * kDegToRad;
  k.ta = number("ta_deg") * kDegToRad;
  return k;
}

}  // namespace sailtraj
