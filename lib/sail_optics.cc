#include "sailtraj/lib/sail_optics.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "sailtraj/lib/validation.h"

namespace sailtraj {
namespace {

constexpr std::pair<SailOpticsModel, std::string_view> kModelText[] = {
    {SailOpticsModel::kIdeal, "ideal"},
    {SailOpticsModel::kOptical, "optical"},
    {SailOpticsModel::kParametric, "parametric"},
};

}  // namespace

std::string ToString(SailOpticsModel model) {
  for (const auto& [value, text] : kModelText)
    if (value == model) return std::string(text);
  return "unknown";
}

bool FromString(std::string_view text, SailOpticsModel* model) {
  for (const auto& [value, name] : kModelText)
    if (name == text) {
      *model = value;
      return true;
    }
  return false;
}

bool ParametricSailOptics::Validate(std::string* message) const {
  const struct {
    const char* name;
    double value;
  } fields[] = {{"reflectivity", reflectivity},
                {"specular_fraction", specular_fraction},
                {"front_emissivity", front_emissivity},
                {"back_emissivity", back_emissivity},
                {"front_non_lambertian", front_non_lambertian},
                {"back_non_lambertian", back_non_lambertian}};
  for (const auto& f : fields) {
    if (std::isfinite(f.value) && f.value >= 0.0 && f.value <= 1.0) continue;
    std::ostringstream os;
    os.precision(17);
    os << "ParametricSailOptics." << f.name << " = " << f.value << " must be in [0, 1]";
    return ValidIfEmpty(os.str(), message);
  }
  if (!(front_emissivity + back_emissivity > 0.0))
    return ValidIfEmpty(
        "ParametricSailOptics.front_emissivity + back_emissivity = 0 must be "
        "positive",
        message);
  return true;
}

bool SailOptics::Validate(std::string* message) const {
  switch (model) {
    case SailOpticsModel::kIdeal:
      return true;
    case SailOpticsModel::kOptical:
      return optical.Validate(message);
    case SailOpticsModel::kParametric:
      return parametric.Validate(message);
  }
  std::ostringstream os;
  os << "SailOptics.model = " << static_cast<int>(model) << " is not one of ideal, optical, "
     << "parametric";
  return ValidIfEmpty(os.str(), message);
}

SailOpticsCoefficients OpticsCoefficients(const SailOptics& o) {
  switch (o.model) {
    case SailOpticsModel::kIdeal:
      return {1.0, 0.0, 0.0};
    case SailOpticsModel::kOptical: {
      const SailForceCoefficients gh = ForceCoefficients(o.optical);  // lib/nonideal_sail.h
      return {0.5 * (gh.g - gh.h), 0.0, 0.5 * gh.h};
    }
    case SailOpticsModel::kParametric: {
      const ParametricSailOptics& p = o.parametric;
      const double rs = p.reflectivity * p.specular_fraction;
      const double emission = (1.0 - p.reflectivity) *
                              (p.front_emissivity * p.front_non_lambertian -
                               p.back_emissivity * p.back_non_lambertian) /
                              (p.front_emissivity + p.back_emissivity);
      const double diffuse = p.front_non_lambertian * (1.0 - p.specular_fraction) * p.reflectivity;
      return {rs, 0.5 * (diffuse + emission), 0.5 * (1.0 - rs)};
    }
  }
  return {};
}

}  // namespace sailtraj
