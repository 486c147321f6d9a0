// Objectives on the sail transcription for the NLP solver (D71, docs/optimization.md): a Mayer
// term, the sum of linear terms in the free time variables (the transfer time is end - start) and
// scalar functions of one node's time, state and control (a PointConstraint of size 1, e.g. the
// departure apogee, ApogeeAltitudeConstraint with target 0). Exact gradients: the time terms are
// linear, the node functions are differentiated by complex step in the state, the control and the
// node's time (chained through the free-time map). (The Lagrange integral of the general form lives
// on the general-ODE transcription, mesh/ode_collocation.h.)
#pragma once

#include <memory>
#include <vector>

#include "sailtraj/mesh/point_constraints.h"
#include "sailtraj/mesh/transcription.h"
#include "sailtraj/solver/nlp_solver.h"

namespace sailtraj {

class TranscriptionObjective final : public NlpObjective {
 public:
  // The transcription must outlive the objective (its node times follow X: SyncTimes).
  explicit TranscriptionObjective(const Transcription& transcription)
      : transcription_(transcription) {}
  // + weight * start time and + weight * end time [1/TU]; std::invalid_argument when that
  // time is not free.
  void AddStartTime(double weight);
  void AddEndTime(double weight);
  // The transfer time, end - start [TU], times weight (at least one of them free).
  void AddDuration(double weight);
  // + weight * f(t, x, u) at the node; f must have Size() 1 (std::invalid_argument otherwise).
  void AddNodeFunction(NodeRef where, std::shared_ptr<const PointConstraint> f, double weight);

  // + weight * sum |udot_i|^2 over every segment of every free-control phase [1/TU^2]: a
  // regularisation. Where the sail is edge-on (n_x = 0) its normal has no effect, so the
  // Lagrangian is flat in the normal's other components and the interior-point solver must
  // regularise its Hessian at every step; this term gives those directions curvature
  // (docs/DECISIONS.md D71).
  void AddControlRateSquares(double weight);
  // + weight * sum |udot_i|^2 Delta t_i, the segments' durations [TU] taken when the term is
  // added (they stay fixed when the times are free, so the term stays quadratic): the integral
  // of |udot|^2 over the free-control phases, so the same weight means the same term on every
  // mesh [objective unit * TU] (D133).
  void AddControlRateIntegral(double weight);

  bool Evaluate(const Eigen::VectorXd& x, double* value, Eigen::VectorXd* gradient) const override;
  std::vector<std::vector<int>> HessianGroups(int num_variables) const override;
  // Exact second derivatives (D131): the linear terms have none, the rate squares 2 weight on
  // the diagonal, a node function by hyper-dual pairs over its state, control and time inputs.
  bool HasHessian() const override { return true; }
  bool AddHessian(const Eigen::VectorXd& x, double factor, const HessianSink& add) const override;

 private:
  struct NodeTerm {
    int phase = 0, node = 0;
    std::shared_ptr<const PointConstraint> f;
    double weight = 1;
  };
  const Transcription& transcription_;
  std::vector<std::pair<int, double>> linear_;  // variable index, weight
  std::vector<NodeTerm> nodes_;
  double constant_ = 0;  // the fixed time of AddDuration
  struct RateTerm {
    int index = 0;  // udot_i's first column
    double weight = 0;
  };
  void AddRateTerms(double weight, bool by_duration);
  std::vector<RateTerm> rate_terms_;  // one per segment of the free-control phases
};

}  // namespace sailtraj
