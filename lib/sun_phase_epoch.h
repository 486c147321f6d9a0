// The date on which the true Sun has a given angle in the Earth-Moon synodic frame of that date.
//
// The sail CR3BP's Sun turns uniformly in the synodic frame (Eq. 13: direction [cos a, -sin a, 0]
// from the barycentre, a = omega_s t + theta_s0), and the SSO is locked to that angle; so a CR3BP
// transfer that arrives at Sun angle a_f is carried into the ephemeris model without a
// continuation in the Sun's phase exactly on the dates whose true synodic Sun angle is a_f (one
// per synodic month, 29.53 days). The true angle is measured from the Moon's direction x = r_M /
// |r_M| about its orbital pole z = r_M x v_M / |.| (lib/ephemeris_frames.h), the Sun taken from
// the barycentre b = mu r_M.
#pragma once

#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/ephemeris.h"

namespace sailtraj {

// The true synodic Sun angle at a TT date [rad, in (-pi, pi]], ERFA's Sun and Moon.
double TrueSunAngleAt(const TtJulianDate& epoch, double mu = kMuEarthMoon,
                      const std::string& field = "epoch");

// The first TT date at or after `after` whose true synodic Sun angle equals `angle` [rad] modulo
// 2 pi, located to 1e-3 s. std::invalid_argument naming `field` when the search leaves the
// ephemeris range, and "angle" when it is not finite.
TtJulianDate FirstEpochOfSunAngle(double angle, const TtJulianDate& after, double mu = kMuEarthMoon,
                                  const std::string& field = "epoch");

}  // namespace sailtraj
