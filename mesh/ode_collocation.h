// The 12th-order Gauss-Lobatto segment of mesh/gauss_lobatto7.h (Lobatto IIIA, paper Eqs. 32-37)
// for a general ODE x' = f(t, x, u) on [t0, tf] with fixed or free end times, boundary conditions
// and a Mayer + Lagrange objective: a small optimal-control transcription for SolveNlp
// (solver/nlp_solver.h). First derivatives by complex step; exact second derivatives of the
// Lagrangian (LagrangianHessianPattern) by hyper-dual numbers (lib/hyper_dual.h) when every
// function is also given on them (the Set/Of helpers below take one generic callable for both).
//
// Decision vector (n states, m controls, N segments, node i at t_i = t0 + sigma_i (tf - t0)):
//   [x_0, u_0, x_02, x_03,  x_1, u_1, x_12, x_13,  ...,  x_N, u_N,  (t0), (tf)]
// x_i2, x_i3 are the states at tau_i2, tau_i3 of segment i; t0 / tf exist only when free (t0
// before tf). Constraints F: the defects of every segment (3n rows each: zeta_i1, zeta_ic, zeta_i4
// of n components), then the path constraints at every node (node-major), then the boundary
// conditions, each in the order given.
//
// The control is u_i at every node and linear in tau on each segment, so u is continuous. This
// differs from the sail transcription (mesh/transcription.h), whose control is semilinear (Eq. 31:
// u_i and a rate udot_i per segment, normalised, continuity imposed by Eqs. 40-42).
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>
#include <cstddef>
#include <functional>
#include <type_traits>
#include <vector>

#include "sailtraj/lib/hyper_dual.h"
#include "sailtraj/solver/nlp_solver.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

using Complex = std::complex<double>;

// f(t, x, u) into f[0, n): must be analytic in its arguments (complex step).
template <typename T>
using OdeDynamicsOf = std::function<void(const T& t, const T* x, const T* u, T* f)>;
using OdeDynamics = OdeDynamicsOf<Complex>;

// c(t0, x(t0), tf, x(tf)) into c[0, size): rows of F (NlpBounds decide equality or inequality).
struct OdeBoundaryCondition {
  template <typename T>
  using Function = std::function<void(const T& t0, const T* x0, const T& tf, const T* xf, T* c)>;
  int size = 0;
  Function<Complex> evaluate;
  Function<HyperDual> evaluate_hd;  // the same on hyper-dual numbers (optional: exact Hessian)
  // Both forms from one generic callable (auto parameters).
  template <typename F>
  static OdeBoundaryCondition Of(int size, const F& f) {
    return {size, f, f};
  }
};

// c(t_i, x_i, u_i) into c[0, size) at every node i (e.g. |u|^2 - 1 for a unit-vector control).
struct OdePathConstraint {
  int size = 0;
  OdeDynamicsOf<Complex> evaluate;
  OdeDynamicsOf<HyperDual> evaluate_hd;  // the same on hyper-dual numbers (optional)
  template <typename F>
  static OdePathConstraint Of(int size, const F& f) {
    return {size, f, f};
  }
};

struct OdeCollocationSpec {
  int num_states = 0;                  // n >= 1
  int num_controls = 0;                // m >= 0
  int num_segments = 0;                // N equal segments when node_fractions is empty
  std::vector<double> node_fractions;  // sigma_0 = 0 < ... < sigma_N = 1, or empty
  double t0 = 0.0;                     // fixed initial time, or its initial guess when free_t0
  double tf = 1.0;                     // fixed final time, or its initial guess when free_tf
  bool free_t0 = false;                // t0 is a decision variable
  bool free_tf = false;                // tf is a decision variable
  OdeDynamics dynamics;
  OdeDynamicsOf<HyperDual> dynamics_hd;  // the same f on hyper-dual numbers (optional)
  std::vector<OdePathConstraint> path_constraints;
  std::vector<OdeBoundaryCondition> boundary_conditions;
  // dynamics and dynamics_hd from one generic callable (auto parameters).
  template <typename F>
  void SetDynamics(const F& f) {
    dynamics = f;
    dynamics_hd = f;
  }
};

class OdeCollocation final : public NonlinearSystem {
 public:
  // Throws std::invalid_argument naming the field and its value on an inconsistent spec.
  explicit OdeCollocation(OdeCollocationSpec spec);

