// The runtime motion check (include/pavise/motion_check.hpp) against the tables' collision world (FCL on the URDF's
// padded primitives, the committed allowed-collision list): the generated model is fresh, every element encloses its
// primitive plus the margin, and on seeded random configurations and segments "free" at run time is never "in
// collision" for FCL. The false-alarm rates are printed. Sizes: --cases=N overrides each suite's size, --scale=F
// multiplies them (docs/collision.md, "Runtime motion check").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <pavise/kinematics.hpp>
#include <pavise/motion_check.hpp>
#include <pavise/planner.hpp>
#include <pavise/robot.hpp>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "alloc_trap.hpp"
#include "cases.hpp"
#include "collision_world.hpp"
#include "emit_constants.hpp"
#include "emit_motion_model.hpp"
#include "hash.hpp"
#include "plan_verify.hpp"
#include "throws.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

namespace {

namespace mm = pavise::motion_model;
using pavise::JointVector;
using pavise::Status;
using pavise_host::ArmConfig;
using pavise_host::CollisionWorld;
using Vec3 = Eigen::Vector3d;

const std::string kRoot = PAVISE_SOURCE_DIR;

// The tables' world: default options (no extra padding, 1 cm segment resolution), the committed ACM.
const CollisionWorld& world() {
  static const CollisionWorld w{[] {
    pavise_host::CollisionWorldOptions o;
    o.acm_source = pavise_host::AcmSource::kFile;
    return o;
  }()};
  return w;
}

// The same geometry with segments checked 4x finer than the tables do (2.5 mm between checked states).
const CollisionWorld& fine_world() {
  static const CollisionWorld w{[] {
    pavise_host::CollisionWorldOptions o;
    o.acm_source = pavise_host::AcmSource::kFile;
    o.motion_resolution = 0.0025;
    return o;
  }()};
  return w;
}

int worker_count() { return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 4u)); }

// Runs body(worker, i) for i in [0, n) on a few threads, each index once. FCL only: the heap trap is process-wide,
// so runtime calls stay in the main thread.
template <typename Body>
void parallel_for(std::size_t n, Body body) {
  const int workers = worker_count();
  std::vector<std::thread> threads;
  for (int w = 0; w < workers; ++w)
    threads.emplace_back([&, w] {
      for (std::size_t i = static_cast<std::size_t>(w); i < n; i += static_cast<std::size_t>(workers)) body(w, i);
    });
  for (auto& t : threads) t.join();
}

Status runtime_check(const JointVector& q, pavise::MotionWork* work = nullptr,
                     const pavise::MotionWorld& world = pavise::MotionWorld{}) {
  pavise_test::NoHeapScope no_heap;
  return pavise::check_configuration(world, q, work);
}

// A straight joint-space segment as a timed trajectory: q(t) = a + t (b - a), t in [0, 1], speed |b - a|.
struct Segment {
  JointVector a, b;
};
Status segment_sampler(const void* context, double t, JointVector* q) {
  const auto* s = static_cast<const Segment*>(context);
  *q = s->a + t * (s->b - s->a);
  return Status::kOk;
}
pavise::MotionCheckResult runtime_segment(const JointVector& a, const JointVector& b,
                                          const pavise::MotionWorld& world = pavise::MotionWorld{}) {
  const Segment s{a, b};
  pavise::MotionCheckResult r;
  pavise_test::NoHeapScope no_heap;
  pavise::check_motion(world, &segment_sampler, &s, 1.0, (b - a).cwiseAbs(), pavise::MotionCheckOptions{}, &r);
  return r;
}

// The default table's own world (for a two-arm table the other arm at rest at its home's mirror, with its shield),
// at the tables' and at the fine resolution, and the runtime's world of its right-arm motions.
const CollisionWorld& default_world() {
  static const CollisionWorld w{pavise_host::table_world_options(pavise::default_table())};
  return w;
}
const CollisionWorld& default_fine_world() {
  static const CollisionWorld w{[] {
    pavise_host::CollisionWorldOptions o = pavise_host::table_world_options(pavise::default_table());
    o.motion_resolution = 0.0025;
    return o;
  }()};
  return w;
}
pavise::MotionWorld default_motion_world(pavise::Arm arm = pavise::Arm::kRight) {
  pavise::MotionWorld w;
  EXPECT_EQ(pavise::replan_motion_world(pavise::default_table(), arm, &w), Status::kOk);
  return w;
}

std::string pair_name(std::int32_t k) {
  if (k < 0) return "-";
  return std::string(mm::kElements[mm::kPairs[k].a].source) + " / " + mm::kElements[mm::kPairs[k].b].source;
}

// The element's frame in base_footprint through the runtime FK.
Eigen::Isometry3d element_pose(const mm::Element& e, const pavise::ArmPoses& fk) {
  Eigen::Isometry3d local = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) local.linear()(r, c) = e.rotation[3 * r + c];
  local.translation() = Vec3(e.position[0], e.position[1], e.position[2]);
  if (e.body < 0) return local;
  Eigen::Isometry3d body = Eigen::Isometry3d::Identity();
  body.linear() = fk.frames[static_cast<std::size_t>(e.body)].rotation;
  body.translation() = fk.frames[static_cast<std::size_t>(e.body)].position;
  return body * local;
}

// Distance from a point (element frame) to the element's core: written out independently of the runtime's GJK.
double core_distance(const mm::Element& e, const Vec3& p) {
  if (e.shape == mm::kPoint) return p.norm();
  if (e.shape == mm::kBox) {
    const Vec3 h(e.half[0], e.half[1], e.half[2]);
    return (p.cwiseAbs() - h).cwiseMax(0.0).norm();
  }
  const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - e.half[0]);
  const double axial = std::max(0.0, std::abs(p.z()) - e.half[2]);
  return std::hypot(radial, axial);
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Points on the surface of a primitive in its own frame: a grid of `n` per unit length (at least 3 per edge).
std::vector<Vec3> surface_points(const pavise_host::PrimitiveInfo& p, double per_metre) {
  std::vector<Vec3> out;
  const Vec3 s = p.size;
  auto steps = [&](double len) { return std::max(3, static_cast<int>(std::ceil(len * per_metre))); };
  if (p.shape == pavise_host::PrimitiveShape::kBox) {
    const Vec3 h = 0.5 * s;
    for (int ax = 0; ax < 3; ++ax)
      for (double sign : {-1.0, 1.0}) {
        const int u = (ax + 1) % 3, v = (ax + 2) % 3;
        const int nu = steps(s(u)), nv = steps(s(v));
        for (int i = 0; i <= nu; ++i)
          for (int j = 0; j <= nv; ++j) {
            Vec3 q;
            q(ax) = sign * h(ax);
            q(u) = -h(u) + s(u) * i / nu;
            q(v) = -h(v) + s(v) * j / nv;
            out.push_back(q);
          }
      }
  } else if (p.shape == pavise_host::PrimitiveShape::kCylinder) {
    const double r = s.x(), half = 0.5 * s.z();
    const int na = steps(2 * M_PI * r), nz = steps(s.z()), nr = steps(r);
    for (int i = 0; i < na; ++i) {
      const double a = 2 * M_PI * i / na;
      for (int k = 0; k <= nz; ++k) out.push_back(Vec3(r * std::cos(a), r * std::sin(a), -half + s.z() * k / nz));
      for (int k = 0; k <= nr; ++k)
        for (double z : {-half, half}) out.push_back(Vec3(r * k / nr * std::cos(a), r * k / nr * std::sin(a), z));
    }
  } else {
    const double r = s.x();
    const int n = steps(M_PI * r);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j < 2 * n; ++j) {
        const double th = M_PI * i / n, ph = M_PI * j / n;
        out.push_back(r * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
      }
  }
  return out;
}

