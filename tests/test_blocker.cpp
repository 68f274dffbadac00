// The streaming blocker (blocker.hpp): seeded §IV throws observed at 100 Hz with range-dependent noise. It starts
// once, the shield ends on the true landing, a deflected object makes it change course, exact measurements never
// make it replan, the commanded motion is continuous across every splice, every update's work stays within its
// bound, no update touches the heap, and bad input gets a status without changing anything.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <pavise/pavise.hpp>
#include <pavise/tables.hpp>
#include <vector>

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
  int updates = 0, starts = 0, replans = 0, failed = 0, deferred = 0;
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
    if (u.action == pavise::BlockerAction::kDeferred) ++run.deferred;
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
  for (double bad : {-0.1, 10.5, std::nan("")}) {
    o = pavise::BlockerOptions{};
    o.side_sigma = bad;
    EXPECT_EQ(b.setup(&f.planner, o), Status::kInvalidInput) << bad;
  }
  for (double bad : {-3.01, 1.5, std::nan("")}) {
    o = pavise::BlockerOptions{};
    o.side_slack = bad;
    EXPECT_EQ(b.setup(&f.planner, o), Status::kInvalidInput) << bad;
  }
  o = pavise::BlockerOptions{};
  o.side_sigma = 0.0;  // never defers
  o.side_slack = 1.0;
  EXPECT_EQ(b.setup(&f.planner, o), Status::kOk);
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
  // On a two-arm table the blocker starts the arm of a good estimate's plan and replans only that arm (the table's
  // world rests the other arm at its home). The §IV throws all land on the right half: a start on the left arm (a
  // noisy early estimate across the middle) cannot follow them; a start on the right arm does as with one arm.
  // Each throw runs twice on the same noise draws: never deferring (side_sigma = 0, the rule before side_sigma) and
  // with the default options (a start whose side the estimate cannot tell waits while there is slack).
  Fixture& f = two_arm_fixture();
  if (!pavise::table_serves_both_arms(pavise::default_table())) GTEST_SKIP() << "the default table has one arm";
  pavise::BlockerOptions never;
  never.side_sigma = 0.0;
  pavise_test::ThrowRng rng{pavise_test::seed() ^ 0xB10CCull};
  const std::size_t n = pavise_test::cases(40);
  std::size_t runs = 0, started[2][2] = {}, on_disc[2][2] = {}, deferred_throws = 0;
  for (std::size_t i = 0; i < 20 * n && runs < n; ++i) {
    const pavise::ObjectState o = rng.next_throw();
    if (f.planner.plan(o, &f.oracle) != Status::kOk) continue;
    ++runs;
    const pavise_test::ThrowRng draws = rng;
    for (int rule = 0; rule < 2; ++rule) {
      ASSERT_EQ(f.blocker.setup(&f.planner, rule == 0 ? never : pavise::BlockerOptions{}), Status::kOk);
      pavise_test::ThrowRng noise = draws;
      const ThrowRun r = run_throw(f, o, 0.0, pavise::Vec3::Zero(), 1.0, rule == 0 ? rng : noise);
      EXPECT_FALSE(r.switched_arms);
      EXPECT_TRUE(r.continuous);
      EXPECT_TRUE(r.work_within_bounds);
      EXPECT_LE(r.starts, 1);
      if (rule == 0) {
        EXPECT_EQ(r.deferred, 0);
      }
      if (rule == 1 && r.deferred > 0) ++deferred_throws;
      if (r.starts == 0) continue;
      const int a = r.arm == pavise::Arm::kLeft ? 1 : 0;
      ++started[rule][a];
      if (r.final_error <= pavise::robot::kShieldRadius) ++on_disc[rule][a];
    }
  }
  for (int rule = 0; rule < 2; ++rule)
    std::printf("two arms, %s: %zu right-half throws; started right %zu (%zu end on the disc), left %zu (%zu)\n",
                rule == 0 ? "never deferring" : "default side_sigma", runs, started[rule][0], on_disc[rule][0],
                started[rule][1], on_disc[rule][1]);
  std::printf("two arms: %zu throws deferred their start at least once\n", deferred_throws);
  for (int rule = 0; rule < 2; ++rule) EXPECT_GE(on_disc[rule][0], started[rule][0] * 95 / 100);
  // Deferring on an untrusted side starts the wrong (left) arm less often and ends on the disc more often.
  EXPECT_LT(started[1][1], started[0][1]);
  EXPECT_GT(on_disc[1][0] + on_disc[1][1], on_disc[0][0] + on_disc[0][1]);
}

// [m] first detection of the side tests: farther than kDetectionRange, so that a plan at the first good estimate can
// have slack (the stated covariance, 2 mm + 11.7 cm at 12 m, still makes the early estimates uncertain).
constexpr double kSideRange = 12.0;

