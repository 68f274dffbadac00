// The motion-model emitter (see emit_motion_model.hpp). One element per collision primitive that takes part in a
// checked pair: the primitive itself as the core (box, cylinder, or the centre of a sphere), inflated by the margin
// when it moves, plus an enclosing capsule and a bounding sphere for the cheap early tests. The pairs are exactly the
// collision world's checked primitive pairs (its allowed-collision list removed), so the runtime checks what the
// tables were verified against. The two-arm world (the other arm at rest with its shield) adds the other arm's
// elements, its pairs and, per element, where it lies in the mirror frame (docs/collision.md, "The two-arm world").
#include "emit_motion_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "collision_world.hpp"
#include "emit_constants.hpp"
#include "hash.hpp"

namespace pavise_host {
namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("emit-motion-model: " + what); }

// Shortest decimal text that reads back to exactly the same double (at most 17 significant digits).
std::string num(double v) {
  if (!std::isfinite(v)) fail("non-finite number in the model");
  if (v == 0.0) return "0.0";
  char buf[64];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s(buf);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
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

std::string vec(const Eigen::Vector3d& v) { return "{" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "}"; }

// A radius computed with a square root may round down by an ulp; enclosures are widened by this much [m].
constexpr double kRoundUp = 1e-12;

struct Element {
  PrimitiveInfo p;
  int shape = 0;  // 0 point, 1 cylinder, 2 box (the runtime's codes)
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  double radius = 0.0;
  Eigen::Vector3d cap_half;  // capsule half axis, body frame (static: root)
  double cap_radius = 0.0;
  double bound_radius = 0.0;
  // Where the element lies in the mirror frame (the mirror image of its twin: the other arm's corresponding
  // primitive, or the body primitive's own image), in its body frame, and that image's reach (docs/collision.md).
  Eigen::Vector3d mirror_position = Eigen::Vector3d::Zero();
  ArmConfig mirror_reach = ArmConfig::Zero();
};

Element make_element(const PrimitiveInfo& p, double margin) {
  Element e;
  e.p = p;
  const double m = p.body >= 0 ? margin : 0.0;
  int axis = 0;
  double cap_half = 0.0, cap_r = 0.0;
  switch (p.shape) {
    case PrimitiveShape::kSphere:
      e.shape = 0;
      e.radius = p.size.x() + m;
      cap_r = e.radius;
      break;
    case PrimitiveShape::kCylinder:
      e.shape = 1;
      e.half = Eigen::Vector3d(p.size.x(), p.size.x(), 0.5 * p.size.z());
      e.radius = m;
      // The capsule on the axis with the cylinder's radius contains the cylinder.
      axis = 2;
      cap_half = e.half.z();
      cap_r = p.size.x() + m;
      break;
    case PrimitiveShape::kBox: {
      e.shape = 2;
      e.half = 0.5 * p.size;
      e.radius = m;
      // Along the longest side, with the half diagonal of the cross-section as radius.
      e.half.maxCoeff(&axis);
      double r2 = 0.0;
      for (int i = 0; i < 3; ++i)
        if (i != axis) r2 += e.half(i) * e.half(i);
      cap_half = e.half(axis);
      cap_r = std::sqrt(r2) + kRoundUp + m;
      break;
    }
  }
  e.cap_half = p.offset.linear().col(axis) * cap_half;
  e.cap_radius = cap_r;
  e.bound_radius = cap_half + cap_r + kRoundUp;
  e.mirror_position = p.offset.translation();
  e.mirror_reach = p.reach;
  return e;
}

// S v with S = diag(1, -1, 1): the mirror map of base_footprint (and of every arm frame's local coordinates).
Eigen::Vector3d mirrored(const Eigen::Vector3d& v) { return Eigen::Vector3d(v.x(), -v.y(), v.z()); }

// True if the element's frame and capsule are their own mirror images exactly (S R S = R, S a = +-a), so that its
// mirror image is the same element at the mirrored position: the runtime then moves only the position.
// (A sphere has no frame to speak of; a cylinder needs only its axis to be its own image, +-.)
bool mirror_invariant(const Element& e) {
  const Eigen::Matrix3d& r = e.p.offset.linear();
  const Eigen::Vector3d a = mirrored(e.cap_half);
  if (!(a == e.cap_half || a == -e.cap_half)) return false;
  if (e.shape == 0) return true;
  if (e.shape == 1) {
    const Eigen::Vector3d z = r.col(2), m = mirrored(z);
    return m == z || m == -z;
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if ((i == 1) != (j == 1) && r(i, j) != 0.0) return false;
  return true;
}

// The other arm's twin of a right-arm primitive: "r_X/c" -> "l_X/c", "shield_link/c" -> "l_shield_link/c".
std::string left_twin(const std::string& name) {
  if (name.rfind("r_", 0) == 0) return "l_" + name.substr(2);
  if (name.rfind("shield_link/", 0) == 0) return "l_" + name;
  fail("no left twin for " + name);
}

// The link whose frame arm joint k's child frame is (pavise::arm_poses frame k), with the arm's prefix.
std::string joint_child_link(int k, const char* prefix) {
  std::string j = kRightArmJointNames[static_cast<std::size_t>(k)];
  j = j.substr(2, j.size() - 2 - 6) + "_link";  // "r_shoulder_pan_joint" -> "shoulder_pan_link"
  return prefix + j;
}

// The left arm's rest in the reference world the emitter reads the other arm from: inside the hard limits, every
// roll joint (upper-arm roll, forearm roll, wrist roll) at 0 so that the primitives the tables' world carries
// past a roll joint (exact: they are symmetric about its axis) sit in their body frames as on the right arm.
constexpr std::array<double, kArmJoints> kReferenceLeftJoints = {0.3, 0.2, 0.0, -0.6, 0.0, -0.5, 0.0};

bool near(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double tol) {
  return (a.translation() - b.translation()).cwiseAbs().maxCoeff() <= tol &&
         (a.linear() - b.linear()).cwiseAbs().maxCoeff() <= tol;
}

}  // namespace

std::string emit_motion_model(const MotionModelInputs& inputs) {
  CollisionWorldOptions o;
  o.urdf_path = inputs.urdf_path;
  o.acm_path = inputs.acm_path;
  o.robot_params_path = inputs.robot_params_path;
  o.acm_source = AcmSource::kFile;  // the committed list, or refuse
  const CollisionWorld world(o);
  return emit_motion_model(world, inputs);
}

std::string emit_motion_model(const CollisionWorld& world, const MotionModelInputs& inputs) {
  const CollisionWorldOptions& wo = world.options();
  if (wo.padding != 0.0) fail("the tables' world has no extra padding; this world has " + num(wo.padding));
  if (!(inputs.margin > 0.0 && inputs.margin < 0.05)) fail("the margin must lie in (0, 0.05) m");
  const std::string urdf_text = read_file_text(wo.urdf_path);
  const std::string acm_text = read_file_text(wo.acm_path);
  const std::string params_text = read_file_text(wo.robot_params_path);

  // Elements: every primitive in some checked pair; moving ones first (by body, then name), then static (by name).
  const auto prims = world.primitives();
  const auto pairs = world.checked_primitive_pair_names();
  std::map<std::string, const PrimitiveInfo*> by_name;
  for (const auto& p : prims) by_name[p.name] = &p;
  std::map<std::pair<int, std::string>, const PrimitiveInfo*> used;  // (body or 1000 for static, name)
  for (const auto& pr : pairs)
    for (const std::string* n : {&pr.first, &pr.second}) {
      const PrimitiveInfo* p = by_name.at(*n);
      used[{p->body >= 0 ? p->body : 1000, p->name}] = p;
    }
  std::vector<Element> elems;
  std::map<std::string, int> index;
  int moving = 0;
  for (const auto& kv : used) {
    index[kv.second->name] = static_cast<int>(elems.size());
    elems.push_back(make_element(*kv.second, inputs.margin));
    if (kv.second->body >= 0) ++moving;
  }
  if (elems.size() > 255) fail("more than 255 elements");
  std::vector<std::pair<int, int>> epairs;
  for (const auto& pr : pairs) {
    int a = index.at(pr.first), b = index.at(pr.second);
    if (a > b) std::swap(a, b);  // the moving element first (moving ones have the lower indices)
    if (a >= moving) fail("a checked pair without a moving primitive: " + pr.first + " / " + pr.second);
    epairs.push_back({a, b});
  }
  std::sort(epairs.begin(), epairs.end());

  // ---- the two-arm world: the other (left) arm at rest at given joints, with its shield ----------------------
  // Read from a reference world with the left arm at kReferenceLeftJoints (structural ACM only: the checks below
  // look at every primitive pair that could be checked). Each left primitive is un-posed into its arm frame; it must
  // be its right twin's primitive in the mirrored frame (the URDF writes both arms' collision origins alike), so
  // that the runtime can pose it at any rest by the mirror map.
  CollisionWorldOptions lo = wo;
  lo.acm_source = AcmSource::kNone;
  lo.left_arm_at_joints = true;
  lo.left_arm_joints = kReferenceLeftJoints;
  const CollisionWorld left_world(lo);
  std::map<std::string, PrimitiveInfo> left_prims;
  for (const auto& p : left_world.primitives()) left_prims[p.name] = p;
  const ArmConfig q0 = ArmConfig::Zero();
  std::vector<Element> other;  // other[i] is the twin of moving element i, at rest (no margin)
  std::map<std::string, int> other_index;
  for (int i = 0; i < moving; ++i) {
    const Element& e = elems[static_cast<std::size_t>(i)];
    const std::string twin = left_twin(e.p.name);
    const auto it = left_prims.find(twin);
    if (it == left_prims.end()) fail("the left arm has no primitive " + twin);
    const Eigen::Isometry3d frame = left_world.link_pose(q0, joint_child_link(e.p.body, "l_"));
    const Eigen::Isometry3d local = frame.inverse() * it->second.offset;
    if (it->second.shape != e.p.shape || it->second.size != e.p.size || !near(local, e.p.offset, 1e-12))
      fail(twin + " is not the mirror image of " + e.p.name + " in the left arm's frame");
    if (!mirror_invariant(e)) fail(e.p.name + " is not its own mirror image up to its position");
    PrimitiveInfo pi = e.p;  // the right twin's exact numbers (equal to the left's to 1e-12, checked above)
    pi.name = twin;
    pi.link = it->second.link;
    Element oe = make_element(pi, 0.0);
    oe.p.reach = ArmConfig::Zero();
    oe.mirror_position = mirrored(e.p.offset.translation());
    oe.mirror_reach = ArmConfig::Zero();
    other_index[twin] = static_cast<int>(other.size());
    other.push_back(oe);
    // A moving element in the mirror frame is the image of its left twin: the mirrored position. Its reach about
    // each joint grows by at most the distance it moved (a translation by d changes every distance by <= |d|).
    Element& me = elems[static_cast<std::size_t>(i)];
    me.mirror_position = mirrored(e.p.offset.translation());
    const double shift = (me.mirror_position - e.p.offset.translation()).norm();
    for (int j = 0; j < kArmJoints; ++j)
      me.mirror_reach(j) = e.p.reach(j) > 0.0 ? e.p.reach(j) + (shift > 0.0 ? shift + kRoundUp : 0.0) : 0.0;
  }
  // The body: the tucked world's static elements that do not depend on the left arm's joints (every primitive not
  // on the left arm, and a left one the reference world has at the same place: the turret, coaxial with the pan).
  // In the mirror frame each is the image of its twin: the other side's turret for a turret, itself otherwise.
  std::vector<int> body;
  for (int i = moving; i < static_cast<int>(elems.size()); ++i) {
    const Element& e = elems[static_cast<std::size_t>(i)];
    bool is_body = e.p.link.rfind("l_", 0) != 0;
    if (!is_body) {
      const auto it = left_prims.find(e.p.name);
      const bool same_set =
          it != left_prims.end() && it->second.shape == e.p.shape && it->second.size == e.p.size &&
          (it->second.offset.translation() - e.p.offset.translation()).cwiseAbs().maxCoeff() <= 1e-12 &&
          (e.p.shape == PrimitiveShape::kSphere ||
           (e.p.shape == PrimitiveShape::kCylinder &&
            it->second.offset.linear().col(2).cross(e.p.offset.linear().col(2)).norm() <= 1e-12));
      is_body = same_set;
    }
    if (is_body) body.push_back(i);
  }
  for (int i : body) {
    Element& e = elems[static_cast<std::size_t>(i)];
    const std::string& n = e.p.name;
    std::string twin = n;
    if (n.rfind("r_", 0) == 0) twin = "l_" + n.substr(2);
    if (n.rfind("l_", 0) == 0) twin = "r_" + n.substr(2);
    const auto it = std::find_if(body.begin(), body.end(),
                                 [&](int k) { return elems[static_cast<std::size_t>(k)].p.name == twin; });
    if (it == body.end()) fail("the body primitive " + n + " has no twin " + twin + " in the body");
    const Element& t = elems[static_cast<std::size_t>(*it)];
    if (t.shape != e.shape || t.half != e.half || !mirror_invariant(e) || !mirror_invariant(t))
      fail("the body primitive " + n + " is not its twin's mirror image up to its position");
    e.mirror_position = mirrored(t.p.offset.translation());
  }
  // Every primitive pair the reference world could check between the moving arm and the left arm must be checked:
  // each such left primitive is a twin above (or lies inside one, which the world drops).
  for (const auto& pr : left_world.checked_primitive_pair_names())
    for (const std::string* n : {&pr.first, &pr.second}) {
      const PrimitiveInfo& p = left_prims.at(*n);
      if (p.body >= 0 || p.link.rfind("l_", 0) != 0 || other_index.count(p.name)) continue;
      if (std::find_if(body.begin(), body.end(),
                       [&](int k) { return elems[static_cast<std::size_t>(k)].p.name == p.name; }) == body.end())
        fail("the left arm's primitive " + p.name + " is neither a twin of a moving element nor part of the body");
    }
  // Pairs: the moving-moving and moving-body pairs of the tables' world, and every moving element against every
  // element of the other arm (a superset of what any rest of the other arm's world checks).
  const int n_elems = static_cast<int>(elems.size());
  std::vector<int> two_statics = body;
  for (int i = 0; i < static_cast<int>(other.size()); ++i) two_statics.push_back(n_elems + i);
  if (n_elems + static_cast<int>(other.size()) > 255) fail("more than 255 elements");
  std::vector<std::pair<int, int>> two_pairs;
  for (const auto& pr : epairs)
    if (pr.second < moving || std::find(body.begin(), body.end(), pr.second) != body.end()) two_pairs.push_back(pr);
  for (int a = 0; a < moving; ++a)
    for (int i = 0; i < static_cast<int>(other.size()); ++i) two_pairs.push_back({a, n_elems + i});
  std::sort(two_pairs.begin(), two_pairs.end());

  const ArmConfig& reach = world.joint_reach();
  std::string hash_text = urdf_text + "|" + acm_text + "|" + params_text + "|margin=" + num(inputs.margin);
  const std::uint64_t inputs_hash = fnv1a64(hash_text);

  std::ostringstream o;
  o << "#pragma once\n"
    << "// Generated by pavise_emit_motion_model (host_tools/robot/emit_motion_model.cpp). DO NOT EDIT.\n"
    << "// Inputs (host_tools/robot/): " << basename_of(wo.urdf_path) << " (FNV-1a 64 " << hex64(fnv1a64(urdf_text))
    << "), " << basename_of(wo.acm_path) << " (" << hex64(fnv1a64(acm_text)) << "), "
    << basename_of(wo.robot_params_path) << " (" << hex64(fnv1a64(params_text)) << "); margin " << num(inputs.margin)
    << " m.\n"
    << "// Regenerate: cmake --build build/<dir> --target regen_motion_model\n"
    << "// tests/host/test_motion_check_fcl.cpp fails when this file differs from what the inputs give.\n"
    << "// The runtime motion check's geometry (docs/collision.md, \"Runtime motion check\"): one element per "
       "collision\n"
    << "// primitive of the tables' world that takes part in a checked pair. Element = core (point, cylinder along "
       "local\n"
    << "// z, or box) inflated by `radius`; moving elements are the primitive plus the margin, static ones the "
       "primitive.\n"
    << "// Moving elements live in the child frame of arm joint `body` (pavise::arm_poses frame `body`), static ones\n"
    << "// (body -1) in base_footprint. Units: m. Rotations row-major (columns = the element's axes).\n\n"
    << "#include <cstdint>\n\n"
    << "namespace pavise {\nnamespace motion_model {\n\n"
    << "inline constexpr std::uint32_t kSchemaVersion = 2;\n"
    << "inline constexpr std::uint64_t kUrdfHash = " << hex64(fnv1a64(urdf_text)) << ";  //!< FNV-1a 64 of "
    << basename_of(wo.urdf_path) << "\n"
    << "inline constexpr std::uint64_t kAcmHash = " << hex64(fnv1a64(acm_text)) << ";  //!< FNV-1a 64 of "
    << basename_of(wo.acm_path) << "\n"
    << "inline constexpr std::uint64_t kRobotParamsHash = " << hex64(fnv1a64(params_text)) << ";  //!< FNV-1a 64 of "
    << basename_of(wo.robot_params_path) << "\n"
    << "//! FNV-1a 64 of the three files joined by '|' and \"|margin=\" + the margin.\n"
    << "inline constexpr std::uint64_t kInputsHash = " << hex64(inputs_hash) << ";\n"
    << "//! The collision world's key (URDF, fixed joints, padding) that the allowed-collision list was derived for.\n"
    << "inline constexpr const char* kWorldKey = \"" << world.acm().key << "\";\n"
    << "//! Inflation of every moving element beyond its primitive [m].\n"
    << "inline constexpr double kMargin = " << num(inputs.margin) << ";\n"
    << "//! R_j: largest distance of any primitive distal of joint j from joint j's axis (the generator's motion "
       "bound) [m].\n"
    << "inline constexpr double kJointReach[7] = {";
  for (int j = 0; j < kArmJoints; ++j) o << (j ? ", " : "") << num(reach(j));
  o << "};\n\n"
    << "inline constexpr std::uint8_t kPoint = 0;     //!< core: the point `position` (a sphere of `radius`)\n"
    << "inline constexpr std::uint8_t kCylinder = 1;  //!< core: cylinder, radius half[0], half length half[2] along "
       "local z\n"
    << "inline constexpr std::uint8_t kBox = 2;       //!< core: box with half extents half[0..2]\n\n"
    << "//! One element. The capsule (segment position +- capsule_axis, capsule_radius) contains the element, and the\n"
    << "//! sphere (position, bound_radius) contains the capsule.\n"
    << "struct Element {\n"
    << "  std::int8_t body;        //!< arm joint whose child frame carries it (0..6), -1 static\n"
    << "  std::uint8_t shape;      //!< kPoint, kCylinder, kBox\n"
    << "  double rotation[9];      //!< element frame in the body frame, row-major\n"
    << "  double position[3];      //!< element origin in the body frame [m]\n"
    << "  double half[3];          //!< core half sizes [m]\n"
    << "  double radius;           //!< inflation of the core [m]\n"
    << "  double capsule_axis[3];  //!< half axis of the enclosing capsule, body frame [m]\n"
    << "  double capsule_radius;   //!< [m]\n"
    << "  double bound_radius;     //!< bounding sphere about `position` [m]\n"
    << "  //! Largest distance of the primitive from joint j's axis over all configurations, 0 for joints that do not\n"
    << "  //! move it (its share of kJointReach) [m].\n"
    << "  double reach[7];\n"
    << "  //! Where the element lies in the mirror frame: the mirror image of its twin (the other arm's corresponding\n"
    << "  //! primitive, the other side's turret, or a body primitive's own image), in the body frame [m]. The frame\n"
    << "  //! and the capsule are their own mirror images, so only the position moves (the four boxes whose mesh\n"
    << "  //! bounds are 1 mm wider on one side move by 1 mm). Elements of the tucked left arm: their own position.\n"
    << "  double mirror_position[3];\n"
    << "  //! reach[] of that image: at most reach + the distance it moved [m].\n"
    << "  double mirror_reach[7];\n"
    << "  const char* source;      //!< the collision primitive (\"link/collision-name\")\n"
    << "};\n\n"
    << "inline constexpr int kElementCount = " << elems.size() << ";\n"
    << "//! Elements [0, kMovingElementCount) move with the arm (sorted by body); the rest are static.\n"
    << "inline constexpr int kMovingElementCount = " << moving << ";\n"
    << "inline constexpr Element kElements[kElementCount] = {\n";
  const auto print_element = [&](const Element& e) {
    const Eigen::Matrix3d& r = e.p.offset.linear();
    const Eigen::Vector3d t = e.p.offset.translation();
    o << "    {" << e.p.body << ", " << (e.shape == 0 ? "kPoint" : e.shape == 1 ? "kCylinder" : "kBox") << ",\n     {";
    for (int i = 0; i < 9; ++i) o << (i ? ", " : "") << num(r(i / 3, i % 3));
    o << "},\n     " << vec(t) << ", " << vec(e.half) << ", " << num(e.radius) << ",\n     " << vec(e.cap_half) << ", "
      << num(e.cap_radius) << ", " << num(e.bound_radius) << ",\n     {";
    for (int j = 0; j < kArmJoints; ++j) o << (j ? ", " : "") << num(e.p.reach(j));
    o << "},\n     " << vec(e.mirror_position) << ", {";
    for (int j = 0; j < kArmJoints; ++j) o << (j ? ", " : "") << num(e.mirror_reach(j));
    o << "}, \"" << e.p.name << "\"},\n";
  };
  for (const Element& e : elems) print_element(e);
  o << "};\n\n"
    << "//! A checked pair: element a moves (a < b).\n"
    << "struct ElementPair {\n  std::uint8_t a, b;\n};\n"
    << "//! The collision world's checked primitive pairs, sorted.\n"
    << "inline constexpr int kPairCount = " << epairs.size() << ";\n"
    << "inline constexpr ElementPair kPairs[kPairCount] = {";
  for (std::size_t i = 0; i < epairs.size(); ++i)
    o << (i % 8 == 0 ? "\n    " : " ") << "{" << epairs[i].first << ", " << epairs[i].second << "},";
  o << "\n};\n\n"
    << "// ---- the two-arm world: the other (left) arm at rest at given joints, with its shield -------------------\n"
    << "//! The other arm's elements at rest (no margin): kOtherArmElements[i] is the left twin of moving element i, "
       "in\n"
    << "//! the left arm's frame `body` (the mirror image of pavise::arm_poses frame `body` at the mirrored joints).\n"
    << "//! mirror_position is the element's position mirrored: where it lies when the twin's image is posed instead.\n"
    << "//! Unified element index kElementCount + i.\n"
    << "inline constexpr int kOtherArmElementCount = " << other.size() << ";\n"
    << "inline constexpr Element kOtherArmElements[kOtherArmElementCount] = {\n";
  for (const Element& e : other) print_element(e);
  o << "};\n\n"
    << "//! The static elements of the two-arm world (unified indices): the body (every static element of the tables'\n"
    << "//! world that does not depend on the left arm's joints), then the other arm.\n"
    << "inline constexpr int kTwoArmStaticCount = " << two_statics.size() << ";\n"
    << "inline constexpr std::uint8_t kTwoArmStatics[kTwoArmStaticCount] = {";
  for (std::size_t i = 0; i < two_statics.size(); ++i) o << (i ? ", " : "") << two_statics[i];
  o << "};\n"
    << "//! The two-arm world's pairs (unified indices, sorted): the tables' world's moving-moving and moving-body "
       "pairs,\n"
    << "//! and every moving element against every element of the other arm.\n"
    << "inline constexpr int kTwoArmPairCount = " << two_pairs.size() << ";\n"
    << "inline constexpr ElementPair kTwoArmPairs[kTwoArmPairCount] = {";
  for (std::size_t i = 0; i < two_pairs.size(); ++i)
    o << (i % 8 == 0 ? "\n    " : " ") << "{" << two_pairs[i].first << ", " << two_pairs[i].second << "},";
  o << "\n};\n\n"
    << "}  // namespace motion_model\n}  // namespace pavise\n";
  return o.str();
}

}  // namespace pavise_host
