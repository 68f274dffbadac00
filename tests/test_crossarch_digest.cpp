// Cross-architecture digest: runs a fixed, seeded set of inputs through the public runtime API and prints a digest
// of the exact output bits, one line per section. The aarch64 build runs it under qemu and compares with the same
// program built natively for x86-64 (tests/crossarch/compare_digest.cmake); any differing bit fails that test.
//
//   test_crossarch_digest            one line per section + a total
//   test_crossarch_digest --dump     also every recorded value, to locate the first difference with diff(1)
//   test_crossarch_digest --dump=S   the same for section S only
//   test_crossarch_digest --perturb  flips the lowest bit of the first recorded value (the comparison's self-test)
//
// Adding a section: write `void section_xxx(Recorder& r)` that feeds seeded inputs through the public API and records
// every output with r.add(...), and append it to kSections. Record statuses and every double of every result; inputs
// come from Rng only (a fixed generator whose doubles are exact on every platform, unlike <random> distributions).
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/landing.hpp>
#include <pavise/pavise.hpp>
#include <pavise/planner.hpp>
#include <pavise/quartic.hpp>
#include <pavise/replan.hpp>
#include <pavise/retiming.hpp>
#include <pavise/robot.hpp>
#include <pavise/tables.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace {

// SplitMix64: fully specified integer arithmetic, so every platform draws the same stream.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  //! Uniform in [0, 1): 53 random bits times 2^-53, exact in binary64.
  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  //! Uniform in [lo, hi): one multiply and one add, each correctly rounded (no contraction in this file either).
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  //! A point of the box [lo, hi). Draws x, then y, then z: never draw inside one function call's argument list,
  //! whose evaluation order differs between compilers and targets.
  pavise::Vec3 box(const pavise::Vec3& lo, const pavise::Vec3& hi) {
    pavise::Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = uniform(lo[i], hi[i]);
    return v;
  }

 private:
  std::uint64_t state_;
};

// FNV-1a over the bytes of every recorded value, in a fixed (little-endian) byte order.
class Recorder {
 public:
  Recorder(const char* section, bool dump, bool* perturb) : section_(section), dump_(dump), perturb_(perturb) {}

  void add_u64(std::uint64_t v, char tag) {
    if (*perturb_) {
      v ^= 1u;
      *perturb_ = false;
    }
    if (dump_)
      std::printf("  %s #%llu %c %016llx\n", section_, static_cast<unsigned long long>(count_), tag,
                  static_cast<unsigned long long>(v));
    for (int i = 0; i < 8; ++i) mix(static_cast<std::uint8_t>(v >> (8 * i)));
    ++count_;
  }
  void add(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    // NaN payloads differ by ISA (x86 produces the negative default NaN, aarch64 the positive one); the runtime
    // must never return NaN anyway, so count them and hash one canonical pattern.
    if (v != v) {
      bits = 0x7FF8000000000000ull;
      ++nans_;
    }
    add_u64(bits, 'd');
  }
  void add(std::int64_t v) { add_u64(static_cast<std::uint64_t>(v), 'i'); }
  void add(bool v) { add_u64(v ? 1u : 0u, 'b'); }
  void add(pavise::Status s) { add_u64(static_cast<std::uint8_t>(s), 's'); }
  void add(const pavise::Vec3& v) {
    add(v.x());
    add(v.y());
    add(v.z());
  }
  //! A NUL-terminated string, at most kMaxString bytes.
  void add(const char* s) {
    constexpr std::size_t kMaxString = 256;
    std::size_t n = 0;
    std::uint64_t h = 0xCBF29CE484222325ull;  // the string's own FNV-1a, so --dump shows one line per string
    while (n < kMaxString && s[n] != '\0') {
      h = (h ^ static_cast<std::uint8_t>(s[n])) * 0x100000001B3ull;
      ++n;
    }
    add_u64(n, 'n');
    add_u64(h, 'h');
  }

  std::uint64_t hash() const { return hash_; }
  std::uint64_t count() const { return count_; }
  std::uint64_t nans() const { return nans_; }

