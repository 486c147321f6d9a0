// sailtraj family: continuation of the L2 vertical Lyapunov family. Without --a0-max the
// natural (a0 = 0) family labelled by the tip height z0 (free period); with --a0-max the
// paper's sail-displaced family (Sec. 3.1, Fig. 4): the SSO's natural start continued in a0
// at a fixed period with the pitched Sun-tracking law. One CSV row per member.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>

#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/orbits/orbit_continuation.h"
#include "sailtraj/scenarios/orbits/orbit_family.h"
#include "sailtraj/scenarios/orbits/orbit_io.h"
#include "sailtraj/scenarios/orbits/sso.h"

namespace sailtraj::cli {
namespace {

struct FamilyArgs {
  std::string kind = "vertical-lyapunov";
  std::string point = "L2";
  std::string a0_max;
  std::string steps;
  std::string z0_min = "0.02";
  std::string z0_max = "0.7";
  std::string alpha_deg = "-35.26";
  std::string theta_s0 = kDefaultSunPhase;
  std::string max_step;
  std::string min_step;
  std::string out;
  std::string member, orbit_out;  // --member K --orbit-out FILE
};

int RunFamily(const FamilyArgs& args) {
  // The field table's choices and messages (scenarios/formats/field_reader.h), as Python's
  // (--point also in lower case, as it always was).
  FlagField(Field("family.kind"), args.kind);
  FamilyOptions o;
  o.point = FlagFieldAnyCase(Field("family.point"), args.point).get<std::string>() == "L1"
                ? CollinearPoint::kL1
                : CollinearPoint::kL2;
  const bool sail = !args.a0_max.empty();
  // The field table's ranges and messages (scenarios/formats/field_reader.h), as Python's.
  if (!args.steps.empty()) o.steps = FlagField(Field("family.steps"), args.steps).get<int>();
  if (sail) {
    if (o.point != CollinearPoint::kL2)
      throw InputError("--a0-max: the sail family is available at L2 only (--point " + args.point +
                       ")");
    o.a0_max = FlagField(Field("family.a0_max"), args.a0_max).get<double>();
    o.alpha_deg = FlagField(Field("family.alpha_deg"), args.alpha_deg).get<double>();
    o.theta_s0 = ParseSymmetricSunPhase("--theta-s0", args.theta_s0);
  } else {
    o.z0_min = FlagField(Field("family.z0_min"), args.z0_min).get<double>();
    o.z0_max = FlagField(Field("family.z0_max"), args.z0_max).get<double>();
    if (!(o.z0_max > o.z0_min))
      throw InputError("--z0-max: '" + args.z0_max + "' must exceed --z0-min " + args.z0_min);
  }
  if (!args.max_step.empty()) {
    o.max_step = FlagField(Field("family.max_step"), args.max_step).get<double>();
  }
  if (!args.min_step.empty()) {
    o.min_step = FlagField(Field("family.min_step"), args.min_step).get<double>();
  }
  // --member K --orbit-out FILE: member K (0 = the first CSV row) also as an orbit file.
  int member = -1;
  if (args.member.empty() != args.orbit_out.empty())
    throw InputError("--member, --orbit-out: give both or neither (--member '" + args.member +
                     "', --orbit-out '" + args.orbit_out + "')");
  if (!args.member.empty()) {
    member = FlagField(Field("family.member"), args.member).get<int>();
    const int members = (o.steps > 0 ? o.steps : (sail ? 10 : 20)) + 1;
    if (member >= members)
      throw InputError("--member: '" + args.member + "' must be below the number of members " +
                       std::to_string(members) + " (--steps + 1; 0 = the first row)");
  }
  AtomicOutputFile out("--out", args.out);
  std::unique_ptr<AtomicOutputFile> orbit_out;
  if (member >= 0) orbit_out = std::make_unique<AtomicOutputFile>("--orbit-out", args.orbit_out);
  std::optional<FamilyMember> chosen;
  int written = 0;

  const auto t_start = std::chrono::steady_clock::now();
  const std::string name =
      ToString(sail ? ContinuationParameter::kA0 : ContinuationParameter::kTipHeight);
  const int steps = o.steps > 0 ? o.steps : (sail ? 10 : 20);
  std::cout << "sailtraj family: " << (sail ? "sail-displaced" : "natural") << " " << args.point
            << " vertical Lyapunov family, " << name << " from " << (sail ? 0.0 : o.z0_min)
            << " to " << (sail ? o.a0_max : o.z0_max) << " in " << steps << " intervals\n";
  std::ostream& csv = out.stream();
  csv << "param_" << name
      << ",a0,cone_deg,theta_s0,period,x0,y0,z0,vx0,vy0,vz0,nu1,nu2,nu3,iterations\n";
  FamilyResult r;
  try {
    r = ContinueFamily(o, [&](const FamilyMember& m) {
      if (written++ == member) chosen = m;
      const PeriodicOrbit& orbit = m.orbit;
      const State6d& x = orbit.tip();
      csv << m.parameter << "," << orbit.problem.model.a0 << "," << orbit.problem.cone * kRadToDeg
          << "," << orbit.problem.model.theta_s0 << "," << orbit.problem.period;
      for (int j = 0; j < 6; ++j) csv << "," << x(j);
      for (double nu : m.analysis.stability_indices) csv << "," << nu;
      csv << "," << m.iterations << "\n";
      std::cout << "  " << name << " = " << std::setw(8) << m.parameter << "  period "
                << std::setprecision(10) << orbit.problem.period << std::setprecision(6)
                << "  tip x " << x(0) << " z " << x(2) << " vy " << x(4) << "  nu1 "
                << m.analysis.stability_indices[0] << "\n";
    });
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--max-step/--min-step: ") + e.what());
  }
  if (!r.ok()) {
    std::cerr << "sailtraj family: failed at " << r.message << "\n";
    return kExitFailure;
  }
  if (orbit_out) {  // before the CSV: a failure here leaves neither file
    if (!chosen) {
      std::cerr << "sailtraj family: member " << member << " was not produced (" << written
                << " members)\n";
      return kExitFailure;
    }
    const OrbitTable table = FamilyMemberTable(*chosen);
    orbit_out->stream() << OrbitToJson(table);
    orbit_out->Commit();
    std::cout << "wrote member " << member << " (" << name << " = " << chosen->parameter
              << ", period " << std::setprecision(17) << table.period << std::setprecision(6)
              << " TU, " << table.t.size() << " states) to " << args.orbit_out << "\n";
  }
  out.Commit();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::cout << "wrote " << args.out << " (" << r.members.size() << " members; " << r.accepted_steps
            << " accepted / " << r.rejected_steps << " rejected continuation steps, "
            << r.total_iterations << " Gauss-Newton iterations) in " << seconds << " s\n";
  return kExitOk;
}

}  // namespace

void RegisterFamilyCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<FamilyArgs>();
  auto* sub = app.add_subcommand(
      "family",
      "Continue the vertical Lyapunov family: natural (a0 = 0) members labelled by the tip "
      "height z0, or with --a0-max the sail-displaced family of the SSO (period two synodic "
      "periods, pitched Sun-tracking law) as a function of a0. Writes one CSV row per member: "
      "parameter, a0, cone_deg [deg], theta_s0 [rad], period [TU], tip state [DU, DU/TU], "
      "stability indices, iterations.");
  sub->add_option("--kind", args->kind, "orbit family (vertical-lyapunov)")
      ->type_name("vertical-lyapunov");
  sub->add_option("--point", args->point, "libration point: L2 (default) or L1")
      ->type_name("L1|L2");
  sub->add_option("--a0-max", args->a0_max,
                  "continue the SSO family in a0 from 0 to this [DU/TU^2]")
      ->type_name("DU/TU^2");
  sub->add_option("--steps", args->steps,
                  "intervals between written members (default 20 natural, 10 sail)")
      ->type_name("N");
  sub->add_option("--z0-min", args->z0_min, "natural family: first tip height [DU] (0.02)")
      ->type_name("DU");
  sub->add_option("--z0-max", args->z0_max, "natural family: last tip height [DU] (0.7)")
      ->type_name("DU");
  sub->add_option("--alpha-deg", args->alpha_deg, "sail family: pitch angle [deg] (-35.26)")
      ->type_name("DEG");
  sub->add_option("--theta-s0", args->theta_s0,
                  "sail family: Sun angle at the tip (t = 0) [rad], pi (default) or 0, as a "
                  "number or the text 'pi'")
      ->type_name("RAD|pi");
  sub->add_option("--max-step", args->max_step,
                  "largest continuation step, in the continued parameter: a0 [DU/TU^2] "
                  "with --a0-max, else z0 [DU]")
      ->type_name("STEP");
  sub->add_option("--min-step", args->min_step,
                  "smallest continuation step before giving up (exit 1) [DU/TU^2 or DU, as "
                  "--max-step]")
      ->type_name("STEP");
  sub->add_option("--member", args->member,
                  "with --orbit-out: the member to write, 0 = the first CSV row, up to --steps")
      ->type_name("K");
  sub->add_option("--orbit-out", args->orbit_out,
                  "write member --member as an orbit file (sailtraj.orbit.v1, 400 intervals over "
                  "one period, first state the tip of the CSV row), e.g. for --from-orbit or "
                  "--sso")
      ->type_name("FILE");
  sub->add_option("--out", args->out, "output CSV file")->required()->type_name("FILE");
  sub->callback([args, exit_code] { *exit_code = RunFamily(*args); });
}

}  // namespace sailtraj::cli
