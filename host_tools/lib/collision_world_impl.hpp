#pragma once
// Private to the collision world (collision_world.cpp, collision_world_load.cpp): its state and the helpers both
// files use. Design and bounds: docs/collision.md.
#include <fcl/geometry/collision_geometry.h>
#include <urdf_parser/urdf_parser.h>  // urdf::ModelInterfaceSharedPtr

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "collision_world.hpp"

namespace pavise_host {
namespace collision_internal {

using Iso = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;

//! Squared distance between segments [p1, q1] and [p2, q2] (Ericson, Real-Time Collision Detection §5.1.9).
double segment_distance_sq(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2);

inline double distance_to_axis(const Vec3& p, const Vec3& axis_unit) {
  return (p - p.dot(axis_unit) * axis_unit).norm();
}

}  // namespace collision_internal

struct CollisionWorld::Impl {
  using Iso = collision_internal::Iso;
  using Vec3 = collision_internal::Vec3;

  struct ArmJoint {
    int parent_body = -1;     // -1 = world
    Iso c = Iso::Identity();  // F_parent -> joint frame before its rotation
    Vec3 axis = Vec3::UnitZ();
  };
  struct Link {
    std::string name;
    int body = -1;                 // -1 static, else the last arm joint moving it
    Iso offset = Iso::Identity();  // from F_body (or world) to the link frame
    bool has_geometry = false;
    int parent = -1;  // parent link index
  };
  struct Geom {
    std::string name;  // "link/collision-name" (or "link/#i" when unnamed): the ACM's unit
    int link = -1;
    int body = -1;
    std::shared_ptr<fcl::CollisionGeometry<double>> shape;
    Iso offset = Iso::Identity();         // F_body (or world) -> geometry frame
    Vec3 cap_axis = Vec3::UnitZ();        // bounding capsule axis (geometry frame)
    double cap_half = 0.0;                // [m]
    double cap_radius = 0.0;              // [m]
    ArmConfig reach = ArmConfig::Zero();  // this primitive's share of R_j (0 for joints that do not move it)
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
  std::vector<std::vector<int>> adjacent_links;                 // per link, the adjacent links
  std::vector<std::pair<std::string, std::string>> link_pairs;  // checked pairs (a < b), sorted
  std::vector<Pair> pairs;                                      // checked geometry pairs, sorted by link pair
  std::array<Iso, kMaxCollisionGeoms> static_tf;
  std::array<Capsule, kMaxCollisionGeoms> static_cap;

  // load() reads the URDF into the members above, in stages (collision_world_load.cpp).
  void load();
  double read_model();  //!< the URDF bytes and model; returns the torso_lift value of the robot parameters [m]
  void resolve_fixed_joints(const std::map<std::string, int>& arm_index, double torso_default);
  void read_arm_joints();
  void walk_tree(const std::map<std::string, int>& arm_index);
  void simplify_geometry();
  void check_geometry();
  void set_static_capsules();
  void compute_reach();
  void compute_key();
  void list_candidate_pairs();

  void build_pairs();
  void compute(const ArmConfig& q, Scratch& s) const;
  const Iso& tf(const Scratch& s, int g) const { return geoms[g].body < 0 ? static_tf[g] : s.tf[g]; }
  const Capsule& cap(const Scratch& s, int g) const { return s.cap[g]; }  // compute() fills static ones too
  double lower_bound(const Scratch& s, int g1, int g2) const {
    const Capsule& a = cap(s, g1);
    const Capsule& b = cap(s, g2);
    return std::sqrt(collision_internal::segment_distance_sq(a.p0, a.p1, b.p0, b.p1)) - a.radius - b.radius;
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

}  // namespace pavise_host