std::map<std::string, pavise_host::PrimitiveInfo> primitives_by_name() {
  std::map<std::string, pavise_host::PrimitiveInfo> m;
  for (const auto& p : world().primitives()) m[p.name] = p;
  return m;
}

// a / b as a percentage (and as a plain ratio), b = 0 counting as 1.
double pct(std::uint64_t a, std::uint64_t b) {
  return 100.0 * static_cast<double>(a) / static_cast<double>(std::max<std::uint64_t>(1, b));
}
double per(std::uint64_t a, std::uint64_t b) {
  return static_cast<double>(a) / static_cast<double>(std::max<std::uint64_t>(1, b));
}

double margin_of(const mm::Element& e) { return e.body >= 0 ? mm::kMargin : 0.0; }

// ---- the generated header ----------------------------------------------------------------------------------------

TEST(MotionModelFresh, CommittedHeaderMatchesTheEmitter) {
  pavise_host::MotionModelInputs in;
  in.margin = pavise_host::kDefaultMotionMargin;
  const std::string expected = pavise_host::emit_motion_model(world(), in);
  const std::string committed = pavise_host::read_file_text(kRoot + "/gen/pr2_motion_model.hpp");
  EXPECT_TRUE(committed == expected)
      << "gen/pr2_motion_model.hpp is stale: run `cmake --build <build dir> --target regen_motion_model`";
  // Deterministic: a second emission is byte-identical.
  EXPECT_EQ(pavise_host::emit_motion_model(world(), in), expected);
}

TEST(MotionModelFresh, CompiledModelCarriesTheInputHashes) {
  EXPECT_EQ(mm::kUrdfHash, pavise_host::fnv1a64(pavise_host::read_file_text(pavise_host::default_urdf_path())));
  EXPECT_EQ(mm::kAcmHash, pavise_host::fnv1a64(pavise_host::read_file_text(pavise_host::default_acm_path())));
  EXPECT_EQ(mm::kRobotParamsHash,
            pavise_host::fnv1a64(pavise_host::read_file_text(pavise_host::default_robot_params_path())));
  EXPECT_EQ(std::string(mm::kWorldKey), world().acm().key);
  EXPECT_EQ(mm::kMargin, pavise_host::kDefaultMotionMargin);
}

TEST(MotionModelFresh, MarginFlowsIntoTheHeaderAndBadOnesAreRefused) {
  pavise_host::MotionModelInputs in;
  in.margin = 0.002;
  const std::string text = pavise_host::emit_motion_model(world(), in);
  EXPECT_NE(text.find("kMargin = 0.002;"), std::string::npos);
  char sphere[64];  // the shoulder sphere: r 0.17 + 0.002, printed losslessly
  std::snprintf(sphere, sizeof sphere, "%.17g,", 0.17 + 0.002);
  EXPECT_NE(text.find(sphere), std::string::npos) << sphere;
  EXPECT_NE(text, pavise_host::emit_motion_model(world(), pavise_host::MotionModelInputs{}));
  for (double bad : {0.0, -0.001, 0.05, std::nan("")}) {
    in.margin = bad;
    EXPECT_THROW(pavise_host::emit_motion_model(world(), in), std::runtime_error) << bad;
  }
}

// ---- (a) the model encloses the tables' geometry ------------------------------------------------------------------

TEST(MotionModel, PairsAreTheWorldsCheckedPairs) {
  std::set<std::pair<std::string, std::string>> model;
  for (const auto& p : mm::kPairs) {
    ASSERT_LT(p.a, mm::kMovingElementCount) << "the first element of a pair must move";
    ASSERT_LT(p.a, p.b);
    std::string a = mm::kElements[p.a].source, b = mm::kElements[p.b].source;
    if (b < a) std::swap(a, b);
    EXPECT_TRUE(model.insert({a, b}).second) << "duplicate pair " << a << " / " << b;
  }
  const auto names = world().checked_primitive_pair_names();
  const std::set<std::pair<std::string, std::string>> fcl(names.begin(), names.end());
  EXPECT_EQ(model, fcl);
  EXPECT_EQ(static_cast<std::size_t>(mm::kPairCount), world().checked_primitive_pairs());
  EXPECT_GE(pavise::kMotionPairs, static_cast<std::uint32_t>(mm::kPairCount));
}

TEST(MotionModel, ElementsAreThePrimitivesPlusTheMargin) {
  // Exact for the primitive types: each element's core is its FCL primitive (same shape, sizes and pose, bit for
  // bit), inflated by the margin when it moves and by nothing when it is static.
  const auto prims = primitives_by_name();
  for (const mm::Element& e : mm::kElements) {
    SCOPED_TRACE(e.source);
    const auto it = prims.find(e.source);
    ASSERT_NE(it, prims.end());
    const pavise_host::PrimitiveInfo& p = it->second;
    EXPECT_EQ(e.body, p.body);
    for (int r = 0; r < 3; ++r) {
      EXPECT_EQ(e.position[r], p.offset.translation()(r));
      for (int c = 0; c < 3; ++c) EXPECT_EQ(e.rotation[3 * r + c], p.offset.linear()(r, c));
    }
    const double m = margin_of(e);
    switch (p.shape) {
      case pavise_host::PrimitiveShape::kBox:
        ASSERT_EQ(e.shape, mm::kBox);
        for (int i = 0; i < 3; ++i) EXPECT_EQ(e.half[i], 0.5 * p.size(i));
        EXPECT_EQ(e.radius, m);
        break;
      case pavise_host::PrimitiveShape::kCylinder:
        ASSERT_EQ(e.shape, mm::kCylinder);
        EXPECT_EQ(e.half[0], p.size.x());
        EXPECT_EQ(e.half[2], 0.5 * p.size.z());
        EXPECT_EQ(e.radius, m);
        break;
      case pavise_host::PrimitiveShape::kSphere:
        ASSERT_EQ(e.shape, mm::kPoint);
        EXPECT_EQ(e.radius, p.size.x() + m);
        break;
    }
    for (int j = 0; j < pavise::kArmJoints; ++j) EXPECT_EQ(e.reach[j], p.reach(j));
  }
  for (int j = 0; j < pavise::kArmJoints; ++j) EXPECT_EQ(mm::kJointReach[j], world().joint_reach()(j));
}

