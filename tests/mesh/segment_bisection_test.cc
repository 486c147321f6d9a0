// Re-propagation mismatches and bisection (mesh/segment_bisection.h, D130) on the provided
// verified transfer: its segments re-propagate to the verify tolerance; a node moved by 1e-6
// flags exactly the two segments beside it, and bisection splits those two at their midpoints
// and keeps every other node.
#include "sailtraj/mesh/segment_bisection.h"

#include <gtest/gtest.h>

#include <string>

#include "sailtraj/mesh/solution_io.h"

namespace sailtraj {
namespace {

const std::string kSol = std::string(SAILTRAJ_SOURCE_DIR) + "/tests/data/verify_heo_0125_w1.json";

TEST(SegmentBisection, AVerifiedTransferRePropagatesEverywhere) {
  const Solution s = ReadSolutionFile(kSol);
  const SegmentMismatch m = PhaseSegmentMismatch(s.model, s.phases);
  ASSERT_EQ(m.error.size(), s.phases.size());
  for (size_t p = 0; p < s.phases.size(); ++p)
    EXPECT_EQ(m.error[p].size() + 1, s.phases[p].t.size());
  // `sailtraj verify` passes this file at 1e-8 DU (VerifyOptions::propagation_tolerance).
  EXPECT_LT(m.max, 1e-8);
  EXPECT_EQ(m.CountAbove(1e-8), 0);
  const auto times = BisectedNodeTimes(s.phases, m, 1e-8);
  for (size_t p = 0; p < s.phases.size(); ++p) EXPECT_EQ(times[p], s.phases[p].t);
}

TEST(SegmentBisection, AMovedNodeFlagsItsTwoSegmentsAndOnlyThose) {
  Solution s = ReadSolutionFile(kSol);
  const int p = 1, node = 40;
  ASSERT_GT(static_cast<int>(s.phases[p].t.size()), node + 1);
  s.phases[p].x[node](0) += 1e-6;  // [DU]: 384 m
  const SegmentMismatch m = PhaseSegmentMismatch(s.model, s.phases);
  // Segment node-1 ends 1e-6 away from the moved node; segment node starts from it and its
  // propagation carries the offset (amplified by the state-transition matrix) to node+1.
  EXPECT_NEAR(m.error[p][node - 1], 1e-6, 1e-8);
  EXPECT_GT(m.error[p][node], 1e-7);
  EXPECT_EQ(m.CountAbove(1e-8), 2);
  EXPECT_EQ(m.worst_phase, p);
  const auto times = BisectedNodeTimes(s.phases, m, 1e-8);
  const std::vector<double>& t = s.phases[p].t;
  ASSERT_EQ(times[p].size(), t.size() + 2);
  EXPECT_EQ(times[p][node - 1], t[node - 1]);
  EXPECT_DOUBLE_EQ(times[p][node], 0.5 * (t[node - 1] + t[node]));
  EXPECT_EQ(times[p][node + 1], t[node]);
  EXPECT_DOUBLE_EQ(times[p][node + 2], 0.5 * (t[node] + t[node + 1]));
  EXPECT_EQ(times[p][node + 3], t[node + 1]);
  EXPECT_EQ(times[0], s.phases[0].t);
  // A negative tolerance bisects every segment.
  const auto all = BisectedNodeTimes(s.phases, m, -1.0);
  EXPECT_EQ(all[p].size(), 2 * t.size() - 1);
}

}  // namespace
}  // namespace sailtraj
