// Closed-form IK of the PR2 right arm with the upper-arm roll q3 fixed (pr2.md section 4, variant A; derivation
// in docs/robot.md). Frame: torso_lift_link, wrist centre w relative to the shoulder-pan origin.
//
//   w = Rz(q1) (a1 ex + Ry(q2) v),   v = (d3 + d5 c4, d5 s3 s4, -d5 c3 s4)   (the wrist seen from the lift point)
//
// |w|^2 = a1^2 + |v|^2 + 2 a1 h with h = c2 vx + s2 vz, so h = K + L c4 is LINEAR in c4; h^2 + wz^2 = vx^2 + vz^2
// then gives a quadratic in c4. Because h keeps its sign (it is not squared away), each root gives exactly one
// (q2, q1): no spurious roots to filter, unlike the cosine-equation route. The wrist is an X-Y-X Euler set.
#include <pavise/ik.hpp>

#include <pavise/portable_math.hpp>
#include <pavise/robot.hpp>

#include "detail/arm_geometry.hpp"
#include "detail/fixed_order.hpp"

#include <cmath>
#include <cstddef>

namespace pavise {
namespace {

constexpr double kA1 = pr2::kShoulderOffset;
constexpr double kD3 = pr2::kUpperArmLength;
constexpr double kD5 = pr2::kForearmLength;
constexpr int kElbowRoots = 2;  // quadratic in cos(q4)
constexpr int kElbowSigns = 2;  // q4 = -acos, +acos
constexpr int kWristSigns = 2;  // sin(q6) < 0, > 0
static_assert(kElbowRoots * kElbowSigns * kWristSigns == static_cast<int>(kMaxIkSolutions), "branch count");
//! A discriminant above -this * (b^2 + |4ac|) counts as a double root (rounding at the workspace boundary) [-].
constexpr double kDiscriminantTolerance = 1e-12;

inline bool within(int joint, double v) noexcept {
  const std::size_t k = static_cast<std::size_t>(joint);
  return v >= pr2::kSoftLower[k] && v <= pr2::kSoftUpper[k];
}

//! Roots of the elbow quadratic closer than this (in cos q4) trigger the Newton polish [-].
constexpr double kFoldRootGap = 1e-2;
//! Absolute slack of ik_arm_distance_bounds [rad]: far above the rounding of a cosine-sine pair (1e-16).
constexpr double kScreenMargin = 1e-9;
//! Newton steps of the polish: one already takes a 1e-9 rad error to rounding level (quadratic convergence).
constexpr int kFoldPolishSteps = 1;

//! Shoulder pan, lift and elbow angles with their cosines and sines.
struct ArmAngles {
  double q1 = 0, q2 = 0, q4 = 0, c1 = 1, s1 = 0, c2 = 1, s2 = 0, c4 = 1, s4 = 0;
};

//! Wrist centre relative to the pan origin for joints 1, 2, 4 (joint 3 given by c3, s3).
inline Vec3 wrist_centre(const ArmAngles& a, double c3, double s3) noexcept {
  const double vx = kD3 + kD5 * a.c4, vy = kD5 * s3 * a.s4, vz = -kD5 * c3 * a.s4;
  const double rx = kA1 + a.c2 * vx + a.s2 * vz;  // radial reach of the wrist in the pan frame
  const double rz = -a.s2 * vx + a.c2 * vz;
  return Vec3(a.c1 * rx - a.s1 * vy, a.s1 * rx + a.c1 * vy, rz);
}

//! One Newton step on wrist_centre(q1, q2, q4) = w with the analytic Jacobian (columns: axis x (point - axis point)).
void polish(const Vec3& w, double c3, double s3, ArmAngles& a) noexcept {
  const Vec3 f = wrist_centre(a, c3, s3);
  const Vec3 lift_axis(-a.s1, a.c1, 0.0);
  const Vec3 lift_point(kA1 * a.c1, kA1 * a.s1, 0.0);
  const Vec3 upper_dir(a.c1 * a.c2, a.s1 * a.c2, -a.s2);  // Rz(q1) Ry(q2) ex
  const Vec3 col2(a.c1 * a.s2, a.s1 * a.s2, a.c2);        // Rz(q1) Ry(q2) ez
  const Vec3 elbow_axis = c3 * lift_axis + s3 * col2;     // Rz(q1) Ry(q2) Rx(q3) ey
  const Vec3 elbow_point = lift_point + kD3 * upper_dir;
  Mat3 j;
  j.col(0) = Vec3(-f.y(), f.x(), 0.0);  // ez x f
  j.col(1) = detail::cross3(lift_axis, f - lift_point);
  j.col(2) = detail::cross3(elbow_axis, f - elbow_point);
  const double det = j.determinant();
  if (!(std::fabs(det) > 1e-30)) return;  // exactly singular: keep the closed-form values
  const Mat3 j_inv = j.inverse();
  const Vec3 d = detail::mul(j_inv, Vec3(w - f));
  a.q1 = robot::wrap_once(a.q1 + d(0));
  a.q2 += d(1);
  a.q4 += d(2);
  pm::sincos(a.q1, &a.s1, &a.c1);
  pm::sincos(a.q2, &a.s2, &a.c2);
  pm::sincos(a.q4, &a.s4, &a.c4);
}

bool valid_pose(const Pose& pose) noexcept {
  const Vec3& p = pose.position;
  // Written so NaN fails every comparison.
  if (!(detail::norm3(p) <= kIkMaxPositionMagnitude)) return false;
  const Mat3& r = pose.rotation;
  const Mat3 e = detail::transposed_mul(r, r) - Mat3::Identity();
  if (!(e.cwiseAbs().maxCoeff() <= kIkOrthonormalityTolerance)) return false;
  return r.determinant() > 0.0;
}

}  // namespace

Pose wrist_in_torso_from_shield(const Pose& shield) noexcept {
  Pose w;
  if constexpr (detail::mount_is_identity()) {
    w.rotation = shield.rotation;
  } else {
    w.rotation = detail::mul_transposed(shield.rotation, detail::mount_rotation());
  }
  w.position = shield.position - detail::mul(w.rotation, detail::wrist_to_shield()) - detail::torso_origin();
  return w;
}

std::size_t select_ik_solution(const FixedVector<JointVector, kMaxIkSolutions>& solutions) noexcept {
  std::size_t best = 0;
  double best_d = 0.0;
  for (std::size_t n = 0; n < solutions.size(); ++n) {
    double d = 0.0;
    for (int i = 0; i < kArmJoints; ++i) {
      if (i == 2) continue;  // the free angle: identical in every solution
      const double e =
          robot::joint_difference(i, solutions[n](i), pr2::kIkSelectionReference[static_cast<std::size_t>(i)]);
      d += e * e;
    }
    if (n == 0 || d < best_d - kIkSelectionTieTolerance) {
      best = n;
      best_d = d;
    }
  }
  return best;
}

namespace {

// The closed form proper; the caller has validated the pose and the free angle is finite.
// Stage 1: the elbow angle. h = K + L c4, and (K + L c4)^2 = (d3 + d5 c4)^2 + d5^2 c3^2 (1 - c4^2) - wz^2, a
// quadratic in c4 = cos(q4); its real roots, larger first (the less bent elbow).
struct ElbowRoots {
  double k = 0.0, l = 0.0;                 // h = k + l c4
  double roots[kElbowRoots] = {0.0, 0.0};  // c4 values, larger first
  int count = 0;
};

ElbowRoots elbow_roots(const Vec3& w, double c3, double s3) noexcept {
  const double wz = w.z();
  const double wxy2 = w.x() * w.x() + w.y() * w.y();
  ElbowRoots e;
  e.k = (wxy2 + wz * wz - kA1 * kA1 - kD3 * kD3 - kD5 * kD5) / (2.0 * kA1);
  e.l = -kD3 * kD5 / kA1;
  const double qa = e.l * e.l - kD5 * kD5 * s3 * s3;  // > 0 on the PR2 (|L| = 1.284 > d5), kept general
  const double qb = 2.0 * (e.k * e.l - kD3 * kD5);
  const double qc = e.k * e.k - kD3 * kD3 - kD5 * kD5 * c3 * c3 + wz * wz;
  if (qa > 0.0) {
    double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0 && disc >= -kDiscriminantTolerance * (qb * qb + std::fabs(4.0 * qa * qc))) disc = 0.0;
    if (disc >= 0.0) {
      // Stable form: no cancellation between -b and sqrt(disc).
      const double sq = std::sqrt(disc);
      const double q = -0.5 * (qb + (qb >= 0.0 ? sq : -sq));
      if (q != 0.0) {
        const double r1 = q / qa;
        const double r2 = qc / q;
        e.roots[0] = r1 >= r2 ? r1 : r2;  // larger cos(q4) first: the less bent elbow
        e.roots[1] = r1 >= r2 ? r2 : r1;
        e.count = disc > 0.0 ? 2 : 1;
      } else {
        e.count = 1;  // b = 0 and disc = 0: the double root c4 = 0
      }
    }
  } else if (qb != 0.0) {
    e.roots[0] = -qc / qb;  // degenerate leading coefficient: linear (does not occur for the PR2 lengths)
    e.count = 1;
  }
  return e;
}

// Stage 2: the shoulder, q2 then q1, for the elbow in *a (q4, c4, s4 set). False when q2 leaves its limits.
bool shoulder_angles(const Vec3& w, double h, double c3, double s3, ArmAngles* a) noexcept {
  const double wz = w.z();
  const double vx = kD3 + kD5 * a->c4;
  const double vy = kD5 * s3 * a->s4;
  const double vz = -kD5 * c3 * a->s4;
  // q2 from  c2 vx + s2 vz = h  and  c2 vz - s2 vx = wz  (unique; vx >= d3 - d5 > 0).
  const double n2 = vx * vx + vz * vz;
  const double c2 = (h * vx + wz * vz) / n2;
  const double s2 = (h * vz - wz * vx) / n2;
  a->q2 = pm::atan2(s2, c2);
  if (!within(1, a->q2)) return false;
  const double m2 = std::sqrt(c2 * c2 + s2 * s2);
  a->c2 = c2 / m2;
  a->s2 = s2 / m2;
  // q1 rotates (hx, vy) onto (wx, wy), where hx = a1 + c2 vx + s2 vz is the lift point's radial reach.
  const double hx = kA1 + a->c2 * vx + a->s2 * vz;
  const double u = w.x() * hx + w.y() * vy;
  const double t = w.y() * hx - w.x() * vy;
  a->q1 = pm::atan2(t, u);
  const double m1 = std::sqrt(u * u + t * t);
  a->c1 = u / m1;
  a->s1 = t / m1;
  return true;
}

// Stage 3: the wrist, q5..q7 completing (q1..q4) to the target rotation rw; appends the solutions within limits
// (branch code: elbow root ri, elbow sign es, wrist sign). False when the wrist is straight (q6 = 0: undetermined).
bool wrist_solutions(const ArmAngles& a, double free_angle, double c3, double s3, const Mat3& rw, int branch,
                     IkSolutions& out) noexcept {
  // Rotation of joints 1-4: Rz(q1) Ry(q2) Rx(q3) Ry(q4), built column by column.
  Mat3 r = Mat3::Identity();
  detail::rotate_local(r, 2, a.c1, a.s1);
  detail::rotate_local(r, 1, a.c2, a.s2);
  detail::rotate_local(r, 0, c3, s3);
  detail::rotate_local(r, 1, a.c4, a.s4);
  // G = r^T rw = Rx(q5) Ry(q6) Rx(q7): G00 = c6, G01 = s6 s7, G02 = s6 c7, G10 = s5 s6, G20 = -c5 s6.
  const double g00 = detail::col_dot(r, 0, rw, 0);
  const double g01 = detail::col_dot(r, 0, rw, 1);
  const double g02 = detail::col_dot(r, 0, rw, 2);
  const double g10 = detail::col_dot(r, 1, rw, 0);
  const double g20 = detail::col_dot(r, 2, rw, 0);
  const double abs_s6 = std::sqrt(g01 * g01 + g02 * g02);
  if (abs_s6 < kIkStraightWristTolerance) return false;
  for (int ws = 0; ws < kWristSigns; ++ws) {  // bounded: kWristSigns
    const double sign6 = ws == 0 ? -1.0 : 1.0;
    const double q6 = pm::atan2(sign6 * abs_s6, g00);
    if (!within(5, q6)) continue;
    const double q7 = pm::atan2(sign6 * g01, sign6 * g02);
    const double q5 = pm::atan2(sign6 * g10, -sign6 * g20);
    JointVector q;
    q << a.q1, a.q2, free_angle, a.q4, q5, q6, q7;
    const std::size_t slot = out.solutions.size();
    if (!out.solutions.push_back(q)) break;  // cannot happen: capacity = branch count
    out.branch[slot] = static_cast<std::uint8_t>(branch | ws);
  }
  return true;
}

// Stages 1 and 2 for every branch: the (q1, q2, q4) triples whose wrist stage runs, in branch order, with the
// flags solve_validated reports. ik_arm_distance_bounds repeats the same first stages, value for value, without the
// arc functions and without dropping any branch.
struct ArmBranches {
  ArmAngles angles[kElbowRoots * kElbowSigns];
  int code[kElbowRoots * kElbowSigns] = {0, 0, 0, 0};  // (ri << 2) | (es << 1)
  int count = 0;
  double c3 = 1.0, s3 = 0.0;
  bool exact_exists = false;   // an exact solution ignoring limits exists (=> kOutsideJointLimits, not kUnreachable)
  Status early = Status::kOk;  // kDegenerate / kUnreachable: the wrist centre on the pan axis
};

void arm_branches(const Pose& target, double free_angle, ArmBranches* out) noexcept {
  ArmBranches& b = *out;
  const Vec3 w = target.position - detail::vec3(pr2::kJointOrigins[0]);
  const double wxy2 = w.x() * w.x() + w.y() * w.y();
  pm::sincos(free_angle, &b.s3, &b.c3);
  const double c3 = b.c3, s3 = b.s3;
  const ElbowRoots elbow = elbow_roots(w, c3, s3);

  // Wrist centre on the pan axis: every q1 fits equally, so the configuration is undetermined.
  if (wxy2 < kIkPanAxisTolerance * kIkPanAxisTolerance) {
    b.early = Status::kUnreachable;
    for (int ri = 0; ri < elbow.count; ++ri)  // bounded: kElbowRoots
      if (elbow.roots[ri] >= -1.0 && elbow.roots[ri] <= 1.0) b.early = Status::kDegenerate;
    return;
  }

  // Two close elbow roots mean the target is near a fold of the position map (its Jacobian is nearly singular), where
  // rounding in the closed form is amplified; those candidates get Newton steps on the exact position equations.
  const bool near_fold = elbow.count == 2 && elbow.roots[0] - elbow.roots[1] < kFoldRootGap;

  for (int ri = 0; ri < elbow.count; ++ri) {  // bounded: kElbowRoots
    const double c4_root = elbow.roots[ri];
    if (!(c4_root >= -1.0 && c4_root <= 1.0)) continue;
    const double h = elbow.k + elbow.l * c4_root;
    const double abs_s4 = std::sqrt((1.0 - c4_root) * (1.0 + c4_root));
    const double acos4 = pm::acos(c4_root);
    for (int es = 0; es < kElbowSigns; ++es) {  // bounded: kElbowSigns
      const double sign4 = es == 0 ? -1.0 : 1.0;
      ArmAngles a;
      a.q4 = sign4 * acos4;
      a.c4 = c4_root;
      a.s4 = sign4 * abs_s4;
      b.exact_exists = true;
      if (!within(3, a.q4)) continue;
      if (!shoulder_angles(w, h, c3, s3, &a)) continue;
      if (near_fold) {
        for (int step = 0; step < kFoldPolishSteps; ++step) polish(w, c3, s3, a);  // bounded: kFoldPolishSteps
        if (!within(1, a.q2) || !within(3, a.q4)) continue;
      }
      if (!within(0, a.q1)) continue;
      // Cheap verification of the position part: the wrist centre from (q1, q2, q4).
      if (!(detail::squared_norm3(wrist_centre(a, c3, s3) - w) <= kIkVerifyTolerance * kIkVerifyTolerance)) continue;
      b.angles[b.count] = a;
      b.code[b.count] = (ri << 2) | (es << 1);
      ++b.count;
    }
  }
}

Status solve_validated(const Pose& target, double free_angle, IkSolutions& out) noexcept {
  out.solutions.clear();
  out.selected = 0;
  if (!within(2, free_angle)) return out.status = Status::kOutsideJointLimits;
  ArmBranches b;
  arm_branches(target, free_angle, &b);
  if (b.early != Status::kOk) return out.status = b.early;
  bool degenerate = false;
  for (int k = 0; k < b.count; ++k) {  // bounded: kElbowRoots * kElbowSigns
    if (!wrist_solutions(b.angles[k], free_angle, b.c3, b.s3, target.rotation, b.code[k], out)) degenerate = true;
  }
  if (!out.solutions.empty()) {
    out.selected = select_ik_solution(out.solutions);
    return out.status = Status::kOk;
  }
  if (degenerate) return out.status = Status::kDegenerate;
  return out.status = b.exact_exists ? Status::kOutsideJointLimits : Status::kUnreachable;
}

Status invalid(IkSolutions& out) noexcept {
  out.solutions.clear();
  out.selected = 0;
  return out.status = Status::kInvalidInput;
}

}  // namespace