TEST(MotionModel, CapsulesAndBoundingSpheresEncloseTheirElements) {
  // The early tests may only declare a pair free if the element really is inside its capsule and sphere. Exact:
  // a convex distance function takes its maximum over a box at a corner; a cylinder of radius r, half length h on
  // the capsule's own segment is inside it iff r <= capsule radius; the sphere contains the capsule iff
  // |half axis| + capsule radius <= bound radius.
  for (const mm::Element& e : mm::kElements) {
    SCOPED_TRACE(e.source);
    const Vec3 axis(e.capsule_axis[0], e.capsule_axis[1], e.capsule_axis[2]);
    Eigen::Matrix3d rot;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) rot(r, c) = e.rotation[3 * r + c];
    const Vec3 local_axis = rot.transpose() * axis;  // in the element frame
    EXPECT_LE(axis.norm() + e.capsule_radius, e.bound_radius);
    if (e.shape == mm::kPoint) {
      EXPECT_EQ(axis.norm(), 0.0);
      EXPECT_GE(e.capsule_radius, e.radius);
    } else if (e.shape == mm::kCylinder) {
      EXPECT_NEAR(local_axis.x(), 0.0, 1e-15);
      EXPECT_NEAR(local_axis.y(), 0.0, 1e-15);
      EXPECT_NEAR(std::abs(local_axis.z()), e.half[2], 1e-15);
      EXPECT_GE(e.capsule_radius, e.half[0] + e.radius);
    } else {
      for (int corner = 0; corner < 8; ++corner) {
        const Vec3 c((corner & 1 ? 1 : -1) * e.half[0], (corner & 2 ? 1 : -1) * e.half[1],
                     (corner & 4 ? 1 : -1) * e.half[2]);
        EXPECT_LE(segment_distance(c, -local_axis, local_axis) + e.radius, e.capsule_radius) << corner;
      }
    }
  }
}

TEST(MotionModel, SurfaceSamplesOfEveryPrimitiveLieInsideTheRuntimeElement) {
  // End to end through both kinematic chains: points on each FCL primitive, posed by the collision world's own tree
  // walk, are inside the runtime element posed by the runtime FK with the full margin to spare (up to 1e-9 m of
  // rounding), and inside its capsule and bounding sphere. 100 samples per metre (<= 1 cm apart) on every face.
  const auto prims = primitives_by_name();
  std::uint64_t st = pavise_test::seed() ^ 0xA11;
  const std::size_t n = pavise_test::cases(200);
  double worst = -1.0;
  std::size_t points = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const ArmConfig q = pavise_host::sample_config(st, world().lower_limits(), world().upper_limits());
    pavise::ArmPoses fk;
    ASSERT_EQ(pavise::arm_poses(q, &fk), Status::kOk);
    for (const mm::Element& e : mm::kElements) {
      if (c > 0 && e.body < 0) continue;  // static: one pass is enough
      const pavise_host::PrimitiveInfo& p = prims.at(e.source);
      const Eigen::Isometry3d body =
          p.body < 0 ? Eigen::Isometry3d::Identity()
                     : world().link_pose(q, pavise::arm_frame_link(p.body));  // the world's frame of the body
      const Eigen::Isometry3d prim_pose = body * p.offset;
      const Eigen::Isometry3d elem_pose = element_pose(e, fk);
      const Vec3 axis = elem_pose.linear() *
                        (p.offset.linear().transpose() * Vec3(e.capsule_axis[0], e.capsule_axis[1], e.capsule_axis[2]));
      for (const Vec3& s : surface_points(p, 100.0)) {
        const Vec3 x = prim_pose * s;  // base_footprint
        const double m = margin_of(e);
        const double excess = core_distance(e, elem_pose.inverse() * x) + m - e.radius;
        worst = std::max(worst, excess);
        ASSERT_LE(excess, 1e-9) << e.source;
        ASSERT_LE(segment_distance(x, elem_pose.translation() - axis, elem_pose.translation() + axis) + m,
                  e.capsule_radius + 1e-9)
            << e.source;
        ASSERT_LE((x - elem_pose.translation()).norm() + m, e.bound_radius + 1e-9) << e.source;
        ++points;
      }
    }
  }
  std::printf(
      "[ enclosure ] %zu surface points of %zu configurations: worst (distance to core + margin - "
      "inflation) %.3g m\n",
      points, n, worst);
}

TEST(MotionModel, ReachBoundsEveryPointsDistanceFromTheJointAxes) {
  // The continuous check's speed bounds rest on reach[j] >= distance of any point of the primitive from joint j's
  // axis, in every configuration (joint j's axis: through frame j's origin along its local axis).
  const auto prims = primitives_by_name();
  std::uint64_t st = pavise_test::seed() ^ 0xA12;
  const std::size_t n = pavise_test::cases(500);
  double tightest = 1e9;
  for (std::size_t c = 0; c < n; ++c) {
    const ArmConfig q = pavise_host::sample_config(st, world().lower_limits(), world().upper_limits());
    pavise::ArmPoses fk;
    ASSERT_EQ(pavise::arm_poses(q, &fk), Status::kOk);
    for (int i = 0; i < mm::kMovingElementCount; ++i) {
      const mm::Element& e = mm::kElements[i];
      const pavise_host::PrimitiveInfo& p = prims.at(e.source);
      const Eigen::Isometry3d pose = element_pose(e, fk);
      for (const Vec3& s : surface_points(p, 30.0)) {
        const Vec3 x = pose * s;
        for (int j = 0; j <= e.body; ++j) {
          const Vec3 o = fk.frames[static_cast<std::size_t>(j)].position;
          const Vec3 u = fk.frames[static_cast<std::size_t>(j)].rotation.col(pavise::pr2::kJointAxes[j]);
          const double d = (x - o - (x - o).dot(u) * u).norm();
          ASSERT_LE(d, e.reach[j] + 1e-9) << e.source << " joint " << j;
          tightest = std::min(tightest, e.reach[j] - d);
        }
      }
    }
  }
  std::printf("[ reach ] smallest slack reach - distance over the samples: %.2g m (the bound is attained)\n", tightest);
}

// ---- (b), (c) against FCL -----------------------------------------------------------------------------------------

// Configuration i of a suite: its own splitmix64 stream, so that any thread can regenerate it.
ArmConfig nth_config(std::uint64_t salt, std::size_t i) {
  std::uint64_t st = pavise_test::seed() ^ (salt + 0x9E3779B97F4A7C15ull * i);
  return pavise_host::sample_config(st, world().lower_limits(), world().upper_limits());
}