 private:
  void mix(std::uint8_t byte) {
    hash_ ^= byte;
    hash_ *= 0x100000001B3ull;
  }
  const char* section_;
  bool dump_;
  bool* perturb_;
  std::uint64_t hash_ = 0xCBF29CE484222325ull;
  std::uint64_t count_ = 0;
  std::uint64_t nans_ = 0;
};

// ---- sections -----------------------------------------------------------------------------------------------

void section_status_table(Recorder& r) {
  for (int v = 0; v < 256; ++v) {
    const auto s = static_cast<pavise::Status>(v);
    r.add(s);
    r.add(pavise::status_name(s));
    r.add(pavise::to_string(s));
    r.add(pavise::is_misuse(s));
  }
}

// Polynomials from chosen roots (real, clustered, double, widely spread, complex pairs) with a random scale, plus
// plain random coefficients; then the cubic and quadratic entry points.
void record_roots(Recorder& r, const pavise::PolynomialRoots& p) {
  r.add(p.status);
  r.add(static_cast<std::int64_t>(p.degree));
  r.add(static_cast<std::int64_t>(p.unrepresentable));
  r.add(static_cast<std::int64_t>(p.roots.size()));
  for (std::size_t i = 0; i < p.roots.size(); ++i) r.add(p.roots[i]);
}

void section_quartic(Recorder& r) {
  constexpr int kCases = 4000;
  Rng rng(0x5155415254494331ull);
  for (int i = 0; i < kCases; ++i) {
    const int kind = static_cast<int>(rng.next() % 5);
    double z[4];
    for (double& v : z) v = rng.uniform(-10.0, 10.0);
    if (kind == 1) z[1] = z[0] * (1.0 + 1e-9 * rng.unit());  // cluster
    if (kind == 2) z[1] = z[0];                              // double root
    if (kind == 3) {
      for (int k = 0; k < 4; ++k) z[k] *= static_cast<double>(1ull << (12 * k));  // spread over ~11 decades
    }
    const double scale = rng.uniform(0.5, 2.0) * (kind == 4 ? 1e-150 : 1.0);
    double a4, a3, a2, a1, a0;
    if (kind == 4 || (i % 7) == 0) {
      // Complex pair (re +- i im) times two real roots.
      const double re = z[0], im = std::abs(z[1]) + 0.25;
      const double q0 = re * re + im * im, q1 = -2.0 * re;  // t^2 + q1 t + q0
      const double s1 = -(z[2] + z[3]), s0 = z[2] * z[3];   // t^2 + s1 t + s0
      a4 = 1.0;
      a3 = q1 + s1;
      a2 = q0 + q1 * s1 + s0;
      a1 = q0 * s1 + q1 * s0;
      a0 = q0 * s0;
    } else {
      const double e1 = z[0] + z[1] + z[2] + z[3];
      const double e2 = z[0] * z[1] + z[0] * z[2] + z[0] * z[3] + z[1] * z[2] + z[1] * z[3] + z[2] * z[3];
      const double e3 = z[0] * z[1] * z[2] + z[0] * z[1] * z[3] + z[0] * z[2] * z[3] + z[1] * z[2] * z[3];
      const double e4 = z[0] * z[1] * z[2] * z[3];
      a4 = 1.0;
      a3 = -e1;
      a2 = e2;
      a1 = -e3;
      a0 = e4;
    }
    record_roots(r, pavise::solve_quartic(scale * a4, scale * a3, scale * a2, scale * a1, scale * a0));
  }
  for (int i = 0; i < kCases / 4; ++i) {
    const double c[5] = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5),
                         rng.uniform(-5, 5)};
    record_roots(r, pavise::solve_quartic(c[0], c[1], c[2], c[3], c[4]));
    record_roots(r, pavise::solve_cubic(c[0], c[1], c[2], c[3]));
    record_roots(r, pavise::solve_quadratic(c[0], c[1], c[2]));
  }
}

void record_landing(Recorder& r, const pavise::LandingPrediction& p) {
  r.add(p.status);
  r.add(p.has_landing);
  r.add(p.time);
  r.add(p.point);
  r.add(p.velocity);
  r.add(p.on_cap);
  r.add(p.angle);
}

