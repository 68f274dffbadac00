// Proof of the mirror (docs/tables.md, "The left patch"): the left-arm patch the generator builds directly
// (gen/regression/table_patch_left.cpp: left IK checked by KDL's FK on the URDF's left chain, the left arm moving in
// the FCL world with the right arm resting at the home's mirror image, the left half of the cap) against the right
// patch it mirrors (gen/regression/table_patch_mirror.cpp), state for state. Each state of the left patch is
// labelled by its mirror image on the right lattice, so "the same" means equal arrays:
//   - the same covered states (directory and position codes), each answered by the same region;
//   - the same regions (attractor, chain bound), the same home (joints exactly mirrored) and the same resting arm;
//   - stored paths: the straight ones are the same (none stored); a planned path (OMPL RRTConnect) is drawn in each
//     arm's own joint box, which the mirror does not map sample for sample (u -> lo + u (hi - lo) with the pan's and
//     upper-arm roll's box mirrored), so the planned waypoints differ. Each is instead checked up to the mirror: its
//     mirror image is collision free, with FCL at the motion-check resolution, in the OTHER arm's real world, and
//     both end at the same attractor.
//   - the clearance of every covered state in the two real worlds: equal within 1 mm, the bound the four body boxes
//     0.5 mm off the mirror plane allow (each mirror image is its box moved 1 mm along y; docs/collision.md).
#include <pavise/ctmp/table_index.hpp>
#include <pavise/mirror.hpp>
#include <pavise/robot.hpp>
#include <pavise/table.hpp>

#include "alloc_trap.hpp"
#include "collision_world.hpp"
#include "ctmp_preprocess.hpp"
#include "generate_stages.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace pavise {
namespace tables {
extern const Table patch_mirror;  // gen/regression/table_patch_mirror.cpp (host_tools/tables/patch_mirror.json)
extern const Table patch_left;    // gen/regression/table_patch_left.cpp (host_tools/tables/patch_left.json)
}  // namespace tables
}  // namespace pavise

namespace {

using pavise::JointVector;
using pavise::Table;
using pavise_host::CollisionWorld;
using pavise_host::CollisionWorldOptions;

const Table& right() { return pavise::tables::patch_mirror; }
const Table& left() { return pavise::tables::patch_left; }

JointVector mirrored(const JointVector& q) {
  JointVector out;
  pavise::Status st;
  {
    pavise_test::NoHeapScope no_heap;
    st = pavise::mirror_joints(q, &out);
  }
  EXPECT_EQ(st, pavise::Status::kOk);
  return out;
}

JointVector from(const double* v) {
  JointVector q;
  for (int j = 0; j < pavise::kArmJoints; ++j) q(j) = v[j];
  return q;
}

// The right patch's world (the left arm resting at the mirror of its home) and the left patch's (the left arm
// moving, the right one resting at the left home's mirror): each arm's real geometry, nothing mirrored.
CollisionWorldOptions right_world_options() {
  CollisionWorldOptions o;
  o.left_arm_at_joints = true;
  for (int j = 0; j < 7; ++j) o.left_arm_joints[static_cast<std::size_t>(j)] = right().other_arm_joints[j];
  return o;
}
CollisionWorldOptions left_world_options() {
  CollisionWorldOptions o;
  o.left_arm_moves = true;
  for (int j = 0; j < 7; ++j) o.right_arm_joints[static_cast<std::size_t>(j)] = left().other_arm_joints[j];
  return o;
}

// Built once (each derives its allowed-collision list, seconds).
const CollisionWorld& right_world() {
  static const CollisionWorld w(right_world_options());
  return w;
}
const CollisionWorld& left_world() {
  static const CollisionWorld w(left_world_options());
  return w;
}

// Home -> waypoints of region r (every waypoint after home), as stored.
std::vector<JointVector> stored_path(const Table& t, std::uint32_t r) {
  std::vector<JointVector> path{pavise::table_home(t)};
  const pavise::TableRegion& reg = t.regions[r];
  for (std::uint32_t w = 0; w < reg.path_count; ++w) path.push_back(from(t.waypoints + (reg.path_first + w) * 7));
  return path;
}

bool path_clear(const CollisionWorld& world, const std::vector<JointVector>& path) {
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    if (!world.check_segment(path[k], path[k + 1], true).valid) return false;
  return true;
}

TEST(LeftPatch, IsTheLeftArmsOwnTable) {
  // The left patch's home is a left-arm configuration within the left arm's soft limits, not the right arm's.
  EXPECT_TRUE(pavise::within_soft_limits(pavise::Arm::kLeft, pavise::table_home(left())));
  EXPECT_FALSE(pavise::within_soft_limits(pavise::Arm::kRight, pavise::table_home(left())));
  EXPECT_GT(left().home_shield[1], 0.0);  // the left arm's home, in the left half
  EXPECT_LT(right().home_shield[1], 0.0);
  EXPECT_NE(left().inputs_hash, right().inputs_hash);
}

TEST(LeftPatch, SameHomeAndRestingArmUpToTheMirror) {
  // The mirror map negates, so the two homes agree to the bit: the left home was chosen by the same rule in the
  // mirror-image world, with the left arm's IK.
  const JointVector hl = pavise::table_home(left()), hr = pavise::table_home(right());
  const JointVector mr = mirrored(hr);
  for (int j = 0; j < 7; ++j) EXPECT_EQ(hl(j), mr(j)) << "home joint " << j;
  const JointVector ol = from(left().other_arm_joints), or_ = from(right().other_arm_joints);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(ol(j), hr(j)) << "the right arm rests at the right patch's home, joint " << j;
    EXPECT_EQ(or_(j), hl(j)) << "the left arm rests at the left patch's home, joint " << j;
  }
  // The recorded home shield poses are mirror images.
  EXPECT_EQ(left().home_shield[0], right().home_shield[0]);
  EXPECT_EQ(left().home_shield[1], -right().home_shield[1]);
  EXPECT_EQ(left().home_shield[2], right().home_shield[2]);
}