TEST(MotionCheckVsFcl, RandomConfigurationsNeverMissAndRarelyFalseAlarm) {
  const std::size_t n = pavise_test::cases(1000000);
  // 1. The runtime, in this thread and under the heap trap (the trap is process-wide, so FCL runs afterwards).
  std::vector<std::int16_t> alarm_pair(n, -1);
  std::vector<char> rt_free(n, 0);
  pavise::MotionWork work;
  {
    pavise_test::NoHeapScope no_heap;
    for (std::size_t i = 0; i < n; ++i) {
      const JointVector q = nth_config(0xC0FFEE, i);
      double clearance = 0.0;
      std::int32_t pair = -1;
      const Status s = pavise::check_configuration(q, &work);
      rt_free[i] = s == Status::kOk;
      if (s == Status::kInCollision) {
        pavise::configuration_clearance(q, 0.0, &clearance, &pair);
        alarm_pair[i] = static_cast<std::int16_t>(pair);
      }
    }
  }
  // 2. FCL on the same configurations, in parallel.
  std::vector<char> fcl_free(n, 0);
  parallel_for(n, [&](int, std::size_t i) { fcl_free[i] = world().is_valid(nth_config(0xC0FFEE, i)); });
  std::size_t n_fcl_free = 0, n_rt_free = 0, misses = 0, alarms = 0;
  std::map<std::int32_t, std::size_t> alarm_pairs;
  for (std::size_t i = 0; i < n; ++i) {
    n_fcl_free += fcl_free[i];
    n_rt_free += rt_free[i];
    if (rt_free[i] && !fcl_free[i]) {
      ++misses;
      const ArmConfig q = nth_config(0xC0FFEE, i);
      ADD_FAILURE() << "runtime free, FCL in collision: q = " << q.transpose().format(Eigen::IOFormat(17));
    }
    if (!rt_free[i] && fcl_free[i]) {
      ++alarms;
      ++alarm_pairs[alarm_pair[i]];
    }
  }
  const double rate = static_cast<double>(alarms) / static_cast<double>(std::max<std::size_t>(1, n_fcl_free));
  std::printf(
      "[ configurations ] %zu random (soft limits): FCL free %zu (%.1f %%), runtime free %zu; misses %zu; "
      "false alarms %zu = %.3f %% of the FCL-free ones\n",
      n, n_fcl_free, pct(n_fcl_free, n), n_rt_free, misses, alarms, 100.0 * rate);
  std::vector<std::pair<std::size_t, std::int32_t>> top;
  for (const auto& kv : alarm_pairs) top.push_back({kv.second, kv.first});
  std::sort(top.rbegin(), top.rend());
  for (std::size_t i = 0; i < std::min<std::size_t>(5, top.size()); ++i)
    std::printf("    false alarms by pair: %6zu  %s\n", top[i].first, pair_name(top[i].second).c_str());
  std::printf(
      "    work per configuration: %.1f pair tests, %.2f capsule tests, %.3f exact tests, %.2f GJK iterations\n",
      per(work.pair_tests, n), per(work.capsule_tests, n), per(work.exact_tests, n), per(work.gjk_iterations, n));
  EXPECT_EQ(misses, 0u);
  EXPECT_LE(rate, 0.02) << "false-alarm bar: 2 % of the FCL-free configurations";
  EXPECT_EQ(work.samples, n);
  EXPECT_LE(work.pair_tests, n * pavise::kMotionPairs);
  EXPECT_LE(work.gjk_iterations, static_cast<std::uint64_t>(work.exact_tests) * pavise::kMaxGjkIterations);
}

TEST(MotionCheckVsFcl, ClearanceIsALowerBoundOnTheRealDistance) {
  // A free configuration with clearance c has the real (FCL) geometry at least c + margin apart: the premise of the
  // continuous check's step.
  std::uint64_t st = pavise_test::seed() ^ 0xC1EA;
  const std::size_t n = pavise_test::cases(3000);
  double tightest = 1e9;
  std::size_t free = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ArmConfig q = pavise_host::sample_config(st, world().lower_limits(), world().upper_limits());
    double c = 0.0;
    Status s;
    {
      pavise_test::NoHeapScope no_heap;
      s = pavise::configuration_clearance(q, 0.05, &c);
    }
    if (s != Status::kOk) continue;
    ++free;
    ASSERT_GE(c, 0.0);
    ASSERT_LE(c, 0.05);
    const double d = world().min_distance(q);
    ASSERT_GE(d, c + mm::kMargin - 1e-6) << "clearance " << c;
    tightest = std::min(tightest, d - c - mm::kMargin);
  }
  std::printf("[ clearance ] %zu free configurations: smallest FCL distance - (clearance + margin) = %.3g m\n", free,
              tightest);
  EXPECT_GT(free, n / 3);
}

// Segment i: a random start and an end within +-span per joint (a tenth of them long, +-1 rad), inside the limits.
std::pair<ArmConfig, ArmConfig> nth_segment(std::size_t i) {
  std::uint64_t st = pavise_test::seed() ^ (0x5E6ull + 0x9E3779B97F4A7C15ull * i);
  const ArmConfig lo = world().lower_limits(), hi = world().upper_limits();
  const double span = i % 10 == 9 ? 1.0 : 0.2;
  const ArmConfig a = pavise_host::sample_config(st, lo, hi);
  const ArmConfig b = pavise_host::sample_config(st, (a.array() - span).max(lo.array()).matrix(),
                                                 (a.array() + span).min(hi.array()).matrix());
  return {a, b};
}

TEST(MotionCheckVsFcl, RandomSegmentsNeverMiss) {
  // Straight joint-space segments within the soft limits, checked continuously at run time. The reference is the
  // tables' FCL segment check at 2.5 mm between checked states (4x finer than the tables' 1 cm); the 1 cm check
  // itself is reported too.
  const std::size_t n = pavise_test::cases(100000);
  std::vector<char> rt_free(n, 0);
  std::uint64_t free_samples = 0, n_rt_free = 0;
  std::uint32_t max_samples = 0, max_bound = 0;
  bool bounds_ok = true;
  {
    pavise_test::NoHeapScope no_heap;
    for (std::size_t i = 0; i < n; ++i) {
      const auto ab = nth_segment(i);
      const Segment seg{ab.first, ab.second};
      pavise::MotionCheckResult r;
      pavise::check_motion(&segment_sampler, &seg, 1.0, (seg.b - seg.a).cwiseAbs(), pavise::MotionCheckOptions{}, &r);
      rt_free[i] = r.status == Status::kOk;
      if (r.status != Status::kOk && r.status != Status::kInCollision) bounds_ok = false;
      if (r.work.samples > r.sample_bound || r.sample_bound > pavise::kMaxMotionSamples ||
          r.work.pair_tests > static_cast<std::uint64_t>(r.work.samples) * pavise::kMotionPairs ||
          r.work.gjk_iterations > static_cast<std::uint64_t>(r.work.exact_tests) * pavise::kMaxGjkIterations)
        bounds_ok = false;
      if (rt_free[i]) {
        ++n_rt_free;
        free_samples += r.work.samples;
      }
      max_samples = std::max(max_samples, r.work.samples);
      max_bound = std::max(max_bound, r.sample_bound);
    }
  }
  // FCL in parallel. The fine reference runs only where it decides something: a runtime-free segment (a miss?) or
  // a segment free at 1 cm (a false alarm?); elsewhere both say the segment collides.
  std::vector<char> coarse_free(n, 0), fine_free(n, 0);
  parallel_for(n, [&](int, std::size_t i) {
    const auto ab = nth_segment(i);
    coarse_free[i] = world().is_segment_valid(ab.first, ab.second);
    if (rt_free[i] || coarse_free[i]) fine_free[i] = fine_world().is_segment_valid(ab.first, ab.second);
  });
  std::size_t n_fine = 0, n_coarse = 0, misses = 0, alarms = 0, coarse_alarms = 0;
  for (std::size_t i = 0; i < n; ++i) {
    n_fine += fine_free[i];
    n_coarse += coarse_free[i];
    if (rt_free[i] && !fine_free[i]) {
      ++misses;
      ADD_FAILURE() << "runtime free, FCL in collision: segment " << i;
    }
    if (!rt_free[i] && fine_free[i]) ++alarms;
    if (!rt_free[i] && coarse_free[i]) ++coarse_alarms;
  }
  std::printf(
      "[ segments ] %zu random: FCL free at 2.5 mm %zu (at 1 cm %zu), runtime free %llu; misses %zu; false "
      "alarms %zu = %.3f %% of the FCL-free ones (vs the 1 cm check: %.3f %%)\n",
      n, n_fine, n_coarse, static_cast<unsigned long long>(n_rt_free), misses, alarms, pct(alarms, n_fine),
      pct(coarse_alarms, n_coarse));
  std::printf("    samples per free segment %.1f, most %u (largest worst-case bound %u)\n",
              per(free_samples, n_rt_free), max_samples, max_bound);
  EXPECT_EQ(misses, 0u);
  EXPECT_TRUE(bounds_ok) << "a check exceeded its counted bounds or ended with an unexpected status";
}

