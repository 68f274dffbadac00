// Collision world (host_tools/lib/collision_world.*): link poses against the runtime FK, known colliding and free
// configurations, the tucked left arm, determinism, prefilter exactness, distance sign, the segment check and its
// resolution bound, and the committed allowed-collision list. See docs/collision.md.
#include <gtest/gtest.h>

#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "cases.hpp"
#include "collision_world.hpp"

namespace {

using pavise_host::ArmConfig;
using pavise_host::CollisionWorld;

const CollisionWorld& world() {
  static const CollisionWorld w{[] {
    pavise_host::CollisionWorldOptions o;
    o.acm_source = pavise_host::AcmSource::kFile;  // the committed ACM must match the URDF
    return o;
  }()};
  return w;
}

ArmConfig cfg(std::initializer_list<double> v) {
  ArmConfig q;
  int i = 0;
  for (double x : v) q(i++) = x;
  return q;
}

bool has_pair(const pavise_host::CollisionReport& r, const std::string& a, const std::string& b) {
  const auto p = a < b ? std::make_pair(a, b) : std::make_pair(b, a);
  return std::find(r.colliding_pairs.begin(), r.colliding_pairs.end(), p) != r.colliding_pairs.end();
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CollisionWorld, LinkPosesMatchRuntimeFk) {
  const CollisionWorld& w = world();
  std::uint64_t st = pavise_test::seed() ^ 0x11;
  const std::size_t n = pavise_test::cases(2000);
  double worst_p = 0.0, worst_r = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    const ArmConfig q = pavise_host::sample_config(st, w.lower_limits(), w.upper_limits());
    pavise::ArmPoses fk;
    ASSERT_EQ(pavise::arm_poses(q, &fk), pavise::Status::kOk);
    for (int f = 0; f < pavise::kArmFrames; ++f) {
      const Eigen::Isometry3d t = w.link_pose(q, pavise::arm_frame_link(f));
      worst_p = std::max(worst_p, (t.translation() - fk.frames[f].position).norm());
      worst_r = std::max(worst_r, (t.linear() - fk.frames[f].rotation).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst_p, 1e-12);
  EXPECT_LT(worst_r, 1e-12);
}

TEST(CollisionWorld, ForearmThroughTorso) {
  const auto r = world().check(cfg({0.5, 0.3, -1.57, -2.1, 0, -0.1, 0}));
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has_pair(r, "r_forearm_link", "torso_lift_link"));
  EXPECT_LT(r.min_distance, -0.05);
}

TEST(CollisionWorld, ShieldInsideHead) {
  const auto r = world().check(cfg({0, -0.35, 0, -1.9, 0, -1.2, 0}));
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has_pair(r, "head_pan_link", "shield_link"));
  EXPECT_LT(r.min_distance, -0.05);
}

TEST(CollisionWorld, GripperInBase) {
  const auto r = world().check(cfg({-0.9, 0.8, -2.4, -1.2, -1.7, -1.1, 0.1}));
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has_pair(r, "base_link", "r_gripper_palm_link"));
  EXPECT_LT(r.min_distance, -0.05);
}

TEST(CollisionWorld, KnownFreeConfigurations) {
  // Straight ahead (elbow and wrist at their soft limits nearest straight), slightly bent, and the right arm
  // "untucked" of pr2.md §2 with the shoulder lifted from 1.0 to 0.6 (see PublishedUntuckedTouchesTuckedLeftArm).
  for (const ArmConfig& q :
       {cfg({0, 0, 0, -0.15, 0, -0.1, 0}), cfg({0, 0, 0, -0.5, 0, -0.3, 0}), cfg({-0.4, 0.6, 0, -2.05, 0, -0.1, 0})}) {
    const auto r = world().check(q);
    EXPECT_TRUE(r.valid) << q.transpose();
    EXPECT_GT(r.min_distance, 0.01) << q.transpose();
    EXPECT_TRUE(world().is_valid(q));
  }
}

TEST(CollisionWorld, PublishedUntuckedTouchesTuckedLeftArm) {
  // pr2.md §2 "right untucked" was published for both arms untucked; with the left arm tucked, the padded model has
  // the right elbow/upper arm in the tucked left gripper (and nothing else).
  const auto r = world().check(cfg({-0.4, 1.0, 0.0, -2.05, 0.0, -0.1, 0.0}));
  EXPECT_FALSE(r.valid);
  for (const auto& p : r.colliding_pairs) EXPECT_EQ(p.first, "l_gripper_palm_link");
}

