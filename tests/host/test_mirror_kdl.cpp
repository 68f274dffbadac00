// The left arm's FK and IK (through the mirror map, mirror.hpp) against KDL on the URDF's own left chain
// (host_tools/robot/pr2_shield.urdf: torso_lift_link -> l_shoulder_pan_link ... l_gripper_tool_frame, shoulder pan
// origin y = +0.188). The URDF models the left arm at rest: each l_* arm joint is fixed, its origin carrying the
// rest angle as one elementary rotation about that joint's axis. The test reads the file with urdfdom, checks that
// form, and turns every l_* arm joint back into the movable joint it stands for (its axis is the right arm's: the
// PR2's arms share the axes; rotation removed from the origin), then appends the shield mount to
// l_gripper_tool_frame and lets kdl_parser build the chain. Nothing of the runtime's mirror map enters the reference:
// the left shoulder's offset and every other origin come from the file's l_* joints.
// If the URDF ever models the left arm with movable joints, they are used as they stand.
#include <pavise/mirror.hpp>
#include <pavise/robot.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"

#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

namespace {

using pavise::Arm;
using pavise::JointVector;
using pavise::Pose;
using pavise::Status;

const std::string kUrdf = std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf";
const std::array<const char*, 7> kLeftJoints = {
    "l_shoulder_pan_joint", "l_shoulder_lift_joint", "l_upper_arm_roll_joint", "l_elbow_flex_joint",
    "l_forearm_roll_joint", "l_wrist_flex_joint",    "l_wrist_roll_joint"};

// The left arm's soft limits as the PR2 URDF states them (pr2.md §2), for sampling.
constexpr double kPi = 3.14159265358979323846;
const double kLeftSoftLower[7] = {0.78539816339744831 - 1.35, -0.3536, -0.65, -2.1213, -kPi, -2.0, -kPi};
const double kLeftSoftUpper[7] = {0.78539816339744831 + 1.35, 1.2963, 3.75, -0.15, kPi, -0.1, kPi};

std::string right_name(const std::string& left) { return "r" + left.substr(1); }

struct KdlLeftArm {
  KDL::Chain chain;              // base_footprint -> l_shield_link: torso_lift_joint + the 7 left arm joints
  std::array<double, 7> rest{};  // the URDF's rest angles of the left arm [rad]
  bool was_fixed = false;

  KdlLeftArm() {
    urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kUrdf);
    if (!model) {
      ADD_FAILURE() << "urdfdom cannot read " << kUrdf;
      return;
    }
    for (std::size_t i = 0; i < kLeftJoints.size(); ++i) {
      auto it = model->joints_.find(kLeftJoints[i]);
      auto rt = model->joints_.find(right_name(kLeftJoints[i]));
      if (it == model->joints_.end() || rt == model->joints_.end()) {
        ADD_FAILURE() << "no joint " << kLeftJoints[i] << " or its right twin";
        return;
      }
      urdf::Joint& l = *it->second;
      const urdf::Joint& r = *rt->second;
      if (l.type != urdf::Joint::FIXED) continue;  // already movable: use as it stands
      was_fixed = true;
      // The rest angle: the origin's rotation must be one elementary rotation about the right twin's axis.
      const urdf::Rotation& o = l.parent_to_joint_origin_transform.rotation;
      const urdf::Vector3& a = r.axis;
      const double vec[3] = {o.x, o.y, o.z};
      const double axis[3] = {a.x, a.y, a.z};
      int k = -1;
      for (int c = 0; c < 3; ++c)
        if (std::fabs(axis[c]) == 1.0) k = c;
      if (k < 0) {
        ADD_FAILURE() << "axis of " << r.name << " is not a coordinate axis";
        return;
      }
      for (int c = 0; c < 3; ++c)
        if (c != k && std::fabs(vec[c]) > 1e-12) ADD_FAILURE() << l.name << ": rpy is not about the joint's axis";
      const double angle = 2.0 * std::atan2(vec[k], o.w);  // quaternion of a rotation about coordinate axis k
      rest[i] = axis[k] * angle;
      l.type = r.type;
      l.axis = r.axis;
      l.parent_to_joint_origin_transform.rotation.setFromRPY(0.0, 0.0, 0.0);
      l.limits = r.limits;  // kinematics only: KDL ignores limits
    }
    if (model->getLink("l_shield_link")) {  // the URDF's own left shield
      KDL::Tree tree;
      if (!kdl_parser::treeFromUrdfModel(*model, tree)) ADD_FAILURE() << "kdl_parser rejects the left-arm model";
      if (!tree.getChain("base_footprint", "l_shield_link", chain)) ADD_FAILURE() << "no chain to l_shield_link";
      return;
    }
    // The shield on the left arm: the right mount mirrored (the default mount, 0.04 m along the tool x axis, is its
    // own mirror image; the check below makes the test refuse a mount it would have to mirror).
    auto mount = model->joints_.find("shield_joint");
    if (mount == model->joints_.end()) {
      ADD_FAILURE() << "no shield_joint";
      return;
    }
    const urdf::Pose& m = mount->second->parent_to_joint_origin_transform;
    double mr, mp, my;
    m.rotation.getRPY(mr, mp, my);
    EXPECT_EQ(m.position.y, 0.0);
    EXPECT_EQ(mr, 0.0);
    EXPECT_EQ(my, 0.0);
    auto shield = std::make_shared<urdf::Link>();
    shield->name = "l_shield_link";
    auto sj = std::make_shared<urdf::Joint>();
    sj->name = "l_shield_joint";
    sj->type = urdf::Joint::FIXED;
    sj->parent_link_name = "l_gripper_tool_frame";
    sj->child_link_name = "l_shield_link";
    sj->parent_to_joint_origin_transform = m;
    model->links_[shield->name] = shield;
    model->joints_[sj->name] = sj;
    auto tool = model->links_.find("l_gripper_tool_frame");
    if (tool == model->links_.end()) {
      ADD_FAILURE() << "no l_gripper_tool_frame";
      return;
    }
    shield->setParent(tool->second);
    shield->parent_joint = sj;
    tool->second->child_links.push_back(shield);
    tool->second->child_joints.push_back(sj);
    KDL::Tree tree;
    if (!kdl_parser::treeFromUrdfModel(*model, tree)) ADD_FAILURE() << "kdl_parser rejects the left-arm model";
    if (!tree.getChain("base_footprint", "l_shield_link", chain)) ADD_FAILURE() << "no chain to l_shield_link";
  }
  KDL::JntArray joints(const JointVector& q) const {
    KDL::JntArray j(chain.getNrOfJoints());
    j(0) = pavise::pr2::kTorsoLift;
    for (int i = 0; i < 7; ++i) j(static_cast<unsigned>(i + 1)) = q(i);
    return j;
  }
  int segment(const std::string& link) const {
    for (unsigned i = 0; i < chain.getNrOfSegments(); ++i)
      if (chain.getSegment(i).getName() == link) return static_cast<int>(i);
    return -1;
  }
};