TEST(MotionCheckVsFcl, CatchesACollisionBetweenFreeSamples) {
  // The collision world's own example: end points, midpoint and 7 evenly spaced states are free, about 1 % of the
  // segment is not.
  JointVector a, b;
  a << -1.5, 0.7, -2.1, -1.6, -2.0, -1.9, 2.6;
  b << -2.1, 0.5, -1.3, -0.8, 2.4, -0.5, 1.8;
  for (int i = 0; i <= 8; ++i) ASSERT_TRUE(world().is_valid(a + (b - a) * (i / 8.0))) << i;
  ASSERT_FALSE(fine_world().is_segment_valid(a, b));
  const pavise::MotionCheckResult r = runtime_segment(a, b);
  EXPECT_EQ(r.status, Status::kInCollision);
  EXPECT_GT(r.collision_time, 0.0);
  EXPECT_LT(r.collision_time, 1.0);
  EXPECT_GE(r.pair, 0);
}

TEST(MotionCheckVsFcl, ShieldAxisPointingAtASphere) {
  // Found by the million-configuration suite: the shield's axis points almost exactly at the left shoulder sphere's
  // centre, and the rim touches it. The support point of a cylinder for such a nearly axial direction must stay on
  // the cylinder, or GJK's lower bound is no bound.
  for (const JointVector& q : {(JointVector() << 0.01984896667659708, 0.32026617757582876, -1.1381288811685994,
                                -1.5541289184529958, -0.46455392672491547, -1.67254010497193, -0.55747853344497589)
                                   .finished(),
                               (JointVector() << 0.2700151216347475, 0.24097141191246696, -0.79429060931451945,
                                -1.4398083466204037, -0.69430395640437537, -1.9484265854424563, 2.5384071702931523)
                                   .finished()}) {
    const auto rep = world().check(q);
    ASSERT_FALSE(rep.valid);
    EXPECT_EQ(rep.closest_pair, std::make_pair(std::string("l_shoulder_pan_link"), std::string("shield_link")));
    EXPECT_EQ(runtime_check(q), Status::kInCollision);
  }
}

// ---- near the real use: the default table ------------------------------------------------------------------------

struct TableStates {
  std::vector<JointVector> q;  // covered states' configurations (runtime IK rule), continuous joints as the IK gives
  std::vector<bool> direct;    // the straight segment from home was verified by the generator
};

const TableStates& table_states() {
  static const TableStates ts = [] {
    TableStates out;
    const pavise::Table& t = pavise::default_table();
    const pavise::JointMap jm = pavise::ik_joint_map_of(t.spec);
    const std::int32_t n_pitch = t.goal.pitch_max - t.goal.pitch_min + 1,
                       n_free = t.goal.free_max - t.goal.free_min + 1;
    const pavise::LatticeAxis& ay = t.spec.axis[pavise::kAxisY];
    const pavise::LatticeAxis& az = t.spec.axis[pavise::kAxisZ];
    const std::size_t stride = std::max<std::size_t>(1, t.state_count / pavise_test::cases(20000));
    std::uint32_t roll_rank_count = 0;
    for (int r = 0; r < 64; ++r) roll_rank_count += (t.goal.roll_mask >> r) & 1u;
    if (roll_rank_count != 1) return out;  // the decoding below assumes a single roll
    for (std::uint32_t cell = 0; cell < t.cell_count; ++cell) {
      const std::int32_t free_off = static_cast<std::int32_t>(cell) % n_free;
      const std::int32_t pitch_off = (static_cast<std::int32_t>(cell) / n_free) % n_pitch;
      const std::int32_t yaw_off = static_cast<std::int32_t>(cell) / n_free / n_pitch;
      for (std::uint32_t k = t.cell_begin[cell]; k < t.cell_begin[cell + 1]; ++k) {
        if (k % stride != 0) continue;
        const std::int32_t code = t.position_code[k];
        pavise::LatticeState s;
        s.i[pavise::kAxisZ] = static_cast<std::int16_t>(az.min_index + code % az.count);
        s.i[pavise::kAxisY] = static_cast<std::int16_t>(ay.min_index + (code / az.count) % ay.count);
        s.i[pavise::kAxisX] =
            static_cast<std::int16_t>(t.spec.axis[pavise::kAxisX].min_index + code / az.count / ay.count);
        int roll = 0;
        while (!((t.goal.roll_mask >> roll) & 1u)) ++roll;
        s.i[pavise::kAxisRoll] = static_cast<std::int16_t>(roll);
        s.i[pavise::kAxisPitch] = static_cast<std::int16_t>(t.goal.pitch_min + pitch_off);
        s.i[pavise::kAxisYaw] =
            static_cast<std::int16_t>((t.goal.yaw_first + yaw_off) % t.spec.axis[pavise::kAxisYaw].count);
        s.i[pavise::kAxisFree] = static_cast<std::int16_t>(t.goal.free_min + free_off);
        JointVector q;
        if (jm.fn(jm.context, s, &q) != Status::kOk) continue;
        out.q.push_back(q);
        out.direct.push_back((t.state_region[k] & pavise::kDirectHomePath) != 0);
      }
    }
    return out;
  }();
  return ts;
}

