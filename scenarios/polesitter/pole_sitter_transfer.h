// The north-to-south pole-sitter transfers of the Heiligers (2012) thesis, Ch. 7 (Secs. 7.1-7.4):
// minimum-propellant SEP transfers between the constant-altitude pole-sitter above the North
// pole and the one below the South pole, in the Sun-Earth CR3BP, on the ODE transcription with
// exact Hessians and mesh refinement (mesh/ode_collocation.h, mesh/ode_refinement.h).
//
// Units: 1 LU = 1 AU, 1 TU = 1/omega (2 pi TU = one year), mass in the injected mass m_inj; mu,
// AU and omega of lib/constants.h (D76, D150). t = 0 at the northern winter solstice, when the
// spacecraft is injected into the North pole-sitter with m_inj.
//
// The pole-sitters (thesis Eq. 5.1, lib/pole_sitter_kinematics.h): North r_N(t) = r_E + d p(t),
// South r_S(t) = r_E - d p(t), p(t) the North polar axis, d = 0.01 AU. In the North pole-sitter
// the SEP supplies the whole required acceleration a_PS(t), so the mass there is
//   m_N(t) = m_inj exp(-A(t) / c),   A(t) = int_0^t |a_PS| dt,   c = Isp g0,
// (the mass the transfer starts with at t0, Eq. 7.8); A is a Fourier series fitted to |a_PS|
// once (spectral: 1e-15), so m_N(t0) is a smooth function of the free t0 on any scalar.
//
// States [r (3), v (3), m] (Eq. 7.2, frame (A) of lib/hybrid_dynamics.h), controls [d (3), G]:
// the thrust T = T_max G d, G in [0, 1], |d|^2 = 1 at the nodes (the magnitude-and-direction
// form of D128 instead of the thesis's Cartesian components with |T| <= T_max, Eq. 7.4), mass
// flow -T_max G / c. Boundary conditions Eqs. 7.8-7.9: [r, v](t0) = North(t0), m(t0) = m_N(t0),
// [r, v](tf) = South(tf); t0 and tf free in the windows of Eq. 7.7. Objective Eq. 7.1 / 7.14,
// read as J = (m_inj - m(tf)) / m_inj + w (tf - t0) / (2 pi) (the printed Eq. 7.14 rewards
// propellant use; with m_inj, w = 0 is Eq. 7.1, as the thesis says), plus the direction
// regularisation of D128.
//
// As the thesis: the cubic Hermite guess of Sec. 7.3 (Eqs. 7.10-7.13, the thrust that flies it,
// the mass by the recurrence of Eq. 3.29), a minimum-energy solve (min int G^2 dt without the
// thrust limit), then the thrust-limited solve, refined until every segment re-propagates to
// refine.state_tolerance, the bang-off-bang switches sit in short segments and the objective
// settles. A refinement that fails is the result's status (never a solution).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "sailtraj/lib/outcome.h"
#include "sailtraj/mesh/ode_refinement.h"

