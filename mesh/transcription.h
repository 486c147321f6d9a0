// The 12th-order Gauss-Lobatto transcription of a multi-phase sail trajectory (paper
// Secs. 5.1-5.5): decision vector laid out as Eqs. 48/50 per phase, constraints as Eqs. 49/51
// (defects Eqs. 32-37, path constraints with slacks Eqs. 38-45, point constraints Eqs. 46-47),
// implementing solver/nonlinear_system.h. The Jacobian pattern is declared once per mesh by
// blocks; values are refilled per block: the defects in closed form (D67), the others by
// complex-step differentiation.
#pragma once

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/hyper_dual.h"
#include "sailtraj/lib/sail_model.h"
#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/solver/nonlinear_system.h"

namespace sailtraj {

// How a phase is steered.
enum class ControlMode {
  kNone,   // sail not deployed (ballistic); no control variables
  kFixed,  // sail on, normal given by a law u(t) (PhaseSpec::fixed_control); no variables
  kFree,   // sail on, u_i and udot_i per segment, semilinear normalised control (Eq. 31)
};
std::string ToString(ControlMode mode);
// "none", "fixed", "free"; false if unknown.
bool FromString(std::string_view text, ControlMode* mode);

// Path constraints of one phase (paper Eqs. 38-45), evaluated at the first node of every
// segment. The control constraints only exist in kFree phases (ignored otherwise).
struct PathConstraintOptions {
  bool cone = true;                // Eq. 38: u_x - eta1^2 = 0 (u_x >= 0)
  bool unit_norm = true;           // Eq. 39: 1 - |u_i| = 0
  bool control_continuity = true;  // Eqs. 40-42: u_i + udot_i Delta_t_i - u_i+1 = 0
  bool earth_altitude = true;      // Eq. 43: R_E + h_min - r13 + eta2^2 = 0
  double min_earth_altitude_km = kMinEarthAltitudeKm;  // h_31,min [km]
  bool moon_altitude = true;                           // Eq. 44: R_M + h_min - r23 + eta3^2 = 0
  double min_moon_altitude_km = kMinMoonAltitudeKm;    // h_32,min [km]
  bool rotation_rate = true;  // Eq. 45: scale (udot_max - |udot_i| - eta4^2) = 0
  double max_rotation_rate_deg_per_day = kMaxSailRateDegPerDay;  // udot_max [deg/day]
  double rotation_rate_scale = 0.01;                             // the factor of Eq. 45 [-]
  // true: Eqs. 38 and 43-45 as equalities with slack variables eta (the Gauss-Newton form);
  // false: as inequalities without slacks, u_x >= 0, R + h - r <= 0, udot_max - |udot| >= 0,
  // whose sides Transcription::ConstraintBounds gives the NLP solver (D71, docs/optimization.md).
  bool slack_form = true;
  // All constraints off (a pure initial-value or boundary-value problem).
  static PathConstraintOptions None();
  // True when valid, else false with *message naming the field and its value (lib/validation.h).
  bool Validate(std::string* message) const;
};

struct PhaseSpec {
  std::string name;
  std::vector<double> t;  // node times [TU], strictly increasing, at least 2
  ControlMode control = ControlMode::kNone;
  // kFixed: unit SSF sail normal as a function of t [TU] (state independent).
  std::function<Vec3d(double)> fixed_control;
  PathConstraintOptions path;
  bool sail_on() const { return control != ControlMode::kNone; }
};

// A node of a phase; node < 0 counts from the phase's end (-1 = the last node).
struct NodeRef {
  int phase = 0;
  int node = 0;
};

struct PointConstraintSpec {
  NodeRef where;
  std::shared_ptr<PointConstraint> constraint;  // shared: callers keep a handle to retarget
};

// Free times (D71, docs/optimization.md): the start of the first phase and/or the end of the last
// phase become decision variables (the last entries of X, start before end) [TU]. Phases listed in
// fixed_duration keep their duration (e.g. the one-day ballistic phase); the others share the
// rest of the span in proportion to their durations in PhaseSpec::t (the reference), and every
// node keeps its fraction of its phase. Node times are then affine in the two time variables,
// so the Sun direction, the segment lengths and the time-dependent point constraints (the
// departure elements) move with them. Phases with ControlMode::kFixed are not allowed (their
// law is sampled at the reference times).
struct FreeTimeSpec {
  bool start = false;
  bool end = false;
  std::vector<int> fixed_duration;  // phase indices
  bool any() const { return start || end; }
};

struct TranscriptionSpec {
  SailModel model;
  std::vector<PhaseSpec> phases;  // consecutive: phase p+1 starts where phase p ends
  std::vector<PointConstraintSpec> point_constraints;
  FreeTimeSpec free_time;
};

// Values of one phase in physical form (what the solution file stores).
struct PhaseValues {
  std::string name;
  ControlMode control = ControlMode::kNone;
  std::vector<double> t;                           // n node times [TU]
  std::vector<State6d> x;                          // n node states
  std::vector<Vec3d> u;                            // n SSF normals (zeros when kNone)
  std::vector<Vec3d> udot;                         // n-1 control rates [1/TU]
  std::vector<std::array<State6d, 2>> x_internal;  // n-1 x (x_i2, x_i3)
  std::vector<Eigen::VectorXd> slack;              // n-1 slack vectors (NumSlacks each)
  bool sail_on() const { return control != ControlMode::kNone; }
};

// Kinds of constraint blocks (one per row range).
enum class BlockKind {
  kDefect,         // 18 rows: zeta_i1, zeta_ic, zeta_i4 (Eqs. 35-37)
  kCone,           // Eq. 38
  kUnitNorm,       // Eq. 39
  kContinuity,     // Eqs. 40-42 (3 rows)
  kEarthAltitude,  // Eq. 43
  kMoonAltitude,   // Eq. 44
  kRotationRate,   // Eq. 45
  kPoint,          // a PointConstraint
  kPhaseLink,      // x_last(p) - x_first(p+1) (6 rows), + u_last(p) - u_first(p+1) when both free
};
std::string ToString(BlockKind kind);

struct BlockInfo {
  BlockKind kind = BlockKind::kDefect;
  int phase = 0;
  int index = 0;           // segment (path/defect), node (point), boundary (link)
  int point = -1;          // index into spec.point_constraints for kPoint
  int row0 = 0, rows = 0;  // constraint rows [row0, row0 + rows)
  std::vector<int> cols;   // decision variables the block depends on
  std::vector<char> mask;  // rows x cols (row-major): structurally non-zero entries
  std::vector<int> slots;  // per mask entry (row-major, -1 if zero): index into values
  int time_cols = 0;       // the last time_cols of cols are free time variables
};

class Transcription final : public NonlinearSystem {
 public:
  // Throws std::invalid_argument naming the phase/field on an inconsistent spec.
  explicit Transcription(TranscriptionSpec spec);

