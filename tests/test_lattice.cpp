// The workspace lattice: key encoding, primitives and wrap, snapping, heuristic, the goal region, next() and the
// greedy walk. Runtime only (runs under qemu-aarch64 too); every runtime call sits in a NoHeapScope.
#include <pavise/ctmp/greedy_search.hpp>
#include <pavise/ctmp/lattice.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

namespace {

using pavise::LatticeState;
using pavise::Status;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

const pavise::LatticeSpec& spec() {
  static const pavise::LatticeSpec s = pavise::paper_lattice_spec();
  return s;
}

LatticeState random_state(std::mt19937_64& rng, const pavise::LatticeSpec& sp) {
  LatticeState s;
  for (int k = 0; k < pavise::kLatticeDims; ++k) {
    std::uniform_int_distribution<int> d(sp.axis[k].min_index, sp.axis[k].min_index + sp.axis[k].count - 1);
    s.i[k] = static_cast<std::int16_t>(d(rng));
  }
  return s;
}

TEST(LatticeSpec, PaperDefaults) {
  const auto& a = spec().axis;
  EXPECT_EQ(pavise::validate_spec(spec()), Status::kOk);
  EXPECT_DOUBLE_EQ(a[pavise::kAxisX].res, 0.02);
  EXPECT_EQ(a[pavise::kAxisRoll].count, 36);
  EXPECT_EQ(a[pavise::kAxisYaw].count, 36);
  EXPECT_EQ(a[pavise::kAxisPitch].count, 19);
  // Free angle: round(4.4 rad / 2.5 deg) = round(100.84) = 101 steps, 102 values, ends exactly on the limits.
  EXPECT_EQ(a[pavise::kAxisFree].count, 102);
  EXPECT_NEAR(a[pavise::kAxisFree].res, 4.4 / 101.0, 1e-15);
  EXPECT_EQ(pavise::axis_value(a[pavise::kAxisFree], 0), -3.75);
  EXPECT_EQ(pavise::axis_value(a[pavise::kAxisFree], 101), 0.65);
  EXPECT_EQ(pavise::axis_value(a[pavise::kAxisPitch], 0), -kPi / 2);
  EXPECT_EQ(pavise::axis_value(a[pavise::kAxisPitch], 18), kPi / 2);
  EXPECT_NEAR(pavise::axis_value(a[pavise::kAxisPitch], 9), 0.0, 1e-15);
  // Position: cell index floor(x / res), value (i + 0.5) res.
  EXPECT_NEAR(pavise::axis_value(a[pavise::kAxisY], -1), -0.01, 1e-15);
  // Wrapping angles decode into (-pi, pi].
  EXPECT_NEAR(pavise::axis_value(a[pavise::kAxisYaw], 35), -10 * kDeg, 1e-15);
  EXPECT_NEAR(pavise::axis_value(a[pavise::kAxisYaw], 18), kPi, 1e-15);
}

TEST(LatticeSpec, RejectsMalformed) {
  pavise::LatticeSpec s = spec();
  s.axis[pavise::kAxisX].res = 0.0;
  EXPECT_EQ(pavise::validate_spec(s), Status::kInvalidInput);
  s = spec();
  s.axis[pavise::kAxisY].min_index = -600;  // does not fit the 10-bit key field
  EXPECT_EQ(pavise::validate_spec(s), Status::kInvalidInput);
  s = spec();
  s.axis[pavise::kAxisFree].count = 300;
  EXPECT_EQ(pavise::validate_spec(s), Status::kInvalidInput);
  s = spec();
  s.axis[pavise::kAxisRoll].count = 35;
  EXPECT_EQ(pavise::validate_spec(s), Status::kInvalidInput);
  s = spec();
  s.axis[pavise::kAxisPitch].origin = std::nan("");
  EXPECT_EQ(pavise::validate_spec(s), Status::kInvalidInput);
}

TEST(LatticeState, KeyRoundTripAndOrder) {
  std::mt19937_64 rng(pavise_test::seed());
  const std::size_t n = pavise_test::cases(20000);
  LatticeState prev = random_state(rng, spec());
  for (std::size_t c = 0; c < n; ++c) {
    const LatticeState s = random_state(rng, spec());
    std::uint64_t k = 0;
    LatticeState back;
    {
      pavise_test::NoHeapScope no_heap;
      k = s.key();
      back = LatticeState::from_key(k);
    }
    ASSERT_EQ(back, s);
    EXPECT_EQ(k >> 56, 0u);
    // Key order is lexicographic in (yaw, pitch, roll, free, x, y, z).
    const int order[7] = {pavise::kAxisYaw, pavise::kAxisPitch, pavise::kAxisRoll, pavise::kAxisFree,
                          pavise::kAxisX,   pavise::kAxisY,     pavise::kAxisZ};
    int cmp = 0;
    for (int j = 0; j < 7 && cmp == 0; ++j) {
      if (s.i[order[j]] != prev.i[order[j]]) cmp = s.i[order[j]] < prev.i[order[j]] ? -1 : 1;
    }
    EXPECT_EQ(cmp < 0, s < prev);
    EXPECT_EQ(cmp == 0, s == prev);
    prev = s;
  }
  // A documented fixed value: all-zero angles, position (0, 0, 0) -> biases only.
  LatticeState z;
  EXPECT_EQ(z.key(), (std::uint64_t{512} << 20) | (std::uint64_t{512} << 10) | 512u);
}

TEST(LatticePrimitives, FixedOrderWrapAndRange) {
  LatticeState s;
  s.i = {40, -10, 40, 35, 18, 0, 101};
  LatticeState t;
  bool ok[14];
  {
    pavise_test::NoHeapScope no_heap;
    for (int p = 0; p < 14; ++p) ok[p] = pavise::apply_primitive(spec(), s, p, &t);
  }
  for (int p = 0; p < 14; ++p) {
    const bool expect = !(p == 8 || p == 12);  // +pitch at 90 deg and +fa at the upper limit: no successor
    EXPECT_EQ(ok[p], expect) << p;
  }
  pavise_test::NoHeapScope no_heap;
  ASSERT_TRUE(pavise::apply_primitive(spec(), s, 6, &t));  // +roll wraps 35 -> 0
  EXPECT_EQ(t.i[pavise::kAxisRoll], 0);
  ASSERT_TRUE(pavise::apply_primitive(spec(), s, 11, &t));  // -yaw wraps 0 -> 35
  EXPECT_EQ(t.i[pavise::kAxisYaw], 35);
  ASSERT_TRUE(pavise::apply_primitive(spec(), s, 3, &t));  // -y
  EXPECT_EQ(t.i[pavise::kAxisY], -11);
  for (int k = 0; k < 7; ++k) {
    if (k != pavise::kAxisY) {
      EXPECT_EQ(t.i[k], s.i[k]);
    }
  }
  s.i[pavise::kAxisX] = 49;  // last x cell
  EXPECT_FALSE(pavise::apply_primitive(spec(), s, 0, &t));
  EXPECT_FALSE(pavise::apply_primitive(spec(), s, 14, &t));
  EXPECT_FALSE(pavise::apply_primitive(spec(), s, -1, &t));
}

TEST(LatticePose, RotationConvention) {
  const double r = 0.3, p = -0.4, y = 0.7;
  pavise::Mat3 m;
  {
    pavise_test::NoHeapScope no_heap;
    m = pavise::rotation_zyx(r, p, y);
  }
  const pavise::Mat3 ref = (Eigen::AngleAxisd(y, pavise::Vec3::UnitZ()) * Eigen::AngleAxisd(p, pavise::Vec3::UnitY()) *
                            Eigen::AngleAxisd(r, pavise::Vec3::UnitX()))
                               .toRotationMatrix();
  EXPECT_LT((m - ref).cwiseAbs().maxCoeff(), 1e-15);
  // The normal (local x) does not depend on roll.
  const pavise::Mat3 m2 = pavise::rotation_zyx(r + 1.0, p, y);
  EXPECT_LT((m.col(0) - m2.col(0)).norm(), 1e-15);
  EXPECT_NEAR(m(0, 0), std::cos(p) * std::cos(y), 1e-15);
  EXPECT_NEAR(m(2, 0), -std::sin(p), 1e-15);
}

TEST(LatticePose, StateToPoseToStateRoundTrip) {
  std::mt19937_64 rng(pavise_test::seed() + 1);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4);  // fraction of a step, < half
  const std::size_t n = pavise_test::cases(5000);
  for (std::size_t c = 0; c < n; ++c) {
    LatticeState s = random_state(rng, spec());
    // Away from gimbal lock, where roll and yaw are not separable.
    if (s.i[pavise::kAxisPitch] == 0 || s.i[pavise::kAxisPitch] == 18) s.i[pavise::kAxisPitch] = 9;
    pavise::Pose pose;
    double fa = 0.0;
    LatticeState back;
    Status st1, st2, st3;
    LatticeState back2;
    pavise::Vec3 jp;
    double jr, jpi, jy, jf;
    const auto& a = spec().axis;
    {
      pavise_test::NoHeapScope no_heap;
      st1 = pavise::state_to_pose(spec(), s, &pose, &fa);
      st2 = pavise::snap_pose(spec(), pose, fa, &back);
      // Perturb each coordinate by < half a step: the same state (positions: inside the cell).
      jp = pose.position + pavise::Vec3(jitter(rng), jitter(rng), jitter(rng)) * 0.02;
      jr = pavise::axis_value(a[pavise::kAxisRoll], s.i[pavise::kAxisRoll]) + jitter(rng) * a[pavise::kAxisRoll].res +
           2 * kPi * static_cast<double>(static_cast<int>(c % 3) - 1);  // angle normalisation
      jpi =
          pavise::axis_value(a[pavise::kAxisPitch], s.i[pavise::kAxisPitch]) + jitter(rng) * a[pavise::kAxisPitch].res;
      jy = pavise::axis_value(a[pavise::kAxisYaw], s.i[pavise::kAxisYaw]) + jitter(rng) * a[pavise::kAxisYaw].res;
      jf = fa + jitter(rng) * a[pavise::kAxisFree].res;
      if (s.i[pavise::kAxisFree] == 0) jf = fa + 0.3 * a[pavise::kAxisFree].res;
      if (s.i[pavise::kAxisFree] == 101) jf = fa - 0.3 * a[pavise::kAxisFree].res;
      st3 = pavise::snap_euler(spec(), jp, jr, jpi, jy, jf, &back2);
    }
    ASSERT_EQ(st1, Status::kOk);
    ASSERT_EQ(st2, Status::kOk);
    EXPECT_EQ(back, s);
    ASSERT_EQ(st3, Status::kOk);
    EXPECT_EQ(back2, s);
  }
}