TEST(CollisionWorld, TuckedLeftArmBlocksRightWorkspace) {
  const CollisionWorld& w = world();
  // The tucked left wrist centre sits where pr2.md §2 derives it: (0.118, -0.114, 0.373) in base_link at torso 0.
  const double torso = w.fixed_joint_values().at("torso_lift_joint");
  const Eigen::Vector3d wrist = w.link_pose(ArmConfig::Zero(), "l_wrist_flex_link").translation();
  EXPECT_NEAR(wrist.x(), 0.118, 2e-3);
  EXPECT_NEAR(wrist.y(), -0.114, 2e-3);
  EXPECT_NEAR(wrist.z(), 0.373 + 0.051 + torso, 2e-3);
  EXPECT_FALSE(w.link_moves("l_forearm_link"));
  // A right-arm configuration reaching down across the front of the torso into the tucked left forearm.
  const auto r = w.check(cfg({-0.4, 1.0, -1.7, -1.9, 0.9, -1.3, 1.2}));
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has_pair(r, "l_forearm_link", "r_forearm_link"));
}

// The left arm at the mirror image M q of a right-arm configuration q (pan and the three rolls negated): every
// left link must be the reflection through the x-z plane of its right twin, as the URDF's own left chain gives it.
TEST(CollisionWorld, LeftArmAtTheMirrorIsTheReflectionOfTheRightArm) {
  std::uint64_t st = pavise_test::seed() ^ 0x51;
  const Eigen::Matrix3d s = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  const char* links[] = {"shoulder_pan_link", "shoulder_lift_link", "upper_arm_link",  "elbow_flex_link",
                         "forearm_link",      "wrist_flex_link",    "wrist_roll_link", "gripper_tool_frame"};
  for (int c = 0; c < 20; ++c) {
    const ArmConfig q = pavise_host::sample_config(st, world().lower_limits(), world().upper_limits());
    pavise_host::CollisionWorldOptions o;
    o.left_arm_at_joints = true;
    o.left_arm_joints = {-q(0), q(1), -q(2), q(3), -q(4), q(5), -q(6)};
    o.acm_source = pavise_host::AcmSource::kNone;  // only poses are compared here
    const CollisionWorld w(o);
    for (const char* l : links) {
      const Eigen::Isometry3d r = w.link_pose(q, std::string("r_") + l);
      const Eigen::Isometry3d m = w.link_pose(q, std::string("l_") + l);
      EXPECT_LT((m.translation() - s * r.translation()).norm(), 1e-12) << l;
      EXPECT_LT((m.linear() - s * r.linear() * s).norm(), 1e-12) << l;
    }
    const Eigen::Isometry3d rs = w.link_pose(q, "shield_link"), ls = w.link_pose(q, "l_shield_link");
    EXPECT_LT((ls.translation() - s * rs.translation()).norm(), 1e-12);
    EXPECT_LT((ls.linear() - s * rs.linear() * s).norm(), 1e-12);
  }
}

// A home with the shield on the mid-plane (the paper's homes: y = 0) cannot rest both arms at mirrored homes: the
// two shields overlap. The tucked world has no left shield at all, so the same configuration is free there.
TEST(CollisionWorld, ShieldsOfMirroredCentredHomesOverlap) {
  pavise::JointVector home;
  pavise::Pose target;
  target.position = pavise::Vec3(0.7, 0.0, 0.9);
  target.rotation = pavise::Mat3::Identity();
  bool found = false;
  for (int i = 0; i <= 100 && !found; ++i) {
    if (pavise::ik_selected(target, -3.75 + 0.044 * i, &home) != pavise::Status::kOk) continue;
    found = world().is_valid(home);
  }
  ASSERT_TRUE(found);
  pavise_host::CollisionWorldOptions o;
  o.left_arm_at_joints = true;
  o.left_arm_joints = {-home(0), home(1), -home(2), home(3), -home(4), home(5), -home(6)};
  const CollisionWorld w(o);
  EXPECT_NE(w.acm().key, world().acm().key);
  const auto r = w.check(home);
  EXPECT_FALSE(r.valid);
  EXPECT_TRUE(has_pair(r, "l_shield_link", "shield_link"));
}

TEST(CollisionWorld, LeftArmOutsideItsLimitsIsRefused) {
  pavise_host::CollisionWorldOptions o;
  o.left_arm_at_joints = true;
  o.left_arm_joints = {-1.0, 0.5, 0.0, -1.0, 0.0, -1.0, 0.0};  // pan -1.0: below the left pan's hard limit -0.7146
  o.acm_source = pavise_host::AcmSource::kNone;
  EXPECT_THROW(CollisionWorld{o}, std::runtime_error);
  o.left_arm_joints[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CollisionWorld{o}, std::runtime_error);
  o.left_arm_joints[0] = 0.3;
  EXPECT_NO_THROW(CollisionWorld{o});
}

