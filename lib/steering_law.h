// Pluggable sail steering laws for propagation: off (ballistic), fixed cone/clock in the
// SSF frame, LOSL, and a tabulated control (semilinear per segment as in paper Eq. 31).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

class SteeringLaw {
 public:
  virtual ~SteeringLaw() = default;
  // False: the sail is not deployed and exerts no force.
  virtual bool SailOn() const { return true; }
  // Unit sail normal in the SSF frame at time t [TU] and synodic state x.
  virtual Vec3d NormalSsf(const SailModel& m, double t, const State6d& x) const = 0;
  virtual std::string Name() const = 0;
  // True when NormalSsf does not depend on the state (variational equations can then
  // ignore the control's state derivative).
  virtual bool StateIndependent() const { return true; }
};

class SailOffSteering final : public SteeringLaw {
 public:
  bool SailOn() const override { return false; }
  Vec3d NormalSsf(const SailModel&, double, const State6d&) const override {
    return Vec3d::UnitX();
  }
  std::string Name() const override { return "off"; }
};

// Fixed cone/clock angles [rad]; cone may be negative (the SSO's pitch of -35.26 deg with
// clock 0 is n_SSF = [cos a, 0, sin a]).
class ConeClockSteering final : public SteeringLaw {
 public:
  ConeClockSteering(double cone, double clock)
      : n_(ConeClockToSsf(cone, clock)), cone_(cone), clock_(clock) {}
  Vec3d NormalSsf(const SailModel&, double, const State6d&) const override { return n_; }
  std::string Name() const override;
  double cone() const { return cone_; }
  double clock() const { return clock_; }

 private:
  Vec3d n_;
  double cone_, clock_;
};

class LoslSteering final : public SteeringLaw {
 public:
  Vec3d NormalSsf(const SailModel& m, double t, const State6d& x) const override;
  std::string Name() const override { return "losl"; }
  bool StateIndependent() const override { return false; }
};

// Tabulated control: node times t_k (strictly increasing) with SSF vectors u_k and rates
// udot_k; on [t_k, t_k+1) the normal is (u_k + (t - t_k) udot_k) / |.| (Eq. 31). Outside
// the table the end values are held.
class TabulatedSteering final : public SteeringLaw {
 public:
  TabulatedSteering(std::vector<double> t, std::vector<Vec3d> u, std::vector<Vec3d> udot);
  Vec3d NormalSsf(const SailModel& m, double t, const State6d& x) const override;
  std::string Name() const override { return "table"; }

 private:
  std::vector<double> t_;
  std::vector<Vec3d> u_, udot_;
};

// Parses "off", "losl" or "cone-clock:ALPHA_DEG,DELTA_DEG"; throws std::invalid_argument
// naming the text on anything else.
std::unique_ptr<SteeringLaw> ParseSteeringLaw(const std::string& text);

}  // namespace sailtraj
