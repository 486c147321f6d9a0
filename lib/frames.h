// Frame transformations SYN -> ECL -> ECI (paper Sec. 3.4, Eqs. 14-18), positions and
// velocities, and back. Earth-centred; output in [km], [km/s].
//
// SYN -> ECL: r_ecl = Rz(phi20 + t) r13 * DU, v_ecl = Rz(phi20 + t)(v + w x r13) * DU/TU with
// Rz the counter-clockwise rotation, so that the Moon (r13 = [1, 0, 0]) appears at ecliptic
// longitude phi20 + t. Eq. 15 prints w x r3; the Earth-relative velocity needs w x r13
// (docs/DECISIONS.md). ECL -> ECI: the standard rotation by the obliquity about x
// (the ecliptic pole maps to right ascension 270 deg, declination 90 - 23.44 deg).
#pragma once

#include <Eigen/Core>

#include "sailtraj/lib/sail_model.h"

namespace sailtraj {

struct CartesianKm {
  Vec3d r_km;
  Vec3d v_kms;
};

// Rz(angle): counter-clockwise rotation about z by angle [rad].
template <typename T>
Mat3<T> RotationZ(const T& angle) {
  const T c = internal::Cos(angle), s = internal::Sin(angle);
  Mat3<T> R;
  R << c, -s, T(0), s, c, T(0), T(0), T(0), T(1);
  return R;
}
// Rx(angle): counter-clockwise rotation about x by angle [rad].
template <typename T>
Mat3<T> RotationX(const T& angle) {
  const T c = internal::Cos(angle), s = internal::Sin(angle);
  Mat3<T> R;
  R << T(1), T(0), T(0), T(0), c, -s, T(0), s, c;
  return R;
}

// Synodic state [DU, DU/TU] at time t [TU] -> Earth-centred ecliptic [km, km/s].
// phi20 [rad] is the Moon's ecliptic longitude at t = 0 (Eq. 16).
template <typename T>
void SynodicToEcliptic(double mu, const T& t, double phi20, const State<T>& x, Vec3<T>* r_km,
                       Vec3<T>* v_kms) {
  Vec3<T> r13 = x.template head<3>();
  r13(0) += mu;
  const Vec3<T> w_cross_r(-r13(1), r13(0), T(0));
  const Mat3<T> R = RotationZ<T>(T(phi20) + t);
  *r_km = (R * r13) * kLengthUnitKm;
  *v_kms = (R * (x.template tail<3>() + w_cross_r)) * kVelocityUnitKmS;
}

// Earth-centred ecliptic -> Earth-centred equatorial inertial (Eqs. 17-18).
template <typename T>
Mat3<T> EclipticToEquatorialRotation() {
  return RotationX<T>(T(kObliquityDeg * kDegToRad));
}

// Synodic state -> ECI [km, km/s] (Eqs. 14-18).
template <typename T>
void SynodicToEci(double mu, const T& t, double phi20, const State<T>& x, Vec3<T>* r_km,
                  Vec3<T>* v_kms) {
  Vec3<T> r_ecl, v_ecl;
  SynodicToEcliptic(mu, t, phi20, x, &r_ecl, &v_ecl);
  const Mat3<T> E = EclipticToEquatorialRotation<T>();
  *r_km = E * r_ecl;
  *v_kms = E * v_ecl;
}

CartesianKm SynodicToEci(double mu, double t, double phi20, const State6d& x);
CartesianKm SynodicToEcliptic(double mu, double t, double phi20, const State6d& x);
// Inverses: ECI / ECL [km, km/s] -> synodic state [DU, DU/TU] at time t.
State6d EciToSynodic(double mu, double t, double phi20, const CartesianKm& eci);
State6d EclipticToSynodic(double mu, double t, double phi20, const CartesianKm& ecl);

}  // namespace sailtraj