// The first throw from azimuth `az` on a small grid of speeds, heights and pitches that the planner blocks in time
// from its state at first detection with 0.4 s to spare (so that waiting has slack to spend).
pavise::ObjectState blockable_throw(const pavise::Planner& planner, double az) {
  for (double speed : {3.0, 3.5, 4.0, 5.0}) {       // bounded: 4 speeds
    for (double h : {1.0, 0.8, 1.2, 0.6, 1.4}) {    // bounded: 5 heights
      for (double pitch : {0.0, 0.2, -0.2, 0.4}) {  // bounded: 4 pitches
        const pavise::ObjectState o = pavise_test::protocol_throw(az, speed, h, pitch);
        double t = 0.0;
        while ((pavise_test::advance(o, t).position - kCamera).norm() > kSideRange) t += 1.0 / kRate;
        pavise::Plan p;
        const Status ps = planner.plan(pavise_test::advance(o, t), &p);
        if (ps == Status::kOk && p.margin > 0.4) return o;
      }
    }
  }
  ADD_FAILURE() << "no blockable throw from azimuth " << az;
  return pavise_test::protocol_throw(az, 4.0, 1.0, 0.0);
}

// [rad] an azimuth whose throws land 1-2 cm right of the middle (y = 0 itself is not covered by the default table):
// the side stays untrusted until the estimate's y spread is below about 1 cm.
constexpr double kNearMiddle = -0.015;

// What one update of a side test saw, with the decision recomputed from outside: the side's spread from the landing
// covariance's yy entry, the slack from a plan of the blocker's own filter state at the moment the arm would start.
struct SideStep {
  pavise::BlockerAction action = pavise::BlockerAction::kNone;
  bool unclear = false, slack = false, planned = false;
};

// Exact measurements (the stated covariance still makes the early estimates uncertain) of `o` from first
// detection at kSideRange to the arrival, fed to f.blocker; one SideStep per update that planned.
std::vector<SideStep> run_exact(Fixture& f, const pavise::ObjectState& o, const pavise::BlockerOptions& bo,
                                double* arrival_out) {
  std::vector<SideStep> steps;
  EXPECT_EQ(f.blocker.setup(&f.planner, bo), Status::kOk);
  const pavise::LandingPrediction land = pavise::predict_landing(o, f.planner.goal().cap.params.surface);
  EXPECT_TRUE(land.has_landing);
  *arrival_out = land.time;
  double t = 0.0;
  while ((pavise_test::advance(o, t).position - kCamera).norm() > kSideRange) t += 1.0 / kRate;
  for (; t + kLatency < land.time; t += 1.0 / kRate) {
    const pavise::Vec3 p = pavise_test::advance(o, t).position;
    const double sigma = noise_std((p - kCamera).norm());
    pavise::Measurement m;
    m.time = t;
    m.position = p;
    m.covariance = pavise::Mat3::Identity() * sigma * sigma;
    const double now = t + kLatency;
    Status st;
    {
      pavise_test::NoHeapScope no_heap;
      st = f.blocker.update(m, now, &f.update);
    }
    EXPECT_EQ(st, Status::kOk);
    const pavise::BlockerUpdate& u = f.update;
    EXPECT_LE(u.work.plans + u.work.replans, 1u);
    if (u.work.plans == 0) continue;
    SideStep s;
    s.action = u.action;
    const double side_std = std::sqrt(u.landing.point_covariance(1, 1));
    EXPECT_NEAR(u.side_std, side_std, 1e-12);
    s.unclear =
        std::fabs(u.landing.point.y()) < bo.side_sigma * side_std && side_std > pavise::robot::kShieldRadius / 2;
    const double t0 = now + bo.reaction_latency;
    pavise::ObjectState x;
    pavise::Mat6 cov;
    pavise::Plan plan;
    EXPECT_EQ(f.blocker.filter().state(t0, &x, &cov), Status::kOk);
    f.planner.plan(x, &plan);
    s.planned = plan.has_plan;
    s.slack = t0 + plan.execution_time + bo.side_slack < u.landing.time;
    steps.push_back(s);
  }
  return steps;
}

