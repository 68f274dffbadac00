// The audit of the robot model's mirror symmetry (docs/collision.md, "Mirror symmetry"), read from the URDF itself
// with urdfdom: every body link lies in the mirror plane, every left-arm joint origin is the mirror image of its
// right twin's, and every collision primitive is compared with its mirror image (a body primitive with itself, an
// arm primitive with its twin on the other arm). The asymmetric primitives are listed exactly, with how far each
// mirror image sits from the real primitive: the test fails if one is added, removed or grows, so the list in the
// docs stays the truth.
#include <gtest/gtest.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>

namespace {

const std::string kUrdf = std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf";

Eigen::Matrix3d rotation(const urdf::Rotation& r) { return Eigen::Quaterniond(r.w, r.x, r.y, r.z).toRotationMatrix(); }
Eigen::Vector3d position(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }
const Eigen::Matrix3d kS = Eigen::Vector3d(1, -1, 1).asDiagonal();

bool is_arm_link(const std::string& name) {
  return (name.rfind("r_", 0) == 0 || name.rfind("l_", 0) == 0) && name.find("torso") == std::string::npos;
}

// How a primitive differs from the mirror image of another: shape and sizes, centre offset, and the largest angle
// between corresponding local axes (up to sign: a box, cylinder or sphere is symmetric under each axis reflection).
struct Mismatch {
  double centre = 0.0;    // [m]
  double rotation = 0.0;  // [rad]
  bool same_shape = true;
};

Mismatch compare(const urdf::Collision& a, const urdf::Collision& mirrored_from) {
  Mismatch m;
  const auto& ga = *a.geometry;
  const auto& gb = *mirrored_from.geometry;
  if (ga.type != gb.type) {
    m.same_shape = false;
    return m;
  }
  if (ga.type == urdf::Geometry::BOX) {
    const auto& ba = static_cast<const urdf::Box&>(ga).dim;
    const auto& bb = static_cast<const urdf::Box&>(gb).dim;
    m.same_shape = ba.x == bb.x && ba.y == bb.y && ba.z == bb.z;
  } else if (ga.type == urdf::Geometry::CYLINDER) {
    const auto& ca = static_cast<const urdf::Cylinder&>(ga);
    const auto& cb = static_cast<const urdf::Cylinder&>(gb);
    m.same_shape = ca.radius == cb.radius && ca.length == cb.length;
  } else if (ga.type == urdf::Geometry::SPHERE) {
    m.same_shape = static_cast<const urdf::Sphere&>(ga).radius == static_cast<const urdf::Sphere&>(gb).radius;
  } else {
    m.same_shape = false;
  }
  const Eigen::Vector3d pa = position(a.origin.position);
  const Eigen::Vector3d pb = kS * position(mirrored_from.origin.position);
  m.centre = (pa - pb).norm();
  // A box, cylinder or sphere is symmetric under the reflection of its local y axis, so S R S is the mirrored
  // primitive's rotation; compare modulo the shapes' own symmetries by the images of the local axes up to sign.
  const Eigen::Matrix3d ra = rotation(a.origin.rotation);
  const Eigen::Matrix3d rb = kS * rotation(mirrored_from.origin.rotation) * kS;
  for (int c = 0; c < 3; ++c) {
    const double cosine = std::fabs(ra.col(c).dot(rb.col(c)));
    m.rotation = std::max(m.rotation, std::acos(std::min(1.0, cosine)));
  }
  return m;
}

TEST(MirrorSymmetry, BodyLinksLieInTheMirrorPlane) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kUrdf);
  ASSERT_TRUE(model);
  for (const auto& [name, joint] : model->joints_) {
    if (is_arm_link(joint->child_link_name) || joint->child_link_name == "shield_link") continue;
    const Eigen::Vector3d p = position(joint->parent_to_joint_origin_transform.position);
    const Eigen::Matrix3d r = rotation(joint->parent_to_joint_origin_transform.rotation);
    EXPECT_EQ(p.y(), 0.0) << name;
    EXPECT_LE((kS * r * kS - r).cwiseAbs().maxCoeff(), 1e-15) << name << ": rotation leaves the plane";
    const Eigen::Vector3d axis = position(joint->axis);
    if (joint->type != urdf::Joint::FIXED) {
      EXPECT_TRUE(axis.y() == 0.0 || (axis.x() == 0.0 && axis.z() == 0.0)) << name;
    }
  }
}

