// Where a propagated arc crosses an Earth distance outbound: the trim of the design process
// moves the departure to the outbound GEO crossing of the ballistic arc through it (paper
// Sec. 7.2: "trimmed by cutting or propagating the starting point at/up to GEO-altitude").
#pragma once

#include "sailtraj/lib/propagator.h"

namespace sailtraj {

// The first time, in the arc's order (a backward arc: the latest first), at which the Earth
// distance of `arc` (mass parameter mu) crosses `radius` [DU] with r increasing; NaN when it
// does not. Crossings between recorded points are located on the dense output by bisection
// (to 1e-14 TU). A step can hold a whole shallow dip below the radius with both of its ends
// above (a perigee a few km inside it, D97): when no crossing lies between recorded points,
// the steps with a perigee or apogee are split there and searched again.
double OutboundCrossing(const SailTrajectory& arc, double mu, double radius);

}  // namespace sailtraj