namespace sailtraj {

// Eq. 7.7: short (pi <= t0 <= 3/2 pi, 3/2 pi <= tf <= 2 pi) or long (3/2 pi <= t0 <= 2 pi,
// 3 pi <= tf <= 7/2 pi) [TU].
enum class PoleSitterTransferWindow { kShort, kLong };
std::string ToString(PoleSitterTransferWindow window);  // "short", "long"
bool FromString(std::string_view text, PoleSitterTransferWindow* window);

struct PoleSitterTransferOptions {
  PoleSitterTransferWindow window = PoleSitterTransferWindow::kShort;
  double d_au = 0.01;        // the pole-sitters' distance from the Earth [AU] (Sec. 5.1.1)
  double m_inj_kg = 1000.0;  // mass injected into the North pole-sitter at t = 0 [kg]
  double t_max_n = 0.240;    // maximum SEP thrust [N] (Table 5.4)
  double isp_s = 3200.0;     // [s] (Sec. 2.2.1)
  double g0_m_s2 = 9.80665;  // the thesis's g0 (nomenclature)
  double weight = 0.0;       // w of Eq. 7.14 [-], >= 0
  // false: J's first term is the transfer's own propellant (m(t0) - m(tf)) / m_inj instead of
  // Eq. 7.1's (m_inj - m(tf)) / m_inj, which also counts the North pole-sitter's propellant
  // before t0 (D153).
  bool count_pole_sitting = true;
  // The transfer keeps at least this far from the Earth [AU] (a path constraint at the nodes;
  // 0: none, as the thesis). The CR3BP lumps the Moon into the Earth, so well inside the Moon's
  // orbit (0.00257 AU) it is not the physics, and there the long transfer's refinement found
  // spurious optima that do not re-propagate (D152). Inactive at the optima of docs/
  // pole-sitter-transfer.md (they stay beyond 0.006 AU).
  double min_earth_distance_au = 0.001;
  int segments = 40;  // the first mesh (equal segments)
  // The guess's times [TU]; < 0: the thesis's (Sec. 7.3: xi = 0, t0 = pi, tf = 2 pi for the
  // short window; a 294-day transfer symmetric about 5/2 pi for the long one).
  double t0_guess = -1, tf_guess = -1;
  double direction_regularization = 1e-6;  // eps of D128's term
  OdeRefinementOptions refine = [] {
    OdeRefinementOptions r;
    r.nlp.hessian = NlpHessian::kExact;
    r.nlp.tolerance = 1e-10;
    r.nlp.acceptable_iterations = 0;
    r.nlp.max_iterations = 3000;
    r.min_switch_fraction = 1e-4;
    r.max_segments = 2000;
    return r;
  }();
  // Called after each mesh of the refinement (the library never prints).
  std::function<void(const OdeMeshRecord&)> on_mesh;
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

// The windows of Eq. 7.7 [TU].
struct TimeWindow {
  double t0_lo, t0_hi, tf_lo, tf_hi;
};
TimeWindow WindowOf(PoleSitterTransferWindow window);

// |a_PS(t)| [LU/TU^2] of the constant-altitude pole-sitter at distance d [AU] (North or South:
// the same by symmetry) and its integral from 0, A(t) [LU/TU], by the fitted Fourier series.
class PoleSitterAccelerationIntegral {
 public:
  explicit PoleSitterAccelerationIntegral(double d_au, int harmonics = 24);
  double Acceleration(double t) const;  // direct, from the kinematics
  // A(t) = mean t + sum_k [a_k sin(k t) + b_k (1 - cos(k t))] / k, on any scalar.
  template <typename T>
  T Integral(const T& t) const {
    using std::cos;
    using std::sin;
    T out = mean_ * t;
    for (size_t k = 1; k <= a_.size(); ++k) {
      const T kt = static_cast<double>(k) * t;
      out += (a_[k - 1] * sin(kt) + b_[k - 1] * (1.0 - cos(kt))) / static_cast<double>(k);
    }
    return out;
  }

 private:
  double d_ = 0;
  double mean_ = 0;
  std::vector<double> a_, b_;  // cos, sin coefficients of harmonics 1..K
};

struct PoleSitterTransferResult : Outcome {
  PoleSitterTransferOptions options;  // as solved (guess times filled in)
  double propellant_kg = 0;           // m(t0) - m(tf)
  double start_mass_kg = 0, final_mass_kg = 0;
  double t0 = 0, tf = 0;            // [TU]
  double t0_days = 0, tf_days = 0;  // after the winter solstice [days]
  double transfer_days = 0;         // tf - t0
  double observation_days = 0;      // per pole per cycle: half the cycle - transfer
  double guess_start_mass_kg = 0;   // m_N at the guess's t0 (thesis Sec. 7.3)
  double objective = 0;             // J
  int iterations = 0;               // IPOPT's, both solves and every mesh
  int segments = 0;                 // of the final mesh
  bool second_order_certified = false;
  bool verified = false;  // every segment re-propagated within tolerance
  double kkt_error = 0;
  double max_segment_error = 0;           // worst re-propagation mismatch of a segment
  double start_error = 0, end_error = 0;  // |x - pole-sitter| at t0 and tf, max component
  double end_propagated_error = 0;        // the whole transfer propagated from x(t0)
  double max_thrust_n = 0;
  double min_earth_distance_au = 0;         // the closest node to the Earth [AU]
  std::vector<double> switch_days;          // where G crosses 1/2 [days after the solstice]
  std::vector<double> switch_segment_days;  // the length of the segment at each switch [days]
  std::vector<OdeMeshRecord> meshes;
  // The final mesh and its optimum (node fractions, decision vector) and per node: time [TU],
  // state [r, v, m/m_inj], thrust in (A) [N].
  std::vector<double> node_fractions;
  Eigen::VectorXd x;
  std::vector<double> t;
  std::vector<std::vector<double>> states, thrust_n;
};

PoleSitterTransferResult DesignPoleSitterTransfer(const PoleSitterTransferOptions& options);

}  // namespace sailtraj
