// The Sun and the Moon tabulated over a span for the ephemeris dynamics (lib/ephemeris_dynamics.h):
// ERFA evaluated once per node (lib/ephemeris.h), then cubic Hermite interpolation of each
// body's position from the tabulated positions and velocities, so that a propagation or a
// collocation asks for the third bodies at any time without calling ERFA again.
//
// Time t is in seconds of TT since the table's first epoch. The Hermite error bound is
// h^4 / 384 max |r''''|: for the Moon (|r''''| ~ w^4 l, w = 2.66e-6 rad/s) 8e-6 km at the default
// h = 1 hour, for the Sun 1e-6 km; far below ERFA's own 11 km and 32 km. The velocities are the
// interpolant's derivative (error h^3 / 72 max |r''''| ~ 1e-8 km/s for the Moon).
#pragma once

#include <string>
#include <vector>

#include "sailtraj/lib/ephemeris.h"
#include "sailtraj/lib/ephemeris_dynamics.h"

namespace sailtraj {

class ThirdBodyTable {
 public:
  // Nodes every step_s [s] from `epoch` over span_s [s] (> 0; the last node at or after the
  // span's end). std::invalid_argument naming `field` when an epoch is outside the ephemeris
  // range, and "step_s" / "span_s" when they are not positive and finite.
  ThirdBodyTable(const TtJulianDate& epoch, double span_s, double step_s = 3600.0,
                 const std::string& field = "epoch");

  // The Sun and the Moon (position and velocity of the Moon: the Sun-sail frame's z) at t [s]
  // in [0, span]; std::out_of_range outside [0, last node].
  ThirdBodies At(double t_s) const;
  // The full states at t [s] (the Sun's velocity too).
  SunMoonState StateAt(double t_s) const;

  const TtJulianDate& epoch() const { return epoch_; }
  double span_s() const { return step_s_ * (static_cast<double>(nodes_.size()) - 1.0); }
  double step_s() const { return step_s_; }

 private:
  TtJulianDate epoch_;
  double step_s_;
  std::vector<SunMoonState> nodes_;
};

}  // namespace sailtraj