TEST(MotionCheckVsFcl, DefaultTableStatesAndSegments) {
  const TableStates& ts = table_states();
  ASSERT_GT(ts.q.size(), 1000u);
  const JointVector home = pavise::table_home(pavise::default_table());
  const pavise::MotionWorld mw = default_motion_world();
  std::size_t fcl_free = 0, alarms = 0, misses = 0;
  for (const JointVector& q : ts.q) {
    const bool f = default_world().is_valid(q);
    const bool r = runtime_check(q, nullptr, mw) == Status::kOk;
    fcl_free += f;
    alarms += f && !r;
    misses += r && !f;
  }
  // Segments the generator verified at 1 cm (home -> goal, straight, continuous joints the short way), and segments
  // between consecutive covered states of a cell (neighbouring goal positions); a subsample of each.
  std::size_t direct = 0, direct_alarms = 0, direct_misses = 0, nb = 0, nb_free = 0, nb_alarms = 0, nb_misses = 0;
  const std::size_t every = std::max<std::size_t>(1, ts.q.size() / pavise_test::cases(1000));
  for (std::size_t i = 0; i < ts.q.size(); i += every) {
    if (ts.direct[i]) {
      const JointVector goal = pavise::robot::unwrap_toward(home, ts.q[i]);
      const bool f = default_world().is_segment_valid(home, goal);
      const bool r = runtime_segment(home, goal, mw).status == Status::kOk;
      direct += f;
      direct_alarms += f && !r;
      direct_misses += r && !default_fine_world().is_segment_valid(home, goal);
    }
    if (i + 1 < ts.q.size()) {
      const JointVector b = pavise::robot::unwrap_toward(ts.q[i], ts.q[i + 1]);
      if ((b - ts.q[i]).cwiseAbs().maxCoeff() > 0.5) continue;  // another IK branch: not a neighbour
      ++nb;
      const bool f = default_fine_world().is_segment_valid(ts.q[i], b);
      const bool r = runtime_segment(ts.q[i], b, mw).status == Status::kOk;
      nb_free += f;
      nb_alarms += f && !r;
      nb_misses += r && !f;
    }
  }
  std::printf("[ default table ] %zu covered states: FCL free %zu, false alarms %zu = %.3f %%, misses %zu\n",
              ts.q.size(), fcl_free, alarms, pct(alarms, fcl_free), misses);
  std::printf(
      "[ default table ] %zu verified home -> goal segments (subsample): false alarms %zu = %.3f %%, misses %zu\n",
      direct, direct_alarms, pct(direct_alarms, direct), direct_misses);
  std::printf(
      "[ default table ] %zu segments between neighbouring states: FCL free %zu, false alarms %zu = %.3f %%, "
      "misses %zu\n",
      nb, nb_free, nb_alarms, pct(nb_alarms, nb_free), nb_misses);
  EXPECT_EQ(misses, 0u);
  EXPECT_EQ(direct_misses, 0u);
  EXPECT_EQ(nb_misses, 0u);
}

TEST(MotionCheckVsFcl, PlannedTrajectories) {
  // plan_block's trajectories (verified by the tables at 1 cm): how many the runtime accepts; each accepted one is
  // free for FCL every millisecond.
  pavise_host::ThrowSampler sampler(pavise_test::seed() ^ 0x7A);
  const std::size_t n = pavise_test::cases(300);
  std::size_t planned = 0, accepted = 0, misses = 0;
  std::uint64_t samples = 0;
  static pavise::Plan plan;
  for (std::size_t i = 0; i < n; ++i) {
    const pavise_host::Throw th = sampler.next();
    pavise::plan_block(pavise::default_table(), th.start, pavise::PlanOptions{}, &plan);
    if (!plan.has_plan) continue;
    ++planned;
    pavise::MotionCheckResult r;
    {
      pavise_test::NoHeapScope no_heap;
      // A left plan is checked in the mirror frame, as a replan of it would be.
      pavise::Trajectory t = plan.trajectory;
      if (plan.arm == pavise::Arm::kLeft) pavise::mirror_trajectory(plan.trajectory, &t);
      pavise::check_trajectory(default_motion_world(plan.arm), t, pavise::MotionCheckOptions{}, &r);
    }
    ASSERT_TRUE(r.status == Status::kOk || r.status == Status::kInCollision) << pavise::to_string(r.status);
    if (r.status != Status::kOk) continue;
    ++accepted;
    samples += r.work.samples;
    bool free = true;
    for (double t = 0.0; t <= plan.trajectory.duration && free; t += 0.001) {
      pavise::TrajectorySample s;
      ASSERT_EQ(pavise::sample(plan.trajectory, t, &s), Status::kOk);
      JointVector q = s.position;  // the host world checks a left configuration as its mirror image
      if (plan.arm == pavise::Arm::kLeft) pavise::mirror_joints(s.position, &q);
      free = default_world().is_valid(q);
    }
    misses += !free;
  }
  std::printf(
      "[ plans ] %zu planned trajectories of %zu throws: runtime accepts %zu (%.2f %%), %.1f samples each; "
      "misses %zu\n",
      planned, n, accepted, pct(accepted, planned), per(samples, accepted), misses);
  EXPECT_GT(planned, n / 4);
  EXPECT_EQ(misses, 0u);
}

// ---- (d) the two-arm world: the other arm at rest with its shield, either arm moving -------------------------------
// The reference is FCL on the true primitives (the URDF's padded shapes, posed by the collision world's own tree
// walk): for the right arm the tables' world of a two-arm table itself (its derived ACM); for the left arm, which
// the host world cannot move, every pair the runtime's mirror-frame check stands for, mapped back to the true
// robot (left twin against body or resting right arm), tested with fcl::collide on the true shapes. So the
// left-arm reference sees the four boxes that are 1 mm off their mirror images where they really are.

const pavise::Table& two_arm_table() {
  const pavise::Table* t = pavise::find_table("home_opt");
  EXPECT_NE(t, nullptr);
  return *t;
}

// The table's own world (left arm at other_arm_joints with its shield, its ACM derived as the generator does).
const CollisionWorld& two_arm_world() {
  static const CollisionWorld w{pavise_host::table_world_options(two_arm_table())};
  return w;
}

pavise::MotionWorld runtime_world(const pavise::Table& t, bool mirrored) {
  pavise::MotionWorld w;
  w.mirrored = mirrored;
  w.other_arm_tucked = false;
  for (int j = 0; j < 7; ++j) w.other_arm_joints(j) = t.other_arm_joints[j];
  return w;
}

const mm::Element& unified(int u) {
  return u < mm::kElementCount ? mm::kElements[u] : mm::kOtherArmElements[u - mm::kElementCount];
}

std::string two_arm_pair_name(std::int32_t k) {
  if (k < 0) return "-";
  return std::string(unified(mm::kTwoArmPairs[k].a).source) + " / " + unified(mm::kTwoArmPairs[k].b).source;
}