// Throws from a few metres in front of the robot aimed near the cap, wild throws (mostly misses), grazing throws
// tuned to touch the sphere tangentially, and throws starting on or inside the sphere.
void section_landing(Recorder& r) {
  constexpr int kCases = 3000;
  const pavise::SphericalCap cap = pavise::default_surface();
  Rng rng(0x4C414E44494E4721ull);
  for (int i = 0; i < kCases; ++i) {
    pavise::ObjectState s;
    const int kind = i % 4;
    if (kind == 0 || kind == 1) {
      s.position = rng.box(pavise::Vec3(2.0, -2.0, 0.0), pavise::Vec3(6.0, 2.0, 2.0));
      const pavise::Vec3 target = rng.box(pavise::Vec3(0.0, -0.6, 0.5), pavise::Vec3(1.0, 0.6, 1.8));
      const double flight = rng.uniform(0.3, 1.2);  // [s]
      s.velocity = (target - s.position) / flight;
      s.velocity.z() += 0.5 * pavise::kGravity * flight;
      if (kind == 1) s.velocity += rng.box(pavise::Vec3::Constant(-3.0), pavise::Vec3::Constant(3.0));
    } else if (kind == 2) {
      // Horizontal throw at the height of the sphere's top, offset so the path passes within ~1e-6 m of it.
      const double top = cap.centre.z() + cap.radius;
      s.position = rng.box(pavise::Vec3(1.0, -0.5, top - 1e-6), pavise::Vec3(4.0, 0.5, top + 1e-6));
      s.velocity = rng.box(pavise::Vec3(-8.0, 0.0, -1e-6), pavise::Vec3(-1.0, 0.0, 1e-6));
    } else {
      // On the sphere (radius scaled by 1 +- 1e-12) or inside it, moving in a random direction.
      const pavise::Vec3 dir = rng.box(pavise::Vec3::Constant(-1.0), pavise::Vec3::Constant(1.0));
      const double n = dir.norm() > 1e-3 ? dir.norm() : 1.0;
      s.position = cap.centre + dir / n * cap.radius * (1.0 + rng.uniform(-1e-12, 1e-12)) * (i % 8 == 3 ? 0.5 : 1.0);
      s.velocity = rng.box(pavise::Vec3::Constant(-5.0), pavise::Vec3::Constant(5.0));
    }
    const std::array<double, 5> q = pavise::landing_quartic(s, cap);
    for (double c : q) r.add(c);
    record_landing(r, pavise::predict_landing(s, cap));
  }
}

// FK and IK of seeded configurations, then plan_block on seeded throws of the paper's §IV protocol on the default
// table: status, goal, lattice path and every joint value and time of the plan.
void section_kinematics(Recorder& r) {
  Rng rng(0x4B494E454D415449ull);
  const pavise::JointVector lo = pavise::robot::soft_lower(), hi = pavise::robot::soft_upper();
  for (int i = 0; i < 2000; ++i) {
    pavise::JointVector q;
    for (int j = 0; j < pavise::kArmJoints; ++j) q(j) = rng.uniform(lo(j), hi(j));
    pavise::Pose shield;
    r.add(pavise::shield_pose(q, &shield));
    r.add(shield.position);
    for (int c = 0; c < 3; ++c) r.add(pavise::Vec3(shield.rotation.col(c)));
    pavise::IkSolutions sol;
    r.add(pavise::solve_ik(shield, q(2), &sol));
    r.add(static_cast<std::int64_t>(sol.solutions.size()));
    for (const pavise::JointVector& s : sol.solutions) {
      for (int j = 0; j < pavise::kArmJoints; ++j) r.add(s(j));
    }
  }
}

