#include "sailtraj/scenarios/polesitter/pole_sitter_checks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace sailtraj {

PoleSitterVerifyReport CheckPoleSitter(const PoleSitterSolution& solution,
                                       const PoleSitterVerifyOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  PoleSitterVerifyReport rep;
  const PoleSitterVerification& v = rep.figures = VerifyPoleSitter(solution.result);
  const PoleSitterOptions& p = solution.problem;
  auto add = [&](std::string name, double value, std::string relation, double bound,
                 std::string unit) {
    rep.checks.push_back(
        MakeCheck(std::move(name), value, std::move(relation), bound, 0.0, std::move(unit)));
  };
  add("propagated", v.propagated ? 1 : 0, ">=", 1, "-");
  add("converged", solution.result.summary.converged ? 1 : 0, ">=", 1, "-");
  add("segment_position", v.max_segment_position, "<=", o.max_segment_position, "AU");
  add("segment_mass", v.max_segment_mass, "<=", o.max_segment_mass, "m0");
  add("unit_normal", v.max_unit_error, "<=", o.max_unit_error, "-");
  add("cone_min", v.min_cone_deg, ">=", -1e-9, "deg");
  add("cone_max", v.max_cone_deg, "<=", 90.0 + 1e-6, "deg");
  add("axis_error", v.max_axis_error, "<=", o.max_axis_error, "AU");
  if (p.d_max > 0) add("d_max", v.max_d, "<=", p.d_max + o.d_tolerance, "AU");
  add("d_min", v.min_d, ">=", p.d_min - o.d_tolerance, "AU");
  const double m_file = solution.result.x.back()(6);
  add("mass_with_norm", std::abs(v.norm_mass_final - m_file), "<=", o.mass_tolerance, "m0");
  add("final_mass_kg", v.norm_mass_final * p.m0_kg, "info", 0, "kg");
  add("open_loop_position", v.open_loop_position, "info", 0, "AU");
  const std::string failed = FailedCheckNames(rep.checks);
  rep.status = failed.empty() ? Status::kOk : Status::kFailed;
  rep.message = failed.empty() ? "" : "failed: " + failed;
  rep.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rep;
}

}  // namespace sailtraj