TEST(CollisionWorld, DeterministicAndOrderIndependent) {
  const CollisionWorld& w = world();
  const CollisionWorld w2{[] {
    pavise_host::CollisionWorldOptions o;
    o.acm_source = pavise_host::AcmSource::kFile;
    return o;
  }()};
  std::uint64_t st = pavise_test::seed() ^ 0x22;
  std::vector<ArmConfig> qs;
  for (std::size_t c = 0; c < pavise_test::cases(1000); ++c)
    qs.push_back(pavise_host::sample_config(st, w.lower_limits(), w.upper_limits()));
  std::vector<pavise_host::CollisionReport> fwd;
  for (const auto& q : qs) fwd.push_back(w.check(q));
  for (std::size_t i = qs.size(); i-- > 0;) {
    const auto r = w2.check(qs[i]);
    EXPECT_EQ(r.valid, fwd[i].valid);
    EXPECT_EQ(r.min_distance, fwd[i].min_distance);  // bitwise
    EXPECT_EQ(r.colliding_pairs, fwd[i].colliding_pairs);
    EXPECT_EQ(w.is_valid(qs[i]), fwd[i].valid);
    EXPECT_TRUE(std::is_sorted(r.colliding_pairs.begin(), r.colliding_pairs.end()));
  }
}

TEST(CollisionWorld, ThreadsGiveTheSameAnswers) {
  // The generator checks from both cores at once: const calls share no mutable state.
  const CollisionWorld& w = world();
  std::uint64_t st = pavise_test::seed() ^ 0x66;
  std::vector<ArmConfig> qs;
  for (std::size_t c = 0; c < pavise_test::cases(2000); ++c)
    qs.push_back(pavise_host::sample_config(st, w.lower_limits(), w.upper_limits()));
  std::vector<char> serial(qs.size()), par(qs.size());
  std::vector<double> serial_d(qs.size()), par_d(qs.size());
  for (std::size_t i = 0; i < qs.size(); ++i) {
    serial[i] = w.is_valid(qs[i]);
    serial_d[i] = w.min_distance(qs[i]);
  }
  auto worker = [&](std::size_t first) {
    for (std::size_t i = first; i < qs.size(); i += 2) {
      par[i] = w.is_valid(qs[i]);
      par_d[i] = w.min_distance(qs[i]);
    }
  };
  std::thread t0(worker, 0), t1(worker, 1);
  t0.join();
  t1.join();
  EXPECT_EQ(serial, par);
  EXPECT_EQ(serial_d, par_d);
}

TEST(CollisionWorld, RejectsNonFiniteInput) {
  ArmConfig q = ArmConfig::Zero();
  q(3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)world().is_valid(q), std::invalid_argument);
  EXPECT_THROW((void)world().check_segment(ArmConfig::Zero(), q), std::exception);
}

TEST(CollisionWorld, PrefilterIsExactAndBooleanAgreesWithDistanceSign) {
  const CollisionWorld& w = world();
  const CollisionWorld raw{[] {
    pavise_host::CollisionWorldOptions o;
    o.acm_source = pavise_host::AcmSource::kFile;
    o.prefilter = false;
    return o;
  }()};
  std::uint64_t st = pavise_test::seed() ^ 0x33;
  std::size_t n_valid = 0, n_invalid = 0;
  for (std::size_t c = 0; c < pavise_test::cases(2000); ++c) {
    const ArmConfig q = pavise_host::sample_config(st, w.lower_limits(), w.upper_limits());
    const bool fast = w.is_valid(q);
    const auto full = raw.check(q);  // every pair through FCL collide + FCL signed distance, no pruning
    ASSERT_EQ(fast, full.valid) << q.transpose();
    EXPECT_EQ(w.check(q).colliding_pairs, full.colliding_pairs);
    EXPECT_EQ(w.min_distance(q), full.min_distance);
    // FCL's GJK/EPA distance and its boolean test may disagree within their tolerances at grazing contact.
    if (std::abs(full.min_distance) > 1e-6) {
      EXPECT_EQ(fast, full.min_distance > 0.0) << q.transpose();
    }
    (fast ? n_valid : n_invalid)++;
  }
  EXPECT_GT(n_valid, 0u);
  EXPECT_GT(n_invalid, 0u);
}

