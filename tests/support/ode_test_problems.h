// Problems with published optima shared by the tests of mesh/ode_collocation.h and
// mesh/ode_refinement.h.
#pragma once

#include <vector>

#include "sailtraj/mesh/ode_collocation.h"

namespace sailtraj::test {

// Bryson & Ho (1975) Sec. 2.5, mu = 1: the maximum-radius orbit transfer in tf = 3.32 with
// constant thrust 0.1405 and mass flow 0.0749. States (r, theta, v_r, v_theta), control the
// thrust direction as a unit vector u = (radial, tangential) (|u_i| = 1 at the nodes, u / |u|
// between them). Published r(tf) = 1.5252 (the PSOPT and GPOPS examples: 1.525278).
struct MaxRadius {
  static constexpr double kMu = 1.0, kThrust = 0.1405, kM0 = 1.0, kMdot = 0.0749, kTf = 3.32;
  static OdeCollocationSpec Spec(const std::vector<double>& node_fractions) {
    OdeCollocationSpec s;
    s.num_states = 4;
    s.num_controls = 2;
    s.node_fractions = node_fractions;
    s.t0 = 0.0;
    s.tf = kTf;
    s.SetDynamics([](const auto& t, const auto* x, const auto* u, auto* f) {
      const auto r = x[0], vr = x[2], vt = x[3];
      const auto a = kThrust / ((kM0 - kMdot * t) * sqrt(u[0] * u[0] + u[1] * u[1]));
      f[0] = vr;
      f[1] = vt / r;
      f[2] = vt * vt / r - kMu / (r * r) + a * u[0];
      f[3] = -vr * vt / r + a * u[1];
    });
    s.path_constraints.push_back(
        OdePathConstraint::Of(1, [](const auto&, const auto*, const auto* u, auto* c) {
          c[0] = u[0] * u[0] + u[1] * u[1] - 1.0;
        }));
    s.boundary_conditions.push_back(OdeBoundaryCondition::Of(
        6, [](const auto&, const auto* x0, const auto&, const auto* xf, auto* c) {
          c[0] = x0[0] - 1.0;
          c[1] = x0[1];
          c[2] = x0[2];
          c[3] = x0[3] - 1.0;
          c[4] = xf[2];
          c[5] = xf[3] - sqrt(kMu / xf[0]);
        }));
    return s;
  }
  // The objective -r(tf).
  static OdeObjective Objective(const OdeCollocation& oc) {
    return OdeObjective::Of(
        oc, [](const auto&, const auto*, const auto&, const auto* xf) { return -xf[0]; });
  }
  // The unpowered circular orbit with the thrust near v_theta.
  static Eigen::VectorXd Guess(const OdeCollocation& oc) {
    return oc.InitialGuess([](double t) { return Eigen::Vector4d(1.0, t, 0.0, 1.0).eval(); },
                           [](double) { return Eigen::Vector2d(0.1, 1.0).eval(); });
  }
  // `segments` (a multiple of 4): a quarter on t/tf in [0, 0.42], half on [0.42, 0.62] (the
  // thrust turns by ~150 deg in t = 1.6-1.9), a quarter on [0.62, 1].
  static std::vector<double> GradedMesh(int segments) {
    std::vector<double> s;
    auto uniform = [&](double from, double to, int count) {
      for (int i = 0; i < count; ++i) s.push_back(from + (to - from) * i / count);
    };
    uniform(0.0, 0.42, segments / 4);
    uniform(0.42, 0.62, segments / 2);
    uniform(0.62, 1.0, segments / 4);
    s.push_back(1.0);
    return s;
  }
};

}  // namespace sailtraj::test