void section_planner(Recorder& r) {
  Rng rng(0x504C414E4E455221ull);
  static pavise::Plan plan;
  for (int i = 0; i < 300; ++i) {
    // §IV: start 8 m out on the right half of the arc, horizontal 3..8 m/s at the robot, arriving at 0.4..1.6 m
    // height with a pitch of +-50 deg.
    const double az = rng.uniform(-0.4, 0.0), speed = rng.uniform(3.0, 8.0), h = rng.uniform(0.4, 1.6);
    const double pitch = rng.uniform(-50.0, 50.0) * 3.14159265358979323846 / 180.0;
    const pavise::Vec3 dir(std::cos(az), std::sin(az), 0.0);
    const pavise::Vec3 w = pavise::Vec3(0.0, 0.0, h) - pavise::Vec3(-0.7, 0.0, 0.9);
    const double b = dir.dot(w), c = w.squaredNorm() - 1.56 * 1.56;
    const double rho = -b + std::sqrt(b * b - c), T = (8.0 - rho) / speed, g = pavise::kGravity;
    const double vz0 = speed * std::tan(pitch) + g * T;
    pavise::ObjectState s;
    s.position = 8.0 * dir + pavise::Vec3(0.0, 0.0, h - vz0 * T + 0.5 * g * T * T);
    s.velocity = -speed * dir + pavise::Vec3(0.0, 0.0, vz0);
    r.add(pavise::plan_block(pavise::default_table(), s, pavise::PlanOptions{}, &plan));
    r.add(plan.has_plan);
    if (!plan.has_plan) continue;
    r.add(static_cast<std::int64_t>(plan.goal_state.key()));
    r.add(static_cast<std::int64_t>(plan.region));
    for (const pavise::LatticeState& st : plan.chain) r.add(static_cast<std::int64_t>(st.key()));
    for (const pavise::JointVector& q : plan.trajectory.waypoints) {
      for (int j = 0; j < pavise::kArmJoints; ++j) r.add(q(j));
    }
    r.add(plan.execution_time);
    r.add(plan.margin);
  }
}

// Retiming from seeded moving states: PR2 or random limits, velocities anywhere up to (and at) the limit, goals
// far, near, at the braking point (where the double-double evaluation decides the direction) or behind it; some
// with a requested later arrival. Every phase, range and a few samples, including past the end.
void section_retiming(Recorder& r) {
  Rng rng(0x524554494D494E47ull);
  static pavise::RetimedTrajectory tr;
  for (int i = 0; i < 400; ++i) {
    pavise::JointLimits limits;
    limits.max_velocity = pavise::robot::moveit_max_velocity();
    limits.max_acceleration = pavise::robot::moveit_max_acceleration();
    const bool random_limits = (i % 2) == 1;
    pavise::JointVector q0, v0, goal;
    for (int j = 0; j < pavise::kArmJoints; ++j) {
      if (random_limits) {
        limits.max_velocity(j) = rng.uniform(0.1, 4.0);
        limits.max_acceleration(j) = rng.uniform(0.1, 10.0);
      }
      const double vmax = limits.max_velocity(j), a = limits.max_acceleration(j);
      q0(j) = rng.uniform(-3.0, 3.0);
      const int kind = static_cast<int>(rng.next() % 6);
      v0(j) = kind == 0 ? vmax : (kind == 1 ? -vmax : rng.uniform(-vmax, vmax));
      const double brake = v0(j) * (v0(j) < 0.0 ? -v0(j) : v0(j)) / (2.0 * a);
      const int where = static_cast<int>(rng.next() % 5);
      const double d = where == 0   ? brake
                       : where == 1 ? brake * rng.uniform(0.0, 1.0)
                       : where == 2 ? -brake * rng.uniform(0.0, 2.0)
                       : where == 3 ? rng.uniform(-0.05, 0.05)
                                    : rng.uniform(-4.0, 4.0);
      goal(j) = q0(j) + d;
    }
    const double later = (i % 3) == 0 ? rng.uniform(0.0, 8.0) : 0.0;
    double minimum = 0.0;
    r.add(pavise::minimum_retime_duration(q0, v0, goal, limits, &minimum));
    r.add(minimum);
    r.add(pavise::retime(q0, v0, goal, limits, later, &tr));
    r.add(tr.duration);
    for (int j = 0; j < pavise::kArmJoints; ++j) {
      r.add(tr.minimum_duration(j));
      r.add(tr.lowest(j));
      r.add(tr.highest(j));
      r.add(tr.peak_speed(j));
      for (const pavise::RetimePhase& p : tr.phases[static_cast<std::size_t>(j)]) {
        r.add(p.begin);
        r.add(p.position);
        r.add(p.velocity);
        r.add(p.acceleration);
      }
    }
    for (double f : {0.0, 0.1, 0.37, 0.5, 0.81, 0.999, 1.0, 1.2}) {
      pavise::TrajectorySample s;
      r.add(pavise::sample(tr, f * tr.duration, &s));
      for (int j = 0; j < pavise::kArmJoints; ++j) {
        r.add(s.position(j));
        r.add(s.velocity(j));
        r.add(s.acceleration(j));
      }
    }
  }
}

