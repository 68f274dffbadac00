// Collision world: URDF primitives -> FCL shapes, a cached tree walk for link poses, bounding-capsule prefilter,
// FCL narrow phase, the ACM derivation and the segment check. Design and bounds: docs/collision.md.
#include "collision_world.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <nlohmann/json.hpp>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "hash.hpp"

#ifndef PAVISE_SOURCE_DIR
#define PAVISE_SOURCE_DIR "."
#endif

namespace pavise_host {

const std::array<const char*, kArmJoints> kRightArmJointNames = {
    "r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint", "r_elbow_flex_joint",
    "r_forearm_roll_joint", "r_wrist_flex_joint",    "r_wrist_roll_joint"};
const std::array<double, kArmJoints> kLeftTucked = {0.06024, 1.248526, 1.789070, -1.683386,
                                                    -1.7343417, -0.0962141, -0.0864407};

std::string default_urdf_path() { return std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf"; }
std::string default_acm_path() { return std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/allowed_collisions.json"; }

std::string default_robot_params_path() { return std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_default.json"; }

const char* to_string(AcmReason r) {
  switch (r) {
    case AcmReason::kAdjacent: return "adjacent";
    case AcmReason::kRigid: return "rigid";
    case AcmReason::kStatic: return "static";
    case AcmReason::kAlways: return "always";
    case AcmReason::kNever: return "never";
  }
  return "unknown";
}

static AcmReason reason_from_string(const std::string& s) {
  if (s == "adjacent") return AcmReason::kAdjacent;
  if (s == "rigid") return AcmReason::kRigid;
  if (s == "static") return AcmReason::kStatic;
  if (s == "always") return AcmReason::kAlways;
  if (s == "never") return AcmReason::kNever;
  throw std::runtime_error("allowed_collisions: unknown reason '" + s + "'");
}

static std::pair<std::string, std::string> ordered(const std::string& a, const std::string& b) {
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

bool AllowedCollisions::contains(const std::string& a, const std::string& b) const {
  const auto p = ordered(a, b);
  auto it = std::lower_bound(entries.begin(), entries.end(), p, [](const AcmEntry& e, const auto& k) {
    return std::tie(e.a, e.b) < std::tie(k.first, k.second);
  });
  return it != entries.end() && it->a == p.first && it->b == p.second;
}

ArmConfig sample_config(std::uint64_t& state, const ArmConfig& lo, const ArmConfig& hi) {
  ArmConfig q;
  for (int j = 0; j < kArmJoints; ++j) {
    // splitmix64: portable, so the committed ACM does not depend on the standard library's distributions.
    const double u = splitmix64_unit(state);
    q(j) = lo(j) + u * (hi(j) - lo(j));
  }
  return q;
}

namespace {

using Iso = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;

std::string fmt17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

Iso to_iso(const urdf::Pose& p) {
  Iso t = Iso::Identity();
  t.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return t;
}

//! Squared distance between segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision Detection §5.1.9).
double segment_distance_sq(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= kEps && e <= kEps) return r.squaredNorm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p1 + d1 * s - (p2 + d2 * t)).squaredNorm();
}

double distance_to_axis(const Vec3& p, const Vec3& axis_unit) { return (p - p.dot(axis_unit) * axis_unit).norm(); }

}  // namespace

struct CollisionWorld::Impl {
  struct ArmJoint {
    int parent_body = -1;  // -1 = world
    Iso c = Iso::Identity();  // F_parent -> joint frame before its rotation
    Vec3 axis = Vec3::UnitZ();
  };
  struct Link {
    std::string name;
    int body = -1;  // -1 static, else the last arm joint moving it
    Iso offset = Iso::Identity();  // from F_body (or world) to the link frame
    bool has_geometry = false;
    int parent = -1;  // parent link index
  };
  struct Geom {
    std::string name;  // "link/collision-name" (or "link/#i" when unnamed): the ACM's unit
    int link = -1;
    int body = -1;
    std::shared_ptr<fcl::CollisionGeometry<double>> shape;
    Iso offset = Iso::Identity();  // F_body (or world) -> geometry frame
    Vec3 cap_axis = Vec3::UnitZ();  // bounding capsule axis (geometry frame)
    double cap_half = 0.0;  // [m]
    double cap_radius = 0.0;  // [m]
  };
  struct Capsule {
    Vec3 p0, p1, mid;
    double radius, bound;  // bound = half length + radius (bounding sphere about mid)
  };
  struct Pair {
    int g1, g2;
    int link_pair;  // index into link_pairs
  };
  struct Scratch {
    std::array<Iso, kArmJoints> frames;
    std::array<Iso, kMaxCollisionGeoms> tf;
    std::array<Capsule, kMaxCollisionGeoms> cap;
  };

  CollisionWorldOptions opt;
  urdf::ModelInterfaceSharedPtr model;
  std::string urdf_bytes;
  std::string root;
  std::array<ArmJoint, kArmJoints> arm{};
  ArmConfig lo, hi, reach;
  std::vector<Link> links;
  std::map<std::string, int> link_index;
  std::vector<Geom> geoms;
  std::map<std::string, double> fixed_values;
  std::string key;
  AllowedCollisions acm;
  // Candidate geometry pairs (different links, at least one moving, different bodies), sorted by name.
  std::vector<std::pair<int, int>> candidate_pairs;
  std::vector<std::vector<int>> adjacent_links;  // per link, the adjacent links
  std::vector<std::string> dropped_geoms;
  std::vector<std::pair<std::string, std::string>> link_pairs;  // checked pairs (a < b), sorted
  std::vector<Pair> pairs;  // checked geometry pairs, sorted by link pair
  std::array<Iso, kMaxCollisionGeoms> static_tf;
  std::array<Capsule, kMaxCollisionGeoms> static_cap;

  void load();
  void build_pairs();
  void compute(const ArmConfig& q, Scratch& s) const;
  const Iso& tf(const Scratch& s, int g) const { return geoms[g].body < 0 ? static_tf[g] : s.tf[g]; }
  const Capsule& cap(const Scratch& s, int g) const { return s.cap[g]; }  // compute() fills static ones too
  double lower_bound(const Scratch& s, int g1, int g2) const {
    const Capsule& a = cap(s, g1);
    const Capsule& b = cap(s, g2);
    return std::sqrt(segment_distance_sq(a.p0, a.p1, b.p0, b.p1)) - a.radius - b.radius;
  }
  bool sphere_apart(const Scratch& s, int g1, int g2, double margin) const {
    const Capsule& a = cap(s, g1);
    const Capsule& b = cap(s, g2);
    const double r = a.bound + b.bound + margin;
    return (a.mid - b.mid).squaredNorm() > r * r;
  }
  bool collide(const Scratch& s, int g1, int g2) const;
  double distance(const Scratch& s, int g1, int g2) const;
  bool pair_collides(const Scratch& s, int g1, int g2) const {
    if (!opt.prefilter) return collide(s, g1, g2);
    if (sphere_apart(s, g1, g2, 1e-9)) return false;
    if (lower_bound(s, g1, g2) > 1e-9) return false;
    return collide(s, g1, g2);
  }
};

bool CollisionWorld::Impl::collide(const Scratch& s, int g1, int g2) const {
  fcl::CollisionRequest<double> req;
  fcl::CollisionResult<double> res;
  fcl::collide(geoms[g1].shape.get(), tf(s, g1), geoms[g2].shape.get(), tf(s, g2), req, res);
  return res.isCollision();
}

double CollisionWorld::Impl::distance(const Scratch& s, int g1, int g2) const {
  fcl::DistanceRequest<double> req;
  req.enable_signed_distance = true;
  req.enable_nearest_points = false;
  fcl::DistanceResult<double> res;
  fcl::distance(geoms[g1].shape.get(), tf(s, g1), geoms[g2].shape.get(), tf(s, g2), req, res);
  return res.min_distance;
}

void CollisionWorld::Impl::compute(const ArmConfig& q, Scratch& s) const {
  if (!q.allFinite()) throw std::invalid_argument("collision world: non-finite joint angle");
  for (int k = 0; k < kArmJoints; ++k) {
    const ArmJoint& j = arm[k];
    const Iso base = j.parent_body < 0 ? j.c : s.frames[j.parent_body] * j.c;
    s.frames[k] = base * Eigen::AngleAxisd(q(k), j.axis);
  }
  // Static capsules are copied so the pair loop reads one contiguous array without branching on the body.
  std::copy(static_cap.begin(), static_cap.begin() + static_cast<std::ptrdiff_t>(geoms.size()), s.cap.begin());
  for (std::size_t g = 0; g < geoms.size(); ++g) {
    const Geom& gm = geoms[g];
    if (gm.body < 0) continue;
    Iso& t = s.tf[g];
    t = s.frames[gm.body] * gm.offset;
    Capsule& c = s.cap[g];
    const Vec3 h = t.linear() * (gm.cap_axis * gm.cap_half);
    c.mid = t.translation();
    c.p0 = c.mid - h;
    c.p1 = c.mid + h;
    c.radius = gm.cap_radius;
    c.bound = gm.cap_half + gm.cap_radius;
  }
}

void CollisionWorld::Impl::load() {
  if (opt.urdf_path.empty()) opt.urdf_path = default_urdf_path();
  if (opt.acm_path.empty()) opt.acm_path = default_acm_path();
  if (opt.robot_params_path.empty()) opt.robot_params_path = default_robot_params_path();
  double torso_default = 0.0;
  {
    std::ifstream in(opt.robot_params_path);
    if (in) {
      const auto j = nlohmann::json::parse(in);
      if (j.contains("torso_lift")) torso_default = j.at("torso_lift").get<double>();
    }
  }
  {
    std::ifstream in(opt.urdf_path, std::ios::binary);
    if (!in) throw std::runtime_error("collision world: cannot read URDF " + opt.urdf_path);
    std::ostringstream ss;
    ss << in.rdbuf();
    urdf_bytes = ss.str();
  }
  model = urdf::parseURDF(urdf_bytes);
  if (!model) throw std::runtime_error("collision world: cannot parse URDF " + opt.urdf_path);
  const urdf::LinkConstSharedPtr root_link = model->getRoot();
  root = root_link->name;

  // Resolve every movable non-arm joint to one value (mimic joints after their masters).
  std::map<std::string, int> arm_index;
  for (int k = 0; k < kArmJoints; ++k) arm_index[kRightArmJointNames[k]] = k;
  for (const auto& kv : opt.joint_positions) {
    if (!model->getJoint(kv.first)) throw std::runtime_error("collision world: unknown joint " + kv.first);
    if (arm_index.count(kv.first)) throw std::runtime_error("collision world: arm joint in joint_positions: " + kv.first);
  }
  for (const auto& kv : opt.joint_origins)
    if (!model->getJoint(kv.first)) throw std::runtime_error("collision world: unknown joint " + kv.first);
  std::map<std::string, urdf::JointSharedPtr> joints(model->joints_.begin(), model->joints_.end());
  for (const auto& kv : joints) {
    const urdf::Joint& jt = *kv.second;
    if (jt.type == urdf::Joint::FIXED || arm_index.count(jt.name) || jt.mimic) continue;
    double v = 0.0;
    auto it = opt.joint_positions.find(jt.name);
    if (it != opt.joint_positions.end()) {
      v = it->second;
    } else {
      if (jt.name == "torso_lift_joint") v = torso_default;
      for (int k = 0; k < kArmJoints; ++k) {
        std::string left = kRightArmJointNames[k];
        left[0] = 'l';
        if (jt.name == left) v = kLeftTucked[k];
      }
      if (jt.limits && jt.type != urdf::Joint::CONTINUOUS) v = std::clamp(v, jt.limits->lower, jt.limits->upper);
    }
    fixed_values[jt.name] = v;
  }
  for (const auto& kv : joints) {
    const urdf::Joint& jt = *kv.second;
    if (!jt.mimic || jt.type == urdf::Joint::FIXED) continue;
    auto m = fixed_values.find(jt.mimic->joint_name);
    if (m == fixed_values.end())
      throw std::runtime_error("collision world: mimic joint " + jt.name + " follows an arm or unknown joint");
    fixed_values[jt.name] = m->second * jt.mimic->multiplier + jt.mimic->offset;
  }

  // Arm joints: types, axes and soft limits.
  for (int k = 0; k < kArmJoints; ++k) {
    urdf::JointConstSharedPtr jt = model->getJoint(kRightArmJointNames[k]);
    if (!jt) throw std::runtime_error(std::string("collision world: URDF lacks ") + kRightArmJointNames[k]);
    if (jt->type != urdf::Joint::REVOLUTE && jt->type != urdf::Joint::CONTINUOUS)
      throw std::runtime_error(std::string("collision world: arm joint is not revolute: ") + jt->name);
    arm[k].axis = Vec3(jt->axis.x, jt->axis.y, jt->axis.z).normalized();
    if (jt->type == urdf::Joint::CONTINUOUS) {
      lo(k) = -M_PI;
      hi(k) = M_PI;
    } else if (jt->safety) {
      lo(k) = jt->safety->soft_lower_limit;
      hi(k) = jt->safety->soft_upper_limit;
    } else {
      lo(k) = jt->limits->lower;
      hi(k) = jt->limits->upper;
    }
  }

  // Tree walk in a deterministic order (children sorted by name).
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{root_link, -1}};
  std::vector<bool> arm_seen(kArmJoints, false);
  while (!stack.empty()) {
    auto [lk, parent] = stack.back();
    stack.pop_back();
    Link L;
    L.name = lk->name;
    L.parent = parent;
    if (parent >= 0) {
      const urdf::Joint& jt = *lk->parent_joint;
      const Link& P = links[parent];
      Iso origin = to_iso(jt.parent_to_joint_origin_transform);
      auto ov = opt.joint_origins.find(jt.name);
      if (ov != opt.joint_origins.end()) origin = ov->second;
      auto ai = arm_index.find(jt.name);
      if (ai != arm_index.end()) {
        const int k = ai->second;
        arm[k].parent_body = P.body;
        arm[k].c = P.offset * origin;
        arm_seen[k] = true;
        L.body = k;
        L.offset = Iso::Identity();
      } else {
        Iso motion = Iso::Identity();
        const Vec3 axis = Vec3(jt.axis.x, jt.axis.y, jt.axis.z);
        if (jt.type != urdf::Joint::FIXED) {
          const double v = fixed_values.at(jt.name);
          if (jt.type == urdf::Joint::REVOLUTE || jt.type == urdf::Joint::CONTINUOUS)
            motion.linear() = Eigen::AngleAxisd(v, axis.normalized()).toRotationMatrix();
          else if (jt.type == urdf::Joint::PRISMATIC)
            motion.translation() = axis.normalized() * v;
          else if (v != 0.0)
            throw std::runtime_error("collision world: unsupported joint type for " + jt.name);
        }
        L.body = P.body;
        L.offset = P.offset * origin * motion;
      }
    }
    const int me = static_cast<int>(links.size());
    link_index[L.name] = me;
    for (const auto& col : lk->collision_array) {
      if (!col || !col->geometry) continue;
      Geom g;
      g.name = L.name + "/" + (col->name.empty() ? "#" + std::to_string(&col - &lk->collision_array[0]) : col->name);
      g.link = me;
      g.body = L.body;
      g.offset = L.offset * to_iso(col->origin);
      const double pad = opt.padding;
      switch (col->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*col->geometry);
          const Vec3 d(b.dim.x + 2 * pad, b.dim.y + 2 * pad, b.dim.z + 2 * pad);
          g.shape = std::make_shared<fcl::Box<double>>(d.x(), d.y(), d.z());
          int ax = 0;
          d.maxCoeff(&ax);
          g.cap_axis = Vec3::Unit(ax);
          g.cap_half = 0.5 * d(ax);
          double r2 = 0.0;
          for (int i = 0; i < 3; ++i)
            if (i != ax) r2 += 0.25 * d(i) * d(i);
          g.cap_radius = std::sqrt(r2);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*col->geometry);
          g.shape = std::make_shared<fcl::Cylinder<double>>(c.radius + pad, c.length + 2 * pad);
          g.cap_axis = Vec3::UnitZ();
          g.cap_half = 0.5 * c.length + pad;
          g.cap_radius = c.radius + pad;
          break;
        }
        case urdf::Geometry::SPHERE: {
          const auto& sp = static_cast<const urdf::Sphere&>(*col->geometry);
          g.shape = std::make_shared<fcl::Sphere<double>>(sp.radius + pad);
          g.cap_half = 0.0;
          g.cap_radius = sp.radius + pad;
          break;
        }
        default:
          throw std::runtime_error("collision world: link " + L.name + " has a non-primitive collision geometry");
      }
      geoms.push_back(g);
      L.has_geometry = true;
    }
    links.push_back(L);
    std::vector<urdf::LinkSharedPtr> kids(lk->child_links.begin(), lk->child_links.end());
    std::sort(kids.begin(), kids.end(), [](const auto& a, const auto& b) { return a->name > b->name; });
    for (const auto& c : kids) stack.push_back({c, me});
  }
  for (int k = 0; k < kArmJoints; ++k) {
    if (!arm_seen[k]) throw std::runtime_error("collision world: arm joint not reachable from the root");
    if (arm[k].parent_body != k - 1)
      throw std::runtime_error("collision world: the arm joints must form a serial chain in URDF order");
  }
  // A sphere centred on, or a cylinder coaxial with, the axis of the joint that moves it occupies the same volume at
  // every angle of that joint: move it to the parent body (exact; e.g. the shoulder turret becomes static).
  for (Geom& g : geoms) {
    while (g.body >= 0) {
      const ArmJoint& jt = arm[g.body];
      const Vec3 c = g.offset.translation();
      const bool on_axis = distance_to_axis(c, jt.axis) < 1e-12;
      const bool symmetric =
          g.cap_half == 0.0 ||
          (dynamic_cast<const fcl::Cylinder<double>*>(g.shape.get()) != nullptr &&
           (g.offset.linear().col(2).cross(jt.axis)).norm() < 1e-12);
      if (!on_axis || !symmetric || dynamic_cast<const fcl::Box<double>*>(g.shape.get()) != nullptr) break;
      g.offset = jt.c * g.offset;
      g.body = jt.parent_body;
    }
  }
  // Drop a cylinder lying inside a coaxial cylinder of the same body (the URDF's upper-arm-roll housing inside the
  // upper arm): the occupied volume is unchanged, and the inner one would otherwise be checked against links the
  // outer one is allowed to overlap.
  for (std::size_t i = 0; i < geoms.size(); ++i) {
    const auto* ci = dynamic_cast<const fcl::Cylinder<double>*>(geoms[i].shape.get());
    if (!ci) continue;
    for (std::size_t k = 0; k < geoms.size(); ++k) {
      const auto* ck = dynamic_cast<const fcl::Cylinder<double>*>(geoms[k].shape.get());
      if (k == i || !ck || geoms[k].body != geoms[i].body || ck->radius < ci->radius) continue;
      const Vec3 ak = geoms[k].offset.linear().col(2), ai = geoms[i].offset.linear().col(2);
      const Vec3 d = geoms[i].offset.translation() - geoms[k].offset.translation();
      if (ak.cross(ai).norm() > 1e-12 || (d - d.dot(ak) * ak).norm() > 1e-12) continue;
      if (std::abs(d.dot(ak)) + 0.5 * ci->lz > 0.5 * ck->lz) continue;
      if (ck->radius == ci->radius && ck->lz == ci->lz && k > i) continue;  // identical: keep the first
      dropped_geoms.push_back(geoms[i].name + " (inside " + geoms[k].name + ")");
      geoms.erase(geoms.begin() + static_cast<std::ptrdiff_t>(i));
      --i;
      break;
    }
  }
  for (Link& l : links) l.has_geometry = false;
  for (const Geom& g : geoms) links[g.link].has_geometry = true;
  {
    std::set<std::string> names;
    for (const Geom& g : geoms)
      if (!names.insert(g.name).second) throw std::runtime_error("collision world: duplicate collision name " + g.name);
  }
  if (geoms.size() > static_cast<std::size_t>(kMaxCollisionGeoms))
    throw std::runtime_error("collision world: more than kMaxCollisionGeoms primitives");

  for (std::size_t g = 0; g < geoms.size(); ++g) {
    if (geoms[g].body >= 0) continue;
    static_tf[g] = geoms[g].offset;
    Capsule& c = static_cap[g];
    const Vec3 h = geoms[g].offset.linear() * (geoms[g].cap_axis * geoms[g].cap_half);
    c.mid = geoms[g].offset.translation();
    c.p0 = c.mid - h;
    c.p1 = c.mid + h;
    c.radius = geoms[g].cap_radius;
    c.bound = geoms[g].cap_half + geoms[g].cap_radius;
  }

  // R_j (docs/collision.md §motion bound). |t(C_i)| is the constant distance between consecutive joint origins.
  for (int j = 0; j < kArmJoints; ++j) {
    double r = 0.0;
    for (const Geom& g : geoms) {
      if (g.body < j) continue;
      const Vec3 e0 = g.offset * (-g.cap_half * g.cap_axis), e1 = g.offset * (g.cap_half * g.cap_axis);
      double bound;
      if (g.body == j) {
        bound = std::max(distance_to_axis(e0, arm[j].axis), distance_to_axis(e1, arm[j].axis)) + g.cap_radius;
      } else {
        double path = 0.0;
        for (int i = j + 2; i <= g.body; ++i) path += arm[i].c.translation().norm();
        bound = distance_to_axis(arm[j + 1].c.translation(), arm[j].axis) + path + std::max(e0.norm(), e1.norm()) +
                g.cap_radius;
      }
      r = std::max(r, bound);
    }
    reach(j) = r;
  }

  // The key: everything the ACM depends on.
  std::uint64_t h = fnv1a64(kFnv1aOffset, urdf_bytes);
  for (const auto& kv : fixed_values) h = fnv1a64(h, "|" + kv.first + "=" + fmt17(kv.second));
  for (const auto& kv : opt.joint_origins) {
    h = fnv1a64(h, "|origin:" + kv.first);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) h = fnv1a64(h, "," + fmt17(kv.second.matrix()(r, c)));
  }
  h = fnv1a64(h, "|padding=" + fmt17(opt.padding));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  key = buf;

  // Adjacency: joined by one joint, links without geometry transparent (nearest ancestor with geometry).
  adjacent_links.assign(links.size(), {});
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (!links[i].has_geometry) continue;
    int p = links[i].parent;
    while (p >= 0 && !links[p].has_geometry) p = links[p].parent;
    if (p >= 0) {
      adjacent_links[i].push_back(p);
      adjacent_links[p].push_back(static_cast<int>(i));
    }
  }
  std::vector<int> order(geoms.size());
  for (std::size_t i = 0; i < geoms.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return geoms[a].name < geoms[b].name; });
  for (std::size_t x = 0; x < order.size(); ++x)
    for (std::size_t y = x + 1; y < order.size(); ++y) {
      const Geom &a = geoms[order[x]], &b = geoms[order[y]];
      if (a.link == b.link) continue;  // one rigid part
      candidate_pairs.push_back({order[x], order[y]});
    }
}