// The true robot's name of what a mirror-frame element stands for: a moving element is the left twin of its
// right primitive, the other arm's element the right primitive itself, a turret the other side's.
std::string swap_side(const std::string& n) {
  if (n.rfind("r_", 0) == 0) return "l_" + n.substr(2);
  if (n.rfind("l_shield_link/", 0) == 0) return n.substr(2);
  if (n.rfind("l_", 0) == 0) return "r_" + n.substr(2);
  if (n.rfind("shield_link/", 0) == 0) return "l_" + n;
  return n;
}
std::string true_name(int u) {
  const std::string n = unified(u).source;
  if (u < mm::kMovingElementCount || u >= mm::kElementCount) return swap_side(n);
  return n.find("turret") != std::string::npos ? swap_side(n) : n;
}

std::shared_ptr<fcl::CollisionGeometry<double>> fcl_shape(const pavise_host::PrimitiveInfo& p) {
  switch (p.shape) {
    case pavise_host::PrimitiveShape::kBox:
      return std::make_shared<fcl::Box<double>>(p.size.x(), p.size.y(), p.size.z());
    case pavise_host::PrimitiveShape::kCylinder:
      return std::make_shared<fcl::Cylinder<double>>(p.size.x(), p.size.z());
    case pavise_host::PrimitiveShape::kSphere:
      break;
  }
  return std::make_shared<fcl::Sphere<double>>(p.size.x());
}

// The true robot with the left arm moving and the right arm resting at `home`: each primitive's shape and pose.
// The left primitives come from a world with the left arm at the given joints (the world's tree walk on the URDF's
// left chain); the right ones from the tucked world's right arm posed at home.
struct TrueLeftScene {
  std::map<std::string, std::pair<std::shared_ptr<fcl::CollisionGeometry<double>>, Eigen::Isometry3d>> prims;
};

TrueLeftScene true_left_scene(const JointVector& left_q, const JointVector& home) {
  pavise_host::CollisionWorldOptions o;
  o.acm_source = pavise_host::AcmSource::kNone;
  o.left_arm_at_joints = true;
  for (int j = 0; j < 7; ++j) o.left_arm_joints[static_cast<std::size_t>(j)] = left_q(j);
  const CollisionWorld w(o);
  TrueLeftScene s;
  for (const auto& p : w.primitives()) {
    const Eigen::Isometry3d body =
        p.body < 0 ? Eigen::Isometry3d::Identity() : w.link_pose(home, pavise::arm_frame_link(p.body));
    s.prims[p.name] = {fcl_shape(p), body * p.offset};
  }
  return s;
}

// True if some pair the mirror-frame check stands for overlaps in the true robot (FCL); `which` gets its index.
bool true_left_collides(const TrueLeftScene& s, std::int32_t* which) {
  for (int k = 0; k < mm::kTwoArmPairCount; ++k) {
    const auto& a = s.prims.at(true_name(mm::kTwoArmPairs[k].a));
    const auto& b = s.prims.at(true_name(mm::kTwoArmPairs[k].b));
    fcl::CollisionObject<double> oa(a.first, a.second), ob(b.first, b.second);
    fcl::CollisionRequest<double> req;
    fcl::CollisionResult<double> res;
    if (fcl::collide(&oa, &ob, req, res) > 0) {
      *which = k;
      return true;
    }
  }
  return false;
}

TEST(TwoArmModel, PairsCoverEveryCheckedPairOfTheTablesWorld) {
  // Every primitive pair the two-arm table's world checks (its derived ACM removed) is a pair of the runtime's
  // two-arm world; the runtime checks more (every moving element against every element of the resting arm).
  std::set<std::pair<std::string, std::string>> model;
  for (const auto& p : mm::kTwoArmPairs) {
    ASSERT_LT(p.a, mm::kMovingElementCount);
    std::string a = unified(p.a).source, b = unified(p.b).source;
    if (b < a) std::swap(a, b);
    EXPECT_TRUE(model.insert({a, b}).second) << a << " / " << b;
  }
  const auto names = two_arm_world().checked_primitive_pair_names();
  for (const auto& pr : names)
    EXPECT_TRUE(model.count(pr)) << "not checked at run time: " << pr.first << " / " << pr.second;
  std::printf("[ two-arm pairs ] the table's world checks %zu primitive pairs, the runtime %d\n", names.size(),
              mm::kTwoArmPairCount);
  EXPECT_EQ(pavise::kMotionPairs, static_cast<std::uint32_t>(std::max(mm::kPairCount, mm::kTwoArmPairCount)));
  // The other arm's elements are the moving elements' twins at rest: same shape and sizes, no margin.
  for (int i = 0; i < mm::kOtherArmElementCount; ++i) {
    const mm::Element &o = mm::kOtherArmElements[i], &m = mm::kElements[i];
    EXPECT_EQ(o.shape, m.shape);
    EXPECT_EQ(o.body, m.body);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(o.half[c], m.half[c]);
    EXPECT_EQ(o.radius, m.radius - mm::kMargin + (m.shape == mm::kPoint ? 0.0 : 0.0)) << o.source;
    EXPECT_EQ(swap_side(m.source), o.source);
  }
}

TEST(TwoArmModel, TrueLeftSceneMatchesTheMirrorOfTheRightArm) {
  // The reference's own premise, checked: with both arms at mirror-image configurations, each left primitive is the
  // mirror image of its right twin up to the 1 mm of the four asymmetric boxes (docs/collision.md, "Mirror symmetry").
  std::uint64_t st = pavise_test::seed() ^ 0x2A2;
  for (int c = 0; c < 5; ++c) {
    const ArmConfig q = pavise_host::sample_config(st, world().lower_limits(), world().upper_limits());
    JointVector m;
    ASSERT_EQ(pavise::mirror_joints(q, &m), Status::kOk);
    const TrueLeftScene s = true_left_scene(m, q);
    double worst = 0.0;
    for (int i = 0; i < mm::kMovingElementCount; ++i) {
      const std::string r = mm::kElements[i].source, l = swap_side(r);
      const Eigen::Vector3d pr = s.prims.at(r).second.translation(), pl = s.prims.at(l).second.translation();
      worst = std::max(worst, (pl - Eigen::Vector3d(pr.x(), -pr.y(), pr.z())).norm());
    }
    EXPECT_LE(worst, 1e-3 + 1e-9);
    EXPECT_GE(worst, 1e-3 - 1e-9) << "the asymmetric boxes are 1 mm off their mirror images";
  }
}