TEST(LatticePose, SnapStatuses) {
  pavise_test::NoHeapScope no_heap;
  LatticeState s;
  const pavise::Vec3 p(0.81, -0.29, 0.91);
  EXPECT_EQ(pavise::snap_euler(spec(), p, std::nan(""), 0, 0, 0, &s), Status::kInvalidInput);
  EXPECT_EQ(pavise::snap_euler(spec(), p, 0, 0, INFINITY, 0, &s), Status::kInvalidInput);
  EXPECT_EQ(pavise::snap_euler(spec(), p, 0, 0, 0, 1e9, &s), Status::kInvalidInput);
  EXPECT_EQ(pavise::snap_euler(spec(), pavise::Vec3(0.1, 0, 0.9), 0, 0, 0, 0, &s), Status::kNotCovered);
  EXPECT_EQ(pavise::snap_euler(spec(), p, 0, 0, 0, 0.7, &s), Status::kOutsideJointLimits);
  EXPECT_EQ(pavise::snap_euler(spec(), p, 0, 0, 0, -3.77, &s), Status::kOk);  // within half a step of the limit
  EXPECT_EQ(s.i[pavise::kAxisFree], 0);
  // Yaw -12 deg normalises to 348 deg -> index 35; 2 pi + 0.01 -> index 0; roll exactly 2 pi -> 0.
  ASSERT_EQ(pavise::snap_euler(spec(), p, 2 * kPi, 0, -12 * kDeg, 0, &s), Status::kOk);
  EXPECT_EQ(s.i[pavise::kAxisYaw], 35);
  EXPECT_EQ(s.i[pavise::kAxisRoll], 0);
  ASSERT_EQ(pavise::snap_euler(spec(), p, 0, 0, 2 * kPi + 0.01, 0, &s), Status::kOk);
  EXPECT_EQ(s.i[pavise::kAxisYaw], 0);
  EXPECT_EQ(s.i[pavise::kAxisX], 40);
  EXPECT_EQ(s.i[pavise::kAxisY], -15);
  EXPECT_EQ(s.i[pavise::kAxisZ], 45);
  pavise::Pose bad;
  bad.position = p;
  bad.rotation = pavise::Mat3::Identity() * 2.0;
  EXPECT_EQ(pavise::snap_pose(spec(), bad, 0.0, &s), Status::kInvalidInput);
  bad.rotation = -pavise::Mat3::Identity();  // det -1
  EXPECT_EQ(pavise::snap_pose(spec(), bad, 0.0, &s), Status::kInvalidInput);
  // Gimbal lock: pitch -90 deg, the whole turn goes to roll; the pose is still reproduced.
  pavise::Pose g;
  g.position = p;
  g.rotation = pavise::rotation_zyx(0.0, -kPi / 2, 0.0) * pavise::rotation_zyx(30 * kDeg, 0.0, 0.0);
  ASSERT_EQ(pavise::snap_pose(spec(), g, 0.0, &s), Status::kOk);
  pavise::Pose back;
  double fa = 0;
  ASSERT_EQ(pavise::state_to_pose(spec(), s, &back, &fa), Status::kOk);
  EXPECT_LT((back.rotation - g.rotation).cwiseAbs().maxCoeff(), 1e-9);
}

