// Runtime motion check (motion_check.hpp): the generated elements of gen/pr2_motion_model.hpp posed by the runtime
// FK, each checked pair through three stages of increasing cost and exactness: bounding spheres, enclosing capsules
// (segment distance), then GJK on the exact cores (point, cylinder, box) whose lower bound proves separation. Only
// + - * / and sqrt decide anything here, so the answers are the same bits on every IEEE-754 target.
#include <cmath>
#include <cstddef>
#include <pavise/kinematics.hpp>
#include <pavise/motion_check.hpp>
#include <pavise/robot.hpp>

#include "pr2_constants.hpp"
#include "pr2_motion_model.hpp"

namespace pavise {
namespace {

namespace mm = motion_model;

static_assert(mm::kSchemaVersion == 1, "gen/pr2_motion_model.hpp has another schema: regenerate it");
static_assert(mm::kUrdfHash == pr2::kUrdfHash, "the motion model and the FK constants come from different URDFs");
static_assert(mm::kRobotParamsHash == pr2::kConfigHash, "the motion model and the FK constants disagree on the robot");
static_assert(mm::kMovingElementCount > 0 && mm::kMovingElementCount <= mm::kElementCount, "malformed motion model");
static_assert(mm::kMargin > 0.0, "the continuous check needs a positive margin");

constexpr int kMoving = mm::kMovingElementCount;
constexpr int kPairs = mm::kPairCount;

//! Rounding allowance of every distance decision [m]: the computed distances (FK, products, GJK's bound) are within
//! ~1e-12 m of exact, so separation is only claimed with this much to spare, far below the 1 mm margin.
constexpr double kAllowance = 1e-6;
//! GJK stops when its bounds are this close [m]: the remaining uncertainty is then below the allowance.
constexpr double kGjkTolerance = 1e-7;

Vec3 v3(const double* p) noexcept { return Vec3(p[0], p[1], p[2]); }

//! A moving element posed in base_footprint for one configuration.
struct Posed {
  Vec3 centre;
  Vec3 cap_a, cap_b;
  Mat3 rotation;  // filled lazily: only the exact test needs it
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
//! every point pair is at least that far apart, whatever the accuracy of the direction.
double segment_lower_bound(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) noexcept {
  const Vec3 u = p1 - p0, v = q1 - q0, w = p0 - q0;
  const double a = u.dot(u), b = u.dot(v), c = v.dot(v), d = u.dot(w), e = v.dot(w);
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
  const Vec3 n = (w + sc * u) - tc * v;  // from the point on [q0, q1] to the point on [p0, p1]
  const double len = n.norm();
  if (!(len > 0.0)) return 0.0;
  const double a0 = n.dot(p0), a1 = n.dot(p1), b0 = n.dot(q0), b1 = n.dot(q1);
  return ((a0 < a1 ? a0 : a1) - (b0 > b1 ? b0 : b1)) / len;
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
        s += (axis.dot(u) >= 0.0 ? half(i) : -half(i)) * axis;
      }
      return s;
    }
    // Cylinder along the local z axis: the rim point farthest along u, computed in the element frame so that it lies
    // on the cylinder (up to rounding) even when u is nearly axial. A point outside the core would break the lower
    // bound GJK relies on.
    const Vec3 l = rotation.transpose() * u;
    const double rho = std::sqrt(l.x() * l.x() + l.y() * l.y());
    Vec3 local(0.0, 0.0, l.z() >= 0.0 ? half(2) : -half(2));
    if (rho > 0.0) {
      local.x() = half(0) * (l.x() / rho);
      local.y() = half(0) * (l.y() / rho);
    }
    return centre + rotation * local;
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
    const double d1 = -ab.dot(a), d2 = -ac.dot(a);
    if (d1 <= 0.0 && d2 <= 0.0) {
      out.keep1(a);
      return a;
    }
    const double d3 = -ab.dot(b), d4 = -ac.dot(b);
    if (d3 >= 0.0 && d4 <= d3) {
      out.keep1(b);
      return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
      out.keep2(a, b);
      return a + (d1 / (d1 - d3)) * ab;
    }
    const double d5 = -ab.dot(c), d6 = -ac.dot(c);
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
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0.0 ? -p[0].dot(ab) / len2 : 0.0;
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
      const Vec3 nrm = (y - x).cross(z - x);
      const double so = -x.dot(nrm), sw = (w - x).dot(nrm);
      if (!(so * sw < 0.0)) continue;
      const double dq = triangle(x, y, z, *this).squaredNorm();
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
    const double vv = v.squaredNorm();
    if (!(vv > 0.0)) return r;  // touching or overlapping cores
    const Vec3 w = A.support(-v) - B.support(v);
    const double vn = std::sqrt(vv);
    // Every point x of A - B has x.v >= w.v: the cores are at least w.v / |v| apart.
    const double lower = v.dot(w) / vn;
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
  if (!p.has_rotation) {
    p.rotation = fk.frames[static_cast<std::size_t>(e.body)].rotation * element_rotation(e);
    p.has_rotation = true;
  }
  return Core{e.shape, p.centre, p.rotation, v3(e.half)};
}

Core static_core(const mm::Element& e) noexcept {
  return Core{e.shape, v3(e.position), element_rotation(e), v3(e.half)};
}

//! The first stage in structure-of-arrays form (so that it vectorises): per pair the partner's centre (NaN for a
//! moving partner, which the second pass handles) and the sum of the two bounding radii; pairs of moving element a
//! are [first[a], first[a + 1]) (kPairs is sorted by a).
struct BroadPhase {
  double x[kPairs], y[kPairs], z[kPairs], reach[kPairs];
  int first[kMoving + 1];
};

constexpr BroadPhase make_broad_phase() {
  BroadPhase b{};
  for (int a = 0; a <= kMoving; ++a) b.first[a] = kPairs;  // bounded: mm::kMovingElementCount
  for (int k = kPairs - 1; k >= 0; --k) {                  // bounded: kMotionPairs
    const mm::Element& e = mm::kElements[mm::kPairs[k].b];
    const bool moves = mm::kPairs[k].b < kMoving;
    const double nan = __builtin_nan("");
    b.x[k] = moves ? nan : e.position[0];
    b.y[k] = moves ? nan : e.position[1];
    b.z[k] = moves ? nan : e.position[2];
    b.reach[k] = mm::kElements[mm::kPairs[k].a].bound_radius + e.bound_radius;
    b.first[mm::kPairs[k].a] = k;
  }
  for (int a = kMoving - 1; a >= 0; --a)  // bounded: mm::kMovingElementCount; elements without pairs
    if (b.first[a] > b.first[a + 1]) b.first[a] = b.first[a + 1];
  return b;
}
constexpr BroadPhase kBroad = make_broad_phase();
static_assert(kBroad.first[0] == 0, "motion model pairs must be sorted by their moving element");

//! Per continuous check: each pair's speed bound and the time windows it grants (docs/collision.md). V_p bounds how
//! fast any point of one element of pair p moves relative to the other: for a static partner the moving element's
//! reach about the joints that carry it, for two moving elements the distal one's reach about the joints between
//! their bodies (in the proximal body's frame, only those move it).
struct PairMotion {
  double inv_speed[kPairs];   // 1 / V_p [s/m] (+inf for a pair that cannot move)
  double inflation[kPairs];   // m_p: the margin, or twice it when both elements move [m]
  double far_window[kPairs];  // (cap + 2 m_p) / V_p: the step a pair allows when it is more than cap apart [s]
  double max_speed;           // max_p V_p [m/s]
};

void pair_motion(const JointVector& max_speed, double cap, PairMotion& pm) noexcept {
  pm.max_speed = 0.0;
  for (int k = 0; k < kPairs; ++k) {  // bounded: kMotionPairs
    const mm::Element& ea = mm::kElements[mm::kPairs[k].a];
    const bool b_moves = mm::kPairs[k].b < kMoving;
    const mm::Element& moved = b_moves ? mm::kElements[mm::kPairs[k].b] : ea;
    const int first_joint = b_moves ? ea.body + 1 : 0;
    double v = 0.0;
    for (int j = first_joint; j < kArmJoints; ++j) v += moved.reach[j] * std::fabs(max_speed(j));  // bounded: 7
    pm.inflation[k] = b_moves ? 2.0 * mm::kMargin : mm::kMargin;
    pm.inv_speed[k] = v > 0.0 ? 1.0 / v : __builtin_inf();
    pm.far_window[k] = (cap + 2.0 * pm.inflation[k]) * pm.inv_speed[k];
    if (v > pm.max_speed) pm.max_speed = v;
  }
}

//! The pair loop shared by every check. Returns kOk with *clearance (a lower bound on the smallest distance between
//! the elements of any pair, capped at `cap`) and, given `motion`, *step: the longest step to the next sample that
//! the margin argument allows; or kInCollision with *pair. cap = 0 without motion: the boolean check (each pair stops
//! at its first proof).
Status run_pairs(const JointVector& q, double cap, const PairMotion* motion, double* clearance, double* step,
                 std::int32_t* pair, MotionWork& work) noexcept {
  ArmPoses fk;
  if (arm_poses(q, fk) != Status::kOk) return Status::kInvalidInput;
  ++work.samples;
  Posed moving[kMoving];
  for (int i = 0; i < kMoving; ++i) {  // bounded: mm::kMovingElementCount
    const mm::Element& e = mm::kElements[i];
    const Pose& f = fk.frames[static_cast<std::size_t>(e.body)];
    // The capsule is centred on the element origin: centre +- half axis.
    moving[i].centre = f.rotation * v3(e.position) + f.position;
    const Vec3 half = f.rotation * v3(e.capsule_axis);
    moving[i].cap_a = moving[i].centre - half;
    moving[i].cap_b = moving[i].centre + half;
    moving[i].has_rotation = false;
  }
  // 1. Bounding spheres more than `cap` apart: nothing more to learn from the pair. A flat pass that vectorises.
  double ax[kPairs], ay[kPairs], az[kPairs], excess[kPairs];
  for (int a = 0; a < kMoving; ++a) {                              // bounded: mm::kMovingElementCount
    for (int k = kBroad.first[a]; k < kBroad.first[a + 1]; ++k) {  // bounded: kMotionPairs in all
      ax[k] = moving[a].centre.x();
      ay[k] = moving[a].centre.y();
      az[k] = moving[a].centre.z();
    }
  }
  const double extra = cap + kAllowance;
  for (int k = 0; k < kPairs; ++k) {  // bounded: kMotionPairs
    const double dx = ax[k] - kBroad.x[k], dy = ay[k] - kBroad.y[k], dz = az[k] - kBroad.z[k];
    const double r = kBroad.reach[k] + extra;
    excess[k] = dx * dx + dy * dy + dz * dz - r * r;  // NaN for a moving partner: decided in the loop below
  }
  work.pair_tests += kMotionPairs;
  double clear = cap;
  double best_step = __builtin_inf();
  for (int k = 0; k < kPairs; ++k) {  // bounded: kMotionPairs
    const int ia = mm::kPairs[k].a, ib = mm::kPairs[k].b;
    const mm::Element &ea = mm::kElements[ia], &eb = mm::kElements[ib];
    const bool b_moves = ib < kMoving;  // static elements are posed in base_footprint already
    Posed& pa = moving[ia];
    bool far = excess[k] > 0.0;
    if (b_moves) {
      const double reach = ea.bound_radius + eb.bound_radius + extra;
      far = (pa.centre - moving[ib].centre).squaredNorm() > reach * reach;
    }
    if (far) {
      if (motion != nullptr && motion->far_window[k] < best_step) best_step = motion->far_window[k];
      continue;
    }
    // 2. Enclosing capsules.
    ++work.capsule_tests;
    const double rc = ea.capsule_radius + eb.capsule_radius;
    const double lower = b_moves ? segment_lower_bound(pa.cap_a, pa.cap_b, moving[ib].cap_a, moving[ib].cap_b)
                                 : segment_lower_bound(pa.cap_a, pa.cap_b, v3(eb.position) - v3(eb.capsule_axis),
                                                       v3(eb.position) + v3(eb.capsule_axis));
    const double free_at = rc + kAllowance;
    double c = 0.0;
    if (lower > free_at) {
      c = lower - free_at;
    } else {
      // 3. Exact cores: separation by more than the two inflations, proven by GJK's lower bound. Refined only as
      // far as this pair could still shorten the step (or lower the clearance).
      ++work.exact_tests;
      const Core ca = moving_core(ea, pa, fk);
      const Core cbc = b_moves ? moving_core(eb, moving[ib], fk) : static_core(eb);
      const double threshold = ea.radius + eb.radius + kAllowance;
      double target = clear;
      if (motion != nullptr) {
        const double useful = best_step / motion->inv_speed[k] - 2.0 * motion->inflation[k];
        target = useful < cap ? (useful > 0.0 ? useful : 0.0) : cap;
      }
      const GjkResult g = gjk(ca, cbc, threshold, threshold + target);
      work.gjk_iterations += g.iterations;
      if (!g.separated) {
        if (pair != nullptr) *pair = k;
        return Status::kInCollision;
      }
      c = g.lower - threshold;
    }
    if (c > cap) c = cap;
    if (c < clear) clear = c;
    if (motion != nullptr) {
      const double w = (c + 2.0 * motion->inflation[k]) * motion->inv_speed[k];
      if (w < best_step) best_step = w;
    }
  }
  *clearance = clear;
  if (step != nullptr) *step = best_step;
  return Status::kOk;
}

}  // namespace

