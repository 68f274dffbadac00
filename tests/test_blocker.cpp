// The streaming blocker (blocker.hpp): seeded §IV throws observed at 100 Hz with range-dependent noise. It starts
// once, the shield ends on the true landing, a deflected object makes it change course, exact measurements never
// make it replan, the commanded motion is continuous across every splice, every update's work stays within its
// bound, no update touches the heap, and bad input gets a status without changing anything.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <pavise/pavise.hpp>
#include <pavise/tables.hpp>

#include "alloc_trap.hpp"
#include "cases.hpp"
#include "protocol_throws.hpp"

namespace {

using pavise::Status;

constexpr double kRate = 100.0;                                            // [Hz]
constexpr double kLatency = 0.02;                                          // [s] capture -> arrival
constexpr double kDetectionRange = 6.0;                                    // [m] from the camera
const pavise::Vec3 kCamera(0.02, 0.0, 1.44);                               // [m] roughly the PR2 head
double noise_std(double range) { return 0.002 + 0.0008 * range * range; }  // [m] isotropic: 2 mm + 2.9 cm at 6 m

struct Fixture {
  pavise::Planner planner;
  pavise::Plan oracle;
  pavise::Blocker blocker;
  pavise::BlockerUpdate update;
};
// The right arm only (the paper's setting): these tests are about the blocker's mechanics on the §IV protocol's
// right half. With both arms (the default table serves both) an early, noisy estimate can start the left arm for a
// right-half throw, and a replan never switches arms (Blocker.TwoArmsKeepTheArmTheyStartedWith).
Fixture& fixture() {
  static Fixture f;
  pavise::PlanOptions o;
  o.both_arms = false;
  if (!f.planner.ready()) f.planner.setup(pavise::default_table(), o);
  return f;
}
Fixture& two_arm_fixture() {
  static Fixture f;
  if (!f.planner.ready()) f.planner.setup(pavise::default_table());
  return f;
}

// The object's true state at time t of a throw that is at `o` at t = 0 and whose velocity changes by `kick` at
// t_kick (a deflection; kick = 0: none).
pavise::ObjectState truth(const pavise::ObjectState& o, double t, double t_kick, const pavise::Vec3& kick) {
  if (t <= t_kick) return pavise_test::advance(o, t);
  pavise::ObjectState k = pavise_test::advance(o, t_kick);
  k.velocity += kick;
  return pavise_test::advance(k, t - t_kick);
}

struct ThrowRun {
  int updates = 0, starts = 0, replans = 0, failed = 0;
  double final_error = 1e9;  // [m] the current goal's landing vs the true landing
  double start_time = -1.0;  // [s] when the blocker started the arm
  bool work_within_bounds = true, continuous = true, heap_free = true;
  pavise::Arm arm = pavise::Arm::kRight;  // the arm of the motion in force
  bool switched_arms = false;             // a motion of another arm replaced the first one
};

// Feeds one throw to the blocker from first detection until the object reaches the cap.
ThrowRun run_throw(Fixture& f, const pavise::ObjectState& o, double t_kick, const pavise::Vec3& kick,
                   double noise_scale, pavise_test::ThrowRng& rng) {
  ThrowRun run;
  f.blocker.reset();
  const pavise::SphericalCap cap = f.planner.goal().cap.params.surface;
  // The true landing (after the kick, if any) and the time of first detection.
  const pavise::ObjectState kicked = truth(o, t_kick, t_kick, kick);
  pavise::ObjectState after = kicked;
  after.velocity += kick;
  const pavise::LandingPrediction land = pavise::predict_landing(t_kick > 0.0 ? after : o, cap);
  const double arrival = land.time + (t_kick > 0.0 ? t_kick : 0.0);
  double t = 0.0;
  while ((truth(o, t, t_kick, kick).position - kCamera).norm() > kDetectionRange && t < arrival) t += 1.0 / kRate;
  pavise::Vec3 goal_landing = pavise::Vec3::Zero();
  for (; t < arrival; t += 1.0 / kRate) {
    const pavise::Vec3 p = truth(o, t, t_kick, kick).position;
    const double sigma = noise_scale * noise_std((p - kCamera).norm());
    pavise::Measurement m;
    m.time = t;
    m.position = p + sigma * pavise::Vec3(rng.normal(), rng.normal(), rng.normal());
    m.covariance = pavise::Mat3::Identity() * (sigma > 0.0 ? sigma * sigma : 1e-12);
    const double now = t + kLatency;
    if (now >= arrival) break;
    pavise::TrajectorySample before_splice{}, after_splice{};
    const pavise::BlockerMotion old_motion = f.blocker.current();
    Status st;
    {
      pavise_test::NoHeapScope no_heap;
      st = f.blocker.update(m, now, &f.update);
    }
    const pavise::BlockerUpdate& u = f.update;
    EXPECT_TRUE(st == Status::kOk || st == Status::kRejectedByGate || st == Status::kTrackLost)
        << pavise::status_name(st);
    ++run.updates;
    const pavise::BlockerWork& w = u.work;
    if (w.filter_updates > 1 || w.landing_calls > pavise::kLandingCallsPerEstimate || w.plans + w.replans > 1)
      run.work_within_bounds = false;
    if (u.plan_changed && f.blocker.current().motion.arm != run.arm) {
      if (run.starts > 0 || u.action != pavise::BlockerAction::kStarted) run.switched_arms = true;
      run.arm = f.blocker.current().motion.arm;
    }
    if (u.action == pavise::BlockerAction::kStarted) {
      ++run.starts;
      run.start_time = now;
      goal_landing = u.landing.point;
    }
    if (u.action == pavise::BlockerAction::kPlanFailed) ++run.failed;
    if (u.action == pavise::BlockerAction::kReplanned) {
      ++run.replans;
      goal_landing = u.landing.point;
      // The old motion up to the splice, the new one from it: the same state at the splice.
      const double splice = f.blocker.current().start;
      EXPECT_GE(splice, now);
      EXPECT_EQ(pavise::sample(old_motion.motion, splice - old_motion.start, &before_splice), Status::kOk);
      EXPECT_EQ(f.blocker.sample(splice, &after_splice), Status::kOk);
      const double jump = (before_splice.position - after_splice.position).cwiseAbs().maxCoeff();
      const double vjump = (before_splice.velocity - after_splice.velocity).cwiseAbs().maxCoeff();
      if (!(jump <= 1e-9 && vjump <= 1e-6)) run.continuous = false;
    }
  }
  if (run.starts > 0) run.final_error = (goal_landing - land.point).norm();
  return run;
}

TEST(Blocker, SetupRefusesAPlannerNotReadyAndBadOptions) {
  pavise::Planner idle;
  pavise::Blocker b;
  EXPECT_EQ(b.setup(nullptr), Status::kNotReady);
  EXPECT_EQ(b.setup(&idle), Status::kNotReady);
  Fixture& f = fixture();
  pavise::BlockerOptions o;
  o.replan_sigma = -1.0;
  EXPECT_EQ(b.setup(&f.planner, o), Status::kInvalidInput);
  o = pavise::BlockerOptions{};
  o.reaction_latency = std::nan("");
  EXPECT_EQ(b.setup(&f.planner, o), Status::kInvalidInput);
  o = pavise::BlockerOptions{};
  o.filter.gate_threshold = 0.0;
  EXPECT_EQ(b.setup(&f.planner, o), Status::kInvalidInput);
  EXPECT_EQ(b.setup(&f.planner), Status::kOk);
  pavise::BlockerUpdate u;
  pavise::Blocker unset;
  EXPECT_EQ(unset.update(pavise::Measurement{}, 0.0, &u), Status::kNotReady);
}

TEST(Blocker, StartsOnceAndEndsOnTheTrueLandingOfNoisyThrows) {
  Fixture& f = fixture();
  ASSERT_EQ(f.blocker.setup(&f.planner), Status::kOk);
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0xB10CCull};
  const std::size_t n = pavise_test::cases(40);
  std::size_t runs = 0, started = 0, on_disc = 0;
  int most_replans = 0;
  for (std::size_t i = 0; i < 20 * n && runs < n; ++i) {
    const pavise::ObjectState o = rng.next_throw();
    if (f.planner.plan(o, &f.oracle) != Status::kOk) continue;  // throws the oracle blocks in time
    ++runs;
    const ThrowRun r = run_throw(f, o, 0.0, pavise::Vec3::Zero(), 1.0, rng);
    EXPECT_LE(r.starts, 1);
    EXPECT_TRUE(r.work_within_bounds);
    EXPECT_TRUE(r.continuous);
    started += r.starts;
    if (r.final_error <= pavise::robot::kShieldRadius) ++on_disc;
    most_replans = std::max(most_replans, r.replans);
  }
  ASSERT_GT(runs, 0u);
  std::printf(
      "blocker: %zu throws, %zu started, %zu end with the goal's landing within the disc radius of the true "
      "landing, at most %d replans\n",
      runs, started, on_disc, most_replans);
  EXPECT_EQ(started, runs);
  EXPECT_GE(on_disc, runs * 95 / 100);
}