TEST(Blocker, AnUntrustedSideWaitsWhileThereIsSlackThenStarts) {
  // Landing next to the middle: the side is not trusted until late, so the blocker defers while the plan leaves
  // slack and starts once it no longer does. With a slack of 0.1 s the arm it starts is still at its goal before the
  // object arrives; with the default (negative: a late plan is deferred too) the start comes later but still comes.
  Fixture& f = two_arm_fixture();
  if (!f.planner.two_arms()) GTEST_SKIP() << "the default table has one arm";
  const pavise::ObjectState o = blockable_throw(f.planner, kNearMiddle);
  double arrival = 0.0;
  // Counts the deferred updates and the starts; `forced`: the start came while the side was still untrusted.
  auto count = [&](const pavise::BlockerOptions& bo, int* deferred, int* started, bool* forced) {
    *deferred = *started = 0;
    *forced = false;
    for (const SideStep& s : run_exact(f, o, bo, &arrival)) {
      if (s.action == pavise::BlockerAction::kDeferred) {
        ++*deferred;
        EXPECT_EQ(*started, 0);
        EXPECT_TRUE(s.planned);
        EXPECT_TRUE(s.unclear && s.slack);  // deferred only on an untrusted side with slack
      } else if (s.action == pavise::BlockerAction::kStarted) {
        ++*started;
        EXPECT_TRUE(s.planned);
        EXPECT_TRUE(!s.unclear || !s.slack);  // a clear side, or the slack ran out
        *forced = s.unclear;
      } else if (*started == 0 && s.planned) {
        ADD_FAILURE() << "a plan neither deferred nor started";
      }
    }
  };
  pavise::BlockerOptions in_time;
  in_time.side_slack = 0.1;
  int deferred = 0, started = 0;
  bool forced = false;
  count(in_time, &deferred, &started, &forced);
  EXPECT_GT(deferred, 0);
  EXPECT_EQ(started, 1);
  EXPECT_EQ(f.blocker.phase(), pavise::BlockerPhase::kFinal);
  EXPECT_LE(f.blocker.execution_time(), arrival);
  // A larger slack runs out sooner: the start is forced while the side is still untrusted, after fewer deferrals.
  pavise::BlockerOptions more = in_time;
  more.side_slack = 0.3;
  int deferred_more = 0, started_more = 0;
  bool forced_more = false;
  count(more, &deferred_more, &started_more, &forced_more);
  EXPECT_EQ(started_more, 1);
  EXPECT_TRUE(forced_more);
  EXPECT_LT(deferred_more, deferred);
  EXPECT_GT(deferred_more, 0);
  EXPECT_LE(f.blocker.execution_time(), arrival);
  // The default defers at least as long, and still starts (at the latest once the spread is within half the disc).
  int deferred_default = 0, started_default = 0;
  bool forced_default = false;
  count(pavise::BlockerOptions{}, &deferred_default, &started_default, &forced_default);
  std::printf(
      "near the middle: deferred updates %d (slack 0.3 s, forced %d), %d (0.1 s, forced %d), %d (default "
      "%.2f s, forced %d)\n",
      deferred_more, forced_more, deferred, forced, deferred_default, pavise::BlockerOptions{}.side_slack,
      forced_default);
  EXPECT_EQ(started_default, 1);
  EXPECT_GE(deferred_default, deferred);
}

TEST(Blocker, AClearSideStartsAsWithoutTheSideRule) {
  // Landing well inside the right half: the first estimates' spread still spans both halves (deferred), and the
  // blocker starts the right arm on the first estimate whose side is clear; a blocker that never defers starts on the
  // first plan. With one arm nothing is deferred, whatever the side.
  Fixture& f = two_arm_fixture();
  if (!f.planner.two_arms()) GTEST_SKIP() << "the default table has one arm";
  pavise::BlockerOptions never;
  never.side_sigma = 0.0;
  double arrival = 0.0;
  const pavise::ObjectState right = blockable_throw(f.planner, -0.35);
  const std::vector<SideStep> a = run_exact(f, right, pavise::BlockerOptions{}, &arrival);
  const pavise::Arm arm = f.blocker.current().motion.arm;
  const std::vector<SideStep> b = run_exact(f, right, never, &arrival);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(b.front().action, pavise::BlockerAction::kStarted);
  std::size_t clear = 0;
  while (clear < a.size() && a[clear].unclear) ++clear;
  ASSERT_LT(clear, a.size());
  for (std::size_t k = 0; k < clear; ++k) EXPECT_EQ(a[k].action, pavise::BlockerAction::kDeferred) << k;
  EXPECT_EQ(a[clear].action, pavise::BlockerAction::kStarted);
  EXPECT_EQ(arm, pavise::Arm::kRight);
  EXPECT_LE(clear + 1, a.size());
  std::printf("clear side: deferred %zu updates, then started the right arm\n", clear);

  Fixture& one = fixture();
  const std::vector<SideStep> c = run_exact(one, right, pavise::BlockerOptions{}, &arrival);
  ASSERT_FALSE(c.empty());
  EXPECT_TRUE(c.front().unclear);
  EXPECT_EQ(c.front().action, pavise::BlockerAction::kStarted);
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