// ---- heuristic and next() ---------------------------------------------------------------------------------------

// A box G_S over index ranges (inclusive), for synthetic tests.
struct BoxRegion {
  std::array<std::int32_t, 7> lo{}, hi{};
  static bool contains(const void* ctx, const LatticeState& s) {
    const auto* b = static_cast<const BoxRegion*>(ctx);
    for (int k = 0; k < 7; ++k) {
      if (k == pavise::kAxisRoll || k == pavise::kAxisYaw) {
        const int n = 36;  // wrapping window lo..hi (mod 36)
        const int off = ((s.i[k] - b->lo[k]) % n + n) % n;
        if (off > ((b->hi[k] - b->lo[k]) % n + n) % n) return false;
      } else if (s.i[k] < b->lo[k] || s.i[k] > b->hi[k]) {
        return false;
      }
    }
    return true;
  }
  pavise::GoalPredicate predicate() const { return {&BoxRegion::contains, this}; }
};

BoxRegion default_box() {
  BoxRegion b;
  b.lo = {35, -20, 30, 34, 6, 34, 40};
  b.hi = {45, -10, 40, 2, 12, 3, 50};
  return b;
}

// Joint map for tests: q = linear in the cell values (so h ties exactly under symmetric moves); optional tiny
// per-state noise emulating another platform's last bits.
struct LinearJoints {
  double noise = 0.0;
  static Status map(const void* ctx, const LatticeState& s, pavise::JointVector* q) {
    const auto* self = static_cast<const LinearJoints*>(ctx);
    for (int k = 0; k < 7; ++k) (*q)[k] = 0.1 * static_cast<double>(s.i[k]);
    if (self->noise != 0.0) {
      const std::uint64_t k = s.key() * 0x9E3779B97F4A7C15ull;
      (*q)[0] += self->noise * (static_cast<double>(k >> 11) / 9007199254740992.0 - 0.5);
    }
    return Status::kOk;
  }
  pavise::JointMap joint_map() const { return {&LinearJoints::map, this}; }
};