// A random configuration of the suite's stream (right-arm joints; its mirror is a left-arm configuration).
TEST(TwoArmVsFcl, RandomConfigurationsOfEitherArmNeverMiss) {
  const pavise::Table& t = two_arm_table();
  JointVector home;
  for (int j = 0; j < 7; ++j) home(j) = t.home_joints[j];
  const std::size_t n = pavise_test::cases(100000), n_left = pavise_test::cases(4000);
  const pavise::MotionWorld right_w = runtime_world(t, false), left_w = runtime_world(t, true);
  // 1. The runtime (heap trap, this thread): right configurations in the true frame, left ones in the mirror frame.
  std::vector<char> rt_right(n, 0), rt_left(n_left, 0);
  pavise::MotionWork work;
  {
    pavise_test::NoHeapScope no_heap;
    for (std::size_t i = 0; i < n; ++i)
      rt_right[i] = pavise::check_configuration(right_w, nth_config(0x2A2A, i), &work) == Status::kOk;
    for (std::size_t i = 0; i < n_left; ++i)
      rt_left[i] = pavise::check_configuration(left_w, nth_config(0x2A2B, i), &work) == Status::kOk;
  }
  // 2. FCL: the table's world for the right arm; the true robot for the left arm at the mirror image.
  std::vector<char> ref_right(n, 0), ref_left(n_left, 0);
  std::vector<std::int32_t> left_pair(n_left, -1);
  parallel_for(n, [&](int, std::size_t i) { ref_right[i] = two_arm_world().is_valid(nth_config(0x2A2A, i)); });
  parallel_for(n_left, [&](int, std::size_t i) {
    JointVector ql;
    pavise::mirror_joints(nth_config(0x2A2B, i), &ql);
    ref_left[i] = !true_left_collides(true_left_scene(ql, home), &left_pair[i]);
  });
  std::size_t misses = 0, free_r = 0, alarms_r = 0, free_l = 0, alarms_l = 0;
  for (std::size_t i = 0; i < n; ++i) {
    free_r += ref_right[i];
    alarms_r += ref_right[i] && !rt_right[i];
    if (rt_right[i] && !ref_right[i]) ++misses, ADD_FAILURE() << "right arm: runtime free, FCL in collision";
  }
  for (std::size_t i = 0; i < n_left; ++i) {
    free_l += ref_left[i];
    alarms_l += ref_left[i] && !rt_left[i];
    if (rt_left[i] && !ref_left[i])
      ++misses, ADD_FAILURE() << "left arm: runtime free, FCL in collision: " << two_arm_pair_name(left_pair[i]);
  }
  std::printf(
      "[ two-arm configurations ] right arm: %zu random, FCL free %zu, false alarms %.2f %%; left arm (mirror frame, "
      "true geometry): %zu random, FCL free %zu, false alarms %.2f %%; misses %zu\n",
      n, free_r, pct(alarms_r, free_r), n_left, free_l, pct(alarms_l, free_l), misses);
  EXPECT_EQ(misses, 0u);
  EXPECT_GT(free_l, n_left / 4);
  EXPECT_LE(pct(alarms_r, free_r), 3.0);
  EXPECT_LE(pct(alarms_l, free_l), 3.0);
  EXPECT_LE(work.pair_tests, (n + n_left) * pavise::kMotionPairs);
}

TEST(TwoArmVsFcl, RandomSegmentsOfEitherArmNeverMiss) {
  // Straight segments (+-0.2 rad per joint) from free configurations; the reference checks states every 2.5 mm of
  // the motion bound (the table world's R_j), on the table's world (right) or the true robot (left).
  const pavise::Table& t = two_arm_table();
  JointVector home;
  for (int j = 0; j < 7; ++j) home(j) = t.home_joints[j];
  const std::size_t n = pavise_test::cases(3000), n_left = pavise_test::cases(100);
  std::vector<Segment> segs_r, segs_l;
  std::uint64_t st = pavise_test::seed() ^ 0x5E6;
  auto make = [&](std::vector<Segment>& out, std::size_t count) {
    while (out.size() < count) {
      Segment s;
      s.a = pavise_host::sample_config(st, world().lower_limits(), world().upper_limits());
      s.b = s.a;
      for (int j = 0; j < 7; ++j) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        s.b(j) += 0.4 * (static_cast<double>(st >> 11) * 0x1.0p-53 - 0.5);
      }
      out.push_back(s);
    }
  };
  make(segs_r, n);
  make(segs_l, n_left);
  const pavise::MotionWorld right_w = runtime_world(t, false), left_w = runtime_world(t, true);
  std::vector<char> rt_r(n, 0), rt_l(n_left, 0);
  {
    pavise_test::NoHeapScope no_heap;
    for (std::size_t i = 0; i < n + n_left; ++i) {
      const Segment& s = i < n ? segs_r[i] : segs_l[i - n];
      const JointVector speed = (s.b - s.a).cwiseAbs();
      pavise::MotionCheckResult r;
      pavise::check_motion(i < n ? right_w : left_w, &segment_sampler, &s, 1.0, speed, pavise::MotionCheckOptions{},
                           &r);
      (i < n ? rt_r[i] : rt_l[i - n]) = r.status == Status::kOk;
    }
  }
  std::vector<char> miss_r(n, 0), miss_l(n_left, 0);
  parallel_for(n, [&](int, std::size_t i) {
    if (!rt_r[i]) return;
    const Segment& s = segs_r[i];
    const int steps = std::max(1, static_cast<int>(std::ceil(two_arm_world().motion_bound(s.a, s.b) / 0.0025)));
    for (int k = 0; k <= steps && !miss_r[i]; ++k)
      miss_r[i] = !two_arm_world().is_valid(s.a + (s.b - s.a) * (static_cast<double>(k) / steps));
  });
  parallel_for(n_left, [&](int, std::size_t i) {
    if (!rt_l[i]) return;
    const Segment& s = segs_l[i];
    const int steps = std::max(1, static_cast<int>(std::ceil(two_arm_world().motion_bound(s.a, s.b) / 0.0025)));
    for (int k = 0; k <= steps && !miss_l[i]; ++k) {
      JointVector ql;
      pavise::mirror_joints(s.a + (s.b - s.a) * (static_cast<double>(k) / steps), &ql);
      std::int32_t pair = -1;
      miss_l[i] = true_left_collides(true_left_scene(ql, home), &pair);
    }
  });
  std::size_t acc_r = 0, acc_l = 0, misses = 0;
  for (std::size_t i = 0; i < n; ++i) acc_r += rt_r[i], misses += miss_r[i];
  for (std::size_t i = 0; i < n_left; ++i) acc_l += rt_l[i], misses += miss_l[i];
  std::printf(
      "[ two-arm segments ] right: %zu of %zu accepted; left (mirror frame): %zu of %zu accepted; "
      "reference every 2.5 mm; misses %zu\n",
      acc_r, n, acc_l, n_left, misses);
  EXPECT_EQ(misses, 0u);
  EXPECT_GT(acc_l, n_left / 5);
}

TEST(TwoArmVsFcl, RefusesWhatTheModelCannotRepresent) {
  pavise::MotionWorld w;
  w.mirrored = true;  // the tucked world has no mirror image in the model
  const JointVector q = JointVector::Zero();
  EXPECT_EQ(pavise::check_configuration(w, q), Status::kInvalidInput);
  w.other_arm_tucked = false;
  w.other_arm_joints(3) = std::nan("");
  EXPECT_EQ(pavise::check_configuration(w, q), Status::kInvalidInput);
  pavise::MotionCheckResult r;
  EXPECT_EQ(pavise::check_motion(w, &segment_sampler, nullptr, 1.0, JointVector::Zero(), {}, &r),
            Status::kInvalidInput);
  EXPECT_EQ(pavise::motion_speed_bound(pavise::MotionWorld{true, true, JointVector::Zero()}, JointVector::Ones()), 0.0);
}

}  // namespace
