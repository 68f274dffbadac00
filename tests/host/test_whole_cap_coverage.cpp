// The whole cap's exhaustive coverage check with both arms (whole_cap_coverage.hpp) on the two-arm regression patch
// (gen/regression/table_patch_mirror.cpp), over the patch's cells and their mirror images and the table's own
// direction window. The two halves are computed independently (the right arm in the table's world; the left arm's
// reachability in its own FCL world with its own IK, its coverage through the mirrored landing's candidates), so the
// robot's symmetry is a property the result must show: every pair and its mirror image get the same class. The
// figures on the shipped two-arm table come from `pavise coverage --table home_opt` (docs/tables.md, "The whole cap").
#include <pavise/table.hpp>

#include "whole_cap_coverage.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <tuple>

namespace pavise {
namespace tables {
extern const Table patch_mirror;  // gen/regression/table_patch_mirror.cpp (host_tools/tables/patch_mirror.json)
}  // namespace tables
}  // namespace pavise

namespace {

using pavise_host::CapHalf;
using pavise_host::WholeCapClass;

TEST(WholeCapCoverage, BothHalvesOfThePatchAreMirrorImages) {
  pavise_host::WholeCapOptions o;
  o.threads = 2;
  o.box = {0.70, 0.90, -0.20, 0.20, 1.00, 1.20};  // the patch's cells (y < 0) and their mirror images
  o.table_window_only = true;
  const pavise_host::WholeCapResult r = pavise_host::measure_whole_cap(pavise::tables::patch_mirror, o);
  const pavise_host::WholeCapCounts& right = r.half[0];
  const pavise_host::WholeCapCounts& left = r.half[1];
  std::printf(
      "patch_mirror, right half: %zu pairs, %zu covered, %zu reachable not covered, %zu unreachable, %zu in "
      "collision\n",
      right.pairs, right.covered, right.reachable_not_covered, right.unreachable, right.in_collision);
  std::printf(
      "patch_mirror, left half:  %zu pairs, %zu covered, %zu reachable not covered, %zu unreachable, %zu in "
      "collision\n",
      left.pairs, left.covered, left.reachable_not_covered, left.unreachable, left.in_collision);
  ASSERT_GT(right.covered, 100u);  // not vacuous
  EXPECT_EQ(right.pairs, left.pairs);
  EXPECT_EQ(right.cells, left.cells);
  // Pair for pair: (ix, iy, iz, yaw, pitch) -> class; the mirror image of (iy, yaw) is (-1 - iy, -yaw).
  std::map<std::tuple<int, int, int, int, int>, const pavise_host::WholeCapPair*> by_key;
  for (const auto& p : r.pairs) by_key[{p.ix, p.iy, p.iz, p.yaw_deg, p.pitch_deg}] = &p;
  std::size_t compared = 0, differing = 0;
  for (const auto& p : r.pairs) {
    if (p.half != CapHalf::kRight) continue;
    const auto it = by_key.find({p.ix, -1 - p.iy, p.iz, -p.yaw_deg, p.pitch_deg});
    ASSERT_NE(it, by_key.end()) << "no mirror image of a right-half pair";
    const pavise_host::WholeCapPair& m = *it->second;
    EXPECT_EQ(m.half, CapHalf::kLeft);
    ++compared;
    differing += m.cls != p.cls;
    // Each half is covered by its own arm (the other arm's candidates lie outside its half's goal region here).
    EXPECT_EQ(p.covered_by_right, m.covered_by_left);
    EXPECT_EQ(p.covered_by_left, m.covered_by_right);
  }
  EXPECT_EQ(compared, right.pairs);
  EXPECT_EQ(differing, 0u);
  EXPECT_EQ(right.covered, left.covered);
  EXPECT_EQ(right.reachable_not_covered, left.reachable_not_covered);
  EXPECT_EQ(right.unreachable, left.unreachable);
  EXPECT_EQ(right.in_collision, left.in_collision);
}

TEST(WholeCapCoverage, RefusesAOneArmTable) {
  pavise::Table t = pavise::tables::patch_mirror;
  t.other_arm = pavise::OtherArm::kTucked;
  EXPECT_THROW(pavise_host::measure_whole_cap(t, pavise_host::WholeCapOptions{}), std::runtime_error);
}

}  // namespace
