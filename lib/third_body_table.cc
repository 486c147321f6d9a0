#include "sailtraj/lib/third_body_table.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/constants.h"

namespace sailtraj {
namespace {

// Cubic Hermite on [0, h] at s = t / h in [0, 1]: position and its time derivative.
void Hermite(const Vec3d& p0, const Vec3d& v0, const Vec3d& p1, const Vec3d& v1, double h, double s,
             Vec3d* p, Vec3d* v) {
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
               h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s,
               d11 = 3 * s2 - 2 * s;
  *p = h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1;
  *v = (d00 * p0 + d01 * p1) / h + d10 * v0 + d11 * v1;
}

}  // namespace

ThirdBodyTable::ThirdBodyTable(const TtJulianDate& epoch, double span_s, double step_s,
                               const std::string& field)
    : epoch_(epoch), step_s_(step_s) {
  auto bad = [](const char* name, double v) {
    std::ostringstream os;
    os.precision(17);
    os << "ThirdBodyTable." << name << " = " << v << " must be positive and finite";
    throw std::invalid_argument(os.str());
  };
  if (!(std::isfinite(step_s) && step_s > 0)) bad("step_s", step_s);
  if (!(std::isfinite(span_s) && span_s > 0)) bad("span_s", span_s);
  const long n = static_cast<long>(std::ceil(span_s / step_s - 1e-9)) + 1;
  nodes_.reserve(n);
  for (long k = 0; k < n; ++k)
    nodes_.push_back(SunMoonEphemeris(AddDays(epoch, k * step_s / kSecondsPerDay), field));
}

SunMoonState ThirdBodyTable::StateAt(double t_s) const {
  const double last = span_s();
  if (!(t_s >= 0.0 && t_s <= last)) {
    std::ostringstream os;
    os.precision(17);
    os << "ThirdBodyTable: t = " << t_s << " s is outside the table's [0, " << last << "] s";
    throw std::out_of_range(os.str());
  }
  const size_t i = std::min(static_cast<size_t>(t_s / step_s_), nodes_.size() - 2);
  const double s = (t_s - static_cast<double>(i) * step_s_) / step_s_;
  const SunMoonState& a = nodes_[i];
  const SunMoonState& b = nodes_[i + 1];
  SunMoonState out;
  Hermite(a.sun_r_km, a.sun_v_kms, b.sun_r_km, b.sun_v_kms, step_s_, s, &out.sun_r_km,
          &out.sun_v_kms);
  Hermite(a.moon_r_km, a.moon_v_kms, b.moon_r_km, b.moon_v_kms, step_s_, s, &out.moon_r_km,
          &out.moon_v_kms);
  return out;
}

ThirdBodies ThirdBodyTable::At(double t_s) const {
  const SunMoonState s = StateAt(t_s);
  return {s.sun_r_km, s.moon_r_km, s.moon_v_kms};
}

}  // namespace sailtraj
