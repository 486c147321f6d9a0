#include "sailtraj/scenarios/dgeo/dgeo_transfer_checks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "sailtraj/lib/displaced_geo.h"
#include "sailtraj/mesh/ode_refinement.h"

namespace sailtraj {

DgeoTransferVerifyReport CheckDgeoTransfer(const DgeoTransferSolution& sol,
                                           const DgeoTransferVerifyOptions& v) {
  const auto start = std::chrono::steady_clock::now();
  DgeoTransferVerifyReport rep;
  const DgeoTransferOptions& o = sol.options;
  std::vector<Check>& c = rep.checks;
  auto finish = [&](Status status, std::string message) {
    rep.status = status;
    rep.message = std::move(message);
    rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return rep;
  };
  OdeCollocationSpec spec = DgeoTransferSpec(o, sol.node_fractions, 1.0);
  std::unique_ptr<OdeCollocation> oc;
  try {
    oc = std::make_unique<OdeCollocation>(spec);
  } catch (const std::exception& e) {
    return finish(Status::kInvalidInput, std::string("solution.node_fractions: ") + e.what());
  }
  if (sol.x.size() != oc->NumVariables())
    return finish(Status::kInvalidInput, "solution.x: " + std::to_string(sol.x.size()) +
                                             " values, the mesh of node_fractions needs " +
                                             std::to_string(oc->NumVariables()));
  const Eigen::VectorXd& X = sol.x;
  rep.segments = oc->NumSegments();
  const int last = oc->NumNodes() - 1;
  const double omega = GeoAngularVelocity();
  const double speed = kThesisGeoRadiusKm * 1e3 * omega;  // r_GEO omega [m/s]
  const double k = PropellantPerThrustTime(o);
  const bool hybrid = o.beta0 > 0;

  // Re-propagation, segment by segment and over the whole transfer.
  double worst = 0;
  int worst_segment = 0;
  const std::vector<double> errors = SegmentErrors(*oc, X);
  for (size_t i = 0; i < errors.size(); ++i)
    if (!(errors[i] <= worst)) worst = errors[i], worst_segment = static_cast<int>(i);
  c.push_back(MakeCheck("segment re-propagation", worst, "<=", v.max_segment_error, 0, "-",
                        "segment " + std::to_string(worst_segment)));
  // The ends (Eqs. 4.11, 4.24-4.25): r, phi, V = [0, V_theta, 0]; q(0) = 0.
  const double phi_f = std::asin(o.h_km / kThesisGeoRadiusKm), rp = 1 - o.h_km / kThesisGeoRadiusKm;
  double r0 = 1, phi0 = 0, vt0 = 1, r1 = 1, phi1 = phi_f, vt1 = std::cos(phi_f);
  if (o.kind == DgeoTransferKind::kNorthToSouth)
    phi0 = phi_f, vt0 = std::cos(phi_f), phi1 = -phi_f;
  else if (o.kind == DgeoTransferKind::kParkingToDgeo)
    r0 = rp, vt0 = std::sqrt(1 / rp);
  else if (o.kind == DgeoTransferKind::kDgeoToParking)
    phi0 = phi_f, vt0 = std::cos(phi_f), r1 = rp, phi1 = 0, vt1 = std::sqrt(1 / rp);
  const Eigen::VectorXd x0 = oc->state(X, 0), xf = oc->state(X, last);
  const double start_error =
      std::max({std::abs(x0[0] - r0), std::abs(x0[2] - phi0), std::abs(x0[3]),
                std::abs(x0[4] - vt0), std::abs(x0[5]), std::abs(x0[6])});
  const double end_error = std::max({std::abs(xf[0] - r1), std::abs(xf[2] - phi1), std::abs(xf[3]),
                                     std::abs(xf[4] - vt1), std::abs(xf[5])});
  c.push_back(MakeCheck("start conditions", start_error, "<=", v.max_boundary_error, 0, "-"));
  c.push_back(MakeCheck("end conditions", end_error, "<=", v.max_boundary_error, 0, "-"));
  Eigen::VectorXd end;
  double pos_m = std::numeric_limits<double>::infinity(), vel_m_s = pos_m, q_end = pos_m;
  if (PropagateTrajectory(*oc, X, &end)) {
    Eigen::VectorXd target = xf;
    target[0] = r1, target[2] = phi1, target[3] = 0, target[4] = vt1, target[5] = 0;
    const auto ce = SphericalToCartesian(end.data()), ct = SphericalToCartesian(target.data());
    pos_m = (ce.head<3>() - ct.head<3>()).norm() * kThesisGeoRadiusKm * 1e3;
    vel_m_s = (ce.tail<3>() - ct.tail<3>()).norm() * speed;
    q_end = end[6];
  }
  c.push_back(MakeCheck("whole transfer, end position", pos_m, "<=", v.max_end_position_m, 0, "m",
                        "propagated from x(0)"));
  c.push_back(MakeCheck("whole transfer, end velocity", vel_m_s, "<=", v.max_end_velocity_m_s, 0,
                        "m/s", "propagated from x(0)"));
  // Path constraints at the nodes.
  double d_unit = 0, n_unit = 0, min_cos = 1, min_gamma = 0, max_gamma = 0;
  for (int i = 0; i <= last; ++i) {
    const Eigen::VectorXd u = oc->control(X, i), x = oc->state(X, i);
    d_unit = std::max(d_unit, std::abs(u.head<3>().squaredNorm() - 1));
    min_gamma = std::min(min_gamma, u[3]);
    max_gamma = std::max(max_gamma, u[3]);
    if (hybrid) {
      double rs[3];
      SunSailDirectionSpherical<double>(x[1], x[2], o.SunElevationDeg() * kDegToRad, rs);
      n_unit = std::max(n_unit, std::abs(u.segment<3>(4).squaredNorm() - 1));
      min_cos = std::min(min_cos, u[4] * rs[0] + u[5] * rs[1] + u[6] * rs[2]);
    }
  }
  c.push_back(MakeCheck("thrust direction |d|^2 - 1", d_unit, "<=", v.max_unit_error, 0, "-"));
  c.push_back(MakeCheck("thrust fraction, min", min_gamma, ">=", 0, 1e-9, "-"));
  c.push_back(MakeCheck("thrust fraction, max", max_gamma, "<=", 1, 1e-9, "-"));
  if (hybrid) {
    c.push_back(MakeCheck("sail normal |n|^2 - 1", n_unit, "<=", v.max_unit_error, 0, "-"));
    c.push_back(MakeCheck("sail faces the Sun, min n.r_s", min_cos, ">=", 0, 1e-9, "-"));
  }
  const double tf_days = oc->tf(X) / omega / kSecondsPerDay;
  c.push_back(MakeCheck("tf", tf_days, "<=", o.MaxDays(), 1e-9, "days"));
  // The propellant: the file's, its decision vector's and the re-propagated one.
  const double g_nodes = 1e3 * o.m0_kg * k * xf[6], g_prop = 1e3 * o.m0_kg * k * q_end;
  c.push_back(MakeCheck("propellant, file vs nodes", sol.propellant_g, "=", g_nodes,
                        v.max_propellant_error_g, "g"));
  c.push_back(
      MakeCheck("propellant, re-propagated", g_prop, "=", g_nodes, v.max_propellant_error_g, "g"));
  if (!AllPass(c)) return finish(Status::kFailed, "failed: " + FailedCheckNames(c));
  return finish(Status::kOk, "every check passed");
}

}  // namespace sailtraj
