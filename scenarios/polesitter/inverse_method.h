// The inverse method of Ceriotti & McInnes (2011), Sec. II.A, Algorithm 1: along a prescribed
// path r(t) in the Sun-Earth CR3BP (lib/hybrid_dynamics.h), at each of N + 1 times the required
// acceleration (Eqs. 1, 14-16), the sail attitude that minimises the SEP thrust (Eqs. 17-19),
// the SEP thrust that remains, and the mass by the paper's explicit update (Eq. 20).
//
// The minimisation over cone and clock (Eq. 17) reduces exactly to one over the cone: for a
// fixed cone the sail force lies on a cone about r1_hat and a . a_s is largest when its clock
// equals the clock delta_a of a (Eq. 18). The cone angle (Eq. 19) is sampled on an even grid of
// [0, pi/2] and every sampled local minimum refined by Brent's derivative-free method (the paper
// uses fmincon from 4 starts); tests/scenarios/polesitter compare it with a 2-D grid search.
#pragma once

#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/hybrid_dynamics.h"
#include "sailtraj/lib/pole_sitter_kinematics.h"
#include "sailtraj/scenarios/polesitter/distance_shapes.h"

namespace sailtraj {

// A prescribed path: r, r', r'' in frame (A) at time t [TU].
using PathFunction = std::function<PathPoint<double>(double t)>;

// The pole-sitter path of Eq. 13 for a distance law d(t); obliquity delta_eq [rad].
PathFunction PoleSitterPath(const DistanceLaw& d, double mu = kMuSunEarth,
                            double obliquity = kPoleSitterObliquityDeg * kDegToRad);

struct ConeSearchOptions {
  int grid_points = 16;     // cone angles sampled evenly on [0, pi/2] (>= 3), endpoints included
  double tolerance = 1e-9;  // Brent brackets the minimiser to this + 1.5e-8 alpha [rad]
  // Empty when valid, else a message naming the field and its value.
  std::string Validate() const;
};

// The minimum-SEP-thrust sail attitude at one point (Eqs. 15-19).
struct MinimumThrustAttitude {
  double required_cone = 0;        // alpha_a of the required acceleration (Eq. 16) [rad]
  double required_clock = 0;       // delta_a (Eq. 16) [rad]; 0 when alpha_a is 0 or pi
  double cone = 0;                 // alpha* in [0, pi/2] [rad]; pi/2 (edge-on) when beta0 = 0
  double clock = 0;                // delta* = delta_a (Eq. 18) [rad]
  double force_angle = 0;          // theta(alpha*) of Eq. 6 [rad]
  Vec3d normal_b = Vec3d::Zero();  // n^(B) (Eq. 9) [-]
  Vec3d sail_acceleration = Vec3d::Zero();  // a_s in (A) [LU/TU^2]
  Vec3d sep_acceleration = Vec3d::Zero();   // a_T = a - a_s in (A) [LU/TU^2]
};

// Eqs. 15-19 at position r [LU] with mass m [m0] for the required acceleration a (Eq. 1)
// [LU/TU^2]. Throws std::invalid_argument for invalid options or a non-positive mass.
MinimumThrustAttitude FindMinimumThrustAttitude(const HybridModel& model, const Vec3d& r, double m,
                                                const Vec3d& required_acceleration,
                                                const ConeSearchOptions& options = {});

struct InverseMethodOptions {
  double t0 = 0.0;                     // start, the winter solstice [TU]
  double tf = 2.0 * std::numbers::pi;  // end, one year later [TU]
  int num_steps = 2000;                // N intervals of Delta t = (tf - t0) / N (Eq. 20)
  double initial_mass = 1.0;           // m(t0) [m0]
  double dry_mass = 0.0;  // the run stops (kMassDepleted) where Eq. 20 would go below it [m0]
  ConeSearchOptions cone_search;
  // Empty when valid, else a message naming the field and its value.
  std::string Validate() const;
};

enum class InverseMethodStatus {
  kNotRun,
  kCompleted,     // every one of the N + 1 samples computed
  kMassDepleted,  // Eq. 20 would take the mass below dry_mass; the samples end before
};
std::string ToString(InverseMethodStatus status);

struct InverseMethodSample {
  double t = 0;                                 // [TU]
  double mass = 0;                              // m(t) [m0]
  Vec3d r = Vec3d::Zero();                      // [LU]
  Vec3d v = Vec3d::Zero();                      // [LU/TU]
  Vec3d required_acceleration = Vec3d::Zero();  // a of Eq. 1 [LU/TU^2]
  MinimumThrustAttitude sail;
  double thrust = 0;        // |T| = m |a_T| [m0 LU/TU^2]
  double thrust_cone = 0;   // alpha_T of a_T (Eq. 16) [rad]
  double thrust_clock = 0;  // delta_T of a_T (Eq. 16) [rad]
};

struct InverseMethodResult {
  InverseMethodStatus status = InverseMethodStatus::kNotRun;
  std::string message;                                           // why it stopped early, else empty
  std::vector<InverseMethodSample> samples;                      // t_0 ... t_N
  double final_mass = std::numeric_limits<double>::quiet_NaN();  // m(t_N) [m0]
  double propellant_fraction = std::numeric_limits<double>::quiet_NaN();  // 1 - m(t_N)/m(t0)
  double max_thrust = std::numeric_limits<double>::quiet_NaN();  // max_i |T(t_i)| [m0 LU/TU^2]
};

// Algorithm 1. The mass update m_{i+1} = m_i - |T_i| Delta t / v_e (Eq. 20) holds the thrust of
// t_i over [t_i, t_i+1]; the last sample, at t_N = tf, gets its controls but no update (the
// paper's loop "while t <= tf" would also update past tf). Throws std::invalid_argument for
// an invalid model or options.
InverseMethodResult RunInverseMethod(const HybridModel& model, const PathFunction& path,
                                     const InverseMethodOptions& options = {});

// The constant distance in [d_lo, d_hi] [LU] with the largest mass at tf (paper Fig. 7), by a
// golden-section search to within `tolerance` [LU]; m(tf) is assumed unimodal on the bracket.
struct FlatDistanceOptimum {
  double distance = 0;    // [LU]
  double final_mass = 0;  // [m0]
  int runs = 0;           // inverse-method runs used
};
FlatDistanceOptimum FindBestFlatDistance(const HybridModel& model,
                                         const InverseMethodOptions& options, double d_lo,
                                         double d_hi, double tolerance = 1e-6,
                                         double obliquity = kPoleSitterObliquityDeg * kDegToRad);

}  // namespace sailtraj
