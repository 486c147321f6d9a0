#include "sailtraj/lib/frames.h"

namespace sailtraj {

CartesianKm SynodicToEci(double mu, double t, double phi20, const State6d& x) {
  CartesianKm out;
  SynodicToEci<double>(mu, t, phi20, x, &out.r_km, &out.v_kms);
  return out;
}

CartesianKm SynodicToEcliptic(double mu, double t, double phi20, const State6d& x) {
  CartesianKm out;
  SynodicToEcliptic<double>(mu, t, phi20, x, &out.r_km, &out.v_kms);
  return out;
}

State6d EclipticToSynodic(double mu, double t, double phi20, const CartesianKm& ecl) {
  const Mat3d Rt = RotationZ<double>(phi20 + t).transpose();
  const Vec3d r13 = Rt * ecl.r_km / kLengthUnitKm;
  const Vec3d v_inertial = Rt * ecl.v_kms / kVelocityUnitKmS;  // v + w x r13
  State6d x;
  x.head<3>() = r13;
  x(0) -= mu;
  x.tail<3>() = v_inertial - Vec3d(-r13(1), r13(0), 0.0);
  return x;
}

State6d EciToSynodic(double mu, double t, double phi20, const CartesianKm& eci) {
  const Mat3d Et = EclipticToEquatorialRotation<double>().transpose();
  return EclipticToSynodic(mu, t, phi20, CartesianKm{Et * eci.r_km, Et * eci.v_kms});
}

}  // namespace sailtraj