TEST(LatticeHeuristic, LatticeMetricExactAndWrapped) {
  pavise::Heuristic h;
  h.weights = {2, 2, 2, 3, 3, 3, 1};
  LatticeState a, b;
  a.i = {40, -10, 40, 35, 9, 1, 50};
  b.i = {41, -12, 40, 1, 9, 34, 47};  // roll 35 -> 1: 2 steps, yaw 1 -> 34: 3 steps the short way
  pavise::HeuristicTarget t;
  pavise::HValue v;
  pavise::LatticeWork work;
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::prepare_target(spec(), h, b, &t, &work), Status::kOk);
    ASSERT_TRUE(pavise::heuristic_to(spec(), h, t, a, &v, &work));
  }
  EXPECT_EQ(v.h2, 4u * 1 + 4u * 4 + 9u * 4 + 9u * 9 + 1u * 9);
  EXPECT_EQ(v.h, std::sqrt(static_cast<double>(v.h2)));
  EXPECT_EQ(work.heuristic_evals, 1u);
  EXPECT_EQ(work.joint_calls, 0u);
  h.weights[0] = 0;
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(pavise::prepare_target(spec(), h, b, &t), Status::kInvalidInput);
}

TEST(LatticeNext, ArgminPrimitiveOrderAndDeterminism) {
  const BoxRegion box = default_box();
  const pavise::GoalPredicate g = box.predicate();
  pavise::Heuristic h;  // lattice metric, unit weights
  LatticeState target, s;
  target.i = {40, -15, 35, 0, 9, 0, 45};
  s.i = {42, -15, 33, 0, 9, 0, 45};  // +2 in x, -2 in z: both reduce equally -> first in order (-x, p = 1) wins
  pavise::HeuristicTarget t;
  pavise::GreedyStep step, again;
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::prepare_target(spec(), h, target, &t), Status::kOk);
    ASSERT_EQ(pavise::greedy_next(spec(), h, g, t, s, &step), Status::kOk);
    ASSERT_EQ(pavise::greedy_next(spec(), h, g, t, s, &again), Status::kOk);
  }
  ASSERT_TRUE(step.found());
  EXPECT_EQ(step.primitive, 1);
  EXPECT_EQ(step.next.i[pavise::kAxisX], 41);
  EXPECT_EQ(step.ties, 0);  // exact integer metric, δ = 0: nothing platform-dependent to report
  EXPECT_EQ(step.candidates, 0x3FFF);
  EXPECT_EQ(again.next, step.next);
  EXPECT_EQ(again.primitive, step.primitive);
  // Weighted: z steps cost more, so reducing z gains more and wins.
  h.weights = {1, 1, 3, 1, 1, 1, 1};
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::prepare_target(spec(), h, target, &t), Status::kOk);
    ASSERT_EQ(pavise::greedy_next(spec(), h, g, t, s, &step), Status::kOk);
  }
  EXPECT_EQ(step.primitive, 4);  // +z
  // Successors outside G_S are never candidates.
  LatticeState corner;
  corner.i = {45, -10, 40, 2, 12, 3, 50};  // upper corner of the box
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::greedy_next(spec(), h, g, t, corner, &step), Status::kOk);
  }
  for (int p = 0; p < 14; p += 2) EXPECT_EQ((step.candidates >> p) & 1u, 0u) << p;
}