TEST(MirrorSymmetry, LeftJointOriginsMirrorTheRightOnes) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kUrdf);
  ASSERT_TRUE(model);
  int twins = 0;
  for (const auto& [name, joint] : model->joints_) {
    if (name.rfind("r_", 0) != 0 && name != "shield_joint") continue;
    const auto it = model->joints_.find(name == "shield_joint" ? std::string("l_shield_joint") : "l" + name.substr(1));
    if (name == "shield_joint" && it == model->joints_.end()) continue;  // a URDF without the left shield
    ASSERT_NE(it, model->joints_.end()) << "no left twin of " << name;
    ++twins;
    const Eigen::Vector3d pr = position(joint->parent_to_joint_origin_transform.position);
    const Eigen::Vector3d pl = position(it->second->parent_to_joint_origin_transform.position);
    EXPECT_EQ(pl, kS * pr) << name;
    const Eigen::Matrix3d rr = rotation(joint->parent_to_joint_origin_transform.rotation);
    const Eigen::Matrix3d rl = rotation(it->second->parent_to_joint_origin_transform.rotation);
    if (joint->type != urdf::Joint::FIXED || it->second->type != urdf::Joint::FIXED || name == "shield_joint") {
      EXPECT_LE((rl - kS * rr * kS).cwiseAbs().maxCoeff(), 1e-15) << name;  // movable: rpy 0 on both
      EXPECT_EQ(position(it->second->axis), position(joint->axis)) << name;
    }
  }
  // The 7 arm joints, the fixed upper_arm, forearm, gripper_palm and gripper_tool joints, and the shield mount.
  EXPECT_EQ(twins, model->getLink("l_shield_link") ? 12 : 11);
}

TEST(MirrorSymmetry, CollisionPrimitivesAndTheirMirrorImages) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kUrdf);
  ASSERT_TRUE(model);
  // link/collision -> offset [m] between the primitive and the mirror image of its counterpart.
  std::map<std::string, double> asymmetric;
  int compared = 0;
  for (const auto& [name, link] : model->links_) {
    const bool right = name.rfind("r_", 0) == 0 && is_arm_link(name);
    const bool left = name.rfind("l_", 0) == 0 && is_arm_link(name);
    if (left) continue;  // compared from the right twin
    urdf::LinkConstSharedPtr twin = link;
    if (name == "shield_link" && model->getLink("l_shield_link")) {
      twin = model->getLink("l_shield_link");  // the right shield's twin on the left arm
    } else if (right) {
      twin = model->getLink("l" + name.substr(1));
      ASSERT_TRUE(twin) << "no left twin of " << name;
      ASSERT_EQ(twin->collision_array.size(), link->collision_array.size()) << name;
    }
    for (const auto& c : link->collision_array) {
      const urdf::CollisionSharedPtr* match = nullptr;
      for (const auto& t : twin->collision_array)
        if (t->name == c->name) match = &t;
      ASSERT_NE(match, nullptr) << name << "/" << c->name << " has no twin";
      const Mismatch m = compare(**match, *c);
      ++compared;
      EXPECT_TRUE(m.same_shape) << name << "/" << c->name;
      EXPECT_LE(m.rotation, 1e-12) << name << "/" << c->name;
      if (m.centre > 0.0) asymmetric[name + "/" + c->name] = m.centre;
    }
  }
  for (const auto& [k, d] : asymmetric) std::printf("asymmetric: %s, mirror image %.4f m away\n", k.c_str(), d);
  std::printf("%d primitives compared with their mirror images, %zu asymmetric\n", compared, asymmetric.size());
  // The known list (docs/collision.md, "Mirror symmetry"): boxes on axis-aligned mesh bounds that are 1 mm wider on
  // one side of the link's x-z plane, so the box centre sits 0.5 mm off it and its mirror image 1 mm away. Both arms
  // use the same (unmirrored) meshes, hence the same boxes. Each mirror image lies inside the real box grown by
  // 1 mm, against the model's padding of 10 mm over the mesh bounds.
  const std::map<std::string, double> expected = {
      {"head_pan_link/head_pan_box", 0.001},
      {"r_elbow_flex_link/elbow_flex_box", 0.001},
      {"r_gripper_palm_link/palm_box", 0.001},
      {"r_shoulder_lift_link/shoulder_lift_box", 0.001},
  };
  ASSERT_EQ(asymmetric.size(), expected.size());
  for (const auto& [k, d] : expected) {
    ASSERT_EQ(asymmetric.count(k), 1u) << k;
    EXPECT_NEAR(asymmetric[k], d, 1e-12) << k;
  }
}

}  // namespace
