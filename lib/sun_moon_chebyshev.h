// The Sun and the Moon over a span as piecewise Chebyshev polynomials of their ERFA positions
// (lib/ephemeris.h), so that the Earth-Moon rotating-pulsating frame of lib/
// synodic_ephemeris_dynamics.h can be differentiated to the third order in time, and evaluated
// at a time of any scalar type (double, std::complex<double>, HyperDual: free final times make
// the time a variable of the collocation).
//
// Why positions only: eraMoon98's velocity is not the derivative of its position (it neglects a
// term of < 3 mm/s, docs/ephemeris.md); a frame built from ERFA's position, velocity and a
// differenced acceleration is then inconsistent at that level, and a propagation in it drifts.
// Here each piece of piece_s seconds is the least-squares Chebyshev polynomial of the positions
// at 4 (degree + 1) Chebyshev-Gauss points; the velocity, acceleration and jerk are the
// derivatives of that polynomial, exactly consistent with the position.
//
// One piece by default (D171): at a boundary between pieces the derivatives jump by the
// derivatives of ERFA's evaluation noise (~1e-7 km: the rounding of its time argument), and a
// state carried across the jump in the frame's velocity picks up ~1e-9 DU, 1e4 times the error of
// one smooth piece (measured in tests/lib/synodic_ephemeris_dynamics_test.cc). The automatic
// degree 1.5 per day + 20 (170 for the longest automatic piece of 100 days) converges to ERFA's
// noise: 3e-7 km for the Moon over 72 days at degree 100 (1.7e-5 km at 80, 1.4e-2 km at 60).
//
// Time: seconds of TT since the table's epoch.
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/ephemeris.h"
#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

// A body's geocentric position and its first three time derivatives [km, km/s, km/s^2, km/s^3].
template <typename T>
struct BodyKinematics {
  Vec3<T> r, v, a, j;
};

class SunMoonChebyshev {
 public:
  // Pieces of piece_s [s] from `epoch` covering span_s [s] (> 0; the last piece ends at or after
  // the span's end), each of `degree` (in [4, 200]). piece_s = 0: automatic, equal pieces of at
  // most 100 days; degree = 0: automatic, 1.5 per day of the piece + 20. std::invalid_argument
  // naming `field` when an epoch is outside the ephemeris range, and "span_s" / "piece_s" /
  // "degree" when invalid.
  SunMoonChebyshev(const TtJulianDate& epoch, double span_s, double piece_s = 0.0, int degree = 0,
                   const std::string& field = "epoch");

  // The Moon and the Sun at t [s since epoch()], t in [0, span_s()] (std::out_of_range
  // otherwise, with 1e-6 s of slack for rounding).
  template <typename T>
  BodyKinematics<T> Moon(const T& t_s) const;
  template <typename T>
  BodyKinematics<T> Sun(const T& t_s) const;
  // The Sun's position only (what the dynamics need) [km].
  template <typename T>
  Vec3<T> SunPosition(const T& t_s) const;

  const TtJulianDate& epoch() const { return epoch_; }
  double span_s() const { return piece_s_ * static_cast<double>(pieces_); }
  double piece_s() const { return piece_s_; }
  int degree() const { return degree_; }

 private:
  static constexpr int kOversampling = 4;  // ERFA samples per coefficient (the .cc)
  template <typename T>
  BodyKinematics<T> Evaluate(int body, const T& t_s, int derivatives) const;
  // coeffs_[((body * pieces_ + piece) * 4 + derivative) * (degree_ + 1) + m]: the Chebyshev
  // coefficients of the position (derivative 0) and of its derivatives in seconds.
  TtJulianDate epoch_;
  double piece_s_;
  int degree_;
  int pieces_;
  std::vector<Vec3d> coeffs_;
};

}  // namespace sailtraj
