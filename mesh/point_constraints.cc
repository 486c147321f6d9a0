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
void NodeEciElements(const SailModel& m, double t, double phi20, const State<T>& x, T* incl,
                     T* cos_argp, T* sin_argp, T* perigee_km, double gm_km3s2) {
  Vec3<T> r_km, v_kms;
  SynodicToEci<T>(m.mu, T(t), phi20, x, &r_km, &v_kms);  // Eqs. 14-18
  InclinationArgpPerigee<T>(r_km, v_kms, gm_km3s2, incl, cos_argp, sin_argp, perigee_km);
}

template <typename T>
void InclinationConstraint::Eval(const SailModel& m, double t, const State<T>& x, const Vec3<T>&,
                                 T* c) const {
  T incl, ca, sa, rp;
  NodeEciElements<T>(m, t, phi20_, x, &incl, &ca, &sa, &rp);
  c[0] = incl - T(target_);
}

template <typename T>
void ArgPerigeeConstraint::Eval(const SailModel& m, double t, const State<T>& x, const Vec3<T>&,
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
void PerigeeAltitudeConstraint::Eval(const SailModel& m, double t, const State<T>& x,
                                     const Vec3<T>&, T* c) const {
  T incl, ca, sa, rp;
  NodeEciElements<T>(m, t, phi20_, x, &incl, &ca, &sa, &rp, gm_);
  c[0] = (rp - T(kEarthRadiusKm + target_km_)) / T(kLengthUnitKm);
}

#define SAILTRAJ_INSTANTIATE(T)                                                                   \
  template void NodeEciElements<T>(const SailModel&, double, double, const State<T>&, T*, T*, T*, \
                                   T*, double);                                                   \
  template void InclinationConstraint::Eval<T>(const SailModel&, double, const State<T>&,         \
                                               const Vec3<T>&, T*) const;                         \
  template void ArgPerigeeConstraint::Eval<T>(const SailModel&, double, const State<T>&,          \
                                              const Vec3<T>&, T*) const;                          \
  template void PerigeeAltitudeConstraint::Eval<T>(const SailModel&, double, const State<T>&,     \
                                                   const Vec3<T>&, T*) const;
SAILTRAJ_INSTANTIATE(double)
SAILTRAJ_INSTANTIATE(Complex)
#undef SAILTRAJ_INSTANTIATE

}  // namespace sailtraj