TEST(Blocker, TwoArmsKeepTheArmTheyStartedWith) {
  // On a two-arm table the blocker starts the arm of the first good estimate's plan and replans only that arm (the
  // table's world rests the other arm at its home). The §IV throws all land on the right half: a start on the left
  // arm (a noisy early estimate across the middle) cannot follow them; a start on the right arm does as with one arm.
  Fixture& f = two_arm_fixture();
  if (!pavise::table_serves_both_arms(pavise::default_table())) GTEST_SKIP() << "the default table has one arm";
  ASSERT_EQ(f.blocker.setup(&f.planner), Status::kOk);
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0xB10CCull};
  const std::size_t n = pavise_test::cases(40);
  std::size_t runs = 0, started[2] = {0, 0}, on_disc[2] = {0, 0};
  for (std::size_t i = 0; i < 20 * n && runs < n; ++i) {
    const pavise::ObjectState o = rng.next_throw();
    if (f.planner.plan(o, &f.oracle) != Status::kOk) continue;
    ++runs;
    const ThrowRun r = run_throw(f, o, 0.0, pavise::Vec3::Zero(), 1.0, rng);
    EXPECT_FALSE(r.switched_arms);
    EXPECT_TRUE(r.continuous);
    if (r.starts == 0) continue;
    const int a = r.arm == pavise::Arm::kLeft ? 1 : 0;
    ++started[a];
    if (r.final_error <= pavise::robot::kShieldRadius) ++on_disc[a];
  }
  std::printf("two arms: %zu right-half throws; started right %zu (%zu end on the disc), left %zu (%zu)\n", runs,
              started[0], on_disc[0], started[1], on_disc[1]);
  EXPECT_GE(on_disc[0], started[0] * 95 / 100);
}