TEST(CollisionWorld, SegmentCatchesCollisionBetweenFreeSamples) {
  const CollisionWorld& w = world();
  // Found by search: end points, the midpoint and 7 evenly spaced states are free; about 1 % of the segment is not.
  const ArmConfig a = cfg({-1.5, 0.7, -2.1, -1.6, -2.0, -1.9, 2.6});
  const ArmConfig b = cfg({-2.1, 0.5, -1.3, -0.8, 2.4, -0.5, 1.8});
  for (int i = 0; i <= 8; ++i) ASSERT_TRUE(w.is_valid(a + (b - a) * (i / 8.0))) << i;
  const auto r = w.check_segment(a, b);
  EXPECT_FALSE(r.valid);
  EXPECT_GT(r.first_invalid_t, 0.0);
  EXPECT_LT(r.first_invalid_t, 1.0);
  EXPECT_FALSE(w.is_valid(a + (b - a) * r.first_invalid_t));
  EXPECT_FALSE(w.is_segment_valid(a, b));
  EXPECT_FALSE(w.is_segment_valid(b, a));
  // A free segment is checked completely: N + 1 states.
  const ArmConfig c = cfg({0, 0, 0, -0.5, 0, -0.3, 0}), d = cfg({-0.4, 0.6, 0, -2.05, 0, -0.1, 0});
  const auto rf = w.check_segment(c, d);
  EXPECT_TRUE(rf.valid);
  EXPECT_EQ(rf.states_checked, rf.steps + 1);
}

TEST(CollisionWorld, SegmentResolutionBoundHolds) {
  // Between consecutive checked states no sampled point of the arm/shield travels more than the resolution.
  const CollisionWorld& w = world();
  const double res = w.options().motion_resolution;
  struct Probe {
    const char* link;
    Eigen::Vector3d p;
  };
  const std::vector<Probe> probes = {{"shield_link", {0.01, 0.09, 0}},
                                     {"shield_link", {-0.01, -0.09 * 0.7071, 0.09 * 0.7071}},
                                     {"r_gripper_palm_link", {0.209, 0.07, 0.038}},
                                     {"r_gripper_palm_link", {0.209, -0.07, -0.038}},
                                     {"r_elbow_flex_link", {0.103, 0.056, 0.09}},
                                     {"r_upper_arm_link", {0.494, 0.108, 0}},
                                     {"r_shoulder_lift_link", {0.132, 0.086, 0.137}}};
  std::uint64_t st = pavise_test::seed() ^ 0x44;
  double worst = 0.0;
  for (std::size_t c = 0; c < pavise_test::cases(40); ++c) {
    const ArmConfig a = pavise_host::sample_config(st, w.lower_limits(), w.upper_limits());
    const ArmConfig b = pavise_host::sample_config(st, w.lower_limits(), w.upper_limits());
    const int n = w.segment_steps(a, b);
    for (int i = 0; i < n; i += std::max(1, n / 16)) {
      double path = 0.0;
      constexpr int kSub = 32;
      for (const Probe& pr : probes) {
        double len = 0.0;
        Eigen::Vector3d prev = w.link_pose(a + (b - a) * (double(i) / n), pr.link) * pr.p;
        for (int k = 1; k <= kSub; ++k) {
          const double t = (i + double(k) / kSub) / n;
          const Eigen::Vector3d cur = w.link_pose(a + (b - a) * t, pr.link) * pr.p;
          len += (cur - prev).norm();
          prev = cur;
        }
        path = std::max(path, len);
      }
      worst = std::max(worst, path);
    }
  }
  EXPECT_LE(worst, res);
  EXPECT_GT(worst, 0.2 * res);  // the bound is conservative, not vacuous
}

TEST(AllowedCollisions, CommittedFileIsCurrentAndReproducible) {
  const CollisionWorld& w = world();
  const std::string text = read(pavise_host::default_acm_path());
  const auto file = pavise_host::acm_from_json(text);
  ASSERT_EQ(file.key, w.acm().key) << "URDF or parameters changed: rerun `pavise derive-acm`";
  // Byte-identical re-derivation with the file's own sample count and seed.
  const auto again = w.derive_acm(file.samples, file.seed, file.never_margin);
  EXPECT_EQ(pavise_host::acm_to_json(again, "host_tools/robot/pr2_shield.urdf"), text) << "rerun `pavise derive-acm`";
}

TEST(AllowedCollisions, SmallerIndependentSampleAgrees) {
  const CollisionWorld& w = world();
  const auto& file = w.acm();
  const auto small = w.derive_acm(pavise_test::cases(5000), pavise_test::seed() ^ 0x55, file.never_margin);
  std::map<std::pair<std::string, std::string>, pavise_host::AcmReason> s;
  for (const auto& e : small.entries) s[{e.a, e.b}] = e.reason;
  std::size_t never = 0;
  for (const auto& e : file.entries) {
    auto it = s.find({e.a, e.b});
    ASSERT_NE(it, s.end()) << e.a << " " << e.b << " " << pavise_host::to_string(e.reason);
    // Structural reasons are exact; 'never' must survive a fresh sample + refinement; 'always' must still collide
    // in every fresh sample.
    EXPECT_EQ(it->second, e.reason) << e.a << " " << e.b;
    never += e.reason == pavise_host::AcmReason::kNever;
  }
  EXPECT_GT(never, 0u);
}

}  // namespace