// Replans from seeded mid-motion states on the default table: a §IV throw and its plan, a splice during its motion
// after a reaction latency, and a second estimate (the object on its parabola then, its velocity perturbed by up
// to 0.3 m/s per axis); then a replan of that replan 20 ms later. Status, choice, splice state, every phase of the
// transition, times, the motion check's result and the counted work (the sample times follow the clearances, so
// the counts expose any difference in the check's arithmetic).
void record_replan(Recorder& r, const pavise::Replan& p) {
  r.add(p.status);
  r.add(p.has_plan);
  r.add(p.landing.time);
  r.add(p.landing.point);
  r.add(static_cast<std::int64_t>(p.work.candidates));
  r.add(static_cast<std::int64_t>(p.work.covered));
  r.add(static_cast<std::int64_t>(p.work.retimes));
  r.add(static_cast<std::int64_t>(p.work.limit_rejections));
  r.add(static_cast<std::int64_t>(p.work.motion_checks));
  r.add(static_cast<std::int64_t>(p.work.collision_rejections));
  r.add(static_cast<std::int64_t>(p.work.budget_rejections));
  r.add(static_cast<std::int64_t>(p.work.motion.samples));
  r.add(static_cast<std::int64_t>(p.work.motion.capsule_tests));
  r.add(static_cast<std::int64_t>(p.work.motion.exact_tests));
  r.add(static_cast<std::int64_t>(p.work.motion.gjk_iterations));
  if (!p.has_plan) return;
  r.add(static_cast<std::int64_t>(p.goal_state.key()));
  r.add(static_cast<std::int64_t>(p.candidate));
  for (int j = 0; j < pavise::kArmJoints; ++j) {
    r.add(p.start.position(j));
    r.add(p.start.velocity(j));
    r.add(p.goal_joints(j));
    for (const pavise::RetimePhase& ph : p.trajectory.phases[static_cast<std::size_t>(j)]) {
      r.add(ph.begin);
      r.add(ph.position);
      r.add(ph.velocity);
      r.add(ph.acceleration);
    }
  }
  r.add(p.trajectory.duration);
  r.add(p.execution_time);
  r.add(p.margin);
  r.add(p.check.min_clearance);
  r.add(p.check.speed_bound);
  r.add(static_cast<std::int64_t>(p.check.sample_bound));
}

