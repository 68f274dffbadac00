// The constants emitter (see emit_constants.hpp). Every structural assumption of the runtime FK/IK is checked here,
// so a URDF edit that the closed-form IK cannot follow fails at generation time instead of giving wrong angles.
#include "emit_constants.hpp"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "hash.hpp"

namespace pavise_host {
namespace {

constexpr double kExact = 0.0;      // structural zeros must be exact zeros in the file
constexpr double kAxisTol = 1e-12;  // cylinder-axis check of the shield visual
constexpr int kJoints = 7;

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("emit-constants: " + what); }

// Shortest decimal text that reads back to exactly the same double (at most 17 significant digits).
std::string num(double v) {
  if (!std::isfinite(v)) fail("non-finite number in the inputs");
  if (v == 0.0) return "0.0";
  char buf[64];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s(buf);
  // Integral values print as plain decimals (30.0, not 3e+01).
  if (s.find('e') != std::string::npos && std::fabs(v) >= 1.0 && std::fabs(v) < 1e15 && v == std::floor(v)) {
    std::snprintf(buf, sizeof buf, "%.1f", v);
    s = buf;
  }
  // Keep it a floating literal so the header never has an int where a double is meant.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string arr(const std::array<double, 3>& a) { return "{" + num(a[0]) + ", " + num(a[1]) + ", " + num(a[2]) + "}"; }

template <std::size_t N>
std::string arr(const std::array<double, N>& a) {
  std::string s = "{";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + num(a[i]);
  return s + "}";
}

std::string hex64(std::uint64_t h) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%016llxULL", static_cast<unsigned long long>(h));
  return buf;
}

std::string basename_of(const std::string& p) {
  const auto pos = p.find_last_of('/');
  return pos == std::string::npos ? p : p.substr(pos + 1);
}

std::array<double, 3> xyz(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

bool rotation_is_identity(const urdf::Rotation& r) {
  return r.x == kExact && r.y == kExact && r.z == kExact;  // urdfdom stores rpy 0 0 0 as (0, 0, 0, 1) exactly
}

// Row-major rotation matrix of a unit quaternion, the same formula KDL uses for Rotation::Quaternion.
std::array<double, 9> matrix_of(const urdf::Rotation& q) {
  const double x = q.x, y = q.y, z = q.z, w = q.w;
  const double x2 = x * x, y2 = y * y, z2 = z * z, w2 = w * w;
  return {w2 + x2 - y2 - z2,     2 * x * y - 2 * w * z, 2 * x * z + 2 * w * y, 2 * w * z + 2 * x * y, w2 - x2 + y2 - z2,
          2 * y * z - 2 * w * x, 2 * x * z - 2 * w * y, 2 * y * z + 2 * w * x, w2 - x2 - y2 + z2};
}

urdf::JointConstSharedPtr joint_named(const urdf::ModelInterface& m, const std::string& name) {
  auto j = m.getJoint(name);
  if (!j) fail("the URDF has no joint '" + name + "'");
  return j;
}

// The joint whose child is `link` (every link but the root has one).
urdf::JointConstSharedPtr parent_joint_of(const urdf::ModelInterface& m, const std::string& link) {
  auto l = m.getLink(link);
  if (!l) fail("the URDF has no link '" + link + "'");
  if (!l->parent_joint) fail("link '" + link + "' has no parent joint");
  return l->parent_joint;
}

void require_identity_fixed(const urdf::Joint& j) {
  const auto& o = j.parent_to_joint_origin_transform;
  if (j.type != urdf::Joint::FIXED || o.position.x != kExact || o.position.y != kExact || o.position.z != kExact ||
      !rotation_is_identity(o.rotation))
    fail("joint '" + j.name + "' must be a fixed joint with a zero origin (the FK treats its links as one frame)");
}

struct ArmJoint {
  std::string name, child;
  std::array<double, 3> origin{};
  int axis = 0;  // 0 = x, 1 = y, 2 = z
  bool continuous = false;
  double hard_lower = 0, hard_upper = 0, soft_lower = 0, soft_upper = 0, velocity = 0, effort = 0;
};

}  // namespace

std::string read_file_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read '" + path + "'");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

bool write_if_changed(const std::string& path, const std::string& text) {
  {
    std::ifstream f(path, std::ios::binary);
    if (f) {
      std::ostringstream ss;
      ss << f.rdbuf();
      if (ss.str() == text) return false;
    }
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write '" + path + "'");
  out << text;
  if (!out) throw std::runtime_error("write to '" + path + "' failed");
  return true;
}

std::string emit_pr2_constants(const std::string& urdf_path, const std::string& config_path) {
  return emit_pr2_constants_from_text(read_file_text(urdf_path), read_file_text(config_path), basename_of(urdf_path),
                                      basename_of(config_path));
}

namespace {

// Everything gen/pr2_constants.hpp states, read from the URDF and the config and checked against what the runtime
// FK/IK assume.
struct Pr2Model {
  std::string model_name;
  std::array<double, 3> base_in_fp{}, torso_origin{};
  double torso_lift = 0, torso_soft_lower = 0, torso_soft_upper = 0, torso_velocity = 0;
  std::array<ArmJoint, kJoints> arm;
  std::array<std::vector<std::string>, kJoints> aliases;  // links rigidly identical to joint i's child
  std::array<double, 3> wrist_to_tool{};
  std::array<double, 3> mount_pos{};
  std::array<double, 9> mount_rot{};
  double disc_radius = 0, disc_length = 0;
  std::vector<double> moveit_v, moveit_a, ref;
};

// ---- base and torso ------------------------------------------------------------------------------------------
void read_base_and_torso(const urdf::ModelInterface& m, const nlohmann::json& cfg, Pr2Model* r) {
  const auto fp = joint_named(m, "base_footprint_joint");
  if (fp->type != urdf::Joint::FIXED || fp->parent_link_name != "base_footprint" ||
      fp->child_link_name != "base_link" || !rotation_is_identity(fp->parent_to_joint_origin_transform.rotation))
    fail("base_footprint_joint must be fixed base_footprint -> base_link with rpy 0");
  r->base_in_fp = xyz(fp->parent_to_joint_origin_transform.position);

  const auto torso = joint_named(m, "torso_lift_joint");
  if (torso->type != urdf::Joint::PRISMATIC || torso->parent_link_name != "base_link" ||
      torso->child_link_name != "torso_lift_link" ||
      !rotation_is_identity(torso->parent_to_joint_origin_transform.rotation) || torso->axis.x != kExact ||
      torso->axis.y != kExact || torso->axis.z != 1.0 || !torso->limits || !torso->safety)
    fail(
        "torso_lift_joint must be prismatic base_link -> torso_lift_link along +z, rpy 0, with limits and soft limits");
  r->torso_origin = xyz(torso->parent_to_joint_origin_transform.position);
  r->torso_lift = cfg.at("torso_lift").get<double>();
  if (!(r->torso_lift >= torso->safety->soft_lower_limit && r->torso_lift <= torso->safety->soft_upper_limit))
    fail("config torso_lift " + num(r->torso_lift) + " lies outside the URDF soft limits");
  r->torso_soft_lower = torso->safety->soft_lower_limit;
  r->torso_soft_upper = torso->safety->soft_upper_limit;
  r->torso_velocity = torso->limits->velocity;
}

// ---- from the shield down to the wrist: the mount joint, the tool frame, the palm -----------------------------
// Returns the shield joint; *link is the wrist roll joint's child, the palm links are its aliases.
urdf::JointConstSharedPtr read_tool_chain(const urdf::ModelInterface& m, const std::vector<std::string>& names,
                                          Pr2Model* r, std::string* link) {
  const auto shield_joint = parent_joint_of(m, "shield_link");
  if (shield_joint->type != urdf::Joint::FIXED || shield_joint->parent_link_name != "r_gripper_tool_frame")
    fail("shield_link must hang on a fixed joint from r_gripper_tool_frame");
  const auto tool_joint = parent_joint_of(m, "r_gripper_tool_frame");
  if (tool_joint->type != urdf::Joint::FIXED ||
      !rotation_is_identity(tool_joint->parent_to_joint_origin_transform.rotation))
    fail("r_gripper_tool_frame must hang on a fixed joint with rpy 0");
  r->wrist_to_tool = xyz(tool_joint->parent_to_joint_origin_transform.position);

  // Between the wrist roll link and the tool frame: fixed identity joints only (the palm).
  *link = tool_joint->parent_link_name;
  for (int guard = 0; guard < 8; ++guard) {
    const auto j = parent_joint_of(m, *link);
    if (j->name == names[kJoints - 1]) break;
    require_identity_fixed(*j);
    r->aliases[kJoints - 1].push_back(*link);
    *link = j->parent_link_name;
  }
  return shield_joint;
}

// One arm joint: origin, axis (the PR2's z y x y x y x), limits.
ArmJoint read_arm_joint(const urdf::Joint& j, int i) {
  constexpr std::array<int, kJoints> kExpectedAxis = {2, 1, 0, 1, 0, 1, 0};  // z y x y x y x (the PR2 arm)
  ArmJoint a;
  a.name = j.name;
  a.child = j.child_link_name;
  const auto& o = j.parent_to_joint_origin_transform;
  if (!rotation_is_identity(o.rotation)) fail("joint '" + a.name + "' must have origin rpy 0 (the IK assumes it)");
  a.origin = xyz(o.position);
  const std::array<double, 3> ax = xyz(j.axis);
  a.axis = kExpectedAxis[i];
  for (int k = 0; k < 3; ++k)
    if (ax[k] != (k == a.axis ? 1.0 : 0.0)) fail("joint '" + a.name + "' has an unexpected axis");
  if (j.type == urdf::Joint::CONTINUOUS) {
    a.continuous = true;
    a.hard_lower = a.soft_lower = -M_PI;
    a.hard_upper = a.soft_upper = M_PI;
  } else if (j.type == urdf::Joint::REVOLUTE) {
    if (!j.limits) fail("joint '" + a.name + "' has no limits");
    a.hard_lower = j.limits->lower;
    a.hard_upper = j.limits->upper;
    // Soft limits: the safety controller's when present (what the PR2 IK uses), else the hard ones.
    a.soft_lower = j.safety ? j.safety->soft_lower_limit : a.hard_lower;
    a.soft_upper = j.safety ? j.safety->soft_upper_limit : a.hard_upper;
    if (!(a.soft_lower < a.soft_upper && a.soft_lower >= a.hard_lower && a.soft_upper <= a.hard_upper))
      fail("joint '" + a.name + "' has inconsistent soft limits");
  } else {
    fail("joint '" + a.name + "' must be revolute or continuous");
  }
  if (!j.limits || !(j.limits->velocity > 0)) fail("joint '" + a.name + "' needs a velocity limit");
  a.velocity = j.limits->velocity;
  a.effort = j.limits->effort;
  return a;
}

// ---- the arm: walk up from the wrist to torso_lift_link ------------------------------------------------------
void read_arm(const urdf::ModelInterface& m, const std::vector<std::string>& names, std::string link, Pr2Model* r) {
  for (int i = kJoints - 1; i >= 0; --i) {
    const auto j = parent_joint_of(m, link);
    if (j->name != names[i])
      fail("expected joint '" + names[i] + "' above link '" + link + "', found '" + j->name + "'");
    r->arm[i] = read_arm_joint(*j, i);
    link = j->parent_link_name;
    // Fixed identity joints between this joint and the next one down (e.g. r_upper_arm_joint) fold into one frame.
    if (i > 0) {
      for (int guard = 0; guard < 8; ++guard) {
        const auto up = parent_joint_of(m, link);
        if (up->name == names[i - 1]) break;
        require_identity_fixed(*up);
        r->aliases[i - 1].push_back(link);
        link = up->parent_link_name;
      }
    }
  }
  if (link != "torso_lift_link") fail("the arm must start at torso_lift_link");
  const auto& arm = r->arm;
  for (int i = 0; i < kJoints; ++i) {
    const bool along_x = arm[i].origin[1] == kExact && arm[i].origin[2] == kExact;
    const bool zero = along_x && arm[i].origin[0] == kExact;
    if ((i == 1 || i == 3 || i == 5) && !(along_x && arm[i].origin[0] > 0))
      fail("joint '" + arm[i].name + "' origin must be a positive offset along x (the IK's a1/d3/d5)");
    if ((i == 2 || i == 4 || i == 6) && !zero) fail("joint '" + arm[i].name + "' origin must be zero");
  }
  if (!(arm[3].origin[0] > arm[5].origin[0])) fail("the IK assumes the upper arm is longer than the forearm");
  if (!(r->wrist_to_tool[1] == kExact && r->wrist_to_tool[2] == kExact)) fail("the tool offset must lie along x");
}

// ---- the shield (the mount) ---------------------------------------------------------------------------------
void read_shield(const urdf::ModelInterface& m, const urdf::Joint& shield_joint, Pr2Model* r) {
  const auto& mount = shield_joint.parent_to_joint_origin_transform;
  r->mount_pos = xyz(mount.position);
  r->mount_rot = matrix_of(mount.rotation);
  const auto shield = m.getLink("shield_link");
  if (!shield->visual || !shield->visual->geometry || shield->visual->geometry->type != urdf::Geometry::CYLINDER)
    fail("shield_link needs a cylinder <visual> (the true disc)");
  const auto& disc = static_cast<const urdf::Cylinder&>(*shield->visual->geometry);
  const auto vr = matrix_of(shield->visual->origin.rotation);
  const auto& vp = shield->visual->origin.position;
  // The cylinder axis (visual z) must be the shield_link x axis, and the disc centred on the link origin.
  if (std::fabs(vr[2] - 1.0) > kAxisTol || std::fabs(vr[5]) > kAxisTol || std::fabs(vr[8]) > kAxisTol ||
      vp.x != kExact || vp.y != kExact || vp.z != kExact)
    fail("the shield visual must be centred on shield_link with its axis along shield_link x");
  if (!(disc.radius > 0 && disc.length > 0)) fail("the shield disc needs a positive radius and thickness");
  r->disc_radius = disc.radius;
  r->disc_length = disc.length;
}

// ---- config extras ------------------------------------------------------------------------------------------
void read_config_extras(const nlohmann::json& cfg, Pr2Model* r) {
  r->moveit_v = cfg.at("moveit_limits").at("max_velocity").get<std::vector<double>>();
  r->moveit_a = cfg.at("moveit_limits").at("max_acceleration").get<std::vector<double>>();
  r->ref = cfg.at("ik_selection_reference").get<std::vector<double>>();
  if (r->moveit_v.size() != kJoints || r->moveit_a.size() != kJoints || r->ref.size() != kJoints)
    fail("config moveit_limits and ik_selection_reference need 7 values each");
}

template <typename F>
std::string per_joint(F get) {
  std::array<double, kJoints> v{};
  for (int i = 0; i < kJoints; ++i) v[i] = get(i);
  return arr(v);
}

// ---- text -----------------------------------------------------------------------------------------------------
void banner_base_and_torso(const Pr2Model& r, const std::string& urdf_text, const std::string& config_text,
                           const std::string& urdf_name, const std::string& config_name, std::ostringstream& o) {
  o << "#pragma once\n"
    << "// Generated by pavise_emit_constants (host_tools/robot/emit_constants.cpp). DO NOT EDIT.\n"
    << "// Inputs (host_tools/robot/): " << urdf_name << " (FNV-1a 64 " << hex64(fnv1a64(urdf_text)) << "), "
    << config_name << " (FNV-1a 64 " << hex64(fnv1a64(config_text)) << ").\n"
    << "// Regenerate: cmake --build build/<dir> --target regen_constants\n"
    << "//   or: pavise emit-constants --urdf host_tools/robot/" << urdf_name << " --config host_tools/robot/"
    << config_name << " --out gen/pr2_constants.hpp\n"
    << "// tests/host/test_constants_fresh.cpp fails when this file differs from what the inputs give.\n"
    << "// Units: m, rad, rad/s, rad/s^2. Frames: see docs/robot.md. Joint order: shoulder pan ... wrist roll.\n\n"
    << "#include <array>\n#include <cstdint>\n\n"
    << "namespace pavise {\nnamespace pr2 {\n\n"
    << "inline constexpr std::uint64_t kUrdfHash = " << hex64(fnv1a64(urdf_text)) << ";  //!< FNV-1a 64 of "
    << urdf_name << "\n"
    << "inline constexpr std::uint64_t kConfigHash = " << hex64(fnv1a64(config_text)) << ";  //!< FNV-1a 64 of "
    << config_name << "\n"
    << "inline constexpr const char* kModelName = \"" << r.model_name << "\";\n\n"
    << "//! base_link origin in base_footprint (base_footprint_joint) [m].\n"
    << "inline constexpr std::array<double, 3> kBaseLinkInFootprint = " << arr(r.base_in_fp) << ";\n"
    << "//! torso_lift_joint origin in base_link, at joint value 0 [m]; the joint moves along +z.\n"
    << "inline constexpr std::array<double, 3> kTorsoLiftOrigin = " << arr(r.torso_origin) << ";\n"
    << "//! The torso_lift_joint value the runtime assumes (config torso_lift) [m].\n"
    << "inline constexpr double kTorsoLift = " << num(r.torso_lift) << ";\n"
    << "inline constexpr double kTorsoLiftSoftLower = " << num(r.torso_soft_lower) << ";  //!< [m]\n"
    << "inline constexpr double kTorsoLiftSoftUpper = " << num(r.torso_soft_upper) << ";  //!< [m]\n"
    << "inline constexpr double kTorsoLiftVelocity = " << num(r.torso_velocity) << ";  //!< [m/s]\n\n";
}

void joint_tables(const Pr2Model& r, std::ostringstream& o) {
  o << "inline constexpr int kJoints = " << kJoints << ";\n"
    << "inline constexpr std::array<const char*, kJoints> kJointNames = {";
  for (int i = 0; i < kJoints; ++i) o << (i ? ", " : "") << "\"" << r.arm[i].name << "\"";
  o << "};\n"
    << "//! URDF child link of each arm joint (the frame the FK reports for it).\n"
    << "inline constexpr std::array<const char*, kJoints> kJointChildLinks = {";
  for (int i = 0; i < kJoints; ++i) o << (i ? ", " : "") << "\"" << r.arm[i].child << "\"";
  o << "};\n"
    << "//! Links rigidly identical to kJointChildLinks[i] (fixed joints with zero origin), \"\" if none.\n"
    << "inline constexpr std::array<const char*, kJoints> kJointChildAliases = {";
  for (int i = 0; i < kJoints; ++i) {
    std::string s;
    for (const auto& a : r.aliases[i]) s += (s.empty() ? "" : ",") + a;
    o << (i ? ", " : "") << "\"" << s << "\"";
  }
  o << "};\n"
    << "//! Joint origin in the previous joint's child frame (joint 0: in torso_lift_link) [m]; every rpy is 0.\n"
    << "inline constexpr std::array<std::array<double, 3>, kJoints> kJointOrigins = {{";
  for (int i = 0; i < kJoints; ++i) o << (i ? ", " : "") << arr(r.arm[i].origin);
  o << "}};\n"
    << "//! Joint axis: 0 = +x, 1 = +y, 2 = +z of the joint frame.\n"
    << "inline constexpr std::array<int, kJoints> kJointAxes = {";
  for (int i = 0; i < kJoints; ++i) o << (i ? ", " : "") << r.arm[i].axis;
  o << "};\n"
    << "//! Continuous joints have no limits; their angles are reported in [-pi, pi].\n"
    << "inline constexpr std::array<bool, kJoints> kJointContinuous = {";
  for (int i = 0; i < kJoints; ++i) o << (i ? ", " : "") << (r.arm[i].continuous ? "true" : "false");
  o << "};\n"
    << "//! Soft limits (URDF safety_controller; +-pi for continuous joints) [rad]: what FK/IK users must respect.\n"
    << "inline constexpr std::array<double, kJoints> kSoftLower = "
    << per_joint([&](int i) { return r.arm[i].soft_lower; }) << ";\n"
    << "inline constexpr std::array<double, kJoints> kSoftUpper = "
    << per_joint([&](int i) { return r.arm[i].soft_upper; }) << ";\n"
    << "//! Hard limits (URDF <limit>; +-pi for continuous joints) [rad].\n"
    << "inline constexpr std::array<double, kJoints> kHardLower = "
    << per_joint([&](int i) { return r.arm[i].hard_lower; }) << ";\n"
    << "inline constexpr std::array<double, kJoints> kHardUpper = "
    << per_joint([&](int i) { return r.arm[i].hard_upper; }) << ";\n"
    << "//! URDF velocity limits (0.6 x alpha-tested) [rad/s].\n"
    << "inline constexpr std::array<double, kJoints> kVelocityLimit = "
    << per_joint([&](int i) { return r.arm[i].velocity; }) << ";\n"
    << "//! URDF effort limits [N m].\n"
    << "inline constexpr std::array<double, kJoints> kEffortLimit = "
    << per_joint([&](int i) { return r.arm[i].effort; }) << ";\n"
    << "//! MoveIt trajectory limits (config moveit_limits; not part of a URDF) [rad/s], [rad/s^2].\n"
    << "inline constexpr std::array<double, kJoints> kMoveItMaxVelocity = "
    << per_joint([&](int i) { return r.moveit_v[i]; }) << ";\n"
    << "inline constexpr std::array<double, kJoints> kMoveItMaxAcceleration = "
    << per_joint([&](int i) { return r.moveit_a[i]; }) << ";\n\n";
}

void arm_lengths_and_shield(const Pr2Model& r, std::ostringstream& o) {
  o << "//! Derived arm lengths used by the analytic IK [m]: pan axis to lift point, shoulder to elbow, elbow to "
       "wrist.\n"
    << "inline constexpr double kShoulderOffset = " << num(r.arm[1].origin[0]) << ";\n"
    << "inline constexpr double kUpperArmLength = " << num(r.arm[3].origin[0]) << ";\n"
    << "inline constexpr double kForearmLength = " << num(r.arm[5].origin[0]) << ";\n"
    << "//! r_gripper_tool_frame origin in the wrist frame (" << r.arm[6].child << ") [m]; rotation identity.\n"
    << "inline constexpr std::array<double, 3> kWristToTool = " << arr(r.wrist_to_tool) << ";\n"
    << "inline constexpr const char* kToolLink = \"r_gripper_tool_frame\";\n"
    << "inline constexpr const char* kShieldLink = \"shield_link\";\n\n"
    << "//! The shield mount: shield_link origin in r_gripper_tool_frame [m] and its rotation (row-major). The disc\n"
    << "//! normal is the shield_link x axis; the disc is centred on the shield_link origin.\n"
    << "inline constexpr std::array<double, 3> kShieldMountPosition = " << arr(r.mount_pos) << ";\n"
    << "inline constexpr std::array<double, 9> kShieldMountRotation = " << arr(r.mount_rot) << ";\n"
    << "inline constexpr double kShieldRadius = " << num(r.disc_radius) << ";     //!< [m], from the shield <visual>\n"
    << "inline constexpr double kShieldThickness = " << num(r.disc_length) << ";  //!< [m]\n\n"
    << "//! The IK selection rule's reference configuration (config; entry 2 is replaced by the free angle) [rad].\n"
    << "inline constexpr std::array<double, kJoints> kIkSelectionReference = "
    << per_joint([&](int i) { return r.ref[i]; }) << ";\n\n"
    << "}  // namespace pr2\n}  // namespace pavise\n";
}

}  // namespace

std::string emit_pr2_constants_from_text(const std::string& urdf_text, const std::string& config_text,
                                         const std::string& urdf_name, const std::string& config_name) {
  const auto model = urdf::parseURDF(urdf_text);
  if (!model) fail("the URDF does not parse");
  nlohmann::json cfg;
  try {
    cfg = nlohmann::json::parse(config_text);
  } catch (const std::exception& e) {
    fail(std::string("the config does not parse: ") + e.what());
  }
  const auto& m = *model;
  if (!m.getRoot() || m.getRoot()->name != "base_footprint") fail("the URDF root must be base_footprint");
  Pr2Model r;
  r.model_name = m.getName();
  read_base_and_torso(m, cfg, &r);
  const auto names = cfg.at("arm_joints").get<std::vector<std::string>>();
  if (names.size() != kJoints) fail("config arm_joints must name 7 joints");
  std::string wrist_link;
  const auto shield_joint = read_tool_chain(m, names, &r, &wrist_link);
  read_arm(m, names, wrist_link, &r);
  read_shield(m, *shield_joint, &r);
  read_config_extras(cfg, &r);

  std::ostringstream o;
  banner_base_and_torso(r, urdf_text, config_text, urdf_name, config_name, o);
  joint_tables(r, o);
  arm_lengths_and_shield(r, o);
  return o.str();
}

}  // namespace pavise_host
