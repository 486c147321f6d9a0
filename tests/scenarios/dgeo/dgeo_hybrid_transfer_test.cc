// Tests of the hybrid sail + SEP transfers of scenarios/dgeo/dgeo_transfer.h (thesis Sec. 4.5,
// Fig. 4.10: GEO to the 35 km displaced GEO in winter, the Sun line fixed), checked against
// what the optimiser does not know: the SEP dynamics where the sail is edge-on, the SEP optimum
// the continuation starts from, the independent re-propagation of the written file
// (scenarios/dgeo/dgeo_transfer_checks.h), and the whole transfer flown with the SEP switched off
// where the optimum needs no propellant.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/displaced_geo.h"
#include "sailtraj/mesh/ode_refinement.h"
#include "sailtraj/scenarios/dgeo/dgeo_io.h"
#include "sailtraj/scenarios/dgeo/dgeo_transfer.h"
#include "sailtraj/scenarios/dgeo/dgeo_transfer_checks.h"

namespace sailtraj {
namespace {

// Table 4.1's 35 km case (m0 2912 kg) with the tests' coarse refinement (objective settled to
// 1e-4, switches resolved to 1e-2 of tf); the default's figures are in docs/dgeo.md.
DgeoTransferOptions Hybrid35(double beta0, double step) {
  DgeoTransferOptions o;
  o.h_km = 35;
  o.m0_kg = 2912;
  o.beta0 = beta0;
  o.beta0_step = step;
  o.refine.objective_tolerance = 1e-4;
  o.refine.min_switch_fraction = 1e-2;
  return o;
}

TEST(DgeoHybridTransfer, EdgeOnSailLeavesTheSepDynamics) {
  // The hybrid transcription's dynamics with the sail edge-on (n.r_s = 0) are the SEP
  // transcription's, to rounding; and with the SEP off and the sail face-on they are two-body
  // motion plus beta0 (m0 / m) mu_sun / AU^2 along r_s.
  DgeoTransferOptions sep = Hybrid35(0, 0.01), hyb = Hybrid35(0.04, 0.01);
  const std::vector<double> mesh = {0.0, 0.5, 1.0};
  const OdeCollocationSpec a = DgeoTransferSpec(sep, mesh, 1.0);
  const OdeCollocationSpec b = DgeoTransferSpec(hyb, mesh, 1.0);
  ASSERT_EQ(a.num_controls, 4);
  ASSERT_EQ(b.num_controls, 7);
  const double psi = 23.5 * kDegToRad;
  using C = std::complex<double>;
  const C x[7] = {1.0001, 0.8, 2e-4, 1e-4, 0.9999, -3e-5, 0.2};
  double rs[3];
  SunSailDirectionSpherical<double>(0.8, 2e-4, psi, rs);
  const Eigen::Vector3d r(rs[0], rs[1], rs[2]);
  const Eigen::Vector3d edge = r.unitOrthogonal();
  const C u4[4] = {0.6, 0.0, 0.8, 0.7};
  const C u7[7] = {0.6, 0.0, 0.8, 0.7, edge[0], edge[1], edge[2]};
  C fa[7], fb[7];
  a.dynamics(C(0), x, u4, fa);
  b.dynamics(C(0), x, u7, fb);
  for (int k = 0; k < 7; ++k) EXPECT_NEAR(fb[k].real(), fa[k].real(), 1e-16) << k;
  const C off[4] = {1.0, 0.0, 0.0, 0.0};
  const C face[7] = {1.0, 0.0, 0.0, 0.0, rs[0], rs[1], rs[2]};
  a.dynamics(C(0), x, off, fa);
  b.dynamics(C(0), x, face, fb);
  const double k = PropellantPerThrustTime(hyb);
  const double omega = GeoAngularVelocity();
  const double unit = kThesisGeoRadiusKm * omega * omega;  // [km/s^2]
  const double g = 0.04 * kSunGravityAt1AuKmS2 / unit / (1 - k * 0.2);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(fb[3 + i].real() - fa[3 + i].real(), g * rs[i], 1e-15);
}

TEST(DgeoHybridTransfer, Fig410NoPropellantAtBeta004) {
  // Fig. 4.10: "beta0 >= 0.04 can even result in a propellant-free transfer" (GEO to 35 km,
  // winter). One continuation step from the SEP optimum to beta0 = 0.04 (objective settled to
  // 1e-3 of it: the sweep of docs/dgeo.md uses the same).
  DgeoTransferOptions o = Hybrid35(0.04, 0.04);
  o.refine.objective_tolerance = 1e-3;
  const DgeoTransferResult r = DesignDgeoTransfer(o);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.continuation.size(), 2u);
  std::printf("beta0 0.04: %.3g g, tf %.4f d, %d segments, %d it, %.1f s\n", r.propellant_g,
              r.tf_days, r.segments, r.iterations, r.wall_s);
  // The continuation starts from the SEP optimum: the pure-SEP design, to rounding (the same
  // problem solved the same way; Table 4.1's 260.5 g within 0.5 %).
  DgeoTransferOptions sep = o;
  sep.beta0 = 0;
  const DgeoTransferResult s = DesignDgeoTransfer(sep);
  ASSERT_TRUE(s.ok()) << s.message;
  EXPECT_NEAR(r.continuation[0].propellant_g, s.propellant_g, 1e-9 * s.propellant_g);
  EXPECT_NEAR(s.propellant_g, 260.5, 0.005 * 260.5);
  // No propellant, to IPOPT's tolerance (1e-10 on an objective of order 1: 1e-10 of the SEP
  // thrust-on time is 3e-8 g).
  EXPECT_LT(r.propellant_g, 1e-3);
  EXPECT_LT(r.max_thrust_n, 1e-6);
  EXPECT_TRUE(std::isnan(r.impulsive_bound_g));  // an SEP bound: the sail's push is free
  EXPECT_FALSE(std::isnan(s.impulsive_bound_g));
  EXPECT_TRUE(r.second_order_certified);
  // Verified from the file: written, read back and re-propagated (dynamics, path constraints,
  // ends, propellant).
  const DgeoTransferSolution file = ReadDgeoTransferJson(DgeoTransferJson(r));
  const DgeoTransferVerifyReport v = CheckDgeoTransfer(file);
  EXPECT_TRUE(v.ok()) << v.message;
  // The sail alone flies it: the SEP switched off at every node, the whole transfer propagated
  // from GEO lands on the displaced GEO (within 1 m and 1 mm/s; the collocated transfer's own
  // end error is 6e-7 m).
  const OdeCollocation oc(DgeoTransferSpec(r.options, r.node_fractions, 1.0));
  Eigen::VectorXd X = r.x;
  for (int i = 0; i < oc.NumNodes(); ++i) X[oc.ControlIndex(i) + 3] = 0.0;
  Eigen::VectorXd end;
  ASSERT_TRUE(PropagateTrajectory(oc, X, &end));
  Eigen::VectorXd target = end;
  const double phi_f = std::asin(35 / kThesisGeoRadiusKm);
  target[0] = 1, target[2] = phi_f, target[3] = 0, target[4] = std::cos(phi_f), target[5] = 0;
  const auto ce = SphericalToCartesian(end.data()), ct = SphericalToCartesian(target.data());
  const double omega = GeoAngularVelocity();
  EXPECT_LT((ce.head<3>() - ct.head<3>()).norm() * kThesisGeoRadiusKm * 1e3, 1.0);
  EXPECT_LT((ce.tail<3>() - ct.tail<3>()).norm() * kThesisGeoRadiusKm * 1e3 * omega, 1e-3);
  // The sail never faces away from the Sun (it feathers to 89.5 deg where its push would not
  // help) and its acceleration is at most beta0 mu_sun / AU^2 (the mass stays m0).
  for (size_t i = 0; i < r.sail_cone_deg.size(); ++i) {
    EXPECT_LE(r.sail_cone_deg[i], 90.0 + 1e-7);
    EXPECT_LE(r.sail_accel_mm_s2[i], 0.04 * kSunGravityAt1AuKmS2 * 1e6 * (1 + 1e-12));
  }
}

TEST(DgeoHybridTransfer, BadOptionsNameTheField) {
  DgeoTransferOptions o;
  o.beta0 = 1.5;
  DgeoTransferResult r = DesignDgeoTransfer(o);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("beta0: value 1.5 is outside [0, 1]"), std::string::npos) << r.message;
  o = DgeoTransferOptions();
  o.beta0 = 0.02;
  o.kind = DgeoTransferKind::kNorthToSouth;
  r = DesignDgeoTransfer(o);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("beta0: value 0.02 is not solved for north-to-south"), std::string::npos)
      << r.message;
  o = DgeoTransferOptions();
  o.beta0 = 0.02;
  o.sun_elevation_deg = 100;
  EXPECT_NE(DesignDgeoTransfer(o).message.find("sun_elevation_deg: value 100"), std::string::npos);
  o = DgeoTransferOptions();
  o.beta0_step = 0;
  EXPECT_NE(DesignDgeoTransfer(o).message.find("beta0_step: value 0"), std::string::npos);
  // The thesis's seasons (Sec. 4.5): winter for GEO to the north displaced GEO, spring or
  // autumn for the parking-orbit transfers.
  EXPECT_DOUBLE_EQ(DgeoTransferOptions().SunElevationDeg(), 23.5);
  o = DgeoTransferOptions();
  o.kind = DgeoTransferKind::kParkingToDgeo;
  EXPECT_DOUBLE_EQ(o.SunElevationDeg(), 0.0);
}

}  // namespace
}  // namespace sailtraj