Pose to_pose(const KDL::Frame& f) {
  Pose p;
  p.position = pavise::Vec3(f.p.x(), f.p.y(), f.p.z());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) p.rotation(r, c) = f.M(r, c);
  return p;
}

double angle_between(const pavise::Mat3& a, const pavise::Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

JointVector random_left(std::mt19937_64& rng) {
  JointVector q;
  for (int i = 0; i < 7; ++i) q(i) = std::uniform_real_distribution<double>(kLeftSoftLower[i], kLeftSoftUpper[i])(rng);
  return q;
}

// The left link of an ArmFrame: the right arm's link name with l_ for r_ (shield_link -> l_shield_link).
std::string left_link(int frame) {
  const std::string r = pavise::arm_frame_link(frame);
  if (r == pavise::pr2::kShieldLink) return "l_shield_link";
  return "l" + r.substr(1);
}

TEST(MirrorKdl, LeftChainHasTheExpectedJoints) {
  KdlLeftArm arm;
  ASSERT_EQ(arm.chain.getNrOfJoints(), 8u);
  for (int f = 0; f < pavise::kArmFrames; ++f) EXPECT_GE(arm.segment(left_link(f)), 0) << left_link(f);
  // The rest pose the URDF holds the left arm at is inside the left arm's hard limits (the tucked pose's wrist flex
  // lies 3.8 mrad beyond the soft limit, pr2.md §2), which is the mirror image of the right arm's limits.
  if (arm.was_fixed) {
    std::printf("URDF left rest pose: %.7g %.7g %.7g %.7g %.7g %.7g %.7g\n", arm.rest[0], arm.rest[1], arm.rest[2],
                arm.rest[3], arm.rest[4], arm.rest[5], arm.rest[6]);
  }
}

TEST(MirrorKdl, LeftLimitsAreTheUrdfs) {
  // A URDF with a movable left arm states its limits: the soft (safety controller) limits must be the mirror map's.
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kUrdf);
  ASSERT_TRUE(model);
  const JointVector lo = pavise::soft_lower(Arm::kLeft), hi = pavise::soft_upper(Arm::kLeft);
  int checked = 0;
  for (std::size_t i = 0; i < kLeftJoints.size(); ++i) {
    const urdf::JointConstSharedPtr j = model->getJoint(kLeftJoints[i]);
    ASSERT_TRUE(j) << kLeftJoints[i];
    if (j->type != urdf::Joint::REVOLUTE || !j->safety) continue;
    EXPECT_NEAR(j->safety->soft_lower_limit, lo(static_cast<int>(i)), 1e-12) << kLeftJoints[i];
    EXPECT_NEAR(j->safety->soft_upper_limit, hi(static_cast<int>(i)), 1e-12) << kLeftJoints[i];
    ++checked;
  }
  std::printf("%d left soft limits checked against the URDF\n", checked);
}