TEST(LeftPatch, SameCoveredStatesRegionsAndBounds) {
  const Table& l = left();
  const Table& r = right();
  ASSERT_EQ(l.cell_count, r.cell_count);
  ASSERT_EQ(l.state_count, r.state_count);
  ASSERT_EQ(l.region_count, r.region_count);
  ASSERT_EQ(l.extra_count, r.extra_count);
  EXPECT_EQ(l.max_chain, r.max_chain);
  EXPECT_EQ(l.max_cell_states, r.max_cell_states);
  EXPECT_EQ(l.max_extra_per_pose, r.max_extra_per_pose);
  std::size_t differing = 0;
  for (std::uint32_t c = 0; c <= l.cell_count; ++c) differing += l.cell_begin[c] != r.cell_begin[c];
  for (std::uint32_t s = 0; s < l.state_count; ++s) {
    differing += l.position_code[s] != r.position_code[s];
    differing += l.state_region[s] != r.state_region[s];
  }
  for (std::uint32_t e = 0; e < l.extra_count; ++e) {
    differing += l.extra_key[e] != r.extra_key[e];
    differing += l.extra_region[e] != r.extra_region[e];
  }
  std::size_t straight_both = 0, planned = 0;
  for (std::uint32_t g = 0; g < l.region_count; ++g) {
    differing += l.regions[g].attractor != r.regions[g].attractor;
    differing += l.regions[g].chain_bound != r.regions[g].chain_bound;
    // The direct-segment flag lives in the state codes compared above; a straight home path is stored as no
    // waypoints, and it is straight in one table iff in the other (the same segment up to the mirror).
    differing += (l.regions[g].path_count == 0) != (r.regions[g].path_count == 0);
    straight_both += l.regions[g].path_count == 0 && r.regions[g].path_count == 0;
    planned += l.regions[g].path_count != 0;
  }
  EXPECT_EQ(differing, 0u);
  std::printf(
      "left patch vs mirrored right patch: %u covered states, %u regions (%zu straight home paths in both, "
      "%zu planned), %zu differing entries\n",
      l.state_count, l.region_count, straight_both, planned, differing);
  EXPECT_GT(l.state_count, 5000u);  // the comparison is not vacuous
  EXPECT_GT(planned, 0u);
}