  // NonlinearSystem. Every block is dense in its columns (f is a black box): a defect block in
  // x_i, u_i, x_i2, x_i3, x_i+1, u_i+1 and the free times, a path block in x_i, u_i and the free
  // times, a boundary block in x_0, x_N and the free times. Values by complex step, by column.
  int NumVariables() const override { return num_variables_; }
  int NumConstraints() const override { return num_constraints_; }
  const SparseMatrixd& JacobianPattern() const override { return pattern_; }
  bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* residual) const override;
  bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                        SparseMatrixd* jacobian) const override;
  // Exact second derivatives (D122), when dynamics_hd and every evaluate_hd are set (nullptr
  // otherwise): a defect block's Hessian by the chain rule through the 7 points, from the
  // hyper-dual Hessians of f at each point; path and boundary blocks by hyper-dual pairs.
  const SparseMatrixd* LagrangianHessianPattern() const override {
    return hessian_pattern_.nonZeros() ? &hessian_pattern_ : nullptr;
  }
  bool EvaluateLagrangianHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                 SparseMatrixd* hessian) const override;

  const OdeCollocationSpec& spec() const { return spec_; }
  int NumStates() const { return n_; }
  int NumControls() const { return m_; }
  int NumSegments() const { return static_cast<int>(sigma_.size()) - 1; }
  int NumNodes() const { return static_cast<int>(sigma_.size()); }
  const std::vector<double>& node_fractions() const { return sigma_; }

  // Offsets into the decision vector (-1 when absent).
  int StateIndex(int node) const { return node * stride_; }
  int ControlIndex(int node) const { return m_ > 0 ? node * stride_ + n_ : -1; }
  int InternalStateIndex(int segment, int k) const {  // k = 0: x_i2, 1: x_i3
    return segment * stride_ + n_ + m_ + k * n_;
  }
  int T0Index() const { return t0_index_; }
  int TfIndex() const { return tf_index_; }
  // First rows of blocks in F (for NlpBounds on inequality rows).
  int DefectRow(int segment) const { return 3 * n_ * segment; }
  int PathRow(int node, int k) const { return path_row0_ + node * path_rows_ + path_offset_[k]; }
  int BoundaryRow(int k) const { return boundary_row0_[k]; }

  // Accessors on a decision vector.
  Eigen::VectorXd state(const Eigen::VectorXd& X, int node) const;
  Eigen::VectorXd control(const Eigen::VectorXd& X, int node) const;
  Eigen::VectorXd internal_state(const Eigen::VectorXd& X, int segment, int k) const;
  double t0(const Eigen::VectorXd& X) const;
  double tf(const Eigen::VectorXd& X) const;
  std::vector<double> NodeTimes(const Eigen::VectorXd& X) const;
  // The segment polynomials (Eq. 28) and the linear control at any t (clamped to [t0, tf]):
  // with InitialGuess, a solution re-interpolated onto another mesh.
  Eigen::VectorXd StateAt(const Eigen::VectorXd& X, double t) const;
  Eigen::VectorXd ControlAt(const Eigen::VectorXd& X, double t) const;

  // A decision vector from functions of t, at the spec's t0 and tf (the guesses of free times):
  // x at the nodes and at tau_i2, tau_i3, u at the nodes (zeros when control_of_t is empty).
  Eigen::VectorXd InitialGuess(
      const std::function<Eigen::VectorXd(double)>& state_of_t,
      const std::function<Eigen::VectorXd(double)>& control_of_t = {}) const;

  // Complex-step size of the Jacobian and gradient (as Transcription::kComplexStep).
  static constexpr double kComplexStep = 1e-30;

 private:
  friend class OdeObjective;
  // Decision variables a block reads, and where the free times are among them (-1: fixed).
  struct Columns {
    std::vector<int> cols;
    int t0_pos = -1, tf_pos = -1;
  };
  enum class Kind { kDefect, kPath, kBoundary };
  struct Block {
    Kind kind = Kind::kDefect;
    int index = 0;           // segment (defect), node (path)
    int which = 0;           // index into path_constraints / boundary_conditions
    int row0 = 0, rows = 0;  // rows [row0, row0 + rows) of F
    std::vector<int> slots;  // rows x cols (row-major): index into the Jacobian's values
  };
  // The 7 LGL points of a segment: times, states (Eqs. 32-34 at the defect points), controls,
  // and f (at the defect points only when requested), point-major.
  template <typename T>
  struct SegmentPoints {
    T dt;
    std::array<T, 7> t;
    std::vector<T> x, u, f;
  };

  const Columns& ColumnsOf(const Block& b) const {
    if (b.kind == Kind::kDefect) return segment_cols_[b.index];
    return b.kind == Kind::kPath ? node_cols_[b.index] : endpoint_cols_;
  }
  template <typename T>
  T StartTime(const Columns& c, const T* in) const {
    return c.t0_pos >= 0 ? in[c.t0_pos] : T(spec_.t0);
  }
  template <typename T>
  T EndTime(const Columns& c, const T* in) const {
    return c.tf_pos >= 0 ? in[c.tf_pos] : T(spec_.tf);
  }
  template <typename T>
  static std::vector<T> Gather(const Columns& c, const Eigen::VectorXd& X) {
    std::vector<T> in(c.cols.size());
    for (size_t k = 0; k < c.cols.size(); ++k) in[k] = T(X[c.cols[k]]);
    return in;
  }
  // The segment holding t and tau of t in it.
  int Locate(const Eigen::VectorXd& X, double t, double* tau) const;
  template <typename T>
  void EvalSegment(int segment, const T* in, bool defect_f, SegmentPoints<T>* p) const;
  template <typename T>
  void EvalBlock(const Block& b, const T* in, T* out) const;
  // f on hyper-dual numbers at one point: the seeds are set by the caller.
  void Dynamics(const HyperDual& t, const HyperDual* x, const HyperDual* u, HyperDual* f) const {
    spec_.dynamics_hd(t, x, u, f);
  }
  // The lower triangle of sum_r weight_r d^2 out_r / d in^2 of a block, dense (k x k,
  // column-major, k = its columns), by hyper-dual pairs.
  void BlockHessianByPairs(const Block& b, const Eigen::VectorXd& X, const double* weights,
                           Eigen::MatrixXd* h) const;
  // The same for a defect block by the chain rule through the points (mesh/ode_hessian.cc).
  void DefectHessian(const Block& b, const Eigen::VectorXd& X, const double* weights,
                     Eigen::MatrixXd* h) const;
  void BuildHessianPattern();

  OdeCollocationSpec spec_;
  int n_ = 0, m_ = 0, stride_ = 0;
  std::vector<double> sigma_;
  int t0_index_ = -1, tf_index_ = -1;
  int num_variables_ = 0, num_constraints_ = 0;
  int path_row0_ = 0, path_rows_ = 0;
  std::vector<int> path_offset_, boundary_row0_;
  std::vector<Columns> segment_cols_, node_cols_;
  Columns endpoint_cols_;
  std::vector<Block> blocks_;
  SparseMatrixd pattern_;
  SparseMatrixd hessian_pattern_;                // lower triangle; empty without hyper-dual forms
  std::vector<std::vector<int>> hessian_slots_;  // per block: k x k (col-major, lower) or -1
};

