#include "sailtraj/lib/steering_law.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/losl_steering.h"

namespace sailtraj {

std::string ConeClockSteering::Name() const {
  std::ostringstream os;
  os << "cone-clock:" << cone_ * kRadToDeg << "," << clock_ * kRadToDeg;
  return os.str();
}

Vec3d LoslSteering::NormalSsf(const SailModel& m, double t, const State6d& x) const {
  return LoslNormalSsf(InertialVelocitySsf(m, t, x));
}

TabulatedSteering::TabulatedSteering(std::vector<double> t, std::vector<Vec3d> u,
                                     std::vector<Vec3d> udot)
    : t_(std::move(t)), u_(std::move(u)), udot_(std::move(udot)) {
  if (t_.empty() || u_.size() != t_.size() || udot_.size() + 1 < t_.size())
    throw std::invalid_argument("TabulatedSteering: need n times, n controls, n-1 rates");
  for (size_t k = 1; k < t_.size(); ++k)
    if (!(t_[k] > t_[k - 1]))
      throw std::invalid_argument("TabulatedSteering: times must increase strictly");
}

Vec3d TabulatedSteering::NormalSsf(const SailModel&, double t, const State6d&) const {
  if (t <= t_.front()) return u_.front().normalized();
  if (t >= t_.back()) return u_.back().normalized();
  const size_t k = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
  return (u_[k] + (t - t_[k]) * udot_[k]).normalized();
}

std::unique_ptr<SteeringLaw> ParseSteeringLaw(const std::string& text) {
  if (text == "off") return std::make_unique<SailOffSteering>();
  if (text == "losl") return std::make_unique<LoslSteering>();
  const std::string prefix = "cone-clock:";
  if (text.rfind(prefix, 0) == 0) {
    const std::string rest = text.substr(prefix.size());
    const auto comma = rest.find(',');
    if (comma != std::string::npos) {
      try {
        size_t p1 = 0, p2 = 0;
        const std::string s1 = rest.substr(0, comma), s2 = rest.substr(comma + 1);
        const double a = std::stod(s1, &p1), d = std::stod(s2, &p2);
        if (p1 == s1.size() && p2 == s2.size() && std::isfinite(a) && std::isfinite(d)) {
          if (std::abs(a) > 90.0)
            throw std::invalid_argument("steering: cone angle " + s1 +
                                        " deg is outside [-90, 90] deg");
          return std::make_unique<ConeClockSteering>(a * kDegToRad, d * kDegToRad);
        }
      } catch (const std::invalid_argument& e) {
        if (std::string(e.what()).rfind("steering:", 0) == 0) throw;
      } catch (const std::out_of_range&) {
      }
    }
  }
  throw std::invalid_argument("steering: unknown steering law '" + text +
                              "' (expected off, losl or cone-clock:ALPHA_DEG,DELTA_DEG)");
}

}  // namespace sailtraj
