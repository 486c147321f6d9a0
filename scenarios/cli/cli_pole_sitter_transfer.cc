// sailtraj pole-sitter-transfer: the minimum-propellant SEP transfer from the North to the South
// constant-altitude pole-sitter (Heiligers 2012 thesis, Ch. 7;
// scenarios/polesitter/pole_sitter_transfer.h), written as a sailtraj.pole_sitter_transfer.v1
// file. A line of progress per mesh on stderr, a summary on stdout. Exit 0 converged and
// verified (file written), 1 not converged (no file), 2 bad input (no file).
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>

#include "sailtraj/lib/constants.h"
#include "sailtraj/scenarios/cli/cli_commands.h"
#include "sailtraj/scenarios/cli/cli_util.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_transfer.h"
#include "sailtraj/scenarios/polesitter/pole_sitter_transfer_io.h"

namespace sailtraj::cli {
namespace {

std::string Fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

std::string Scientific(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2e", v);
  return text;
}

struct TransferArgs {
  std::string window = "short", beta0 = "0", weight = "0", segments = "40", t_max = "0.240",
              isp = "3200", m_inj = "1000", keep_out = "", objective_tolerance = "1e-7",
              switch_fraction = "1e-4", out;
  bool quiet = false;
};

int Run(const TransferArgs& a) {
  PoleSitterTransferOptions o;
  // The field table's choices, ranges and messages (scenarios/formats/field_reader.h).
  FromString(FlagField(Field("pole_sitter_transfer.window"), a.window).get<std::string>(),
             &o.window);
  const double beta0 = FlagField(Field("beta0"), a.beta0).get<double>();
  if (beta0 != 0)
    throw InputError("beta0: value " + a.beta0 +
                     ": the hybrid transfers of Sec. 7.4.3 are not implemented yet; only 0 "
                     "(SEP) is solved");
  o.weight = FlagField(Field("pole_sitter_transfer.weight"), a.weight).get<double>();
  o.segments = FlagField(Field("segments"), a.segments).get<int>();
  o.t_max_n = FlagField(Field("pole_sitter_transfer.t_max_n"), a.t_max).get<double>();
  o.isp_s = FlagField(Field("isp_s"), a.isp).get<double>();
  o.m_inj_kg = FlagField(Field("m0_kg"), a.m_inj).get<double>();
  if (!a.keep_out.empty())
    o.min_earth_distance_au =
        FlagField(Field("pole_sitter_transfer.min_earth_distance_au"), a.keep_out).get<double>();
  // The long window's default refinement is coarser: finer, its warm starts leave the optimum
  // for a worse one (docs/pole-sitter-transfer.md, "Refinement").
  const bool coarse = o.window == PoleSitterTransferWindow::kLong;
  o.refine.objective_tolerance =
      FlagField(Field("dgeo.objective_tolerance"),
                a.objective_tolerance.empty() ? (coarse ? "1e-4" : "1e-7") : a.objective_tolerance)
          .get<double>();
  o.refine.min_switch_fraction =
      FlagField(Field("dgeo.switch_resolution"),
                a.switch_fraction.empty() ? (coarse ? "1e-2" : "1e-4") : a.switch_fraction)
          .get<double>();
  if (std::string why; !o.Validate(&why)) throw InputError(why);
  AtomicOutputFile out("--out", a.out);  // a bad folder fails before the solve
  const bool quiet = a.quiet;
  if (!quiet)
    std::cerr << "pole-sitter-transfer: " << ToString(o.window) << " window, w " << o.weight
              << ", T_max " << o.t_max_n << " N, Isp " << o.isp_s << " s, " << o.m_inj_kg
              << " kg injected at the winter solstice; a minimum-energy solve, then the "
                 "thrust-limited one refined until it re-propagates (30-120 s)\n";
  o.on_mesh = [quiet](const OdeMeshRecord& m) {
    if (quiet) return;
    std::cerr << "  mesh " << m.segments << " segments: " << (m.converged ? "converged" : "FAILED")
              << ", " << m.iterations << " iterations, J " << Fixed(m.objective, 9)
              << ", worst segment " << Scientific(m.max_error) << ", " << m.switch_segments
              << " switch segments to bisect, " << Fixed(m.seconds, 1) << " s" << std::endl;
  };
  o.refine.nlp.progress = [](const NlpIterate&) { return !InterruptRequested(); };
  InstallInterruptHandler();
  const PoleSitterTransferResult r = DesignPoleSitterTransfer(o);
  if (r.status == Status::kInvalidInput) throw InputError(r.message);
  const double pi = std::numbers::pi;
  std::cout << "North-to-south pole-sitter transfer (thesis Ch. 7), " << ToString(o.window)
            << " window, d " << o.d_au << " AU, m_inj " << o.m_inj_kg << " kg, T_max " << o.t_max_n
            << " N, Isp " << o.isp_s << " s, w " << o.weight << "\n  " << ToString(r.status) << ": "
            << r.message << "\n";
  if (r.segments > 0) {
    std::cout << "  propellant " << Fixed(r.propellant_kg, 3) << " kg (m(t0) "
              << Fixed(r.start_mass_kg, 3) << " kg, m(tf) " << Fixed(r.final_mass_kg, 3)
              << " kg)\n  t0 " << Fixed(r.t0 / pi, 5) << " pi (" << Fixed(r.t0_days, 2)
              << " d after the winter solstice), tf " << Fixed(r.tf / pi, 5) << " pi ("
              << Fixed(r.tf_days, 2) << " d), transfer " << Fixed(r.transfer_days, 2)
              << " d, observation per pole " << Fixed(r.observation_days, 2) << " d\n  "
              << r.segments << " segments, " << r.meshes.size() << " meshes, " << r.iterations
              << " IPOPT iterations, " << Fixed(r.wall_s, 1) << " s; KKT error "
              << Scientific(r.kkt_error) << "\n  verified " << (r.verified && r.ok() ? "yes" : "no")
              << " (worst segment " << Scientific(r.max_segment_error)
              << "; ends on the pole-sitters to "
              << Scientific(std::max(r.start_error, r.end_error)) << ")"
              << ", second-order certified " << (r.second_order_certified ? "yes" : "no")
              << "\n  closest to the Earth " << Fixed(r.min_earth_distance_au, 5)
              << " AU; peak thrust " << Fixed(r.max_thrust_n, 4) << " N; switches [days]:";
    for (size_t i = 0; i < r.switch_days.size(); ++i)
      std::cout << " " << Fixed(r.switch_days[i], 3);
    std::cout << "\n";
  }
  if (InterruptRequested()) return kExitInterrupted;
  if (!r.ok()) {  // never a point as a solution
    std::cout << "  no transfer found (nothing written): " << r.message << "\n";
    return kExitFailure;
  }
  out.stream() << PoleSitterTransferToJson(r).dump(1) << "\n";
  out.Commit();
  std::cout << "  wrote " << a.out << " (" << kPoleSitterTransferFormatV1 << ")\n";
  return kExitOk;
}

}  // namespace

void RegisterPoleSitterTransferCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<TransferArgs>();
  auto* c = app.add_subcommand(
      "pole-sitter-transfer",
      "Minimum-propellant SEP transfer from the North to the South constant-altitude "
      "pole-sitter (d = 0.01 AU; Heiligers 2012 thesis, Ch. 7): Sun-Earth CR3BP (mu 3.0404e-6, "
      "1 AU, 1 TU = 58.13 d, obliquity 23.5 deg), injected at the winter solstice, t0 and tf "
      "free in the windows of Eq. 7.7, the cubic Hermite guess of Sec. 7.3, a minimum-energy "
      "solve, then the thrust-limited solve with exact Hessians refined until every segment "
      "re-propagates to 1e-9 and the bang-off-bang switches sit in short segments. Exit 1 when "
      "that fails (no file).");
  c->add_option("--window", args->window,
                "short (pi <= t0 <= 3/2 pi, 3/2 pi <= tf <= 2 pi) or long (3/2 pi <= t0 <= 2 pi, "
                "3 pi <= tf <= 7/2 pi), Eq. 7.7 (default short)")
      ->type_name("short|long");
  c->add_option("--beta0", args->beta0,
                "sail lightness number at injection, in [0, 1] (default 0: SEP; the hybrid "
                "variant is not implemented yet)")
      ->type_name("B");
  c->add_option("--weight", args->weight,
                "w of Eq. 7.14: J = (m_inj - m_f) / m_inj + w (tf - t0) / 2 pi (default 0)")
      ->type_name("W");
  c->add_option("--segments", args->segments, "segments of the first mesh (default 40)")
      ->type_name("N");
  c->add_option("--t-max-n", args->t_max, "maximum SEP thrust [N] (default 0.240)")->type_name("N");
  c->add_option("--isp-s", args->isp, "SEP specific impulse [s] (default 3200; g0 9.80665)")
      ->type_name("S");
  c->add_option("--m0-kg", args->m_inj, "mass injected at the winter solstice [kg] (1000)")
      ->type_name("KG");
  c->add_option("--min-earth-distance-au", args->keep_out,
                "the transfer keeps this far from the Earth at the nodes [AU] (default "
                "0.001; 0: none, as the thesis; D152)")
      ->type_name("AU");
  c->add_option("--objective-tolerance", args->objective_tolerance,
                "relative change of J between two meshes that ends the refinement (1e-7 short, "
                "1e-4 long)")
      ->type_name("REL");
  c->add_option("--switch-resolution", args->switch_fraction,
                "segments holding a thrust switch are bisected down to this fraction of the "
                "transfer (default 1e-4 short, 1e-2 long)")
      ->type_name("FRACTION");
  c->add_option("--out", args->out, "the optimum: FILE.json")->type_name("FILE")->required();
  c->add_flag("--quiet", args->quiet, "no progress lines on stderr");
  c->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace sailtraj::cli
