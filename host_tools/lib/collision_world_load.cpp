// The collision world's loader: URDF -> joints resolved to one value each, the serial arm, links and their FCL
// primitives (with bounding capsules), simplifications that keep the occupied volume, the per-joint reach bounds,
// the ACM key, and the candidate primitive pairs. Design and bounds: docs/collision.md.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <urdf_parser/urdf_parser.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "collision_world_impl.hpp"
#include "hash.hpp"

namespace pavise_host {
namespace {

using collision_internal::distance_to_axis;
using Iso = collision_internal::Iso;
using Vec3 = collision_internal::Vec3;

std::string fmt17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

Iso to_iso(const urdf::Pose& p) {
  Iso t = Iso::Identity();
  t.translation() = Vec3(p.position.x, p.position.y, p.position.z);
  t.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return t;
}

// The FCL shape of one URDF primitive grown by `pad` on every side, and its bounding capsule.
void set_shape(const urdf::Geometry& geometry, double pad, const std::string& link, CollisionWorld::Impl::Geom* g) {
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geometry);
      const Vec3 d(b.dim.x + 2 * pad, b.dim.y + 2 * pad, b.dim.z + 2 * pad);
      g->shape = std::make_shared<fcl::Box<double>>(d.x(), d.y(), d.z());
      int ax = 0;
      d.maxCoeff(&ax);
      g->cap_axis = Vec3::Unit(ax);
      g->cap_half = 0.5 * d(ax);
      double r2 = 0.0;
      for (int i = 0; i < 3; ++i)
        if (i != ax) r2 += 0.25 * d(i) * d(i);
      g->cap_radius = std::sqrt(r2);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geometry);
      g->shape = std::make_shared<fcl::Cylinder<double>>(c.radius + pad, c.length + 2 * pad);
      g->cap_axis = Vec3::UnitZ();
      g->cap_half = 0.5 * c.length + pad;
      g->cap_radius = c.radius + pad;
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sp = static_cast<const urdf::Sphere&>(geometry);
      g->shape = std::make_shared<fcl::Sphere<double>>(sp.radius + pad);
      g->cap_half = 0.0;
      g->cap_radius = sp.radius + pad;
      break;
    }
    default:
      throw std::runtime_error("collision world: link " + link + " has a non-primitive collision geometry");
  }
}

}  // namespace

void CollisionWorld::Impl::load() {
  if (opt.urdf_path.empty()) opt.urdf_path = default_urdf_path();
  if (opt.acm_path.empty()) opt.acm_path = default_acm_path();
  if (opt.robot_params_path.empty()) opt.robot_params_path = default_robot_params_path();
  const double torso_default = read_model();
  std::map<std::string, int> arm_index;
  const auto& moving = opt.left_arm_moves ? kLeftArmJointNames : kRightArmJointNames;
  for (int k = 0; k < kArmJoints; ++k) arm_index[moving[k]] = k;
  resolve_fixed_joints(arm_index, torso_default);
  read_arm_joints();
  walk_tree(arm_index);
  simplify_geometry();
  check_geometry();
  set_static_capsules();
  compute_reach();
  compute_key();
  list_candidate_pairs();
}

double CollisionWorld::Impl::read_model() {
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
  return torso_default;
}

