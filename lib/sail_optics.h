// The sail's optical model, selectable: the ideal reflector, the optical model of lib/
// nonideal_sail.h (the pole-sitter's g and h coefficients: specular reflection and absorption)
// or the thesis's parametric model (McInnes 1999, Sec. 2.6: reflection with a specular fraction,
// absorption and thermal re-emission from both faces, non-Lambertian coefficients B). Each
// reduces to three numbers of one formula, so that the dynamics are written once:
//   a = a0' [c_nn cos^2(alpha) n + c_n cos(alpha) n + c_u cos(alpha) u]
// with u the unit Sun-sail vector (incoming light), n the sail normal (n . u = cos(alpha) >= 0)
// and a0' the characteristic acceleration of an ideal sail of the same area and mass at that
// distance. The photon pressure on the area A cos(alpha) carries momentum along u; what is
// reflected specularly (fraction r s) returns it along n, what is reflected diffusely
// (r (1 - s)) and re-emitted (1 - r, in proportion to eps B of each face) pushes along n:
//   ideal:      c_nn = 1,           c_n = 0,                                   c_u = 0
//   optical:    c_nn = (g - h) / 2, c_n = 0,                                   c_u = h / 2
//   parametric: c_nn = r s,         c_n = [B_f (1 - s) r
//                                          + (1 - r)(eps_f B_f - eps_b B_b) / (eps_f + eps_b)] / 2,
//                                                                              c_u = (1 - r s) / 2
// (the optical model's g = 1 + r, h = 1 - r is the parametric one with s = 1 and no emission).
// At alpha = 0 the acceleration is a0' (c_nn + c_n + c_u) along n = u: the parametric model's
// (1 + r s + B_f (1 - s) r + (1 - r)(eps_f B_f - eps_b B_b) / (eps_f + eps_b)) / 2 = 0.9082 for
// the thesis's values (r = 0.88, s = 0.94, eps_f = 0.05, eps_b = 0.55, B_f = 0.79, B_b = 0.55).
#pragma once

#include <string>
#include <string_view>

#include "sailtraj/lib/nonideal_sail.h"
#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

enum class SailOpticsModel { kIdeal, kOptical, kParametric };
std::string ToString(SailOpticsModel model);  // "ideal", "optical", "parametric"
bool FromString(std::string_view text, SailOpticsModel* model);

// The parametric model's properties (thesis Eqs. 2.30-2.36; McInnes 1999, Table 2.3).
struct ParametricSailOptics {
  double reflectivity = 0.88;          // r [-], in [0, 1]
  double specular_fraction = 0.94;     // s (r_s) [-], in [0, 1]
  double front_emissivity = 0.05;      // eps_f [-], in [0, 1]
  double back_emissivity = 0.55;       // eps_b [-], in [0, 1]
  double front_non_lambertian = 0.79;  // B_f [-], in [0, 1]
  double back_non_lambertian = 0.55;   // B_b [-], in [0, 1]
  // True when valid, else false with *message naming the field and its value (lib/validation.h);
  // eps_f + eps_b must be positive.
  bool Validate(std::string* message) const;
};

// The selection and the properties of the chosen model (the others are ignored).
struct SailOptics {
  SailOpticsModel model = SailOpticsModel::kIdeal;
  NonIdealSailOptics optical;       // kOptical: the pole-sitter's film (g = 1.875, h = 0.125)
  ParametricSailOptics parametric;  // kParametric
  bool Validate(std::string* message) const;
};

// The three numbers of the formula above.
struct SailOpticsCoefficients {
  double c_nn = 1.0;  // [-]
  double c_n = 0.0;   // [-]
  double c_u = 0.0;   // [-]
};
SailOpticsCoefficients OpticsCoefficients(const SailOptics& optics);

// a / a0' for the normal n and the unit Sun-sail vector u (same frame): the formula above.
// n is used as given (the optimiser keeps |n| = 1 and n . u >= 0), so it stays smooth.
template <typename T>
Vec3<T> SailOpticsAcceleration(const SailOpticsCoefficients& c, const Vec3<T>& n,
                               const Vec3<T>& u) {
  const T cn = n(0) * u(0) + n(1) * u(1) + n(2) * u(2);  // no conjugation
  return (T(c.c_nn) * cn * cn + T(c.c_n) * cn) * n + (T(c.c_u) * cn) * u;
}

}  // namespace sailtraj
