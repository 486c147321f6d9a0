// A small sail transcription with every kind of block: a ballistic departure of fixed
// duration with the time-dependent departure constraints, then a free-control sail phase with
// every path constraint and the arrival target; optional free start and end times (tests of
// mesh/free_time.cc and mesh/transcription_hessian.cc).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <random>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/transcription.h"
#include "support/earth_curve.h"

namespace sailtraj::testing {

inline std::vector<double> Linspace(double a, double b, int n) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = a + (b - a) * i / (n - 1);
  return t;
}

// A ballistic departure of fixed duration with the time-dependent departure constraints, then
// a free-control sail phase with every path constraint and the arrival target.
struct Problem {
  std::unique_ptr<Transcription> tr;
  Eigen::VectorXd x;
};

inline Problem Make(bool free_start, bool free_end, bool slack_form) {
  TranscriptionSpec spec;
  spec.model.a0 = kDefaultA0;
  spec.model.theta_s0 = 0.4;
  PhaseSpec p0, p1;
  p0.name = "deploy";
  p0.t = Linspace(-0.8, -0.6, 3);
  p0.control = ControlMode::kNone;
  p0.path = PathConstraintOptions::None();
  p0.path.earth_altitude = true;
  p0.path.slack_form = slack_form;
  p1.name = "transfer";
  p1.t = {-0.6, -0.45, -0.3, -0.2, 0.0};
  p1.control = ControlMode::kFree;
  p1.path.slack_form = slack_form;
  spec.phases = {p0, p1};
  const double phi20 = 0.7;
  spec.point_constraints.push_back({{0, 0}, std::make_shared<EarthDistanceConstraint>()});
  spec.point_constraints.push_back(
      {{0, 0}, std::make_shared<InclinationConstraint>(6 * kDegToRad, phi20)});
  spec.point_constraints.push_back(
      {{0, 0},
       std::make_shared<ArgPerigeeConstraint>(178 * kDegToRad, phi20, ArgPerigeeForm::kAtan2)});
  spec.point_constraints.push_back(
      {{0, 0}, std::make_shared<PerigeeAltitudeConstraint>(250.0, phi20)});
  spec.point_constraints.push_back({{1, -1},
                                    std::make_shared<TargetStateControlConstraint>(
                                        State6d::Constant(0.2), Vec3d(0.8, 0.1, 0.5))});
  spec.free_time.start = free_start;
  spec.free_time.end = free_end;
  spec.free_time.fixed_duration = {0};
  Problem out;
  out.tr = std::make_unique<Transcription>(spec);
  out.x = out.tr->InitialGuess(EarthCurveState, EarthCurveControl);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1e-3, 1e-3);
  for (int i = 0; i < out.x.size(); ++i) out.x[i] += U(rng);
  return out;
}

}  // namespace sailtraj::testing