// Every movable non-arm joint resolved to one value (mimic joints after their masters).
void CollisionWorld::Impl::resolve_fixed_joints(const std::map<std::string, int>& arm_index, double torso_default) {
  for (const auto& kv : opt.joint_positions) {
    if (!model->getJoint(kv.first)) throw std::runtime_error("collision world: unknown joint " + kv.first);
    if (arm_index.count(kv.first))
      throw std::runtime_error("collision world: arm joint in joint_positions: " + kv.first);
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
      bool left_given = false;
      for (int k = 0; k < kArmJoints; ++k) {
        const std::size_t u = static_cast<std::size_t>(k);
        if (opt.left_arm_moves) {
          // The resting arm is the right one (the left arm's joints are the arm joints, skipped above).
          if (jt.name != kRightArmJointNames[u]) continue;
          left_given = true;
          v = opt.right_arm_joints[u];
          continue;
        }
        if (jt.name != kLeftArmJointNames[u]) continue;
        left_given = opt.left_arm_at_joints;
        v = left_given ? opt.left_arm_joints[u] : kLeftTucked[u];
      }
      const bool limited = jt.limits && jt.type != urdf::Joint::CONTINUOUS;
      if (left_given && (!std::isfinite(v) || (limited && (v < jt.limits->lower || v > jt.limits->upper))))
        throw std::runtime_error("collision world: resting arm value of " + jt.name + " outside its hard limits");
      // The tucked pose is 3.8 mrad outside the wrist's soft limit but inside the hard limits (pr2.md §2), so the
      // clamp leaves every tucked value as it is; it only brings other defaults (0) into range.
      if (limited) v = std::clamp(v, jt.limits->lower, jt.limits->upper);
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
}

// Arm joints: types, axes and soft limits.
void CollisionWorld::Impl::read_arm_joints() {
  const auto& names = opt.left_arm_moves ? kLeftArmJointNames : kRightArmJointNames;
  for (int k = 0; k < kArmJoints; ++k) {
    urdf::JointConstSharedPtr jt = model->getJoint(names[k]);
    if (!jt) throw std::runtime_error(std::string("collision world: URDF lacks ") + names[k]);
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
}

// Tree walk in a deterministic order (children sorted by name): every link's body and offset, its primitives, and
// the arm joints' frames; then the arm must be a serial chain in URDF order.
void CollisionWorld::Impl::walk_tree(const std::map<std::string, int>& arm_index) {
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{model->getRoot(), -1}};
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
    // The left shield exists only while the left arm is out of its tucked pose, the right one unless a moving left
    // arm's world leaves it out (CollisionWorldOptions).
    const bool dropped = (L.name == kLeftShieldLink && !opt.left_arm_at_joints && !opt.left_arm_moves) ||
                         (L.name == kRightShieldLink && opt.left_arm_moves && !opt.right_arm_shield);
    for (const auto& col : lk->collision_array) {
      if (!col || !col->geometry || dropped) continue;
      Geom g;
      g.name = L.name + "/" + (col->name.empty() ? "#" + std::to_string(&col - &lk->collision_array[0]) : col->name);
      g.link = me;
      g.body = L.body;
      g.offset = L.offset * to_iso(col->origin);
      set_shape(*col->geometry, opt.padding, L.name, &g);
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
}

// Two exact simplifications, neither changes the occupied volume.
void CollisionWorld::Impl::simplify_geometry() {
  // A sphere centred on, or a cylinder coaxial with, the axis of the joint that moves it occupies the same volume at
  // every angle of that joint: move it to the parent body (exact; e.g. the shoulder turret becomes static).
  for (Geom& g : geoms) {
    while (g.body >= 0) {
      const ArmJoint& jt = arm[g.body];
      const Vec3 c = g.offset.translation();
      const bool on_axis = distance_to_axis(c, jt.axis) < 1e-12;
      const bool symmetric =
          g.cap_half == 0.0 || (dynamic_cast<const fcl::Cylinder<double>*>(g.shape.get()) != nullptr &&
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
      geoms.erase(geoms.begin() + static_cast<std::ptrdiff_t>(i));
      --i;
      break;
    }
  }
}

// Links with geometry after the simplifications, unique primitive names, and the capacity.
void CollisionWorld::Impl::check_geometry() {
  for (Link& l : links) l.has_geometry = false;
  for (const Geom& g : geoms) links[g.link].has_geometry = true;
  {
    std::set<std::string> names;
    for (const Geom& g : geoms)
      if (!names.insert(g.name).second) throw std::runtime_error("collision world: duplicate collision name " + g.name);
  }
  if (geoms.size() > static_cast<std::size_t>(kMaxCollisionGeoms))
    throw std::runtime_error("collision world: more than kMaxCollisionGeoms primitives");
}

void CollisionWorld::Impl::set_static_capsules() {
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
}

// R_j (docs/collision.md §motion bound). |t(C_i)| is the constant distance between consecutive joint origins.
void CollisionWorld::Impl::compute_reach() {
  for (int j = 0; j < kArmJoints; ++j) {
    double r = 0.0;
    for (Geom& g : geoms) {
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
      g.reach(j) = bound;
      r = std::max(r, bound);
    }
    reach(j) = r;
  }
}

// The key: everything the ACM depends on.
void CollisionWorld::Impl::compute_key() {
  std::uint64_t h = fnv1a64(kFnv1aOffset, urdf_bytes);
  for (const auto& kv : fixed_values) h = fnv1a64(h, "|" + kv.first + "=" + fmt17(kv.second));
  for (const auto& kv : opt.joint_origins) {
    h = fnv1a64(h, "|origin:" + kv.first);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) h = fnv1a64(h, "," + fmt17(kv.second.matrix()(r, c)));
  }
  h = fnv1a64(h, "|padding=" + fmt17(opt.padding));
  if (opt.left_arm_at_joints) h = fnv1a64(h, "|left_shield");
  if (opt.left_arm_moves) h = fnv1a64(h, opt.right_arm_shield ? "|left_arm_moves" : "|left_arm_moves|no_right_shield");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  key = buf;
}

// Adjacency (joined by one joint, links without geometry transparent: nearest ancestor with geometry) and the
// candidate primitive pairs (different links), sorted by name.
void CollisionWorld::Impl::list_candidate_pairs() {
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

}  // namespace pavise_host