  // NonlinearSystem.
  int NumVariables() const override { return num_variables_; }
  int NumConstraints() const override { return num_constraints_; }
  const SparseMatrixd& JacobianPattern() const override { return pattern_; }
  bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* residual) const override;
  // The defect blocks in closed form (mesh/defect_jacobian.cc), the others by complex step.
  bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                        SparseMatrixd* jacobian) const override;
  // Every block by complex step: the reference the closed-form defects are tested against
  // (same pattern and values to rounding), 6-9x slower (D67).
  bool EvaluateJacobianByComplexStep(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                                     SparseMatrixd* jacobian) const;

  // Exact second derivatives of the constraints (issue 34, docs/DECISIONS.md D131,
  // mesh/transcription_hessian.cc): a defect block by the chain rule through its 7 points
  // (mesh/internal/lobatto_hessian.h) with hyper-dual Hessians of the gravity and of the sail
  // term at each point, the control-continuity rows in closed form, the other blocks by
  // hyper-dual pairs over their columns; free times included. The pattern: the lower triangle
  // of every nonlinear block's columns.
  // Built on the first call (the Gauss-Newton solves never ask for it), like SyncTimes a
  // change of mutable state: one Transcription must not be used from two threads at once.
  const SparseMatrixd* LagrangianHessianPattern() const override;
  bool EvaluateLagrangianHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                 SparseMatrixd* hessian) const override;

  const TranscriptionSpec& spec() const { return spec_; }
  const SailModel& model() const { return spec_.model; }
  // Values only (a0 continuation etc.); the pattern does not depend on the model.
  void set_model(const SailModel& model);
  // Changes path-constraint bounds of a phase without touching the pattern.
  void SetPathBounds(int phase, double min_earth_altitude_km, double min_moon_altitude_km,
                     double max_rotation_rate_deg_per_day);

  int NumPhases() const { return static_cast<int>(spec_.phases.size()); }
  int NumNodes(int phase) const { return static_cast<int>(spec_.phases[phase].t.size()); }
  int NumSegments(int phase) const { return NumNodes(phase) - 1; }
  bool HasControlVariables(int phase) const {
    return spec_.phases[phase].control == ControlMode::kFree;
  }
  // Slack variables per segment (eta1..eta4 of the enabled constraints, in that order).
  int NumSlacks(int phase) const { return layout_[phase].num_slacks; }
  // Variables per segment (28 for a free-control phase with all path constraints).
  int VariablesPerSegment(int phase) const { return layout_[phase].per_segment; }

  double time(int phase, int node) const { return spec_.phases[phase].t[node]; }
  double time_step(int phase, int segment) const {
    return spec_.phases[phase].t[segment + 1] - spec_.phases[phase].t[segment];
  }
  // Resolves a NodeRef (negative node counts from the end); throws if out of range.
  int ResolveNode(const NodeRef& ref) const;

  // Offsets into the decision vector (-1 when absent).
  int StateIndex(int phase, int node) const;
  int ControlIndex(int phase, int node) const;                  // u_i (free phases)
  int ControlRateIndex(int phase, int segment) const;           // udot_i (free phases)
  int InternalStateIndex(int phase, int segment, int k) const;  // k = 0: x_i2, 1: x_i3
  int SlackIndex(int phase, int segment) const;

  // Free times (TranscriptionSpec::free_time): indices of the start and end time variables,
  // -1 when that time is fixed.
  int StartTimeIndex() const { return start_time_index_; }
  int EndTimeIndex() const { return end_time_index_; }
  bool HasFreeTimes() const { return start_time_index_ >= 0 || end_time_index_ >= 0; }
  // Moves the node times (spec().phases[p].t, time(), time_step(), the Sun-sail frames) to
  // the time variables of X. EvaluateResidual, EvaluateJacobian, Unpack and Pack call it, so
  // with free times the node times are those of the last X given to one of them (one
  // Transcription must not be evaluated from two threads at once). False, times untouched,
  // when the scaled phases' share of the span would not be positive. No-op without free times.
  bool SyncTimes(const Eigen::VectorXd& X) const;
  // d t(phase, node) / d (start time, end time) variable [-] (0 for a fixed one).
  std::array<double, 2> TimeSensitivity(int phase, int node) const;
  // Sides of every constraint row for an NLP solver: [0, 0] for equalities; the slack-free
  // path constraints (PathConstraintOptions::slack_form = false) one-sided with +-infinity.
  void ConstraintBounds(Eigen::VectorXd* lower, Eigen::VectorXd* upper) const;

  // Accessors on a decision vector.
  State6d state(const Eigen::VectorXd& X, int phase, int node) const;
  // SSF normal at a node as the dynamics see it: free = the variable u_i, fixed = the law,
  // none = zeros.
  Vec3d control(const Eigen::VectorXd& X, int phase, int node) const;
  Vec3d control_rate(const Eigen::VectorXd& X, int phase, int segment) const;
  State6d internal_state(const Eigen::VectorXd& X, int phase, int segment, int k) const;
  Eigen::VectorXd slack(const Eigen::VectorXd& X, int phase, int segment) const;

  // Hermite data of a segment: values at tau = 0, tau_i2, tau_i3, 1 and x' = Delta_t f.
  void SegmentData(const Eigen::VectorXd& X, int phase, int segment, std::array<State6d, 4>* values,
                   std::array<State6d, 4>* slopes) const;
  // The segment polynomials (Eq. 28) at any t of the phase [TU].
  State6d InterpolateState(const Eigen::VectorXd& X, int phase, double t) const;
  // The control the dynamics use at t (Eq. 31 in free phases; unit vector or zeros).
  Vec3d InterpolateControl(const Eigen::VectorXd& X, int phase, double t) const;

  // Pack/unpack the decision vector in physical form.
  std::vector<PhaseValues> Unpack(const Eigen::VectorXd& X) const;
  // Throws std::invalid_argument when the values do not fit this transcription's layout.
  Eigen::VectorXd Pack(const std::vector<PhaseValues>& values) const;

  // Initial guess from a state function of t (e.g. a propagation's dense output) and, for
  // free phases, a control function (SSF normal, normalised here): u_i = u(t_i),
  // udot_i = (u(t_i+1) - u(t_i)) / Delta_t_i, slacks from ComputeSlacks.
  Eigen::VectorXd InitialGuess(const std::function<State6d(double)>& state_of_t,
                               const std::function<Vec3d(double)>& control_of_t = {}) const;
  // Sets every slack from the states and controls in *X: eta = sqrt(max(0, margin)).
  void ComputeSlacks(Eigen::VectorXd* X) const;

  const std::vector<BlockInfo>& blocks() const { return blocks_; }
  // "phase 0 'transfer' segment 3 defect zeta_ic[2]" etc., for diagnostics.
  std::string RowLabel(int row) const;
  // Complex-step size of the Jacobian (exact to rounding; see docs/DECISIONS.md).
  static constexpr double kComplexStep = 1e-30;

 private:
  struct PhaseLayout {
    int offset = 0;       // first variable of the phase
    int per_segment = 0;  // variables per segment
    int num_slacks = 0;
    int slack_cone = -1, slack_earth = -1, slack_moon = -1, slack_rate = -1;  // in slacks
    bool free = false;
    // Fixed-control phases: u at the 7 points of every segment.
    std::vector<std::array<Vec3d, 7>> fixed_u;
    // Sail-on phases: the Sun-sail frame (Eqs. 6-8) at the 7 points of every segment.
    std::vector<std::array<Mat3d, 7>> frames;
  };
  void UpdateFrames() const;
  // Segment times for the complex step in free times (mesh/free_time.cc).
  template <typename T>
  struct SegmentClock {
    T t0, dt;
    std::array<Mat3<T>, 7> frames;
  };
  // mesh/free_time.cc: the affine node-time map, the time columns of a block.
  void BuildTimeMap();
  void AddTimeColumns(BlockInfo* block) const;
  bool FillTimeColumns(const BlockInfo& b, const double* in, double* values) const;

  void BuildLayout();
  void BuildBlocks();
  // The point constraints' indices per phase and node (throws on an invalid one).
  std::vector<std::vector<std::vector<int>>> PointConstraintsByNode() const;
  static BlockInfo NewBlock(BlockKind kind, int phase, int index, int rows);
  void AddPointBlock(int phase, int node, int constraint);
  // The defect and the enabled path blocks of a segment, in row order.
  void AddSegmentBlocks(int phase, int segment);
  void AddDefectBlock(int phase, int segment);
  // One row on `count` variables from `first`, plus the segment's slack `slack` if >= 0.
  void AddPathBlock(BlockKind kind, int phase, int segment, int first, int count, int slack);
  void AddContinuityBlock(int phase, int segment);
  void AddPhaseLinkBlock(int phase);
  void BuildPatternAndSlots();
  void AddBlock(BlockInfo block);
  template <typename T>
  void EvalBlock(const BlockInfo& b, const T* in, T* out) const;
  // reuse: f at the state points of an earlier evaluation whose inputs differ from `in` only
  // in the values of state point `changed` (0-3), or nullptr; fs_out: f at the state points.
  template <typename T>
  void EvalDefect(const BlockInfo& b, const T* in, T* out,
                  const std::array<State<T>, 4>* reuse = nullptr, int changed = -1,
                  std::array<State<T>, 4>* fs_out = nullptr,
                  const SegmentClock<T>* clock = nullptr) const;
  // Closed-form defect block: residual (18) into out, d residual / d inputs into jac
  // (18 x cols, row-major, structural zeros included).
  void DefectJacobian(const BlockInfo& b, const double* in, double* out, double* jac) const;
  bool FillJacobian(const Eigen::VectorXd& x, bool closed_form_defects, Eigen::VectorXd* residual,
                    SparseMatrixd* jacobian) const;
  Vec3d NodeControlConstant(int phase, int node) const;
  // mesh/transcription_hessian.cc: the pattern and, per block, sum_r w_r d^2 F_r / d in^2
  // (dense, k x k for the block's k columns).
  void BuildHessianPattern() const;
  Eigen::MatrixXd DefectHessian(const BlockInfo& b, const double* in, const double* w) const;
  Eigen::MatrixXd ContinuityHessian(const BlockInfo& b, const double* w) const;
  Eigen::MatrixXd BlockHessianByPairs(const BlockInfo& b, const double* in, const double* w) const;
  // The node time of (phase, node) on hyper-dual numbers: its value plus the time variables'
  // seeds in[time columns of b] times d t / d (start, end).
  HyperDual NodeTimeHd(const BlockInfo& b, int node, const HyperDual* in) const;

  // Mutable for free times only: SyncTimes moves the node times and frames (see there).
  mutable TranscriptionSpec spec_;
  mutable std::vector<PhaseLayout> layout_;
  // Free times: t(p, i) = c[0] + c[1] start + c[2] end per node; the reference start/end.
  std::vector<std::vector<std::array<double, 3>>> time_coef_;
  double start_ref_ = 0, end_ref_ = 0, fixed_total_ = 0;  // fixed_total_: fixed durations
  int start_time_index_ = -1, end_time_index_ = -1;
  mutable double synced_start_ = 0, synced_end_ = 0;
  std::vector<BlockInfo> blocks_;
  int num_variables_ = 0;
  int num_constraints_ = 0;
  SparseMatrixd pattern_;
  // Lazily built (LagrangianHessianPattern): the lower triangle, and per block the k x k
  // (a <= c) slots into it, or empty.
  mutable SparseMatrixd hessian_pattern_;
  mutable std::vector<std::vector<int>> hessian_slots_;
  mutable bool hessian_built_ = false;
};

}  // namespace sailtraj
