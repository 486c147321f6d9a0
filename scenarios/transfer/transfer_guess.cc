#include "sailtraj/scenarios/transfer/transfer_guess.h"

#include <algorithm>
#include <stdexcept>

#include "sailtraj/lib/steering_law.h"
#include "sailtraj/mesh/trajectory_guess.h"

namespace sailtraj {

TransferGuess BuildTransferGuess(const OrbitTable& sso, double arrival_phase, int window,
                                 const TransferOptions& o) {
  TransferGuess g;
  LoslArcOptions arc_opt = o.arc;
  const double window_tu = o.WindowTu(window);
  arc_opt.max_transfer_time = std::max(arc_opt.max_transfer_time, window_tu);
  const LoslArc arc = PropagateLoslArc(sso, arrival_phase, arc_opt);
  if (!arc.ok) {
    g.status = Status::kFailed;
    g.message = "initial guess: backward LOSL propagation failed (" + arc.stop_reason + ")";
    return g;
  }
  const Cutoff cut = FindCutoff(arc, window_tu);
  if (!cut.found) {
    g.status = Status::kFailed;
    g.message = "initial guess: no cut-off point within the window";
    return g;
  }
  g.cutoff_distance_km = cut.earth_distance_km;
  try {
    const TransferGrid grid =
        MakeTransferGrid(cut.t, arc.t_arrival, o.ballistic_days, o.node_spacing);
    g.spec.model = sso.model;
    PhaseSpec ballistic;
    ballistic.name = "ballistic";
    ballistic.t = grid.ballistic_t;
    ballistic.control = ControlMode::kNone;
    ballistic.path = BallisticPathOptions(o);
    PhaseSpec sail;
    sail.name = "sail";
    sail.t = grid.sail_t;
    sail.control = ControlMode::kFree;
    sail.path = SailPathOptions(o);
    g.spec.phases = {ballistic, sail};
    const auto state = DenseStateFunction(arc.trajectory);
    g.departure_distance = std::make_shared<EarthDistanceConstraint>(
        EarthDistance<double>(sso.model.mu, state(cut.t).head<3>()));
    const Vec3d u_sso = ConeClockToSsf(sso.cone, sso.clock);
    g.arrival = std::make_shared<TargetStateControlConstraint>(arc.x_arrival, u_sso);
    g.spec.point_constraints = {{{0, 0}, g.departure_distance}, {{1, -1}, g.arrival}};
    const Transcription tr(g.spec);
    const auto control =
        SteeringControlFunction(sso.model, std::make_shared<LoslSteering>(), state);
    g.X = tr.InitialGuess(state, control);
    g.status = Status::kOk;
  } catch (const std::invalid_argument& e) {
    g = TransferGuess();
    g.status = Status::kFailed;
    g.message = std::string("initial guess: ") + e.what();
  }
  return g;
}

}  // namespace sailtraj