TEST(MirrorKdl, LeftForwardKinematicsAgrees) {
  KdlLeftArm arm;
  KDL::ChainFkSolverPos_recursive fk(arm.chain);
  int seg[pavise::kArmFrames];
  for (int f = 0; f < pavise::kArmFrames; ++f) seg[f] = arm.segment(left_link(f));
  std::mt19937_64 rng(pavise_test::seed() ^ 0x1ef7);
  const std::size_t n = pavise_test::cases(100000);
  double worst_p = 0.0, worst_r = 0.0, worst_link_p = 0.0, worst_link_r = 0.0;
  for (std::size_t c = 0; c < n; ++c) {
    JointVector q = random_left(rng);
    if (c % 2) {
      std::uniform_real_distribution<double> u(-kPi, kPi);
      for (int i = 0; i < 7; ++i) q(i) = u(rng);
    }
    const KDL::JntArray j = arm.joints(q);
    KDL::Frame tip;
    ASSERT_GE(fk.JntToCart(j, tip), 0);
    const Pose ref = to_pose(tip);
    Pose got;
    pavise::ArmPoses poses;
    {
      pavise_test::NoHeapScope no_heap;
      ASSERT_EQ(pavise::shield_pose(Arm::kLeft, q, &got), Status::kOk);
      ASSERT_EQ(pavise::arm_poses(Arm::kLeft, q, &poses), Status::kOk);
    }
    worst_p = std::max(worst_p, (got.position - ref.position).norm());
    worst_r = std::max(worst_r, angle_between(got.rotation, ref.rotation));
    if (c % 16 == 0) {
      for (int f = 0; f < pavise::kArmFrames; ++f) {
        KDL::Frame lf;
        ASSERT_GE(fk.JntToCart(j, lf, seg[f] + 1), 0);
        const Pose lr = to_pose(lf);
        worst_link_p = std::max(worst_link_p, (poses.frames[f].position - lr.position).norm());
        worst_link_r = std::max(worst_link_r, angle_between(poses.frames[f].rotation, lr.rotation));
      }
    }
  }
  std::printf(
      "left FK vs KDL over %zu configurations: shield max %.3g m / %.3g rad; link frames max %.3g m / %.3g rad\n", n,
      worst_p, worst_r, worst_link_p, worst_link_r);
  EXPECT_LE(worst_p, 1e-12);
  EXPECT_LE(worst_r, 1e-12);
  EXPECT_LE(worst_link_p, 1e-12);
  EXPECT_LE(worst_link_r, 1e-12);
}

TEST(MirrorKdl, LeftIkRoundTripAgainstKdlFk) {
  KdlLeftArm arm;
  KDL::ChainFkSolverPos_recursive fk(arm.chain);
  std::mt19937_64 rng(pavise_test::seed() ^ 0x1e1b);
  const std::size_t n = pavise_test::cases(100000);
  double worst_q = 0.0, worst_p = 0.0, worst_r = 0.0;
  std::size_t failures = 0, total = 0;
  for (std::size_t c = 0; c < n; ++c) {
    const JointVector q = random_left(rng);
    KDL::Frame tip;
    ASSERT_GE(fk.JntToCart(arm.joints(q), tip), 0);
    const Pose target = to_pose(tip);
    pavise::IkSolutions ik;
    Status s;
    {
      pavise_test::NoHeapScope no_heap;
      s = pavise::solve_ik(Arm::kLeft, target, q(2), &ik);
    }
    if (s != Status::kOk) {
      ++failures;
      ADD_FAILURE() << "case " << c << ": " << pavise::status_name(s) << " for q = " << q.transpose();
      continue;
    }
    double best = 1e9;
    for (const JointVector& sol : ik.solutions) {
      double d = 0.0;
      for (int i = 0; i < 7; ++i) d = std::max(d, std::fabs(pavise::robot::joint_difference(i, sol(i), q(i))));
      best = std::min(best, d);
      for (int i = 0; i < 7; ++i) {
        EXPECT_GE(sol(i), kLeftSoftLower[i] - 1e-12);
        EXPECT_LE(sol(i), kLeftSoftUpper[i] + 1e-12);
      }
      KDL::Frame back;
      ASSERT_GE(fk.JntToCart(arm.joints(sol), back), 0);
      const Pose b = to_pose(back);
      worst_p = std::max(worst_p, (b.position - target.position).norm());
      worst_r = std::max(worst_r, angle_between(b.rotation, target.rotation));
    }
    total += ik.solutions.size();
    worst_q = std::max(worst_q, best);
  }
  std::printf(
      "left IK round trip over %zu configurations: %zu failures, max |q - q*| %.3g rad, solutions within "
      "%.3g m / %.3g rad of the KDL pose, %.4f solutions per pose\n",
      n, failures, worst_q, worst_p, worst_r, static_cast<double>(total) / static_cast<double>(n));
  EXPECT_EQ(failures, 0u);
  EXPECT_LE(worst_q, 1e-9);
  EXPECT_LE(worst_p, 1e-9);
  EXPECT_LE(worst_r, 1e-9);
}

}  // namespace
