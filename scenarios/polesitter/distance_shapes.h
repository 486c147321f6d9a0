// The two pole-sitter shapes d(t) of Ceriotti & McInnes (2011), Sec. II.A.2 (Fig. 3): the flat
// orbit, d constant, and the tilted orbit of Eq. 21, whose distance goes from d0 at the winter
// solstice (t = 0) to d1 at the summer solstice (omega t = pi) by the sinusoidal law
//   d(t) = d0 + (d1 - d0) (1 - cos(omega t)) / 2,  omega = 1.
// Each gives d, d' and d'' for Eq. 13 (lib/pole_sitter_kinematics.h). Scalar-generic.
#pragma once

#include <functional>

#include "sailtraj/lib/pole_sitter_kinematics.h"

namespace sailtraj {

// d(t) with its derivatives, for the inverse method.
using DistanceLaw = std::function<DistanceSample<double>(double t)>;

// The flat orbit (Fig. 3a): d(t) = d [LU].
struct FlatShape {
  double d = 0.0;  // [LU]
  template <typename T>
  DistanceSample<T> At(const T& /*t*/) const {
    return {T(d), T(0), T(0)};
  }
  DistanceLaw Law() const {
    return [s = *this](double t) { return s.At(t); };
  }
};

// The tilted orbit (Fig. 3b, Eq. 21): d0 at the winter and d1 at the summer solstice [LU].
struct TiltedShape {
  double d0 = 0.0;  // d(0) [LU]
  double d1 = 0.0;  // d(pi) [LU]
  template <typename T>
  DistanceSample<T> At(const T& t) const {
    const double half = 0.5 * (d1 - d0);
    const T c = internal::Cos(t), s = internal::Sin(t);
    return {T(d0) + half * (T(1) - c), half * s, half * c};
  }
  DistanceLaw Law() const {
    return [s = *this](double t) { return s.At(t); };
  }
};

}  // namespace sailtraj