TEST(LatticeNext, JointMetricReportsTiesWithinDelta) {
  const BoxRegion box = default_box();
  const pavise::GoalPredicate g = box.predicate();
  LinearJoints exact;
  LinearJoints noisy;
  noisy.noise = 1e-13;  // far below δ = 1e-9
  LatticeState target, s;
  target.i = {40, -15, 35, 0, 9, 0, 45};
  s.i = {42, -15, 33, 0, 9, 0, 45};
  for (const LinearJoints* jm : {&exact, &noisy}) {
    const pavise::Heuristic h = pavise::joint_heuristic(jm->joint_map());
    pavise::HeuristicTarget t;
    pavise::GreedyStep step;
    pavise::LatticeWork work;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::prepare_target(spec(), h, target, &t, &work), Status::kOk);
      ASSERT_EQ(pavise::greedy_next(spec(), h, g, t, s, &step, &work), Status::kOk);
    }
    ASSERT_TRUE(step.found());
    // -x (1) and +z (4) reduce h equally: whichever is chosen, the other is reported as a tie.
    EXPECT_TRUE(step.primitive == 1 || step.primitive == 4);
    const int other = step.primitive == 1 ? 4 : 1;
    EXPECT_EQ(step.ties, 1u << other);
    if (jm == &exact) {
      EXPECT_EQ(step.primitive, 1);  // exact tie: primitive order
    }
    EXPECT_EQ(work.joint_calls, 1u + 14u);
    EXPECT_EQ(work.heuristic_evals, 14u);
  }
}

TEST(GreedyWalk, ReachesAttractorAlongL1Path) {
  const BoxRegion box = default_box();
  const pavise::GoalPredicate g = box.predicate();
  pavise::Heuristic h;
  h.weights = {1, 1, 1, 2, 2, 2, 1};
  LatticeState target, s;
  target.i = {40, -15, 35, 0, 9, 0, 45};
  s.i = {43, -17, 35, 35, 10, 2, 44};  // L1 = 3 + 2 + 0 + 1 + 1 + 2 + 1 = 10
  pavise::GreedyChain chain;
  Status st;
  pavise::LatticeWork work;
  {
    pavise_test::NoHeapScope no_heap;
    st = pavise::greedy_walk(spec(), h, g, s, target, 10, &chain, &work);
  }
  ASSERT_EQ(st, Status::kOk);
  ASSERT_EQ(chain.size(), 11u);
  EXPECT_EQ(chain[0], s);
  EXPECT_EQ(chain.back(), target);
  EXPECT_EQ(work.heuristic_evals, 10u * 14u);
  {
    pavise_test::NoHeapScope no_heap;
    st = pavise::greedy_walk(spec(), h, g, s, target, 9, &chain);  // the bound is hit one step early
  }
  EXPECT_EQ(st, Status::kBudgetExhausted);
  LatticeState outside = s;
  outside.i[pavise::kAxisX] = 30;
  {
    pavise_test::NoHeapScope no_heap;
    st = pavise::greedy_walk(spec(), h, g, outside, target, 10, &chain);
  }
  EXPECT_EQ(st, Status::kNotCovered);
  outside.i[pavise::kAxisX] = 10;  // outside the spec
  {
    pavise_test::NoHeapScope no_heap;
    st = pavise::greedy_walk(spec(), h, g, outside, target, 10, &chain);
  }
  EXPECT_EQ(st, Status::kInvalidInput);
  {
    pavise_test::NoHeapScope no_heap;
    st = pavise::greedy_walk(spec(), h, g, target, target, 0, &chain);
  }
  EXPECT_EQ(st, Status::kOk);
  EXPECT_EQ(chain.size(), 1u);
}

