// Point constraints of the transcription (paper Sec. 5.4, Eqs. 46-47, and the parking-orbit
// conditions of Secs. 7.2-7.3): residuals c(t, x, u) of one node, evaluable in double and in
// std::complex<double> (complex-step Jacobians). Targets and bounds are plain members with
// setters, so continuation steps change them without rebuilding the Jacobian pattern.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/hyper_dual.h"
#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

using Complex = std::complex<double>;

// A residual of the state x [DU, DU/TU] and SSF control u at one node, time t [TU].
class PointConstraint {
 public:
  virtual ~PointConstraint() = default;
  virtual int Size() const = 0;
  // True when the residual depends on u (then the node must carry control variables).
  virtual bool UsesControl() const { return false; }
  // True when the residual depends on t (then free node times get Jacobian columns).
  virtual bool UsesTime() const { return false; }
  virtual std::string Name() const = 0;
  virtual void Evaluate(const SailModel& m, double t, const State<double>& x, const Vec3<double>& u,
                        double* c) const = 0;
  // Complex t: the complex step in a free node time (mesh/free_time.cc).
  virtual void Evaluate(const SailModel& m, const Complex& t, const State<Complex>& x,
                        const Vec3<Complex>& u, Complex* c) const = 0;
  // Hyper-dual numbers: exact second derivatives (mesh/transcription_hessian.cc).
  virtual void Evaluate(const SailModel& m, const HyperDual& t, const State<HyperDual>& x,
                        const Vec3<HyperDual>& u, HyperDual* c) const = 0;
};

// Implements both Evaluate overloads with Derived::Eval<T>.
template <typename Derived>
class PointConstraintT : public PointConstraint {
 public:
  void Evaluate(const SailModel& m, double t, const State<double>& x, const Vec3<double>& u,
                double* c) const final {
    static_cast<const Derived*>(this)->template Eval<double>(m, t, x, u, c);
  }
  void Evaluate(const SailModel& m, const Complex& t, const State<Complex>& x,
                const Vec3<Complex>& u, Complex* c) const final {
    static_cast<const Derived*>(this)->template Eval<Complex>(m, t, x, u, c);
  }
  void Evaluate(const SailModel& m, const HyperDual& t, const State<HyperDual>& x,
                const Vec3<HyperDual>& u, HyperDual* c) const final {
    static_cast<const Derived*>(this)->template Eval<HyperDual>(m, t, x, u, c);
  }
};

// x[k] - target[k] for the listed components (default all six) [DU, DU/TU].
class FixedStateConstraint final : public PointConstraintT<FixedStateConstraint> {
 public:
  explicit FixedStateConstraint(const State6d& target,
                                std::vector<int> components = {0, 1, 2, 3, 4, 5});
  int Size() const override { return static_cast<int>(components_.size()); }
  std::string Name() const override { return "fixed_state"; }
  void set_target(const State6d& target) { target_ = target; }
  const State6d& target() const { return target_; }
  template <typename T>
  void Eval(const SailModel&, const T&, const State<T>& x, const Vec3<T>&, T* c) const {
    for (size_t k = 0; k < components_.size(); ++k)
      c[k] = x(components_[k]) - T(target_(components_[k]));
  }

 private:
  State6d target_;
  std::vector<int> components_;
};

// Eq. 46: [x; u] - [x_target; u_target] (9 rows); needs control variables at the node.
class TargetStateControlConstraint final : public PointConstraintT<TargetStateControlConstraint> {
 public:
  TargetStateControlConstraint(const State6d& x_target, const Vec3d& u_target)
      : x_(x_target), u_(u_target) {}
  int Size() const override { return 9; }
  bool UsesControl() const override { return true; }
  std::string Name() const override { return "target_state_control"; }
  void set_target(const State6d& x_target, const Vec3d& u_target) {
    x_ = x_target;
    u_ = u_target;
  }
  template <typename T>
  void Eval(const SailModel&, const T&, const State<T>& x, const Vec3<T>& u, T* c) const {
    for (int k = 0; k < 6; ++k) c[k] = x(k) - T(x_(k));
    for (int k = 0; k < 3; ++k) c[6 + k] = u(k) - T(u_(k));
  }

 private:
  State6d x_;
  Vec3d u_;
};

// Eq. 47, first row: |r13| - distance [DU]. Default: GEO radius R_E + 35,786 km (the paper
// prints the altitude as a radius: REFERENCE.md).
class EarthDistanceConstraint final : public PointConstraintT<EarthDistanceConstraint> {
 public:
  explicit EarthDistanceConstraint(double distance_du = KmToDu(kGeoRadiusKm))
      : distance_(distance_du) {}
  int Size() const override { return 1; }
  std::string Name() const override { return "earth_distance"; }
  void set_distance(double distance_du) { distance_ = distance_du; }
  double distance() const { return distance_; }
  template <typename T>
  void Eval(const SailModel& m, const T&, const State<T>& x, const Vec3<T>&, T* c) const {
    c[0] = EarthDistance<T>(m.mu, x.template head<3>()) - T(distance_);
  }