void CollisionWorld::Impl::build_pairs() {
  link_pairs.clear();
  pairs.clear();
  std::vector<std::tuple<std::pair<std::string, std::string>, std::string, std::string, int, int>> rows;
  for (const auto& cp : candidate_pairs) {
    const Geom &a = geoms[cp.first], &b = geoms[cp.second];
    if (acm.contains(a.name, b.name)) continue;
    rows.emplace_back(ordered(links[a.link].name, links[b.link].name), a.name, b.name, cp.first, cp.second);
  }
  std::sort(rows.begin(), rows.end());
  for (const auto& r : rows) {
    if (link_pairs.empty() || link_pairs.back() != std::get<0>(r)) link_pairs.push_back(std::get<0>(r));
    pairs.push_back({std::get<3>(r), std::get<4>(r), static_cast<int>(link_pairs.size()) - 1});
  }
}

// ---- CollisionWorld --------------------------------------------------------------------------------------------

CollisionWorld::CollisionWorld(const CollisionWorldOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->opt = options;
  impl_->load();
  const AcmSource src = impl_->opt.acm_source;
  AllowedCollisions acm;
  bool have = false;
  if (src == AcmSource::kFile || src == AcmSource::kFileOrDerive) {
    std::ifstream in(impl_->opt.acm_path);
    if (in) {
      std::ostringstream ss;
      ss << in.rdbuf();
      acm = acm_from_json(ss.str());
      if (acm.key == impl_->key) {
        have = true;
      } else if (src == AcmSource::kFile) {
        throw std::runtime_error("collision world: " + impl_->opt.acm_path + " was derived for key " + acm.key +
                                 ", this world has key " + impl_->key + " (rerun `pavise derive-acm`)");
      }
    } else if (src == AcmSource::kFile) {
      throw std::runtime_error("collision world: cannot read " + impl_->opt.acm_path);
    }
    if (!have)
      std::cerr << "collision world: no matching ACM in " << impl_->opt.acm_path << " (key " << impl_->key
                << "); deriving with " << impl_->opt.acm_samples << " samples\n";
  }
  if (!have) {
    acm = src == AcmSource::kNone ? derive_acm(0, 0, impl_->opt.acm_never_margin)
                                  : derive_acm(impl_->opt.acm_samples, impl_->opt.acm_seed, impl_->opt.acm_never_margin);
  }
  set_acm(acm);
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

void CollisionWorld::set_acm(const AllowedCollisions& acm) {
  impl_->acm = acm;
  std::sort(impl_->acm.entries.begin(), impl_->acm.entries.end(),
            [](const AcmEntry& x, const AcmEntry& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  impl_->build_pairs();
}

bool CollisionWorld::is_valid(const ArmConfig& q) const {
  Impl::Scratch s;
  impl_->compute(q, s);
  for (const Impl::Pair& p : impl_->pairs)
    if (impl_->pair_collides(s, p.g1, p.g2)) return false;
  return true;
}

CollisionReport CollisionWorld::check(const ArmConfig& q) const {
  Impl::Scratch s;
  impl_->compute(q, s);
  CollisionReport r;
  int last = -1;
  for (const Impl::Pair& p : impl_->pairs) {
    if (p.link_pair == last) continue;  // pair already reported
    if (impl_->pair_collides(s, p.g1, p.g2)) {
      r.colliding_pairs.push_back(impl_->link_pairs[p.link_pair]);
      last = p.link_pair;
    }
  }
  r.valid = r.colliding_pairs.empty();
  // Minimum distance: exact distances in increasing lower-bound order until the bound exceeds the best.
  std::vector<std::pair<double, int>> order;
  order.reserve(impl_->pairs.size());
  for (std::size_t i = 0; i < impl_->pairs.size(); ++i)
    order.push_back({impl_->opt.prefilter ? impl_->lower_bound(s, impl_->pairs[i].g1, impl_->pairs[i].g2)
                                          : -std::numeric_limits<double>::infinity(),
                     static_cast<int>(i)});
  std::sort(order.begin(), order.end());
  double best = std::numeric_limits<double>::infinity();
  int best_i = -1;
  for (const auto& o : order) {
    if (o.first >= best) break;
    const double d = impl_->distance(s, impl_->pairs[o.second].g1, impl_->pairs[o.second].g2);
    if (d < best) {
      best = d;
      best_i = o.second;
    }
  }
  r.min_distance = best;
  if (best_i >= 0) r.closest_pair = impl_->link_pairs[impl_->pairs[best_i].link_pair];
  return r;
}

double CollisionWorld::min_distance(const ArmConfig& q) const { return check(q).min_distance; }

double CollisionWorld::motion_bound(const ArmConfig& q0, const ArmConfig& q1) const {
  double b = 0.0;
  for (int j = 0; j < kArmJoints; ++j) b += std::abs(q1(j) - q0(j)) * impl_->reach(j);
  return b;
}

int CollisionWorld::segment_steps(const ArmConfig& q0, const ArmConfig& q1) const {
  const double n = std::ceil(motion_bound(q0, q1) / impl_->opt.motion_resolution);
  if (!(n < 1e8)) throw std::runtime_error("collision world: segment too long or not finite");
  return std::max(1, static_cast<int>(n));
}

SegmentReport CollisionWorld::check_segment(const ArmConfig& q0, const ArmConfig& q1, bool check_endpoints) const {
  SegmentReport r;
  r.motion_bound = motion_bound(q0, q1);
  r.steps = segment_steps(q0, q1);
  const int n = r.steps;
  const ArmConfig dq = q1 - q0;
  auto state = [&](int i) -> ArmConfig {
    if (i == n) return q1;
    return q0 + dq * (static_cast<double>(i) / static_cast<double>(n));
  };
  auto test = [&](int i) {
    ++r.states_checked;
    if (!is_valid(state(i))) {
      r.valid = false;
      r.first_invalid_t = static_cast<double>(i) / static_cast<double>(n);
      return false;
    }
    return true;
  };
  if (check_endpoints && (!test(0) || !test(n))) return r;
  // Bisection order (breadth first over halvings): a collision in the middle is found after few checks.
  std::vector<std::pair<int, int>> queue{{0, n}};
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto [a, b] = queue[head];
    if (b - a < 2) continue;
    const int m = a + (b - a) / 2;
    if (!test(m)) return r;
    queue.push_back({a, m});
    queue.push_back({m, b});
  }
  return r;
}

bool CollisionWorld::is_segment_valid(const ArmConfig& q0, const ArmConfig& q1) const {
  return check_segment(q0, q1, true).valid;
}

const std::vector<std::string>& CollisionWorld::dropped_geometry() const { return impl_->dropped_geoms; }
const ArmConfig& CollisionWorld::joint_reach() const { return impl_->reach; }
const ArmConfig& CollisionWorld::lower_limits() const { return impl_->lo; }
const ArmConfig& CollisionWorld::upper_limits() const { return impl_->hi; }
const std::string& CollisionWorld::root_link() const { return impl_->root; }
std::size_t CollisionWorld::checked_primitive_pairs() const { return impl_->pairs.size(); }
const AllowedCollisions& CollisionWorld::acm() const { return impl_->acm; }
const CollisionWorldOptions& CollisionWorld::options() const { return impl_->opt; }
const std::map<std::string, double>& CollisionWorld::fixed_joint_values() const { return impl_->fixed_values; }
std::vector<std::pair<std::string, std::string>> CollisionWorld::checked_pairs() const { return impl_->link_pairs; }

Eigen::Isometry3d CollisionWorld::link_pose(const ArmConfig& q, const std::string& link) const {
  auto it = impl_->link_index.find(link);
  if (it == impl_->link_index.end()) throw std::runtime_error("collision world: unknown link " + link);
  const Impl::Link& L = impl_->links[it->second];
  if (L.body < 0) return L.offset;
  Impl::Scratch s;
  impl_->compute(q, s);
  return s.frames[L.body] * L.offset;
}

bool CollisionWorld::link_moves(const std::string& link) const {
  auto it = impl_->link_index.find(link);
  if (it == impl_->link_index.end()) throw std::runtime_error("collision world: unknown link " + link);
  return impl_->links[it->second].body >= 0;
}

std::vector<std::string> CollisionWorld::collision_links() const {
  std::vector<std::string> out;
  for (const auto& l : impl_->links)
    if (l.has_geometry) out.push_back(l.name);
  std::sort(out.begin(), out.end());
  return out;
}

AllowedCollisions CollisionWorld::derive_acm(std::uint64_t samples, std::uint64_t seed, double never_margin) const {
  const Impl& m = *impl_;
  AllowedCollisions out;
  out.key = m.key;
  out.samples = samples;
  out.seed = seed;
  out.never_margin = never_margin;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::pair<std::string, std::string>, AcmEntry> e;
  // Structural: adjacent links, static (neither moves), rigid (same moving body).
  Impl::Scratch s0;
  m.compute(ArmConfig::Zero(), s0);
  // Sampled pairs. 'always' is decided per link pair (some sampled primitive pair of the two links collides in every
  // sample: overlapping by construction, as MoveIt's ACM), 'never' per primitive pair.
  struct GStat {
    std::pair<int, int> g;
    bool ever_close = false;
    std::vector<std::pair<double, ArmConfig>> closest;  // up to kRefineStarts, ascending (distance or lower bound)
  };
  struct LStat {
    bool ever_free = false;
    std::vector<int> members;  // indices into gs
  };
  constexpr std::size_t kRefineStarts = 8;
  std::vector<GStat> gs;
  std::map<std::pair<int, int>, LStat> ls;
  auto put = [&](int g1, int g2, AcmReason r, double d) {
    auto p = ordered(m.geoms[g1].name, m.geoms[g2].name);
    e[p] = AcmEntry{p.first, p.second, r, d};
  };
  for (const auto& cp : m.candidate_pairs) {
    const Impl::Geom &a = m.geoms[cp.first], &b = m.geoms[cp.second];
    const auto& adj = m.adjacent_links[a.link];
    if (std::find(adj.begin(), adj.end(), b.link) != adj.end()) {
      put(cp.first, cp.second, AcmReason::kAdjacent, nan);
    } else if (a.body == b.body) {
      put(cp.first, cp.second, a.body < 0 ? AcmReason::kStatic : AcmReason::kRigid,
          m.distance(s0, cp.first, cp.second));
    } else {
      GStat t;
      t.g = cp;
      ls[std::minmax(a.link, b.link)].members.push_back(static_cast<int>(gs.size()));
      gs.push_back(t);
    }
  }
  std::uint64_t rng = seed;
  Impl::Scratch s;
  for (std::uint64_t n = 0; n < samples; ++n) {
    const ArmConfig q = sample_config(rng, m.lo, m.hi);
    m.compute(q, s);
    for (auto& kv : ls) {
      LStat& l = kv.second;
      bool coll = false;
      for (int gi : l.members) {
        GStat& t = gs[gi];
        if (l.ever_free && t.ever_close) continue;
        const double lb = m.lower_bound(s, t.g.first, t.g.second);
        double d = lb;
        if (lb <= never_margin) {
          if (m.collide(s, t.g.first, t.g.second)) {
            coll = true;
            d = 0.0;
          } else if (!t.ever_close) {
            d = m.distance(s, t.g.first, t.g.second);
          }
        }
        if (d <= never_margin) t.ever_close = true;
        if (!t.ever_close && (t.closest.size() < kRefineStarts || d < t.closest.back().first)) {
          if (t.closest.size() == kRefineStarts) t.closest.pop_back();
          auto it = std::upper_bound(t.closest.begin(), t.closest.end(), d,
                                     [](double v, const auto& c) { return v < c.first; });
          t.closest.insert(it, {d, q});
        }
      }
      if (!coll) l.ever_free = true;
    }
  }
  // 'never' candidates: refine the closest samples by a deterministic pattern search on the exact distance, so a
  // near miss between samples is not mistaken for a pair that never touches.
  auto pair_distance = [&](const GStat& t, const ArmConfig& q) {
    Impl::Scratch sc;
    m.compute(q, sc);
    return m.distance(sc, t.g.first, t.g.second);
  };
  constexpr int kMaxRefineEvaluations = 4000;
  if (samples > 0)
    for (const auto& kv : ls) {
      for (int gi : kv.second.members) {
        const GStat& t = gs[gi];
        if (!kv.second.ever_free) {
          put(t.g.first, t.g.second, AcmReason::kAlways, nan);
          continue;
        }
        if (t.ever_close) continue;
        double best = std::numeric_limits<double>::infinity();
        for (const auto& start : t.closest) {
          ArmConfig q = start.second;
          double f = pair_distance(t, q);
          int evals = 1;
          for (double step = 0.2; step >= 1e-3 && evals < kMaxRefineEvaluations;) {
            bool improved = false;
            for (int j = 0; j < kArmJoints; ++j)
              for (double sg : {-1.0, 1.0}) {
                ArmConfig qn = q;
                qn(j) = std::clamp(q(j) + sg * step, m.lo(j), m.hi(j));
                const double fn = pair_distance(t, qn);
                ++evals;
                if (fn < f) {
                  f = fn;
                  q = qn;
                  improved = true;
                }
              }
            if (!improved) step *= 0.5;
          }
          best = std::min(best, f);
        }
        if (best > never_margin) put(t.g.first, t.g.second, AcmReason::kNever, best);
      }
    }
  for (auto& kv : e) out.entries.push_back(kv.second);
  return out;
}

// ---- JSON ------------------------------------------------------------------------------------------------------

std::string acm_to_json(const AllowedCollisions& acm, const std::string& urdf_display_path) {
  nlohmann::ordered_json j;
  j["schema"] = 1;
  j["generated_by"] = "pavise derive-acm (host_tools/lib/collision_world.cpp); do not edit; see docs/collision.md";
  j["urdf"] = urdf_display_path;
  j["key"] = acm.key;
  j["samples"] = acm.samples;
  j["seed"] = acm.seed;
  j["never_margin"] = acm.never_margin;
  std::map<std::string, int> counts;
  for (const auto& e : acm.entries) ++counts[to_string(e.reason)];
  j["counts"] = counts;
  nlohmann::ordered_json arr = nlohmann::ordered_json::array();
  for (const auto& e : acm.entries) {
    nlohmann::ordered_json x = nlohmann::ordered_json::array({e.a, e.b, to_string(e.reason)});
    // Distances rounded to 0.1 mm so the file does not churn on last-bit differences between FCL builds.
    if (std::isfinite(e.min_distance)) x.push_back(std::round(e.min_distance * 1e4) / 1e4);
    arr.push_back(x);
  }
  j["pairs"] = arr;
  return j.dump(1) + "\n";
}

AllowedCollisions acm_from_json(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  if (j.at("schema").get<int>() != 1) throw std::runtime_error("allowed_collisions: unknown schema");
  AllowedCollisions a;
  a.key = j.at("key").get<std::string>();
  a.samples = j.at("samples").get<std::uint64_t>();
  a.seed = j.at("seed").get<std::uint64_t>();
  a.never_margin = j.at("never_margin").get<double>();
  for (const auto& x : j.at("pairs")) {
    AcmEntry e{x.at(0).get<std::string>(), x.at(1).get<std::string>(), reason_from_string(x.at(2).get<std::string>()),
               x.size() > 3 ? x.at(3).get<double>() : std::numeric_limits<double>::quiet_NaN()};
    if (e.b < e.a) std::swap(e.a, e.b);
    a.entries.push_back(e);
  }
  std::sort(a.entries.begin(), a.entries.end(),
            [](const AcmEntry& x, const AcmEntry& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  return a;
}

}  // namespace pavise_host
