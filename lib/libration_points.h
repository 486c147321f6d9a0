// Collinear libration points of the CR3BP (roots of dU/dx = 0 on the x-axis).
#pragma once

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

enum class CollinearPoint { kL1, kL2, kL3 };

// x-coordinate [DU] of L1 (between Earth and Moon), L2 (beyond the Moon) or L3 (beyond
// the Earth), solved by Newton's method on the quintic to machine precision.
double CollinearPointX(double mu, CollinearPoint point);

}  // namespace sailtraj