// The motion check inside replan once differed here: Eigen's NEON products fuse multiply-adds (vfmaq_f64), which
// -ffp-contract=off does not reach; the runtime now writes its 3-D products out (src/detail/fixed_order.hpp) and the
// aarch64 build rejects any fused multiply-add in the runtime's objects (test runtime_has_no_fma).
void section_replan(Recorder& r) {
  Rng rng(0x5245504C414E2121ull);
  static pavise::Planner planner;
  static pavise::Plan plan;
  static pavise::Replan replan, again;
  r.add(planner.setup(pavise::default_table()));
  for (int i = 0; i < 300; ++i) {
    const double az = rng.uniform(-0.4, 0.0), speed = rng.uniform(3.0, 8.0), h = rng.uniform(0.4, 1.6);
    const double pitch = rng.uniform(-50.0, 50.0) * 3.14159265358979323846 / 180.0;
    const pavise::Vec3 dir(std::cos(az), std::sin(az), 0.0);
    const pavise::Vec3 w = pavise::Vec3(0.0, 0.0, h) - pavise::Vec3(-0.7, 0.0, 0.9);
    const double b = dir.dot(w), c = w.squaredNorm() - 1.56 * 1.56;
    const double rho = -b + std::sqrt(b * b - c), T = (8.0 - rho) / speed, g = pavise::kGravity;
    const double vz0 = speed * std::tan(pitch) + g * T;
    pavise::ObjectState first;
    first.position = 8.0 * dir + pavise::Vec3(0.0, 0.0, h - vz0 * T + 0.5 * g * T * T);
    first.velocity = -speed * dir + pavise::Vec3(0.0, 0.0, vz0);
    const double fraction = rng.uniform(0.0, 1.0), latency = rng.uniform(0.0, 0.05);
    const pavise::Vec3 dv = rng.box(pavise::Vec3(-0.3, -0.3, -0.3), pavise::Vec3(0.3, 0.3, 0.3));
    r.add(planner.plan(first, &plan));
    if (!plan.has_plan) continue;
    const double elapsed = fraction * plan.execution_time;
    pavise::ObjectState second;
    second.position = first.position + first.velocity * elapsed + pavise::Vec3(0.0, 0.0, -0.5 * g * elapsed * elapsed);
    second.velocity = first.velocity + pavise::Vec3(0.0, 0.0, -g * elapsed) + dv;
    pavise::ReplanOptions options;
    options.reaction_latency = latency;
    r.add(planner.replan(second, pavise::CurrentMotion{&plan.trajectory, nullptr}, elapsed, options, &replan));
    record_replan(r, replan);
    if (!replan.has_plan || latency > 0.02) continue;
    pavise::ObjectState later;
    later.position = second.position + second.velocity * 0.02 + pavise::Vec3(0.0, 0.0, -0.5 * g * 0.02 * 0.02);
    later.velocity = second.velocity + pavise::Vec3(0.0, 0.0, -g * 0.02);
    r.add(planner.replan(later, pavise::CurrentMotion{nullptr, &replan.trajectory}, 0.02 - latency,
                         pavise::ReplanOptions{}, &again));
    record_replan(r, again);
  }
}

struct Section {
  const char* name;
  void (*run)(Recorder&);
};

constexpr Section kSections[] = {
    {"status_table", section_status_table},
    {"quartic", section_quartic},
    {"landing", section_landing},
    {"kinematics", section_kinematics},
    {"planner", section_planner},
    {"retiming", section_retiming},
    {"replan", section_replan},
};

constexpr std::uint64_t kDigestFormat = 1;  // bump when the output format (not the sections) changes

}  // namespace

int main(int argc, char** argv) {
  bool dump = false;
  const char* dump_only = nullptr;  // --dump=<section>: dump that section only
  bool perturb = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--dump") == 0)
      dump = true;
    else if (std::strncmp(argv[i], "--dump=", 7) == 0)
      dump_only = argv[i] + 7;
    else if (std::strcmp(argv[i], "--perturb") == 0)
      perturb = true;
    // Anything else is ignored: ctest passes the common suite flags (--scale=...), and the digest has fixed sizes.
  }
  const bool check_repeat = !perturb;
  std::printf("pavise crossarch digest format %llu\n", static_cast<unsigned long long>(kDigestFormat));
  std::uint64_t total = 0xCBF29CE484222325ull;
  int nan_sections = 0;
  for (const Section& s : kSections) {
    Recorder r(s.name, dump || (dump_only != nullptr && std::strcmp(dump_only, s.name) == 0), &perturb);
    s.run(r);
    // Run twice: a section whose output changes within one process reads uninitialised memory.
    bool no_perturb = false;
    Recorder again(s.name, false, &no_perturb);
    s.run(again);
    if (check_repeat && again.hash() != r.hash()) {
      std::printf("section %s is not deterministic within one process\n", s.name);
      return 1;
    }
    std::printf("section %-16s values=%-8llu nan=%llu fnv1a64=%016llx\n", s.name,
                static_cast<unsigned long long>(r.count()), static_cast<unsigned long long>(r.nans()),
                static_cast<unsigned long long>(r.hash()));
    if (r.nans() > 0) ++nan_sections;
    total = (total ^ r.hash()) * 0x100000001B3ull;
  }
  std::printf("total fnv1a64=%016llx\n", static_cast<unsigned long long>(total));
  // NaN out of the runtime is a bug on its own, whatever the other architecture says.
  return nan_sections == 0 ? 0 : 1;
}