Status check_configuration(const JointVector& q, MotionWork* work) noexcept {
  MotionWork local;
  double clearance = 0.0;
  return run_pairs(q, 0.0, nullptr, &clearance, nullptr, nullptr, work != nullptr ? *work : local);
}

Status configuration_clearance(const JointVector& q, double cap, double* clearance, std::int32_t* pair,
                               MotionWork* work) noexcept {
  if (pair != nullptr) *pair = -1;
  if (clearance == nullptr || !(cap >= 0.0 && cap <= kMaxClearanceCap)) return Status::kInvalidInput;
  *clearance = 0.0;
  MotionWork local;
  return run_pairs(q, cap, nullptr, clearance, nullptr, pair, work != nullptr ? *work : local);
}

double motion_speed_bound(const JointVector& max_speed) noexcept {
  PairMotion pm;
  pair_motion(max_speed, 0.0, pm);
  return pm.max_speed;
}

std::uint32_t motion_sample_bound(double duration, double speed_bound) noexcept {
  if (!(duration >= 0.0) || !(speed_bound >= 0.0)) return 0xFFFFFFFFu;
  const double n = std::floor(duration * speed_bound / (2.0 * mm::kMargin)) + 2.0;
  return n < 4294967295.0 ? static_cast<std::uint32_t>(n) : 0xFFFFFFFFu;
}

Status check_motion(MotionSampler sampler, const void* context, double duration, const JointVector& max_speed,
                    const MotionCheckOptions& options, MotionCheckResult* out) noexcept {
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
  PairMotion pm;
  pair_motion(max_speed, cap, pm);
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
    const Status cs = run_pairs(q, cap, &pm, &c, &step, &pair, out->work);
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
  const Status st = sample(*static_cast<const Trajectory*>(context), t, s);
  if (st == Status::kOk) *q = s.position;
  return st;
}
}  // namespace

Status check_trajectory(const Trajectory& trajectory, const MotionCheckOptions& options,
                        MotionCheckResult* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  JointVector speed;
  if (trajectory_max_speed(trajectory, &speed) != Status::kOk) {
    *out = MotionCheckResult{};
    return out->status = Status::kInvalidInput;
  }
  return check_motion(&sample_trajectory, &trajectory, trajectory.duration, speed, options, out);
}

}  // namespace pavise