Status solve_ik_wrist(const Pose& wrist_in_torso, double free_angle, IkSolutions* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  IkSolutions& out = *out_ptr;
  if (!std::isfinite(free_angle) || !valid_pose(wrist_in_torso)) return invalid(out);
  return solve_validated(wrist_in_torso, free_angle, out);
}

Status solve_ik(const Pose& shield, double free_angle, IkSolutions* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  IkSolutions& out = *out_ptr;
  // Validated before the frame change so a bad rotation is reported, not propagated.
  if (!std::isfinite(free_angle) || !valid_pose(shield)) return invalid(out);
  return solve_validated(wrist_in_torso_from_shield(shield), free_angle, out);
}

IkReference ik_reference(const double (&q)[4]) noexcept {
  IkReference r;
  for (int j = 0; j < 4; ++j) {  // bounded: 4
    r.finite = r.finite && std::isfinite(q[j]);
    pm::sincos(q[j], &r.s[j], &r.c[j]);
  }
  return r;
}

Status ik_arm_distance_bounds(const Pose& wrist_in_torso, double free_angle, const IkReference& reference,
                              IkArmDistanceBounds* out) noexcept {
  if (out == nullptr) return Status::kInvalidInput;
  *out = IkArmDistanceBounds{};
  if (!std::isfinite(free_angle) || !valid_pose(wrist_in_torso)) return Status::kInvalidInput;
  if (!reference.finite) return Status::kInvalidInput;
  if (!within(2, free_angle)) return Status::kOutsideJointLimits;
  // The first stages of arm_branches, value for value up to the angles' cosines and sines; no arc function.
  const Vec3 w = wrist_in_torso.position - detail::vec3(pr2::kJointOrigins[0]);
  const double wxy2 = w.x() * w.x() + w.y() * w.y();
  if (wxy2 < kIkPanAxisTolerance * kIkPanAxisTolerance) return Status::kOk;  // no solution there
  double s3 = 0.0, c3 = 1.0;
  pm::sincos(free_angle, &s3, &c3);
  const ElbowRoots elbow = elbow_roots(w, c3, s3);
  out->exact = !(elbow.count == 2 && elbow.roots[0] - elbow.roots[1] < kFoldRootGap);
  const double* rc = reference.c;
  const double* rs = reference.s;
  // |q - r| from below by the cosine and sine of the angle q: with y = |sin(q - r)|, the distance of q - r to the
  // nearest multiple of 2 pi (<= |q - r|) is >= asin(y) >= y + y^3/6 + 3 y^5 / 40 (the arc sine's series has no
  // negative term) when cos(q - r) >= 0, else >= pi/2. kScreenMargin covers the rounding of y.
  auto distance = [](double c, double s, double cr, double sr) noexcept {
    const double cd = c * cr + s * sr;
    const double y = std::fabs(s * cr - c * sr);
    const double d = cd < 0.0 ? 0.5 * robot::kPi : y + y * y * y / 6.0 + 0.075 * y * y * y * y * y;
    return d > kScreenMargin ? d - kScreenMargin : 0.0;
  };
  for (int ri = 0; ri < elbow.count; ++ri) {  // bounded: kElbowRoots
    const double c4 = elbow.roots[ri];
    if (!(c4 >= -1.0 && c4 <= 1.0)) continue;
    const double h = elbow.k + elbow.l * c4;
    const double abs_s4 = std::sqrt((1.0 - c4) * (1.0 + c4));
    for (int es = 0; es < kElbowSigns; ++es) {  // bounded: kElbowSigns
      ArmAngles a;
      a.c4 = c4;
      a.s4 = (es == 0 ? -1.0 : 1.0) * abs_s4;
      // shoulder_angles without its arc tangents: the normalised (c2, s2) and (c1, s1) of q2 and q1.
      const double vx = kD3 + kD5 * a.c4, vy = kD5 * s3 * a.s4, vz = -kD5 * c3 * a.s4;
      const double n2 = vx * vx + vz * vz;
      const double c2 = (h * vx + w.z() * vz) / n2, s2 = (h * vz - w.z() * vx) / n2;
      const double m2 = std::sqrt(c2 * c2 + s2 * s2);
      if (!(m2 > 0.0)) continue;
      const double hx = kA1 + (c2 / m2) * vx + (s2 / m2) * vz;
      const double u = w.x() * hx + w.y() * vy, t = w.y() * hx - w.x() * vy;
      const double m1 = std::sqrt(u * u + t * t);
      if (!(m1 > 0.0)) continue;
      const std::size_t k = out->count++;
      out->d[k][0] = distance(u / m1, t / m1, rc[0], rs[0]);
      out->d[k][1] = distance(c2 / m2, s2 / m2, rc[1], rs[1]);
      out->d[k][2] = distance(a.c4, a.s4, rc[3], rs[3]);
    }
  }
  return Status::kOk;
}

Status ik_selected(const Pose& shield, double free_angle, JointVector* q_ptr) noexcept {
  if (q_ptr == nullptr) return Status::kInvalidInput;
  JointVector& q = *q_ptr;
  IkSolutions all;
  const Status s = solve_ik(shield, free_angle, &all);
  if (s == Status::kOk) q = all.solutions[all.selected];
  return s;
}

}  // namespace pavise