// ---- goal region -------------------------------------------------------------------------------------------------

TEST(CapGoalRegion, MembershipAndMargins) {
  pavise::CapGoalParams params;
  pavise::CapGoalRegion region;
  {
    pavise_test::NoHeapScope no_heap;
    ASSERT_EQ(pavise::make_cap_goal_region(spec(), params, &region), Status::kOk);
  }
  const pavise::GoalPredicate g = region.predicate();
  // Every position cell of the spec, at one allowed orientation: count the shell, check every member against the
  // definition computed independently here, and that no cell centre sits within 1e-9 of a threshold.
  const pavise::Vec3 c(-0.7, 0.0, 0.9);
  std::size_t members = 0;
  double min_margin = 1e9;
  const auto& a = spec().axis;
  for (int x = a[0].min_index; x < a[0].min_index + a[0].count; ++x) {
    for (int y = a[1].min_index; y < a[1].min_index + a[1].count; ++y) {
      for (int z = a[2].min_index; z < a[2].min_index + a[2].count; ++z) {
        LatticeState s;
        s.i = {static_cast<std::int16_t>(x), static_cast<std::int16_t>(y), static_cast<std::int16_t>(z), 0, 9, 0, 50};
        bool in = false;
        double m = 0;
        {
          pavise_test::NoHeapScope no_heap;
          in = g.contains(g.context, s);
          m = pavise::cap_goal_margin(region, s);
        }
        const pavise::Vec3 p((x + 0.5) * 0.02, (y + 0.5) * 0.02, (z + 0.5) * 0.02);
        const double dist = (p - c).norm();
        const double ang = std::atan2(std::hypot(p.y() - c.y(), p.z() - c.z()), p.x() - c.x());
        const bool expect = p.y() < 0 && std::fabs(dist - 1.56) < 0.02 && ang < 0.4 + 0.0125;
        EXPECT_EQ(in, expect) << x << " " << y << " " << z;
        members += in ? 1 : 0;
        min_margin = std::min(min_margin, m);
      }
    }
  }
  // Right half of the cap: area pi R^2 (1 - cos 0.4125) = 0.64 m^2, shell 2 eps = 0.04 m thick: ~3200 cells.
  EXPECT_GT(members, 2500u);
  EXPECT_LT(members, 4000u);
  EXPECT_GT(min_margin, 1e-9);
  // Orientation window.
  LatticeState s;
  s.i = {42, -10, 45, 0, 9, 0, 50};
  ASSERT_TRUE(pavise::cap_goal_contains(region, s));
  s.i[pavise::kAxisYaw] = 32;  // -40 deg: first of the window
  EXPECT_TRUE(pavise::cap_goal_contains(region, s));
  s.i[pavise::kAxisYaw] = 5;  // 50 deg
  EXPECT_FALSE(pavise::cap_goal_contains(region, s));
  s.i[pavise::kAxisYaw] = 0;
  s.i[pavise::kAxisRoll] = 1;
  EXPECT_FALSE(pavise::cap_goal_contains(region, s));
  s.i[pavise::kAxisRoll] = 0;
  s.i[pavise::kAxisPitch] = 2;
  EXPECT_FALSE(pavise::cap_goal_contains(region, s));
  params.free_max = 102;
  pavise_test::NoHeapScope no_heap;
  EXPECT_EQ(pavise::make_cap_goal_region(spec(), params, &region), Status::kInvalidInput);
}

}  // namespace
