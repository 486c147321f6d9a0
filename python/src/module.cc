// The sailtraj Python extension (_sailtraj); python/sailtraj/__init__.py re-exports it.
#include "bindings.h"
#include "sailtraj/lib/constants.h"

PYBIND11_MODULE(_sailtraj, m) {
  namespace py = pybind11;
  using namespace sailtraj;
  m.doc() =
      "sailtraj: solar-sail trajectory design in the Earth-Moon CR3BP (van den Oever & "
      "Heiligers 2018).\nUnits are the paper's dimensionless ones unless a name carries a unit: "
      "1 DU = 384,400 km, 1 TU = 377,500 s = 4.369 days.";
  py::module_ c = m.def_submodule("constants", "Model constants (paper Tables 1-2).");
  c.attr("mu") = kMuEarthMoon;
  c.attr("length_unit_km") = kLengthUnitKm;
  c.attr("time_unit_s") = kTimeUnitS;
  c.attr("time_unit_days") = kTimeUnitDays;
  c.attr("velocity_unit_km_s") = kVelocityUnitKmS;
  c.attr("omega_sun") = kOmegaSun;
  c.attr("synodic_period_tu") = kSynodicPeriodTu;
  c.attr("earth_radius_km") = kEarthRadiusKm;
  c.attr("moon_radius_km") = kMoonRadiusKm;
  c.attr("geo_radius_km") = kGeoRadiusKm;
  c.attr("mu_earth_cr3bp_km3_s2") = kMuEarthCr3bpKm3S2;
  c.attr("mu_earth_standard_km3_s2") = kMuEarthStandardKm3S2;
  c.attr("default_a0") = kDefaultA0;
  c.attr("min_earth_altitude_km") = kMinEarthAltitudeKm;
  c.attr("min_moon_altitude_km") = kMinMoonAltitudeKm;
  c.attr("max_sail_rate_deg_per_day") = kMaxSailRateDegPerDay;
  c.attr("heo_perigee_altitude_km") = kHeoPerigeeAltitudeKm;
  c.attr("heo_inclination_deg") = kHeoInclinationDeg;
  c.attr("heo_argp_deg") = kHeoArgPerigeeDeg;
  python::BindPhysics(m);
  python::BindOrbits(m);
  python::BindDesign(m);
  python::BindOptimize(m);
  python::BindStudy(m);
  python::BindPoleSitter(m);
  python::BindDgeo(m);
  python::BindPoleSitterTransfer(m);
}