// phi(t0, x(t0), tf, x(tf)): the Mayer term.
template <typename T>
using OdeMayerOf = std::function<T(const T& t0, const T* x0, const T& tf, const T* xf)>;
using OdeMayer = OdeMayerOf<Complex>;
// L(t, x, u): the Lagrange integrand.
template <typename T>
using OdeLagrangeOf = std::function<T(const T& t, const T* x, const T* u)>;
using OdeLagrange = OdeLagrangeOf<Complex>;

// J = phi(t0, x0, tf, xf) + int_t0^tf L dt, the integral by the 7-point Lobatto rule on every
// segment, Delta_t sum_k W_k L(t_k, x_k, u_k), with x_k the state points and the interpolated
// defect-point states (Eqs. 32-34) and u_k the linear control. Exact for L polynomial of
// degree <= 11 in t. Gradient by complex step.
class OdeObjective final : public NlpObjective {
 public:
  // Either term may be empty, not both (throws std::invalid_argument). The collocation must
  // outlive this object.
  OdeObjective(const OdeCollocation& collocation, OdeMayer mayer, OdeLagrange lagrange = {});
  // With the hyper-dual forms of the terms that are given (exact Hessian).
  OdeObjective(const OdeCollocation& collocation, OdeMayer mayer, OdeLagrange lagrange,
               OdeMayerOf<HyperDual> mayer_hd, OdeLagrangeOf<HyperDual> lagrange_hd);
  // Both forms of each term from one generic callable; nullptr for an absent term.
  template <typename M, typename L = std::nullptr_t>
  static OdeObjective Of(const OdeCollocation& collocation, const M& mayer,
                         const L& lagrange = nullptr) {
    OdeMayer m;
    OdeMayerOf<HyperDual> m_hd;
    OdeLagrange l;
    OdeLagrangeOf<HyperDual> l_hd;
    if constexpr (!std::is_same_v<M, std::nullptr_t>) m = mayer, m_hd = mayer;
    if constexpr (!std::is_same_v<L, std::nullptr_t>) l = lagrange, l_hd = lagrange;
    return OdeObjective(collocation, std::move(m), std::move(l), std::move(m_hd), std::move(l_hd));
  }
  bool Evaluate(const Eigen::VectorXd& x, double* value, Eigen::VectorXd* gradient) const override;
  // The Mayer term's columns (x_0, x_N, free times) and, with a Lagrange term, each segment's.
  std::vector<std::vector<int>> HessianGroups(int num_variables) const override;
  // True when every given term has its hyper-dual form.
  bool HasHessian() const override;
  // Each term's Hessian by hyper-dual pairs over its columns.
  bool AddHessian(const Eigen::VectorXd& x, double factor, const HessianSink& add) const override;

  // W_k of the 7-point Lobatto rule on [0, 1]: 1 / (42 P6(2 tau_k - 1)^2), sum 1.
  static const std::array<double, 7>& QuadratureWeights();

 private:
  const OdeCollocation& collocation_;
  OdeMayer mayer_;
  OdeLagrange lagrange_;
  OdeMayerOf<HyperDual> mayer_hd_;
  OdeLagrangeOf<HyperDual> lagrange_hd_;
};

}  // namespace sailtraj