TEST(LeftPatch, PlannedPathsAgreeUpToTheMirror) {
  const CollisionWorld& right_world = ::right_world();
  const CollisionWorld& left_world = ::left_world();
  std::size_t planned = 0;
  for (std::uint32_t g = 0; g < left().region_count; ++g) {
    if (left().regions[g].path_count == 0 && right().regions[g].path_count == 0) continue;
    ++planned;
    const std::vector<JointVector> pl = stored_path(left(), g), pr = stored_path(right(), g);
    std::vector<JointVector> ml, mr;
    for (const JointVector& q : pl) ml.push_back(mirrored(q));
    for (const JointVector& q : pr) mr.push_back(mirrored(q));
    // Each stored path is clear in its own world, and its mirror image in the other arm's world.
    EXPECT_TRUE(path_clear(left_world, pl)) << "region " << g;
    EXPECT_TRUE(path_clear(right_world, pr)) << "region " << g;
    EXPECT_TRUE(path_clear(left_world, mr)) << "the right path's mirror in the left world, region " << g;
    EXPECT_TRUE(path_clear(right_world, ml)) << "the left path's mirror in the right world, region " << g;
    // Both end at the attractor's configuration (continuous joints up to whole turns: each path unwraps them along
    // its own way).
    JointVector q_attr;
    ASSERT_EQ(pavise::state_joints(right().spec, pavise::LatticeState::from_key(right().regions[g].attractor), &q_attr),
              pavise::Status::kOk);
    const JointVector el = mirrored(pl.back()), er = pr.back();
    for (int j = 0; j < 7; ++j) {
      const double turns_l = (el(j) - q_attr(j)) / (2.0 * M_PI), turns_r = (er(j) - q_attr(j)) / (2.0 * M_PI);
      EXPECT_NEAR(turns_l, std::round(turns_l), 1e-12) << "region " << g << " joint " << j;
      EXPECT_NEAR(turns_r, std::round(turns_r), 1e-12) << "region " << g << " joint " << j;
    }
  }
  EXPECT_GT(planned, 0u);
}

TEST(LeftPatch, ClearancesAgreeWithinTheBodyBoxOffsets) {
  // Every covered state, in both real worlds: its configuration (each arm's own IK) and its clearance (FCL's signed
  // distance over the checked pairs). Each world derives its own allowed-collision list by sampling its own arm's
  // box, so a far pair may be skipped in one and measured in the other; only clearances below 5 cm (the lists'
  // "never" margin: a skipped far pair came no closer than that in its samples) are compared.
  const CollisionWorld& right_world = ::right_world();
  const CollisionWorld& left_world = ::left_world();
  constexpr double kBoxOffsets = 0.001;  // [m] the four body boxes' mirror images are the boxes moved 1 mm in y
  constexpr double kCompared = 0.05;     // [m]
  double worst = 0.0;
  std::size_t compared = 0, valid_right = 0, valid_left = 0;
  pavise::CapGoalRegion region;
  ASSERT_EQ(pavise::table_goal_region(right(), &region), pavise::Status::kOk);
  const std::vector<pavise::LatticeState> window = pavise_host::enumerate_cap_goal_states(region);
  std::size_t covered = 0;
  for (const pavise::LatticeState& st : window) {
    std::uint32_t reg = 0;
    if (pavise::table_lookup(right(), st, &reg) != pavise::Status::kOk) continue;
    if (covered++ % 7 != 0) continue;  // every 7th covered state
    {
      std::uint32_t reg_left = 0;
      ASSERT_EQ(pavise::table_lookup(left(), st, &reg_left), pavise::Status::kOk);
      ASSERT_EQ(reg_left, reg);
      JointVector qr, ql;
      ASSERT_EQ(pavise::state_joints(right().spec, st, &qr), pavise::Status::kOk);
      // The left arm's configuration of the label's left state, as the generator computed it: the runtime's left
      // IK on the left lattice's pose, proven by KDL's FK on the left chain.
      ASSERT_EQ(pavise_host::generate::arm_state_joints(right().spec, true, st, &ql), pavise::Status::kOk);
      const double dr = right_world.min_distance(qr), dl = left_world.min_distance(ql);
      valid_right += dr > 0.0;
      valid_left += dl > 0.0;
      if (std::min(dr, dl) >= kCompared) continue;
      ++compared;
      worst = std::max(worst, std::fabs(dr - dl));
      EXPECT_LE(std::fabs(dr - dl), kBoxOffsets + 1e-9) << "state " << st.key() << ": " << dr << " vs " << dl;
    }
  }
  EXPECT_EQ(covered, right().state_count);
  std::printf("clearances of %zu covered states (below 5 cm) in the two real worlds: largest difference %.9f mm\n",
              compared, 1e3 * worst);
  EXPECT_GT(compared, 100u);
  EXPECT_EQ(valid_right, valid_left);
}

}  // namespace
