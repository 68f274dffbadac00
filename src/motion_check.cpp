// Runtime motion check (motion_check.hpp): the generated elements of gen/pr2_motion_model.hpp posed by the runtime
// FK, each checked pair through three stages of increasing cost and exactness: bounding spheres, enclosing capsules
// (segment distance), then GJK on the exact cores (point, cylinder, box) whose lower bound proves separation. Only
// + - * / and sqrt decide anything here, so the answers are the same bits on every IEEE-754 target. The world
// (MotionWorld: the tucked arm, or the other arm at rest; the robot or its mirror image) is posed once per check.
#include <cmath>
#include <cstddef>
#include <pavise/kinematics.hpp>
#include <pavise/mirror.hpp>
#include <pavise/motion_check.hpp>
#include <pavise/robot.hpp>

#include <pavise/gen/pr2_constants.hpp>
#include <pavise/gen/pr2_motion_model.hpp>

#include "detail/fixed_order.hpp"
#include "detail/reflection.hpp"

namespace pavise {
namespace {

namespace mm = motion_model;

static_assert(mm::kSchemaVersion == 2, "gen/pr2_motion_model.hpp has another schema: regenerate it");
static_assert(mm::kUrdfHash == pr2::kUrdfHash, "the motion model and the FK constants come from different URDFs");
static_assert(mm::kRobotParamsHash == pr2::kConfigHash, "the motion model and the FK constants disagree on the robot");
static_assert(mm::kMovingElementCount > 0 && mm::kMovingElementCount <= mm::kElementCount, "malformed motion model");
static_assert(mm::kMargin > 0.0, "the continuous check needs a positive margin");

constexpr int kMoving = mm::kMovingElementCount;
constexpr int kPairs = static_cast<int>(kMotionPairs);  // the larger world's pair count: every per-pair array
constexpr int kTuckedStatics = mm::kElementCount - kMoving;
//! Static elements of one world (the tucked world's, or the two-arm world's body and other arm).
constexpr int kMaxStatics = kTuckedStatics > mm::kTwoArmStaticCount ? kTuckedStatics : mm::kTwoArmStaticCount;
static_assert(mm::kOtherArmElementCount == kMoving, "the other arm's elements are the moving elements' twins");
static_assert(mm::kElementCount + mm::kOtherArmElementCount <= 255, "unified element indices are bytes");

//! An element by unified index: kElements, then kOtherArmElements.
constexpr const mm::Element& element(int u) {
  return u < mm::kElementCount ? mm::kElements[u] : mm::kOtherArmElements[u - mm::kElementCount];
}

//! Rounding allowance of every distance decision [m]: the computed distances (FK, products, GJK's bound) are within
//! ~1e-12 m of exact, so separation is only claimed with this much to spare, far below the 1 mm margin.
constexpr double kAllowance = 1e-6;
//! GJK stops when its bounds are this close [m]: the remaining uncertainty is then below the allowance.
constexpr double kGjkTolerance = 1e-7;

Vec3 v3(const double* p) noexcept { return Vec3(p[0], p[1], p[2]); }

//! A moving element posed in base_footprint for one configuration.
struct Posed {
  Vec3 centre;
  double cap_a[3], cap_b[3];  // enclosing capsule end points
  Mat3 rotation;              // filled lazily: only the exact test needs it
  bool has_rotation;
};

Mat3 element_rotation(const mm::Element& e) noexcept {
  Mat3 r;
  r << e.rotation[0], e.rotation[1], e.rotation[2], e.rotation[3], e.rotation[4], e.rotation[5], e.rotation[6],
      e.rotation[7], e.rotation[8];
  return r;
}

double clamp01(double x) noexcept { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

//! The clamped closest-point parameters of two non-degenerate segments (see segment_lower_bound).
void closest_parameters(double a, double b, double c, double d, double e, double* s_out, double* t_out) noexcept {
  const double D = a * c - b * b;
  double sN, sD = D, tN, tD = D;
  if (!(D > 1e-14 * a * c)) {
    sN = 0.0;
    sD = 1.0;
    tN = e;
    tD = c;
  } else {
    sN = b * e - c * d;
    tN = a * e - b * d;
    if (sN < 0.0) {
      sN = 0.0;
      tN = e;
      tD = c;
    } else if (sN > sD) {
      sN = sD;
      tN = e + b;
      tD = c;
    }
  }
  if (tN < 0.0) {
    tN = 0.0;
    if (-d < 0.0) {
      sN = 0.0;
    } else if (-d > a) {
      sN = sD;
    } else {
      sN = -d;
      sD = a;
    }
  } else if (tN > tD) {
    tN = tD;
    if (-d + b < 0.0) {
      sN = 0.0;
    } else if (-d + b > a) {
      sN = sD;
    } else {
      sN = -d + b;
      sD = a;
    }
  }
  *s_out = sN / sD;
  *t_out = tN / tD;
}

//! A proven lower bound on the distance between the segments [p0, p1] and [q0, q1] [m] (negative when they may
//! touch). The closest points come from the classic clamped closed form (D. Sunday's numerator / denominator
//! formulation; nearly parallel segments: s = 0, t optimised), which rounding can leave slightly off the optimum,
//! so the answer is not their distance but the gap between the two segments along the direction joining them:
//! every point pair is at least that far apart, whatever the accuracy of the direction. Plain doubles: it runs for
//! every pair whose bounding spheres meet.
double segment_lower_bound(const double* p0, const double* p1, const double* q0, const double* q1) noexcept {
  const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
  const double v[3] = {q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]};
  const double w[3] = {p0[0] - q0[0], p0[1] - q0[1], p0[2] - q0[2]};
  const double a = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
  const double b = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  const double c = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
  const double d = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  const double e = v[0] * w[0] + v[1] * w[1] + v[2] * w[2];
  double sc = 0.0, tc = 0.0;
  if (!(a > 0.0) && !(c > 0.0)) {
    // two points
  } else if (!(a > 0.0)) {
    tc = clamp01(e / c);
  } else if (!(c > 0.0)) {
    sc = clamp01(-d / a);
  } else {
    closest_parameters(a, b, c, d, e, &sc, &tc);
  }
  // n: from the point on [q0, q1] to the point on [p0, p1].
  const double n[3] = {w[0] + sc * u[0] - tc * v[0], w[1] + sc * u[1] - tc * v[1], w[2] + sc * u[2] - tc * v[2]};
  const double len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
  if (!(len2 > 0.0)) return 0.0;
  const double a0 = n[0] * p0[0] + n[1] * p0[1] + n[2] * p0[2], a1 = n[0] * p1[0] + n[1] * p1[1] + n[2] * p1[2];
  const double b0 = n[0] * q0[0] + n[1] * q0[1] + n[2] * q0[2], b1 = n[0] * q1[0] + n[1] * q1[1] + n[2] * q1[2];
  return ((a0 < a1 ? a0 : a1) - (b0 > b1 ? b0 : b1)) / std::sqrt(len2);
}

// ---- GJK on the cores ------------------------------------------------------------------------------------------

//! The core of an element in base_footprint: support point in direction u.
struct Core {
  std::uint8_t shape;
  Vec3 centre;
  Mat3 rotation;
  Vec3 half;
  Vec3 support(const Vec3& u) const noexcept {
    if (shape == mm::kPoint) return centre;
    if (shape == mm::kBox) {
      Vec3 s = centre;
      for (int i = 0; i < 3; ++i) {  // bounded: 3 axes
        const Vec3 axis = rotation.col(i);
        s += (detail::dot3(axis, u) >= 0.0 ? half(i) : -half(i)) * axis;
      }
      return s;
    }
    // Cylinder along the local z axis: the rim point farthest along u, computed in the element frame so that it lies
    // on the cylinder (up to rounding) even when u is nearly axial. A point outside the core would break the lower
    // bound GJK relies on.
    const Vec3 l = detail::mul_transposed(rotation, u);
    const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
    Vec3 local(0.0, 0.0, l.z() >= 0.0 ? half(2) : -half(2));
    if (rho > 0.0) {
      local.x() = half(0) * (l.x() / rho);
      local.y() = half(0) * (l.y() / rho);
    }
    return centre + detail::mul(rotation, local);
  }
};

//! The closest point of a simplex (1..4 points) to the origin; reduces the simplex to the feature that holds it.
//! Returns false if the origin lies inside the tetrahedron (the cores overlap).
struct Simplex {
  Vec3 p[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  int n = 0;

  void keep1(const Vec3& a) noexcept {
    p[0] = a;
    n = 1;
  }
  void keep2(const Vec3& a, const Vec3& b) noexcept {
    p[0] = a;
    p[1] = b;
    n = 2;
  }
  void keep3(const Vec3& a, const Vec3& b, const Vec3& c) noexcept {
    p[0] = a;
    p[1] = b;
    p[2] = c;
    n = 3;
  }

  // Ericson 5.1.5 with the query point at the origin; writes the closest point and the reduced feature into `out`.
  static Vec3 triangle(const Vec3& a, const Vec3& b, const Vec3& c, Simplex& out) noexcept {
    const Vec3 ab = b - a, ac = c - a;
    const double d1 = -detail::dot3(ab, a), d2 = -detail::dot3(ac, a);
    if (d1 <= 0.0 && d2 <= 0.0) {
      out.keep1(a);
      return a;
    }
    const double d3 = -detail::dot3(ab, b), d4 = -detail::dot3(ac, b);
    if (d3 >= 0.0 && d4 <= d3) {
      out.keep1(b);
      return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
      out.keep2(a, b);
      return a + (d1 / (d1 - d3)) * ab;
    }
    const double d5 = -detail::dot3(ab, c), d6 = -detail::dot3(ac, c);
    if (d6 >= 0.0 && d5 <= d6) {
      out.keep1(c);
      return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
      out.keep2(a, c);
      return a + (d2 / (d2 - d6)) * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
      out.keep2(b, c);
      return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    }
    const double denom = va + vb + vc;
    out.keep3(a, b, c);
    return a + (vb / denom) * ab + (vc / denom) * ac;
  }

  bool closest(Vec3& v) noexcept {
    if (n == 1) {
      v = p[0];
      return true;
    }
    if (n == 2) {
      const Vec3 ab = p[1] - p[0];
      const double len2 = detail::squared_norm3(ab);
      const double t = len2 > 0.0 ? -detail::dot3(p[0], ab) / len2 : 0.0;
      if (t <= 0.0) {
        keep1(p[0]);
      } else if (t >= 1.0) {
        keep1(p[1]);
      }
      v = n == 1 ? p[0] : (p[0] + t * ab).eval();
      return true;
    }
    if (n == 3) {
      const Vec3 a = p[0], b = p[1], c = p[2];
      v = triangle(a, b, c, *this);
      return true;
    }
    // Tetrahedron (Ericson 5.1.6): the closest point lies on a face whose plane separates the origin from the
    // opposite vertex; none does = the origin is inside.
    const Vec3 a = p[0], b = p[1], c = p[2], d = p[3];
    const Vec3* faces[4][4] = {{&a, &b, &c, &d}, {&a, &c, &d, &b}, {&a, &d, &b, &c}, {&b, &d, &c, &a}};
    int best_face = -1;
    double best = 0.0;
    for (int f = 0; f < 4; ++f) {  // bounded: 4 faces
      const Vec3 &x = *faces[f][0], &y = *faces[f][1], &z = *faces[f][2], &w = *faces[f][3];
      const Vec3 nrm = detail::cross3(y - x, z - x);
      const double so = -detail::dot3(x, nrm), sw = detail::dot3(w - x, nrm);
      if (!(so * sw < 0.0)) continue;
      const double dq = detail::squared_norm3(triangle(x, y, z, *this));
      if (best_face < 0 || dq < best) {
        best_face = f;
        best = dq;
      }
    }
    if (best_face < 0) return false;
    v = triangle(*faces[best_face][0], *faces[best_face][1], *faces[best_face][2], *this);
    return true;
  }
};

struct GjkResult {
  bool separated;  //!< lower bound > threshold
  double lower;    //!< proven lower bound on the core distance [m] (meaningful when separated)
  std::uint32_t iterations;
};

//! Proves or refutes dist(A, B) > threshold for the cores A, B. Stops as soon as the lower bound exceeds
//! `stop_above` (>= threshold), when the bounds meet, when a point of A - B lies within `threshold` of the origin,
//! or after kMaxGjkIterations (then not separated: the conservative answer).
GjkResult gjk(const Core& A, const Core& B, double threshold, double stop_above) noexcept {
  GjkResult r{false, 0.0, 0};
  Simplex s;
  Vec3 v = A.centre - B.centre;  // a point of A - B
  double best_lower = -1.0;
  for (std::uint32_t it = 0; it < kMaxGjkIterations; ++it) {  // bounded: kMaxGjkIterations
    r.iterations = it + 1;
    const double vv = detail::squared_norm3(v);
    if (!(vv > 0.0)) return r;  // touching or overlapping cores
    const Vec3 w = A.support(-v) - B.support(v);
    const double vn = std::sqrt(vv);
    // Every point x of A - B has x.v >= w.v: the cores are at least w.v / |v| apart.
    const double lower = detail::dot3(v, w) / vn;
    if (lower > best_lower) best_lower = lower;
    if (best_lower > stop_above) {
      r.separated = true;
      r.lower = best_lower;
      return r;
    }
    if (vn <= threshold) return r;  // v is a point of A - B: the inflated elements touch
    if (vn - best_lower <= kGjkTolerance) {
      r.separated = best_lower > threshold;
      r.lower = best_lower;
      return r;
    }
    if (s.n == 4) return r;  // cannot happen (closest() reduces), kept as a guard
    s.p[s.n++] = w;
    if (!s.closest(v)) return r;  // the origin is inside A - B
  }
  return r;
}

// ---- the configuration check -----------------------------------------------------------------------------------

Core moving_core(const mm::Element& e, Posed& p, const ArmPoses& fk) noexcept {
  // The element's frame is its own mirror image (mm::Element::mirror_position), so the mirror frame uses it too.
  if (!p.has_rotation) {
    p.rotation = detail::mul(fk.frames[static_cast<std::size_t>(e.body)].rotation, element_rotation(e));
    p.has_rotation = true;
  }
  return Core{e.shape, p.centre, p.rotation, v3(e.half)};
}

//! The per-pair constants of one world in flat arrays (structure of arrays: the first stage is one pass). Pairs of
//! moving element a are [first[a], first[a + 1]) (the pairs are sorted by a, and by b within, so the moving
//! partners come first: [first[a], first_static[a])). A static partner is a slot of the world's static list, posed
//! once per check (WorldPoses).
struct PairTable {
  int count;
  std::uint8_t b[kPairs];       // the partner (unified element index)
  std::uint8_t slot[kPairs];    // a static partner's slot in `statics`
  double reach[kPairs];         // sum of the two bounding radii [m]
  double capsule_free[kPairs];  // sum of the two capsule radii + kAllowance [m]
  double core_free[kPairs];     // sum of the two inflations + kAllowance [m]
  int first[kMoving + 1];
  int first_static[kMoving];
  int static_count;
  std::uint8_t statics[kMaxStatics];  // unified element index of each slot
  std::uint8_t a[kPairs];             // the moving element
};

constexpr PairTable make_pair_table(const mm::ElementPair* pairs, int n, const std::uint8_t* statics, int ns) {
  PairTable t{};
  t.count = n;
  t.static_count = ns;
  for (int s = 0; s < ns; ++s) t.statics[s] = statics[s];  // bounded: kMaxStatics
  for (int a = 0; a <= kMoving; ++a) t.first[a] = n;       // bounded: mm::kMovingElementCount
  for (int a = 0; a < kMoving; ++a) t.first_static[a] = n;
  for (int k = n - 1; k >= 0; --k) {  // bounded: kMotionPairs
    const int ia = pairs[k].a, ib = pairs[k].b;
    const mm::Element &ea = element(ia), &eb = element(ib);
    t.a[k] = static_cast<std::uint8_t>(ia);
    t.b[k] = static_cast<std::uint8_t>(ib);
    t.slot[k] = 0xFF;
    for (int s = 0; s < ns; ++s)  // bounded: kMaxStatics
      if (statics[s] == ib) t.slot[k] = static_cast<std::uint8_t>(s);
    t.reach[k] = ea.bound_radius + eb.bound_radius;
    t.capsule_free[k] = ea.capsule_radius + eb.capsule_radius + kAllowance;
    t.core_free[k] = ea.radius + eb.radius + kAllowance;
    t.first[ia] = k;
    if (ib >= kMoving) t.first_static[ia] = k;
  }
  for (int a = kMoving - 1; a >= 0; --a) {  // bounded: mm::kMovingElementCount; elements without pairs
    if (t.first[a] > t.first[a + 1]) t.first[a] = t.first[a + 1];
    if (t.first_static[a] > t.first[a + 1]) t.first_static[a] = t.first[a + 1];
  }
  return t;
}

struct TuckedStatics {
  std::uint8_t s[kTuckedStatics];
};
constexpr TuckedStatics make_tucked_statics() {
  TuckedStatics t{};
  for (int i = 0; i < kTuckedStatics; ++i) t.s[i] = static_cast<std::uint8_t>(kMoving + i);  // bounded: statics
  return t;
}
constexpr TuckedStatics kTuckedStaticList = make_tucked_statics();
constexpr PairTable kTuckedTable = make_pair_table(mm::kPairs, mm::kPairCount, kTuckedStaticList.s, kTuckedStatics);
constexpr PairTable kTwoArmTable =
    make_pair_table(mm::kTwoArmPairs, mm::kTwoArmPairCount, mm::kTwoArmStatics, mm::kTwoArmStaticCount);

constexpr bool table_well_formed(const PairTable& t, const mm::ElementPair* pairs) {
  if (t.first[0] != 0) return false;
  for (int k = 0; k < t.count; ++k) {  // bounded: kMotionPairs
    if (pairs[k].a >= kMoving || pairs[k].a >= pairs[k].b) return false;
    if (pairs[k].b >= kMoving && t.slot[k] == 0xFF) return false;  // every static partner has a slot
    if (k > 0 && (pairs[k - 1].a > pairs[k].a || (pairs[k - 1].a == pairs[k].a && pairs[k - 1].b >= pairs[k].b)))
      return false;
  }
  for (int s = 0; s < t.static_count; ++s)  // bounded: kMaxStatics
    if (t.statics[s] < kMoving) return false;
  return true;
}
static_assert(table_well_formed(kTuckedTable, mm::kPairs), "motion model pairs must be sorted by (a, b)");
static_assert(table_well_formed(kTwoArmTable, mm::kTwoArmPairs), "two-arm pairs must be sorted by (a, b)");

//! A static element posed for one check: the tucked world's constants, or the two-arm world's body (in the mirror
//! frame at its mirrored position) and the other arm at its rest.
struct StaticPose {
  double centre[3];
  double cap_a[3], cap_b[3];  // enclosing capsule end points
  Mat3 rotation;
};

//! One check's world: its pair table, the frame, and its static elements posed (~2.9 KiB: on the caller's stack).
struct WorldPoses {
  const PairTable* table;
  bool mirrored;
  StaticPose statics[kMaxStatics];
};

void set_pose(const Vec3& centre, const Vec3& half_axis, const Mat3& rotation, StaticPose& p) noexcept {
  for (int c = 0; c < 3; ++c) {  // bounded: 3 coordinates
    p.centre[c] = centre(c);
    p.cap_a[c] = centre(c) - half_axis(c);
    p.cap_b[c] = centre(c) + half_axis(c);
  }
  p.rotation = rotation;
}

//! Poses the world's static elements. kInvalidInput for a world the model cannot represent (mirrored with the other
//! arm tucked) or resting joints that are not finite or beyond robot::kMaxJointMagnitude.
Status make_world(const MotionWorld& world, WorldPoses* w) noexcept {
  if (world.mirrored && world.other_arm_tucked) return Status::kInvalidInput;
  w->mirrored = world.mirrored;
  w->table = world.other_arm_tucked ? &kTuckedTable : &kTwoArmTable;
  ArmPoses rest;
  if (!world.other_arm_tucked) {
    // The left arm's frames are the mirror images of the right arm's at the mirrored joints (mirror.hpp).
    JointVector q;
    if (mirror_joints(world.other_arm_joints, &q) != Status::kOk) return Status::kInvalidInput;
    if (arm_poses(q, &rest) != Status::kOk) return Status::kInvalidInput;
  }
  const PairTable& t = *w->table;
  for (int s = 0; s < t.static_count; ++s) {  // bounded: kMaxStatics
    const int u = t.statics[s];
    const mm::Element& e = element(u);
    const Mat3 r = element_rotation(e);
    if (u < mm::kElementCount) {
      // The body (or the tucked arm): constants; in the mirror frame at the position of its twin's image (the
      // frames and capsules are their own images, docs/collision.md).
      const double* p = world.mirrored ? e.mirror_position : e.position;
      set_pose(v3(p), v3(e.capsule_axis), r, w->statics[s]);
      continue;
    }
    // The other arm: the left twin of a moving element, posed in the left arm's frame `body` as the image of the
    // right arm's frame: S (F (S p) + t). In the mirror frame the resting arm is the image of the right arm at
    // rest, whose element is the right arm's own: S (F p + t). Both with F the right arm's frame at the mirrored
    // joints; every step but F's product is an exact negation.
    const Pose& f = rest.frames[static_cast<std::size_t>(e.body)];
    const Vec3 local = v3(world.mirrored ? e.position : e.mirror_position);
    const Vec3 c = detail::mul(f.rotation, local) + f.position;
    const Vec3 h = detail::mul(f.rotation, v3(e.capsule_axis));
    const Mat3 rot = detail::mul(f.rotation, world.mirrored ? r : detail::reflected(r));
    set_pose(detail::reflected(c), detail::reflected(h), detail::reflected(rot), w->statics[s]);
  }
  return Status::kOk;
}

Core static_core(const mm::Element& e, const StaticPose& p) noexcept {
  return Core{e.shape, v3(p.centre), p.rotation, v3(e.half)};
}

//! Per continuous check: each pair's speed bound and the time windows it grants (docs/collision.md). V_p bounds how
//! fast any point of one element of pair p moves relative to the other: for a static partner the moving element's
//! reach about the joints that carry it, for two moving elements the distal one's reach about the joints between
//! their bodies (in the proximal body's frame, only those move it).
struct PairMotion {
  double inv_speed[kPairs];  // 1 / V_p [s/m] (+inf for a pair that cannot move)
  double inflation[kPairs];  // m_p: the margin, or twice it when both elements move [m]
  double min_far_window;     // min_p (cap + 2 m_p) / V_p: the step if no pair came closer than the cap [s]
  double max_speed;          // max_p V_p [m/s]
};

void pair_motion(const PairTable& t, bool mirrored, const JointVector& max_speed, double cap, PairMotion& pm) noexcept {
  pm.max_speed = 0.0;
  pm.min_far_window = __builtin_inf();
  for (int k = 0; k < t.count; ++k) {  // bounded: kMotionPairs
    const mm::Element& ea = element(t.a[k]);
    const bool b_moves = t.b[k] < kMoving;
    const mm::Element& moved = b_moves ? element(t.b[k]) : ea;
    const int first_joint = b_moves ? ea.body + 1 : 0;
    // In the mirror frame the moving elements are their twins' images, whose reach may exceed theirs by the
    // distance they moved (mm::Element::mirror_reach).
    const double* reach = mirrored ? moved.mirror_reach : moved.reach;
    double v = 0.0;
    for (int j = first_joint; j < kArmJoints; ++j) v += reach[j] * std::fabs(max_speed(j));  // bounded: 7
    pm.inflation[k] = b_moves ? 2.0 * mm::kMargin : mm::kMargin;
    pm.inv_speed[k] = v > 0.0 ? 1.0 / v : __builtin_inf();
    const double w = (cap + 2.0 * pm.inflation[k]) * pm.inv_speed[k];
    if (w < pm.min_far_window) pm.min_far_window = w;
    if (v > pm.max_speed) pm.max_speed = v;
  }
}

//! Proven lower bound on the distance between the enclosing capsules of pair k (minus nothing: raw) [m].
double capsule_lower_bound(int k, const Posed* moving, const WorldPoses& w) noexcept {
  const PairTable& t = *w.table;
  const int ia = t.a[k], ib = t.b[k];
  if (ib < kMoving) return segment_lower_bound(moving[ia].cap_a, moving[ia].cap_b, moving[ib].cap_a, moving[ib].cap_b);
  const StaticPose& sp = w.statics[t.slot[k]];
  return segment_lower_bound(moving[ia].cap_a, moving[ia].cap_b, sp.cap_a, sp.cap_b);
}

//! The exact core of pair k's partner.
Core partner_core(int k, Posed* moving, const ArmPoses& fk, const WorldPoses& w) noexcept {
  const PairTable& t = *w.table;
  const int ib = t.b[k];
  return ib < kMoving ? moving_core(element(ib), moving[ib], fk) : static_core(element(ib), w.statics[t.slot[k]]);
}

//! The step after a free sample: min over pairs of (c_p + 2 m_p) / V_p, with the clearances of the pairs that limit
//! it refined (bounding spheres -> capsules -> GJK) while that can lengthen it, at most kMaxStepRefinements times.
//! The kMaxStepRefinements + 1 smallest windows are kept sorted; every pair outside that list has a window of at least
//! `floor`, so the answer is a valid step whatever the refinements achieved.
double refine_step(const PairMotion& motion, double* pc, std::uint8_t* level, Posed* moving, const ArmPoses& fk,
                   const WorldPoses& world, MotionWork& work) noexcept {
  const PairTable& t = *world.table;
  constexpr int kTop = static_cast<int>(kMaxStepRefinements) + 1;
  double top_w[kTop];
  int top_k[kTop];
  int n = 0;
  double floor = __builtin_inf();
  auto insert = [&](double w, int k) {
    if (n == kTop && !(w < top_w[n - 1])) {
      if (w < floor) floor = w;
      return;
    }
    if (n == kTop) {
      if (top_w[n - 1] < floor) floor = top_w[n - 1];
      --n;
    }
    int i = n;
    while (i > 0 && top_w[i - 1] > w) {  // bounded: kTop
      top_w[i] = top_w[i - 1];
      top_k[i] = top_k[i - 1];
      --i;
    }
    top_w[i] = w;
    top_k[i] = k;
    ++n;
  };
  for (int k = 0; k < t.count; ++k)  // bounded: kMotionPairs
    insert((pc[k] + 2.0 * motion.inflation[k]) * motion.inv_speed[k], k);
  for (std::uint32_t r = 0; r < kMaxStepRefinements && n > 0; ++r) {  // bounded: kMaxStepRefinements
    const int k = top_k[0];
    if (!(top_w[0] < floor) || level[k] == 2) break;  // the limiting window is final
    const double next = n > 1 && top_w[1] < floor ? top_w[1] : floor;
    double c = pc[k];
    if (level[k] == 0) {
      ++work.capsule_tests;
      const double lower = capsule_lower_bound(k, moving, world) - t.capsule_free[k];
      if (lower > c) c = lower;
      level[k] = 1;
    }
    if (level[k] == 1 && !((c + 2.0 * motion.inflation[k]) * motion.inv_speed[k] >= next)) {
      // GJK, stopped once the window no longer limits (or at the cap). A failed proof keeps the capsules' bound.
      ++work.exact_tests;
      const int ia = t.a[k];
      const Core ca = moving_core(element(ia), moving[ia], fk);
      const Core cb = partner_core(k, moving, fk, world);
      const double threshold = t.core_free[k];
      double target = next / motion.inv_speed[k] - 2.0 * motion.inflation[k];
      target = target < kMaxClearanceCap ? target : kMaxClearanceCap;
      const GjkResult g = gjk(ca, cb, threshold, threshold + target);
      work.gjk_iterations += g.iterations;
      if (g.separated && g.lower - threshold > c) c = g.lower - threshold;
      level[k] = 2;
    }
    pc[k] = c < kMaxClearanceCap ? c : kMaxClearanceCap;
    for (int i = 1; i < n; ++i) {  // bounded: kTop; drop the head
      top_w[i - 1] = top_w[i];
      top_k[i - 1] = top_k[i];
    }
    --n;
    const double w = (pc[k] + 2.0 * motion.inflation[k]) * motion.inv_speed[k];
    if (w < floor) {
      insert(w, k);
    }
  }
  return n > 0 && top_w[0] < floor ? top_w[0] : floor;
}

//! The pair loop shared by every check. Returns kOk with *clearance (a lower bound on the smallest distance between
//! the elements of any pair, capped at `cap`) and, given `motion`, *step: the longest step to the next sample that
//! the margin argument allows; or kInCollision with *pair. cap = 0 without motion: the boolean check (each pair stops
//! at its first proof).
Status run_pairs(const WorldPoses& w, const JointVector& q, double cap, const PairMotion* motion, double* clearance,
                 double* step, std::int32_t* pair, MotionWork& work) noexcept {
  const PairTable& t = *w.table;
  ArmPoses fk;
  if (arm_poses(q, &fk) != Status::kOk) return Status::kInvalidInput;
  ++work.samples;
  Posed moving[kMoving];
  for (int i = 0; i < kMoving; ++i) {  // bounded: mm::kMovingElementCount
    const mm::Element& e = mm::kElements[i];
    const Pose& f = fk.frames[static_cast<std::size_t>(e.body)];
    // The capsule is centred on the element origin: centre +- half axis. In the mirror frame the element is its
    // left twin's image, at mirror_position (same frame, same capsule).
    moving[i].centre = detail::mul(f.rotation, v3(w.mirrored ? e.mirror_position : e.position)) + f.position;
    const Vec3 half = detail::mul(f.rotation, v3(e.capsule_axis));
    for (int c = 0; c < 3; ++c) {  // bounded: 3 coordinates
      moving[i].cap_a[c] = moving[i].centre(c) - half(c);
      moving[i].cap_b[c] = moving[i].centre(c) + half(c);
    }
    moving[i].has_rotation = false;
  }
  work.pair_tests += static_cast<std::uint32_t>(t.count);
  const double extra = cap + kAllowance;
  // A first guess of the step, only to stop GJK early in the loop below (refine_step computes the real one).
  double best_step = motion != nullptr ? motion->min_far_window : __builtin_inf();
  // 1. Bounding spheres more than `cap` apart: nothing more to learn from the pair (in motion, it allows its far
  // window). The others go to a short list, in pair order (the pairs are sorted by moving element). One pass without
  // branches: the list index advances by the test's outcome.
  int near[kPairs];
  int n_near = 0;
  for (int a = 0; a < kMoving; ++a) {  // bounded: mm::kMovingElementCount
    const double cx = moving[a].centre.x(), cy = moving[a].centre.y(), cz = moving[a].centre.z();
    const int k0 = t.first_static[a], k1 = t.first[a + 1];
    for (int k = t.first[a]; k < k0; ++k) {  // bounded: kMotionPairs in all
      const double d2 = detail::squared_norm3(moving[a].centre - moving[t.b[k]].centre);
      const double r = t.reach[k] + extra;
      near[n_near] = k;
      n_near += !(d2 > r * r);
    }
    for (int k = k0; k < k1; ++k) {  // bounded: kMotionPairs in all
      const double* b = w.statics[t.slot[k]].centre;
      const double dx = cx - b[0], dy = cy - b[1], dz = cz - b[2];
      const double d2 = dx * dx + dy * dy + dz * dz;
      const double r = t.reach[k] + extra;
      near[n_near] = k;
      n_near += !(d2 > r * r);
    }
  }
  // Per pair, in motion: the proven clearance and how it was obtained (0 bounding spheres, 1 capsules, 2 GJK).
  double pc[kPairs];
  std::uint8_t level[kPairs];
  if (motion != nullptr) {
    for (int k = 0; k < t.count; ++k) {  // bounded: kMotionPairs
      pc[k] = cap;
      level[k] = 0;
    }
  }
  double clear = cap;
  for (int i = 0; i < n_near; ++i) {  // bounded: kMotionPairs
    const int k = near[i];
    const int ia = t.a[k];
    Posed& pa = moving[ia];
    // 2. Enclosing capsules, a proven lower bound on their distance.
    ++work.capsule_tests;
    const double lower = capsule_lower_bound(k, moving, w);
    double c = 0.0;
    std::uint8_t how = 1;
    if (lower > t.capsule_free[k]) {
      c = lower - t.capsule_free[k];
    } else {
      // 3. Exact cores: separation by more than the two inflations, proven by GJK's lower bound. Refined only as
      // far as this pair could still shorten the step (or lower the clearance).
      ++work.exact_tests;
      const Core ca = moving_core(element(ia), pa, fk);
      const Core cb = partner_core(k, moving, fk, w);
      const double threshold = t.core_free[k];
      double target = clear;
      if (motion != nullptr) {
        const double useful = best_step / motion->inv_speed[k] - 2.0 * motion->inflation[k];
        target = useful < cap ? (useful > 0.0 ? useful : 0.0) : cap;
      }
      const GjkResult g = gjk(ca, cb, threshold, threshold + target);
      work.gjk_iterations += g.iterations;
      if (!g.separated) {
        if (pair != nullptr) *pair = k;
        return Status::kInCollision;
      }
      c = g.lower - threshold;
      how = 2;
    }
    if (c < clear) clear = c < cap ? c : cap;
    if (motion != nullptr) {
      pc[k] = c < kMaxClearanceCap ? c : kMaxClearanceCap;
      level[k] = how;
      const double window = (pc[k] + 2.0 * motion->inflation[k]) * motion->inv_speed[k];
      if (window < best_step) best_step = window;
    }
  }
  if (motion != nullptr) best_step = refine_step(*motion, pc, level, moving, fk, w, work);
  *clearance = clear;
  if (step != nullptr) *step = best_step;
  return Status::kOk;
}

}  // namespace

Status check_configuration(const JointVector& q, MotionWork* work) noexcept {
  return check_configuration(MotionWorld{}, q, work);
}

Status check_configuration(const MotionWorld& world, const JointVector& q, MotionWork* work) noexcept {
  WorldPoses w;
  if (make_world(world, &w) != Status::kOk) return Status::kInvalidInput;
  MotionWork local;
  double clearance = 0.0;
  return run_pairs(w, q, 0.0, nullptr, &clearance, nullptr, nullptr, work != nullptr ? *work : local);
}

Status configuration_clearance(const JointVector& q, double cap, double* clearance, std::int32_t* pair,
                               MotionWork* work) noexcept {
  return configuration_clearance(MotionWorld{}, q, cap, clearance, pair, work);
}

Status configuration_clearance(const MotionWorld& world, const JointVector& q, double cap, double* clearance,
                               std::int32_t* pair, MotionWork* work) noexcept {
  if (pair != nullptr) *pair = -1;
  if (clearance == nullptr || !(cap >= 0.0 && cap <= kMaxClearanceCap)) return Status::kInvalidInput;
  *clearance = 0.0;
  WorldPoses w;
  if (make_world(world, &w) != Status::kOk) return Status::kInvalidInput;
  MotionWork local;
  return run_pairs(w, q, cap, nullptr, clearance, nullptr, pair, work != nullptr ? *work : local);
}

double motion_speed_bound(const JointVector& max_speed) noexcept {
  return motion_speed_bound(MotionWorld{}, max_speed);
}

double motion_speed_bound(const MotionWorld& world, const JointVector& max_speed) noexcept {
  if (world.mirrored && world.other_arm_tucked) return 0.0;
  PairMotion pm;
  pair_motion(world.other_arm_tucked ? kTuckedTable : kTwoArmTable, world.mirrored, max_speed, 0.0, pm);
  return pm.max_speed;
}

std::uint32_t motion_sample_bound(double duration, double speed_bound) noexcept {
  if (!(duration >= 0.0) || !(speed_bound >= 0.0)) return 0xFFFFFFFFu;
  const double n = std::floor(duration * speed_bound / (2.0 * mm::kMargin)) + 2.0;
  return n < 4294967295.0 ? static_cast<std::uint32_t>(n) : 0xFFFFFFFFu;
}

Status check_motion(MotionSampler sampler, const void* context, double duration, const JointVector& max_speed,
                    const MotionCheckOptions& options, MotionCheckResult* out) noexcept {
  return check_motion(MotionWorld{}, sampler, context, duration, max_speed, options, out);
}

Status check_motion(const MotionWorld& world, MotionSampler sampler, const void* context, double duration,
                    const JointVector& max_speed, const MotionCheckOptions& options, MotionCheckResult* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  *out = MotionCheckResult{};
  const double cap = options.clearance_cap;
  bool speeds_ok = true;
  for (int j = 0; j < kArmJoints; ++j)  // bounded: kArmJoints
    if (!(max_speed(j) >= 0.0 && max_speed(j) <= kMaxJointSpeed)) speeds_ok = false;
  if (sampler == nullptr || !(duration >= 0.0 && duration <= kMaxMotionDuration) || !speeds_ok ||
      !(cap >= 0.0 && cap <= kMaxClearanceCap)) {
    return out->status = Status::kInvalidInput;
  }
  WorldPoses w;
  if (make_world(world, &w) != Status::kOk) return out->status = Status::kInvalidInput;
  PairMotion pm;
  pair_motion(*w.table, w.mirrored, max_speed, cap, pm);
  out->speed_bound = pm.max_speed;
  out->sample_bound = motion_sample_bound(duration, pm.max_speed);
  if (out->sample_bound > kMaxMotionSamples) return out->status = Status::kBudgetExhausted;
  out->min_clearance = cap;
  double t = 0.0;
  for (std::uint32_t i = 0; i < kMaxMotionSamples; ++i) {  // bounded: kMaxMotionSamples (sample_bound fits)
    JointVector q;
    const Status s = sampler(context, t, &q);
    if (s != Status::kOk) return out->status = s;
    double c = 0.0, step = 0.0;
    std::int32_t pair = -1;
    const Status cs = run_pairs(w, q, cap, &pm, &c, &step, &pair, out->work);
    if (cs == Status::kInCollision) {
      out->collision_time = t;
      out->pair = pair;
      return out->status = Status::kInCollision;
    }
    if (cs != Status::kOk) return out->status = cs;
    if (c < out->min_clearance) out->min_clearance = c;
    if (t >= duration) return out->status = Status::kOk;
    // Each pair p is at least c_p + m_p apart at t in the real geometry and closes at most V_p per second: free on
    // |t' - t| < (c_p + m_p) / V_p. The next sample's pairs are free by at least m_p on their side, so a step of
    // min_p (c_p + 2 m_p) / V_p leaves no gap. Every such step is >= 2 kMargin / max_p V_p.
    t = step < duration - t ? t + step : duration;
  }
  return out->status = Status::kBudgetExhausted;  // unreachable: sample_bound <= kMaxMotionSamples
}

Status trajectory_max_speed(const Trajectory& trajectory, JointVector* max_speed) noexcept {
  if (max_speed == nullptr) return Status::kInvalidInput;
  *max_speed = JointVector::Zero();
  const std::size_t n = trajectory.waypoints.size();
  if (n == 0 || trajectory.velocity.size() + 1 < n || !std::isfinite(trajectory.duration) ||
      trajectory.duration < 0.0) {
    return Status::kInvalidInput;
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {  // bounded: kMaxTrajectoryWaypoints
    for (int j = 0; j < kArmJoints; ++j) {   // bounded: kArmJoints
      const double v = std::fabs(trajectory.velocity[k](j));
      if (!std::isfinite(v)) return Status::kInvalidInput;
      if (v > (*max_speed)(j)) (*max_speed)(j) = v;
    }
  }
  return Status::kOk;
}

namespace {
Status sample_trajectory(const void* context, double t, JointVector* q) noexcept {
  TrajectorySample s;
  const Status st = sample(*static_cast<const Trajectory*>(context), t, &s);
  if (st == Status::kOk) *q = s.position;
  return st;
}
}  // namespace

Status check_trajectory(const Trajectory& trajectory, const MotionCheckOptions& options,
                        MotionCheckResult* out) noexcept {
  return check_trajectory(MotionWorld{}, trajectory, options, out);
}

Status check_trajectory(const MotionWorld& world, const Trajectory& trajectory, const MotionCheckOptions& options,
                        MotionCheckResult* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  JointVector speed;
  if (trajectory_max_speed(trajectory, &speed) != Status::kOk) {
    *out = MotionCheckResult{};
    return out->status = Status::kInvalidInput;
  }
  return check_motion(world, &sample_trajectory, &trajectory, trajectory.duration, speed, options, out);
}

}  // namespace pavise
