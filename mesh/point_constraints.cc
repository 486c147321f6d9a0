#include "sailtraj/mesh/point_constraints.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sailtraj/lib/frames.h"
#include "sailtraj/lib/kepler_elements.h"

namespace sailtraj {
namespace {

double RealPart(double v) { return v; }
double RealPart(const Complex& v) { return v.real(); }
double RealPart(const HyperDual& v) { return v.a; }

}  // namespace

FixedStateConstraint::FixedStateConstraint(const State6d& target, std::vector<int> components)
    : target_(target), components_(std::move(components)) {
  if (components_.empty())
    throw std::invalid_argument("FixedStateConstraint: empty component list");
  for (int k : components_)
    if (k < 0 || k > 5)
      throw std::invalid_argument("FixedStateConstraint: component " + std::to_string(k) +
                                  " is not in 0..5");
}

template <typename T>
void NodeEciElements(const SailModel& m, const T& t, double phi20, const State<T>& x, T* incl,
                     T* cos_argp, T* sin_argp, T* perigee_km, double gm_km3s2) {
  Vec3<T> r_km, v_kms;
  SynodicToEci<T>(m.mu, t, phi20, x, &r_km, &v_kms);  // Eqs. 14-18
  InclinationArgpPerigee<T>(r_km, v_kms, gm_km3s2, incl, cos_argp, sin_argp, perigee_km);
}

template <typename T>
void InclinationConstraint::Eval(const SailModel& m, const T& t, const State<T>& x, const Vec3<T>&,
                                 T* c) const {
  T incl, ca, sa, rp;
  NodeEciElements<T>(m, t, phi20_, x, &incl, &ca, &sa, &rp);
  c[0] = incl - T(target_);
}

template <typename T>
void ArgPerigeeConstraint::Eval(const SailModel& m, const T& t, const State<T>& x, const Vec3<T>&,
                                T* c) const {
  T incl, ca, sa, rp;
  NodeEciElements<T>(m, t, phi20_, x, &incl, &ca, &sa, &rp, gm_);
  if (form_ == ArgPerigeeForm::kSinCos) {
    c[0] = ca - T(std::cos(target_));
    c[1] = sa - T(std::sin(target_));
  } else {
    T d = internal::Atan2(sa, ca) - T(target_);
    // Wrap the real part to (-pi, pi]; a constant shift leaves the derivative unchanged.
    const double two_pi = 2.0 * std::numbers::pi;
    d -= T(two_pi * std::ceil((RealPart(d) - std::numbers::pi) / two_pi));
    c[0] = d;
  }
}

template <typename T>
void PerigeeAltitudeConstraint::Eval(const SailModel& m, const T& t, const State<T>& x,
                                     const Vec3<T>&, T* c) const {
  T incl, ca, sa, rp;
  NodeEciElements<T>(m, t, phi20_, x, &incl, &ca, &sa, &rp, gm_);
  c[0] = (rp - T(kEarthRadiusKm + target_km_)) / T(kLengthUnitKm);
}

template <typename T>
void ApogeeAltitudeConstraint::Eval(const SailModel& m, const T& t, const State<T>& x,
                                    const Vec3<T>&, T* c) const {
  Vec3<T> r_km, v_kms;
  SynodicToEci<T>(m.mu, t, phi20_, x, &r_km, &v_kms);  // Eqs. 14-18
  T incl, ca, sa, rp;
  InclinationArgpPerigee<T>(r_km, v_kms, gm_, &incl, &ca, &sa, &rp);
  // Sums of squares without conjugation (squaredNorm() conjugates: not analytic for the
  // complex step).
  const T r = internal::Sqrt((r_km.array() * r_km.array()).sum());
  const T v2 = (v_kms.array() * v_kms.array()).sum();
  const T a = T(1) / (T(2) / r - v2 / T(gm_));                                 // vis-viva [km]
  c[0] = (T(2) * a - rp - T(kEarthRadiusKm + target_km_)) / T(kLengthUnitKm);  // r_a = 2a - r_p
}

#define SAILTRAJ_INSTANTIATE(T)                                                                 \
  template void NodeEciElements<T>(const SailModel&, const T&, double, const State<T>&, T*, T*, \
                                   T*, T*, double);                                             \
  template void InclinationConstraint::Eval<T>(const SailModel&, const T&, const State<T>&,     \
                                               const Vec3<T>&, T*) const;                       \
  template void ArgPerigeeConstraint::Eval<T>(const SailModel&, const T&, const State<T>&,      \
                                              const Vec3<T>&, T*) const;                        \
  template void PerigeeAltitudeConstraint::Eval<T>(const SailModel&, const T&, const State<T>&, \
                                                   const Vec3<T>&, T*) const;                   \
  template void ApogeeAltitudeConstraint::Eval<T>(const SailModel&, const T&, const State<T>&,  \
                                                  const Vec3<T>&, T*) const;
SAILTRAJ_INSTANTIATE(double)
SAILTRAJ_INSTANTIATE(Complex)
SAILTRAJ_INSTANTIATE(HyperDual)
#undef SAILTRAJ_INSTANTIATE

}  // namespace sailtraj
