// sailtraj propagate: integrates one state of the sail CR3BP (paper Eqs. 2-13) under a
// steering law with DOP853 (lib/propagator.h), forward or backward, with stop events, and
// writes every accepted step to a CSV file.
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "sailtraj/lib/constants.h"
#include "sailtraj/lib/propagator.h"
#include "sailtraj/lib/steering_law.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_orbit_start.h"
#include "sailtraj/scenarios/cli/cli_util.h"

namespace sailtraj::cli {
namespace {

struct PropagateArgs {
  std::string state, t0, tf, a0 = "0", theta_s0 = kDefaultSunPhase, steering = "off";
  std::string stop_earth_altitude, stop_moon_altitude, max_earth_distance;
  std::string rtol = "1e-12", max_steps = "1000000", out;
  // --from-orbit FILE --phase F instead of --state; which model flags were given (an orbit
  // start takes the others from the orbit file).
  std::string from_orbit, phase;
  bool t0_given = false, a0_given = false, theta_s0_given = false, steering_given = false;
};

// An optional number flag checked against its field of the table; empty = not given.
std::optional<double> OptionalNumber(const char* field, const std::string& text) {
  if (text.empty()) return std::nullopt;
  return FlagField(Field(field), text).get<double>();
}

int RunPropagate(const PropagateArgs& a) {
  // --- Validate everything before any work, and open the output first. ---------------
  const std::optional<OrbitStart> start = ReadOrbitStart(a.state, a.from_orbit, a.phase);
  const std::vector<double> s = start ? std::vector<double>(start->x.data(), start->x.data() + 6)
                                      : ParseNumberList("--state", a.state, 6);
  if (!start && !a.t0_given) throw InputError("--t0: required with --state");
  // The field table's ranges and messages (scenarios/formats/field_reader.h), as Python's.
  const double t0 = start && !a.t0_given ? start->t : FlagField(Field("t0"), a.t0).get<double>();
  const double tf = FlagField(Field("tf"), a.tf).get<double>();
  if (tf == t0) throw InputError("--tf: value '" + a.tf + "' equals --t0 (nothing to propagate)");
  SailModel model;
  model.a0 = FlagField(Field("a0"), a.a0).get<double>();
  model.theta_s0 = ParseSunPhase("--theta-s0", a.theta_s0);
  std::unique_ptr<SteeringLaw> steering;
  try {
    steering = ParseSteeringLaw(a.steering);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--steering: ") + e.what());
  }
  if (start) {  // the orbit's model and steering unless a flag says otherwise
    model.mu = start->orbit.model.mu;
    model.omega_s = start->orbit.model.omega_s;
    if (!a.a0_given) model.a0 = start->orbit.model.a0;
    if (!a.theta_s0_given) model.theta_s0 = start->orbit.model.theta_s0;
    if (!a.steering_given)
      steering = std::make_unique<ConeClockSteering>(start->orbit.cone, start->orbit.clock);
  }
  PropagatorOptions options;
  options.rtol = FlagField(Field("propagate.rtol"), a.rtol).get<double>();
  options.atol = options.rtol;
  options.max_steps = FlagField(Field("propagate.max_steps"), a.max_steps).get<int>();
  std::vector<StopEvent> events;
  std::vector<std::string> event_names;
  if (auto v = OptionalNumber("propagate.stop_earth_altitude_km", a.stop_earth_altitude)) {
    events.push_back({StopEventKind::kEarthAltitudeBelow, *v});
    event_names.push_back("Earth altitude below " + a.stop_earth_altitude + " km");
  }
  if (auto v = OptionalNumber("propagate.stop_moon_altitude_km", a.stop_moon_altitude)) {
    events.push_back({StopEventKind::kMoonAltitudeBelow, *v});
    event_names.push_back("Moon altitude below " + a.stop_moon_altitude + " km");
  }
  if (auto v = OptionalNumber("propagate.max_earth_distance", a.max_earth_distance)) {
    events.push_back({StopEventKind::kEarthDistanceAbove, *v});
    event_names.push_back("Earth distance above " + a.max_earth_distance + " DU");
  }
  AtomicOutputFile out("--out", a.out);

  State6d x0;
  for (int i = 0; i < 6; ++i) x0(i) = s[i];
  const SailTrajectory tr = PropagateSail(model, *steering, t0, x0, tf, events, options);

  // --- Write the trajectory (also after a numerical failure: it is valid up to there). -
  std::ostream& csv = out.stream();
  csv << "t,x,y,z,vx,vy,vz,nx,ny,nz\n";
  for (size_t k = 0; k < tr.t.size(); ++k) {
    csv << tr.t[k];
    for (int i = 0; i < 6; ++i) csv << ',' << tr.x[k](i);
    for (int i = 0; i < 3; ++i) csv << ',' << tr.n_syn[k](i);
    csv << '\n';
  }
  out.Commit();

  const double t_end = tr.t.back();
  std::cout.precision(12);
  std::cout << "status: " << ToString(tr.status) << "\n";
  if (tr.status == PropagationStatus::kEvent)
    std::cout << "stopped by: " << event_names[tr.event_index] << "\n";
  std::cout << "final time: " << t_end << " TU (" << TuToDays(t_end) << " days)\n"
            << "steps: " << tr.accepted_steps << " accepted, " << tr.rejected_steps << " rejected\n"
            << "rows written: " << tr.t.size() << " to " << a.out << "\n";
  if (tr.status == PropagationStatus::kReachedFinalTime || tr.status == PropagationStatus::kEvent)
    return kExitOk;
  std::cerr << "sailtraj propagate: the integration failed (" << ToString(tr.status)
            << ") at t = " << t_end << " TU; " << a.out
            << " holds the trajectory up to that point\n";
  return kExitFailure;
}

}  // namespace

void RegisterPropagateCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<PropagateArgs>();
  auto* sub = app.add_subcommand(
      "propagate",
      "Propagate one state of the sail Earth-Moon CR3BP with DOP853 (adaptive 8th order), "
      "forward or backward (TF < T0), until TF or a stop event. Writes a CSV with header "
      "t,x,y,z,vx,vy,vz,nx,ny,nz: one row per accepted step, full precision, the last row at "
      "TF or at the event; n is the unit sail normal in the synodic frame (zeros when the "
      "sail is off). Synodic frame, dimensionless units: 1 DU = 384,400 km, "
      "1 TU = 377,500 s = 4.369 days. Exit 0 on success, 1 if the integration failed "
      "(max steps, non-finite state, step too small: the CSV is still written up to the "
      "failure), 2 on bad input (no file written).");
  sub->add_option("--state", args->state,
                  "initial synodic state x,y,z,vx,vy,vz [DU, DU/TU], six comma-separated "
                  "numbers (barycentric; Earth at x = -mu, Moon at 1 - mu); or --from-orbit")
      ->type_name("X,Y,Z,VX,VY,VZ");
  sub->add_option("--t0", args->t0,
                  "initial time T0 [TU]; required with --state, default PHASE * period with "
                  "--from-orbit")
      ->type_name("TU");
  sub->add_option("--tf", args->tf, "final time TF [TU]; TF < T0 propagates backward")
      ->required()
      ->type_name("TU");
  sub->add_option("--a0", args->a0,
                  "characteristic sail acceleration [DU/TU^2] (0.1 = 0.2698 mm/s^2); "
                  "default 0")
      ->capture_default_str()
      ->type_name("DU/TU^2");
  sub->add_option("--theta-s0", args->theta_s0,
                  "Sun angle at t = 0 [rad], a number or 'pi': Sun direction "
                  "[cos(0.9252 t + theta_s0), -sin(0.9252 t + theta_s0), 0]; default pi, the "
                  "SSO's (a state of an 'sso' orbit file then follows the orbit)")
      ->capture_default_str()
      ->type_name("RAD|pi");
  sub->add_option("--steering", args->steering,
                  "steering law: off (sail not deployed), losl (locally optimal: maximises "
                  "the rate of inertial energy), or cone-clock:ALPHA_DEG,DELTA_DEG (fixed cone "
                  "ALPHA in [-90, 90] deg and clock DELTA [deg] in the Sun-sail frame); "
                  "default off")
      ->capture_default_str()
      ->type_name("off|losl|cone-clock:A,D");
  sub->add_option("--stop-earth-altitude", args->stop_earth_altitude,
                  "stop when the altitude above the Earth (radius 6378.137 km) crosses this "
                  "value [km]")
      ->type_name("KM");
  sub->add_option("--stop-moon-altitude", args->stop_moon_altitude,
                  "stop when the altitude above the Moon (radius 1738 km) crosses this "
                  "value [km]")
      ->type_name("KM");
  sub->add_option("--max-earth-distance", args->max_earth_distance,
                  "stop when the distance from the Earth's centre crosses this value [DU]")
      ->type_name("DU");
  sub->add_option("--rtol", args->rtol,
                  "relative integration tolerance, in (0, 1); the absolute tolerance equals it; "
                  "default 1e-12")
      ->capture_default_str()
      ->type_name("TOL");
  sub->add_option("--max-steps", args->max_steps,
                  "give up (exit 1) after this many accepted + rejected steps; default "
                  "1000000 (a 365-day arc normally needs a few thousand)")
      ->capture_default_str()
      ->type_name("N");
  sub->add_option("--out", args->out, "output CSV file")->required()->type_name("FILE");
  sub->add_option("--from-orbit", args->from_orbit,
                  "start on a periodic orbit file (sailtraj.orbit.v1) instead of --state: its "
                  "state at --phase; --t0 then defaults to PHASE * period (the orbit's clock; "
                  "another --t0 keeps the state but not the orbit's Sun geometry) and --a0, "
                  "--theta-s0 and --steering to the orbit's model and cone-clock law (a flag "
                  "given overrides; mu and the Sun rate are the orbit's)")
      ->type_name("FILE");
  sub->add_option("--phase", args->phase,
                  "with --from-orbit: the start as a fraction of the orbit period, in [0, 1); "
                  "default 0 (the orbit file's first state)")
      ->type_name("FRACTION");
  sub->callback([args, exit_code, sub] {
    args->t0_given = sub->count("--t0") > 0;
    args->a0_given = sub->count("--a0") > 0;
    args->theta_s0_given = sub->count("--theta-s0") > 0;
    args->steering_given = sub->count("--steering") > 0;
    *exit_code = RunPropagate(*args);
  });
}

}  // namespace sailtraj::cli