TEST(Blocker, ExactMeasurementsNeverReplan) {
  Fixture& f = fixture();
  ASSERT_EQ(f.blocker.setup(&f.planner), Status::kOk);
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0xE4AC7ull};
  std::size_t runs = 0;
  for (std::size_t i = 0; i < 400 && runs < pavise_test::cases(20); ++i) {
    const pavise::ObjectState o = rng.next_throw();
    if (f.planner.plan(o, &f.oracle) != Status::kOk) continue;
    ++runs;
    const ThrowRun r = run_throw(f, o, 0.0, pavise::Vec3::Zero(), 0.0, rng);
    EXPECT_EQ(r.starts, 1);
    EXPECT_EQ(r.replans, 0) << "throw " << i;
    EXPECT_LE(r.final_error, 1e-6);
  }
  EXPECT_GT(runs, 0u);
}

TEST(Blocker, ADeflectedObjectMakesItChangeCourse) {
  Fixture& f = fixture();
  ASSERT_EQ(f.blocker.setup(&f.planner), Status::kOk);
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0xDEF1Eull};
  std::size_t runs = 0, moving_at_kick = 0, changed = 0, followed = 0;
  for (std::size_t i = 0; i < 2000 && runs < pavise_test::cases(20); ++i) {
    const pavise::ObjectState o = rng.next_throw();
    if (f.planner.plan(o, &f.oracle) != Status::kOk || f.oracle.arrival_time < 0.9) continue;
    // Kicked 60 % into the flight (the arm is usually moving by then), by 0.5-1 m/s sideways and up to 0.5 m/s up.
    const double t_kick = 0.6 * f.oracle.arrival_time;
    const pavise::Vec3 kick(0.0, rng.u(0.5, 1.0) * (rng.u(0.0, 1.0) < 0.5 ? -1.0 : 1.0), rng.u(0.0, 0.5));
    pavise::ObjectState after = pavise_test::advance(o, t_kick);
    after.velocity += kick;
    pavise::Plan kicked_plan;
    f.planner.plan(after, &kicked_plan);
    if (!kicked_plan.has_plan) continue;  // the deflected object lands where the table covers it
    if ((kicked_plan.landing.point - f.oracle.landing.point).norm() < 2.0 * pavise::robot::kShieldRadius) continue;
    ++runs;
    const ThrowRun r = run_throw(f, o, t_kick, kick, 0.5, rng);
    EXPECT_TRUE(r.work_within_bounds);
    EXPECT_TRUE(r.continuous);
    if (r.start_time >= 0.0 && r.start_time <= t_kick) {  // it was moving when the object changed course
      ++moving_at_kick;
      if (r.replans > 0) ++changed;
    }
    if (r.final_error <= pavise::robot::kShieldRadius) ++followed;
  }
  ASSERT_GT(runs, 0u);
  std::printf(
      "deflected throws: %zu (the arm moving at the kick: %zu, of them replanned: %zu), ended within the disc "
      "radius of the new landing: %zu\n",
      runs, moving_at_kick, changed, followed);
  EXPECT_GT(moving_at_kick, 0u);
  EXPECT_EQ(changed, moving_at_kick);
  EXPECT_GE(followed, runs * 9 / 10);
}

