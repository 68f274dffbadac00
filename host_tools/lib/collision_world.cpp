// Collision world: URDF primitives -> FCL shapes (loaded by collision_world_load.cpp), a cached tree walk for link
// poses, bounding-capsule prefilter, FCL narrow phase, the ACM derivation and the segment check. Design and
// bounds: docs/collision.md.
#include "collision_world.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "collision_world_impl.hpp"
#include "hash.hpp"

#ifndef PAVISE_SOURCE_DIR
#define PAVISE_SOURCE_DIR "."
#endif

namespace pavise_host {

const std::array<const char*, kArmJoints> kRightArmJointNames = {
    "r_shoulder_pan_joint", "r_shoulder_lift_joint", "r_upper_arm_roll_joint", "r_elbow_flex_joint",
    "r_forearm_roll_joint", "r_wrist_flex_joint",    "r_wrist_roll_joint"};
const std::array<const char*, kArmJoints> kLeftArmJointNames = {
    "l_shoulder_pan_joint", "l_shoulder_lift_joint", "l_upper_arm_roll_joint", "l_elbow_flex_joint",
    "l_forearm_roll_joint", "l_wrist_flex_joint",    "l_wrist_roll_joint"};
const std::array<double, kArmJoints> kLeftTucked = {0.06024,    1.248526,   1.789070,  -1.683386,
                                                    -1.7343417, -0.0962141, -0.0864407};

std::string default_urdf_path() { return std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_shield.urdf"; }
std::string default_acm_path() { return std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/allowed_collisions.json"; }

std::string default_robot_params_path() {
  return std::string(PAVISE_SOURCE_DIR) + "/host_tools/robot/pr2_default.json";
}

const char* to_string(AcmReason r) {
  switch (r) {
    case AcmReason::kAdjacent:
      return "adjacent";
    case AcmReason::kRigid:
      return "rigid";
    case AcmReason::kStatic:
      return "static";
    case AcmReason::kAlways:
      return "always";
    case AcmReason::kNever:
      return "never";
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

namespace collision_internal {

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

}  // namespace collision_internal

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

namespace {

// The ACMs this process derived, by (world key, samples, seed, never margin). A derivation is deterministic in these
// (the key covers everything else it reads: docs/collision.md), and one run builds the same world many times (each
// verifier, baseline and test its own), so each world's ACM is derived once per process; derive_acm() itself
// always derives.
using DerivedKey = std::tuple<std::string, std::uint64_t, std::uint64_t, double>;
std::mutex g_derived_mutex;
std::map<DerivedKey, AllowedCollisions> g_derived;

const AllowedCollisions* find_derived(const DerivedKey& k) {
  const std::lock_guard<std::mutex> lock(g_derived_mutex);
  const auto it = g_derived.find(k);
  return it == g_derived.end() ? nullptr : &it->second;  // entries are never erased: the pointer stays valid
}

}  // namespace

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
  }
  if (!have) {
    const bool sampled = src != AcmSource::kNone;
    const DerivedKey k{impl_->key, sampled ? impl_->opt.acm_samples : 0, sampled ? impl_->opt.acm_seed : 0,
                       impl_->opt.acm_never_margin};
    const AllowedCollisions* earlier = find_derived(k);
    if (src == AcmSource::kFileOrDerive)
      std::cerr << "collision world: no matching ACM in " << impl_->opt.acm_path << " (key " << impl_->key << "); "
                << (earlier ? "derived earlier in this process with " : "deriving with ") << std::get<1>(k)
                << " samples\n";
    if (earlier) {
      acm = *earlier;
    } else {
      acm = derive_acm(std::get<1>(k), std::get<2>(k), std::get<3>(k));
      const std::lock_guard<std::mutex> lock(g_derived_mutex);
      g_derived.emplace(k, acm);  // a thread that derived the same world meanwhile got the same entries
    }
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

namespace {

// The mirror image y -> -y of a pose: S T S with S = diag(1, -1, 1) (a proper rotation again).
Eigen::Isometry3d mirror_pose(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d s = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = s * t.linear() * s;
  m.translation() = s * t.translation();
  return m;
}

// The mirrored moving primitives of one configuration: poses and bounding capsules.
struct MirrorSet {
  std::vector<int> geoms;
  std::vector<Eigen::Isometry3d> tf;
  std::vector<collision_internal::Vec3> p0, p1, mid;
};

MirrorSet mirror_set(const CollisionWorld::Impl& w, const ArmConfig& mirrored) {
  CollisionWorld::Impl::Scratch s;
  w.compute(mirrored, s);
  const collision_internal::Vec3 flip(1.0, -1.0, 1.0);
  MirrorSet m;
  for (std::size_t g = 0; g < w.geoms.size(); ++g) {
    if (w.geoms[g].body < 0) continue;
    m.geoms.push_back(static_cast<int>(g));
    m.tf.push_back(mirror_pose(s.tf[g]));
    m.p0.push_back(s.cap[g].p0.cwiseProduct(flip));
    m.p1.push_back(s.cap[g].p1.cwiseProduct(flip));
    m.mid.push_back(s.cap[g].mid.cwiseProduct(flip));
  }
  return m;
}

// Visits every (moving primitive at q, mirrored primitive) pair whose bounding capsules are closer than `within`;
// f(exact signed distance) returns false to stop. Returns false if stopped.
template <class F>
bool for_mirror_pairs(const CollisionWorld::Impl& w, const CollisionWorld::Impl::Scratch& s, const MirrorSet& m,
                      double within, F&& f) {
  for (std::size_t g = 0; g < w.geoms.size(); ++g) {
    const CollisionWorld::Impl::Geom& a = w.geoms[g];
    if (a.body < 0) continue;
    const auto& ca = s.cap[g];
    for (std::size_t k = 0; k < m.geoms.size(); ++k) {
      const CollisionWorld::Impl::Geom& b = w.geoms[static_cast<std::size_t>(m.geoms[k])];
      const double bound_b = b.cap_half + b.cap_radius;
      const double r = ca.bound + bound_b + within;
      if ((ca.mid - m.mid[k]).squaredNorm() > r * r) continue;
      const double lower =
          std::sqrt(collision_internal::segment_distance_sq(ca.p0, ca.p1, m.p0[k], m.p1[k])) - ca.radius - b.cap_radius;
      if (lower > within) continue;
      // Overlapping pairs: FCL's signed distance can fail on the exactly symmetric overlaps a home at y = 0 gives,
      // so a collision is reported as the bounding capsules' (negative) lower bound, which still says how deep.
      fcl::CollisionRequest<double> creq;
      fcl::CollisionResult<double> cres;
      fcl::collide(a.shape.get(), s.tf[g], b.shape.get(), m.tf[k], creq, cres);
      double d = 0.0;
      if (cres.isCollision()) {
        d = std::min(lower, -1e-6);
      } else {
        fcl::DistanceRequest<double> req;
        req.enable_nearest_points = false;
        fcl::DistanceResult<double> res;
        fcl::distance(a.shape.get(), s.tf[g], b.shape.get(), m.tf[k], req, res);
        d = res.min_distance;
      }
      if (!f(d)) return false;
    }
  }
  return true;
}

}  // namespace

bool CollisionWorld::is_mirror_clear(const ArmConfig& q, const ArmConfig& mirrored, double margin) const {
  const MirrorSet m = mirror_set(*impl_, mirrored);
  Impl::Scratch s;
  impl_->compute(q, s);
  return for_mirror_pairs(*impl_, s, m, margin, [margin](double d) { return d > margin; });
}

double CollisionWorld::mirror_distance(const ArmConfig& q, const ArmConfig& mirrored, double cap) const {
  const MirrorSet m = mirror_set(*impl_, mirrored);
  Impl::Scratch s;
  impl_->compute(q, s);
  double best = cap;
  for_mirror_pairs(*impl_, s, m, cap, [&best](double d) {
    best = std::min(best, d);
    return true;
  });
  return best;
}

bool CollisionWorld::is_segment_mirror_clear(const ArmConfig& q0, const ArmConfig& q1, const ArmConfig& mirrored,
                                             double margin) const {
  const MirrorSet m = mirror_set(*impl_, mirrored);
  const int n = segment_steps(q0, q1);
  const ArmConfig dq = q1 - q0;
  Impl::Scratch s;
  auto clear = [&](int i) {
    impl_->compute(i == n ? q1 : ArmConfig(q0 + dq * (static_cast<double>(i) / static_cast<double>(n))), s);
    return for_mirror_pairs(*impl_, s, m, margin, [margin](double d) { return d > margin; });
  };
  if (!clear(0) || !clear(n)) return false;
  std::vector<std::pair<int, int>> queue{{0, n}};  // bisection order, as check_segment
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const auto [a, b] = queue[head];
    if (b - a < 2) continue;
    const int mid = a + (b - a) / 2;
    if (!clear(mid)) return false;
    queue.push_back({a, mid});
    queue.push_back({mid, b});
  }
  return true;
}

const ArmConfig& CollisionWorld::joint_reach() const { return impl_->reach; }
const ArmConfig& CollisionWorld::lower_limits() const { return impl_->lo; }
const ArmConfig& CollisionWorld::upper_limits() const { return impl_->hi; }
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

std::vector<PrimitiveInfo> CollisionWorld::primitives() const {
  std::vector<PrimitiveInfo> out;
  for (const Impl::Geom& g : impl_->geoms) {
    PrimitiveInfo p;
    p.name = g.name;
    p.link = impl_->links[g.link].name;
    p.body = g.body;
    p.offset = g.offset;
    p.reach = g.reach;
    if (const auto* b = dynamic_cast<const fcl::Box<double>*>(g.shape.get())) {
      p.shape = PrimitiveShape::kBox;
      p.size = b->side;
    } else if (const auto* c = dynamic_cast<const fcl::Cylinder<double>*>(g.shape.get())) {
      p.shape = PrimitiveShape::kCylinder;
      p.size = collision_internal::Vec3(c->radius, c->radius, c->lz);
    } else if (const auto* sp = dynamic_cast<const fcl::Sphere<double>*>(g.shape.get())) {
      p.shape = PrimitiveShape::kSphere;
      p.size = collision_internal::Vec3::Constant(sp->radius);
    } else {
      throw std::runtime_error("collision world: unexpected shape type for " + g.name);
    }
    out.push_back(p);
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> CollisionWorld::checked_primitive_pair_names() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const Impl::Pair& p : impl_->pairs) out.push_back(ordered(impl_->geoms[p.g1].name, impl_->geoms[p.g2].name));
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

// Sampled pairs. 'always' is decided per link pair (some sampled primitive pair of the two links collides in every
// sample: overlapping by construction, as MoveIt's ACM), 'never' per primitive pair.
constexpr std::size_t kRefineStarts = 8;
constexpr int kMaxRefineEvaluations = 4000;

class AcmDerivation {
 public:
  explicit AcmDerivation(const CollisionWorld::Impl& m) : m_(m) {}

  // Structural: adjacent links, static (neither moves), rigid (same moving body). The other pairs are sampled.
  void classify_structural() {
    CollisionWorld::Impl::Scratch s0;
    m_.compute(ArmConfig::Zero(), s0);
    for (const auto& cp : m_.candidate_pairs) {
      const CollisionWorld::Impl::Geom &a = m_.geoms[cp.first], &b = m_.geoms[cp.second];
      const auto& adj = m_.adjacent_links[a.link];
      if (std::find(adj.begin(), adj.end(), b.link) != adj.end()) {
        put(cp.first, cp.second, AcmReason::kAdjacent, kNan);
      } else if (a.body == b.body) {
        put(cp.first, cp.second, a.body < 0 ? AcmReason::kStatic : AcmReason::kRigid,
            m_.distance(s0, cp.first, cp.second));
      } else {
        GStat t;
        t.g = cp;
        ls_[std::minmax(a.link, b.link)].members.push_back(static_cast<int>(gs_.size()));
        gs_.push_back(t);
      }
    }
  }

  void sample(std::uint64_t samples, std::uint64_t seed, double never_margin) {
    std::uint64_t rng = seed;
    CollisionWorld::Impl::Scratch s;
    for (std::uint64_t n = 0; n < samples; ++n) {
      const ArmConfig q = sample_config(rng, m_.lo, m_.hi);
      m_.compute(q, s);
      for (auto& kv : ls_) {
        LStat& l = kv.second;
        bool coll = false;
        for (int gi : l.members) {
          GStat& t = gs_[gi];
          if (l.ever_free && t.ever_close) continue;
          coll = record(s, q, never_margin, t) || coll;
        }
        if (!coll) l.ever_free = true;
      }
    }
  }

  // 'always' link pairs, and the 'never' candidates: the closest samples refined by a deterministic pattern search
  // on the exact distance, so a near miss between samples is not mistaken for a pair that never touches.
  void decide_sampled(double never_margin) {
    for (const auto& kv : ls_) {
      for (int gi : kv.second.members) {
        const GStat& t = gs_[gi];
        if (!kv.second.ever_free) {
          put(t.g.first, t.g.second, AcmReason::kAlways, kNan);
          continue;
        }
        if (t.ever_close) continue;
        double best = std::numeric_limits<double>::infinity();
        for (const auto& start : t.closest) best = std::min(best, refine(t, start.second));
        if (best > never_margin) put(t.g.first, t.g.second, AcmReason::kNever, best);
      }
    }
  }

  std::vector<AcmEntry> entries() const {
    std::vector<AcmEntry> out;
    for (const auto& kv : e_) out.push_back(kv.second);
    return out;
  }

 private:
  struct GStat {
    std::pair<int, int> g;
    bool ever_close = false;
    std::vector<std::pair<double, ArmConfig>> closest;  // up to kRefineStarts, ascending (distance or lower bound)
  };
  struct LStat {
    bool ever_free = false;
    std::vector<int> members;  // indices into gs_
  };
  static constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

  void put(int g1, int g2, AcmReason r, double d) {
    auto p = ordered(m_.geoms[g1].name, m_.geoms[g2].name);
    e_[p] = AcmEntry{p.first, p.second, r, d};
  }

  // One sample of one primitive pair; true if it collides there.
  bool record(const CollisionWorld::Impl::Scratch& s, const ArmConfig& q, double never_margin, GStat& t) const {
    bool coll = false;
    const double lb = m_.lower_bound(s, t.g.first, t.g.second);
    double d = lb;
    if (lb <= never_margin) {
      if (m_.collide(s, t.g.first, t.g.second)) {
        coll = true;
        d = 0.0;
      } else if (!t.ever_close) {
        d = m_.distance(s, t.g.first, t.g.second);
      }
    }
    if (d <= never_margin) t.ever_close = true;
    if (!t.ever_close && (t.closest.size() < kRefineStarts || d < t.closest.back().first)) {
      if (t.closest.size() == kRefineStarts) t.closest.pop_back();
      auto it =
          std::upper_bound(t.closest.begin(), t.closest.end(), d, [](double v, const auto& c) { return v < c.first; });
      t.closest.insert(it, {d, q});
    }
    return coll;
  }

  double pair_distance(const GStat& t, const ArmConfig& q) const {
    CollisionWorld::Impl::Scratch sc;
    m_.compute(q, sc);
    return m_.distance(sc, t.g.first, t.g.second);
  }

  // Coordinate pattern search from `q`: the smallest exact distance found [m].
  double refine(const GStat& t, ArmConfig q) const {
    double f = pair_distance(t, q);
    int evals = 1;
    for (double step = 0.2; step >= 1e-3 && evals < kMaxRefineEvaluations;) {
      bool improved = false;
      for (int j = 0; j < kArmJoints; ++j)
        for (double sg : {-1.0, 1.0}) {
          ArmConfig qn = q;
          qn(j) = std::clamp(q(j) + sg * step, m_.lo(j), m_.hi(j));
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
    return f;
  }

  const CollisionWorld::Impl& m_;
  std::map<std::pair<std::string, std::string>, AcmEntry> e_;
  std::vector<GStat> gs_;
  std::map<std::pair<int, int>, LStat> ls_;
};

}  // namespace

AllowedCollisions CollisionWorld::derive_acm(std::uint64_t samples, std::uint64_t seed, double never_margin) const {
  AllowedCollisions out;
  out.key = impl_->key;
  out.samples = samples;
  out.seed = seed;
  out.never_margin = never_margin;
  AcmDerivation d(*impl_);
  d.classify_structural();
  d.sample(samples, seed, never_margin);
  if (samples > 0) d.decide_sampled(never_margin);
  out.entries = d.entries();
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
