// The motion-model emitter (see emit_motion_model.hpp). One element per collision primitive that takes part in a
// checked pair: the primitive itself as the core (box, cylinder, or the centre of a sphere), inflated by the margin
// when it moves, plus an enclosing capsule and a bounding sphere for the cheap early tests. The pairs are exactly the
// collision world's checked primitive pairs (its allowed-collision list removed), so the runtime checks what the
// tables were verified against.
#include "emit_motion_model.hpp"

#include <algorithm>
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
  return e;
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
    << "inline constexpr std::uint32_t kSchemaVersion = 1;\n"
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
    << "  const char* source;      //!< the collision primitive (\"link/collision-name\")\n"
    << "};\n\n"
    << "inline constexpr int kElementCount = " << elems.size() << ";\n"
    << "//! Elements [0, kMovingElementCount) move with the arm (sorted by body); the rest are static.\n"
    << "inline constexpr int kMovingElementCount = " << moving << ";\n"
    << "inline constexpr Element kElements[kElementCount] = {\n";
  for (const Element& e : elems) {
    const Eigen::Matrix3d& r = e.p.offset.linear();
    const Eigen::Vector3d t = e.p.offset.translation();
    o << "    {" << e.p.body << ", " << (e.shape == 0 ? "kPoint" : e.shape == 1 ? "kCylinder" : "kBox") << ",\n     {";
    for (int i = 0; i < 9; ++i) o << (i ? ", " : "") << num(r(i / 3, i % 3));
    o << "},\n     " << vec(t) << ", " << vec(e.half) << ", " << num(e.radius) << ",\n     " << vec(e.cap_half) << ", "
      << num(e.cap_radius) << ", " << num(e.bound_radius) << ",\n     {";
    for (int j = 0; j < kArmJoints; ++j) o << (j ? ", " : "") << num(e.p.reach(j));
    o << "}, \"" << e.p.name << "\"},\n";
  }
  o << "};\n\n"
    << "//! A checked pair: element a moves (a < b).\n"
    << "struct ElementPair {\n  std::uint8_t a, b;\n};\n"
    << "//! The collision world's checked primitive pairs, sorted.\n"
    << "inline constexpr int kPairCount = " << epairs.size() << ";\n"
    << "inline constexpr ElementPair kPairs[kPairCount] = {";
  for (std::size_t i = 0; i < epairs.size(); ++i)
    o << (i % 8 == 0 ? "\n    " : " ") << "{" << epairs[i].first << ", " << epairs[i].second << "},";
  o << "\n};\n\n"
    << "}  // namespace motion_model\n}  // namespace pavise\n";
  return o.str();
}

}  // namespace pavise_host