TEST(Blocker, BadInputGetsAStatusAndChangesNothing) {
  Fixture& f = fixture();
  ASSERT_EQ(f.blocker.setup(&f.planner), Status::kOk);
  pavise::Measurement m;
  m.time = 1.0;
  m.position = pavise::Vec3(5.0, -1.0, 1.5);
  m.covariance = pavise::Mat3::Identity() * 1e-4;
  pavise::BlockerUpdate u;
  EXPECT_EQ(f.blocker.update(m, 1.02, nullptr), Status::kInvalidInput);
  EXPECT_EQ(f.blocker.update(m, 0.99, &u), Status::kInvalidInput);  // processed before it was taken
  EXPECT_EQ(f.blocker.update(m, std::nan(""), &u), Status::kInvalidInput);
  EXPECT_EQ(f.blocker.filter().phase(), pavise::TrackPhase::kEmpty);
  EXPECT_EQ(f.blocker.update(m, 1.02, &u), Status::kOk);
  EXPECT_EQ(f.blocker.filter().phase(), pavise::TrackPhase::kInitialising);
  pavise::Measurement later = m;
  later.time = 1.01;
  EXPECT_EQ(f.blocker.update(later, 1.019, &u), Status::kInvalidInput);  // now went back
  later.position.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(f.blocker.update(later, 1.03, &u), Status::kInvalidInput);
  EXPECT_EQ(f.blocker.filter().track_length(), 1u);
  pavise::TrajectorySample s;
  EXPECT_EQ(f.blocker.sample(2.0, nullptr), Status::kInvalidInput);
  EXPECT_EQ(f.blocker.sample(std::nan(""), &s), Status::kInvalidInput);
  ASSERT_EQ(f.blocker.sample(2.0, &s), Status::kOk);  // still waiting: at home, at rest
  EXPECT_TRUE(s.position == f.planner.home());
  EXPECT_TRUE(s.velocity.isZero());
  EXPECT_EQ(f.blocker.phase(), pavise::BlockerPhase::kWaiting);
}

}  // namespace
