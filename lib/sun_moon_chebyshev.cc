#include "sailtraj/lib/sun_moon_chebyshev.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "sailtraj/lib/hyper_dual.h"

namespace sailtraj {
namespace {

double Real(double x) { return x; }
double Real(const std::complex<double>& x) { return x.real(); }
double Real(const HyperDual& x) { return x.a; }

std::string Invalid(const char* name, double v, const char* rule) {
  std::ostringstream os;
  os.precision(17);
  os << "SunMoonChebyshev." << name << " = " << v << " " << rule;
  return os.str();
}

}  // namespace

SunMoonChebyshev::SunMoonChebyshev(const TtJulianDate& epoch, double span_s, double piece_s,
                                   int degree, const std::string& field)
    : epoch_(epoch), piece_s_(piece_s), degree_(degree) {
  if (!(std::isfinite(span_s) && span_s > 0.0))
    throw std::invalid_argument(Invalid("span_s", span_s, "must be positive and finite"));
  if (!(std::isfinite(piece_s) && piece_s >= 0.0))
    throw std::invalid_argument(Invalid("piece_s", piece_s, "must be non-negative and finite"));
  if (piece_s == 0.0) {
    const double max_piece = 100.0 * kSecondsPerDay;
    piece_s_ = span_s / std::ceil(span_s / max_piece);
  }
  if (degree == 0)
    degree = degree_ = static_cast<int>(std::ceil(1.5 * piece_s_ / kSecondsPerDay)) + 20;
  if (degree < 4 || degree > 200)
    throw std::invalid_argument(Invalid("degree", degree, "must be in [4, 200]"));
  pieces_ = static_cast<int>(std::ceil(span_s / piece_s_ - 1e-12));
  if (pieces_ < 1) pieces_ = 1;
  const int n = degree_;
  const int m1 = n + 1;
  // Least squares on M = kOversampling (n + 1) Chebyshev-Gauss points per piece: T_0..T_{M-1}
  // are discretely orthogonal there, so the fit of degree n is the truncated discrete transform
  // c_k = (2 / M) sum_j f(x_j) T_k(x_j) (c_0 halved). The oversampling averages ERFA's
  // evaluation noise (~1e-7 km: the rounding of its time argument in centuries since J2000
  // times the Moon's 1 km/s), which the derivatives would otherwise amplify.
  const int M = kOversampling * m1;
  coeffs_.assign(static_cast<size_t>(2 * pieces_ * 4 * m1), Vec3d::Zero());
  std::vector<Vec3d> moon(static_cast<size_t>(M)), sun(static_cast<size_t>(M));
  std::vector<double> xs(static_cast<size_t>(M));
  for (int p = 0; p < pieces_; ++p) {
    for (int j = 0; j < M; ++j) {
      const double x = std::cos(std::numbers::pi * (j + 0.5) / M);
      xs[static_cast<size_t>(j)] = x;
      const double t = piece_s_ * (static_cast<double>(p) + 0.5 * (1.0 + x));
      const SunMoonState s = SunMoonEphemeris(AddDays(epoch_, t / kSecondsPerDay), field);
      moon[static_cast<size_t>(j)] = s.moon_r_km;
      sun[static_cast<size_t>(j)] = s.sun_r_km;
    }
    for (int body = 0; body < 2; ++body) {
      const std::vector<Vec3d>& f = body == 0 ? moon : sun;
      Vec3d* c = &coeffs_[static_cast<size_t>(((body * pieces_ + p) * 4) * m1)];
      for (int k = 0; k <= n; ++k) c[k].setZero();
      for (int j = 0; j < M; ++j) {
        // T_k(x_j) by the recurrence.
        const double x = xs[static_cast<size_t>(j)];
        double t0 = 1.0, t1 = x;
        c[0] += f[static_cast<size_t>(j)];
        if (n >= 1) c[1] += x * f[static_cast<size_t>(j)];
        for (int k = 2; k <= n; ++k) {
          const double t2 = 2.0 * x * t1 - t0;
          c[k] += t2 * f[static_cast<size_t>(j)];
          t0 = t1;
          t1 = t2;
        }
      }
      for (int k = 0; k <= n; ++k) c[k] *= 2.0 / M;
      c[0] *= 0.5;
      // Derivative series: d_{k-1} = d_{k+1} + 2 k c_k, d_0 halved; d/dt = (2 / piece) d/dx.
      for (int d = 1; d < 4; ++d) {
        const Vec3d* src = c + (d - 1) * m1;
        Vec3d* dst = c + d * m1;
        for (int k = 0; k <= n; ++k) dst[k].setZero();
        for (int k = n; k >= 1; --k)
          dst[k - 1] = (k + 1 <= n ? dst[k + 1] : Vec3d::Zero()) + 2.0 * k * src[k];
        dst[0] *= 0.5;
        for (int k = 0; k <= n; ++k) dst[k] *= 2.0 / piece_s_;
      }
    }
  }
}

template <typename T>
BodyKinematics<T> SunMoonChebyshev::Evaluate(int body, const T& t_s, int derivatives) const {
  const double tr = Real(t_s);
  const double span = span_s();
  if (!(tr >= -1e-6 && tr <= span + 1e-6)) {
    std::ostringstream os;
    os.precision(17);
    os << "SunMoonChebyshev: t = " << tr << " s is outside the table's [0, " << span << "] s";
    throw std::out_of_range(os.str());
  }
  int p = static_cast<int>(std::floor(tr / piece_s_));
  if (p < 0) p = 0;
  if (p >= pieces_) p = pieces_ - 1;
  const int m1 = degree_ + 1;
  const T x = (t_s - T(piece_s_ * p)) * T(2.0 / piece_s_) - T(1.0);
  const T two_x = T(2.0) * x;
  BodyKinematics<T> out;
  Vec3<T>* dst[4] = {&out.r, &out.v, &out.a, &out.j};
  for (int d = 0; d < 4; ++d) {
    if (d > derivatives) {
      dst[d]->setZero();
      continue;
    }
    const Vec3d* c = &coeffs_[static_cast<size_t>(((body * pieces_ + p) * 4 + d) * m1)];
    // Clenshaw: b_k = c_k + 2 x b_{k+1} - b_{k+2}; f = c_0 + x b_1 - b_2.
    Vec3<T> b1 = Vec3<T>::Zero(), b2 = Vec3<T>::Zero();
    for (int k = degree_; k >= 1; --k) {
      const Vec3<T> b0 = c[k].cast<T>() + two_x * b1 - b2;
      b2 = b1;
      b1 = b0;
    }
    *dst[d] = c[0].cast<T>() + x * b1 - b2;
  }
  return out;
}

template <typename T>
BodyKinematics<T> SunMoonChebyshev::Moon(const T& t_s) const {
  return Evaluate<T>(0, t_s, 3);
}
template <typename T>
BodyKinematics<T> SunMoonChebyshev::Sun(const T& t_s) const {
  return Evaluate<T>(1, t_s, 3);
}
template <typename T>
Vec3<T> SunMoonChebyshev::SunPosition(const T& t_s) const {
  return Evaluate<T>(1, t_s, 0).r;
}

#define SAILTRAJ_INSTANTIATE_SUN_MOON_CHEBYSHEV(T)                      \
  template BodyKinematics<T> SunMoonChebyshev::Moon<T>(const T&) const; \
  template BodyKinematics<T> SunMoonChebyshev::Sun<T>(const T&) const;  \
  template Vec3<T> SunMoonChebyshev::SunPosition<T>(const T&) const;
SAILTRAJ_INSTANTIATE_SUN_MOON_CHEBYSHEV(double)
SAILTRAJ_INSTANTIATE_SUN_MOON_CHEBYSHEV(std::complex<double>)
SAILTRAJ_INSTANTIATE_SUN_MOON_CHEBYSHEV(HyperDual)
#undef SAILTRAJ_INSTANTIATE_SUN_MOON_CHEBYSHEV

}  // namespace sailtraj