 private:
  double distance_;
};

// Osculating ECI elements of the node state (Eqs. 14-18 with phi20, then the two-body
// elements with Earth GM gm_km3s2 [km^3/s^2], by default the CR3BP-consistent one).
template <typename T>
void NodeEciElements(const SailModel& m, const T& t, double phi20, const State<T>& x, T* incl,
                     T* cos_argp, T* sin_argp, T* perigee_km, double gm_km3s2 = kMuEarthCr3bpKm3S2);

// Eq. 47, second row: i_ECI - i_target [rad]. phi20 [rad]: Moon's ecliptic longitude at t=0.
class InclinationConstraint final : public PointConstraintT<InclinationConstraint> {
 public:
  InclinationConstraint(double inclination_rad, double phi20_rad)
      : target_(inclination_rad), phi20_(phi20_rad) {}
  int Size() const override { return 1; }
  std::string Name() const override { return "inclination"; }
  bool UsesTime() const override { return true; }
  void set_target(double inclination_rad) { target_ = inclination_rad; }
  void set_phi20(double phi20_rad) { phi20_ = phi20_rad; }
  template <typename T>
  void Eval(const SailModel& m, const T& t, const State<T>& x, const Vec3<T>&, T* c) const;

 private:
  double target_, phi20_;
};

// Eq. 47, third row: argument of perigee. kSinCos: [cos w - cos w_t, sin w - sin w_t]
// (2 rows, smooth everywhere); kAtan2: atan2(sin w, cos w) - w_t wrapped to (-pi, pi] (1 row).
enum class ArgPerigeeForm { kSinCos, kAtan2 };
class ArgPerigeeConstraint final : public PointConstraintT<ArgPerigeeConstraint> {
 public:
  // earth_gm_km3_s2: the GM of the osculating elements [km^3/s^2].
  ArgPerigeeConstraint(double argp_rad, double phi20_rad,
                       ArgPerigeeForm form = ArgPerigeeForm::kSinCos,
                       double earth_gm_km3_s2 = kMuEarthCr3bpKm3S2)
      : target_(argp_rad), phi20_(phi20_rad), form_(form), gm_(earth_gm_km3_s2) {}
  int Size() const override { return form_ == ArgPerigeeForm::kSinCos ? 2 : 1; }
  std::string Name() const override { return "arg_perigee"; }
  bool UsesTime() const override { return true; }
  void set_target(double argp_rad) { target_ = argp_rad; }
  void set_phi20(double phi20_rad) { phi20_ = phi20_rad; }
  template <typename T>
  void Eval(const SailModel& m, const T& t, const State<T>& x, const Vec3<T>&, T* c) const;

 private:
  double target_, phi20_;
  ArgPerigeeForm form_;
  double gm_;
};

// Perigee altitude of the osculating orbit: (r_p - R_E - h_target) / DU [DU].
class PerigeeAltitudeConstraint final : public PointConstraintT<PerigeeAltitudeConstraint> {
 public:
  PerigeeAltitudeConstraint(double altitude_km, double phi20_rad,
                            double earth_gm_km3_s2 = kMuEarthCr3bpKm3S2)
      : target_km_(altitude_km), phi20_(phi20_rad), gm_(earth_gm_km3_s2) {}
  int Size() const override { return 1; }
  std::string Name() const override { return "perigee_altitude"; }
  bool UsesTime() const override { return true; }
  void set_target_km(double altitude_km) { target_km_ = altitude_km; }
  double target_km() const { return target_km_; }
  void set_phi20(double phi20_rad) { phi20_ = phi20_rad; }
  template <typename T>
  void Eval(const SailModel& m, const T& t, const State<T>& x, const Vec3<T>&, T* c) const;

 private:
  double target_km_, phi20_, gm_;
};

// Apogee altitude of the osculating ECI orbit minus a target, (r_a - R_E - h_target) / DU [DU]
// (r_a = 2a - r_p, a from vis-viva). With target 0 a scalar function of the node: the
// minimum-apogee objective, the launcher-mass objective of paper Fig. 6.
class ApogeeAltitudeConstraint final : public PointConstraintT<ApogeeAltitudeConstraint> {
 public:
  ApogeeAltitudeConstraint(double altitude_km, double phi20_rad,
                           double earth_gm_km3_s2 = kMuEarthCr3bpKm3S2)
      : target_km_(altitude_km), phi20_(phi20_rad), gm_(earth_gm_km3_s2) {}
  int Size() const override { return 1; }
  std::string Name() const override { return "apogee_altitude"; }
  bool UsesTime() const override { return true; }
  void set_target_km(double altitude_km) { target_km_ = altitude_km; }
  template <typename T>
  void Eval(const SailModel& m, const T& t, const State<T>& x, const Vec3<T>&, T* c) const;

 private:
  double target_km_, phi20_, gm_;
};

}  // namespace sailtraj
