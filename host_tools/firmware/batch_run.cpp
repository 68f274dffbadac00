// The batch through the runtime, every output recorded (see batch.hpp). Compiled for the Cortex-M7 image and for
// the x86-64 reference program; the same calls in the same order on both.
#include <array>
#include <cstdint>
#include <cstring>
#include <pavise/blocker.hpp>
#include <pavise/ctmp/greedy_search.hpp>
#include <pavise/estimator.hpp>
#include <pavise/ik.hpp>
#include <pavise/landing.hpp>
#include <pavise/planner.hpp>
#include <pavise/quartic.hpp>
#include <pavise/replan.hpp>
#include <pavise/robot.hpp>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>
#include <pavise/trajectory.hpp>

#include "batch.hpp"

namespace pavise_fw {

namespace {

constexpr std::uint64_t kDigestFormat = 4;  // bump when the recorded fields or their order change

std::uint64_t measure_start(const Meter& m) { return m.now != nullptr ? m.now() : 0u; }
void measure_end(const Meter& m, Op op, std::uint32_t index, std::uint64_t start, std::uint32_t work) {
  if (m.now == nullptr || m.sample == nullptr) return;
  const std::uint64_t end = m.now();
  m.sample(op, index, end - start, work);
}

pavise::ObjectState object_of(const BatchThrow& t) {
  pavise::ObjectState s;
  for (int i = 0; i < 3; ++i) {
    s.position[i] = t.position[i];
    s.velocity[i] = t.velocity[i];
  }
  return s;
}

pavise::Pose pose_of(const BatchPose& p) {
  pavise::Pose pose;
  for (int i = 0; i < 3; ++i) pose.position[i] = p.position[i];
  for (int k = 0; k < 9; ++k) pose.rotation(k % 3, k / 3) = p.rotation[k];
  return pose;
}

void record_landing(Recorder& r, const pavise::LandingPrediction& l) {
  r.add(l.status);
  r.add(l.has_landing);
  r.add(l.time);
  r.add(l.point);
  r.add(l.velocity);
  r.add(l.on_cap);
  r.add(l.angle);
}

void record_trajectory(Recorder& r, const pavise::Trajectory& t) {
  r.add(static_cast<std::uint32_t>(t.waypoints.size()));
  for (const pavise::JointVector& q : t.waypoints) r.add(q);
  r.add(static_cast<std::uint32_t>(t.velocity.size()));
  for (const pavise::JointVector& v : t.velocity) r.add(v);
  const pavise::FixedVector<double, pavise::kMaxTrajectoryWaypoints>* lists[] = {
      &t.segment_time, &t.blend_in, &t.blend_out, &t.arrival, &t.departure};
  for (const auto* list : lists) {
    r.add(static_cast<std::uint32_t>(list->size()));
    for (double v : *list) r.add(v);
  }
  r.add(static_cast<std::uint32_t>(t.corner.size()));
  for (pavise::Corner c : t.corner) r.add(static_cast<std::uint32_t>(c));
  r.add(t.duration);
}

void record_plan_work(Recorder& r, const pavise::PlanWork& w) {
  const std::uint32_t counters[] = {w.candidates,
                                    w.lookups,
                                    w.covered,
                                    w.greedy_steps,
                                    w.ik_calls,
                                    w.timings,
                                    w.lattice.heuristic_evals,
                                    w.lattice.joint_calls,
                                    w.lattice.goal_tests};
  for (std::uint32_t c : counters) r.add(c);
}

void record_replan_work(Recorder& r, const pavise::ReplanWork& w) {
  const std::uint32_t counters[] = {
      w.candidates,           w.covered,           w.retimes,        w.limit_rejections,     w.motion_checks,
      w.collision_rejections, w.budget_rejections, w.motion.samples, w.motion.capsule_tests, w.motion.exact_tests,
      w.motion.gjk_iterations};
  for (std::uint32_t c : counters) r.add(c);
}

void record_plan(Recorder& r, const pavise::Plan& p) {
  r.add(p.status);
  r.add(p.has_plan);
  record_landing(r, p.landing);
  r.add(p.goal_state.key());
  r.add(p.goal_pose.position);
  r.add(p.goal_pose.rotation);
  r.add(p.goal_joints);
  r.add(p.region);
  r.add(static_cast<std::uint32_t>(p.candidate));
  r.add(p.direct);
  r.add(static_cast<std::uint32_t>(p.chain.size()));
  for (const pavise::LatticeState& s : p.chain) r.add(s.key());
  record_trajectory(r, p.trajectory);
  r.add(p.execution_time);
  r.add(p.arrival_time);
  r.add(p.margin);
  record_plan_work(r, p.work);
}

// Status, choice, splice state, every phase of the transition, times, the motion check's result and the counted
// work of a replan (the sample times follow the clearances, so the counts expose any difference in the check's
// arithmetic).
void record_replan(Recorder& r, const pavise::Replan& p) {
  r.add(p.status);
  r.add(p.has_plan);
  record_landing(r, p.landing);
  record_replan_work(r, p.work);
  if (!p.has_plan) return;
  r.add(p.goal_state.key());
  r.add(static_cast<std::uint32_t>(p.candidate));
  r.add(p.start.position);
  r.add(p.start.velocity);
  r.add(p.goal_joints);
  for (const auto& joint : p.trajectory.phases) {
    for (const pavise::RetimePhase& ph : joint) {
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
  r.add(p.check.sample_bound);
}

pavise::Measurement measurement_of(const BatchMeasurement& b) {
  pavise::Measurement m;
  m.time = b.time;
  for (int i = 0; i < 3; ++i) m.position[i] = b.position[i];
  const double* c = b.covariance;  // upper triangle xx, xy, xz, yy, yz, zz
  m.covariance << c[0], c[1], c[2], c[1], c[3], c[4], c[2], c[4], c[5];
  return m;
}

// Everything one Blocker::update answered: statuses, decision, the landing estimate with its uncertainty, the
// replan test's two distances and the counted work (the plan's or replan's counters when one ran).
void record_blocker_update(Recorder& r, const pavise::BlockerUpdate& u) {
  r.add(u.status);
  r.add(u.filter_status);
  r.add(static_cast<std::uint32_t>(u.action));
  r.add(u.plan_status);
  r.add(static_cast<std::uint32_t>(u.phase));
  const pavise::LandingEstimate& l = u.landing;
  r.add(l.status);
  r.add(l.has_landing);
  r.add(l.has_covariance);
  r.add(l.on_cap);
  r.add(l.time);
  r.add(l.time_std);
  r.add(l.point);
  r.add(l.point_covariance);
  r.add(l.angle);
  r.add(u.landing_change);
  r.add(u.change_std);
  r.add(u.plan_changed);
  const pavise::BlockerWork& w = u.work;
  r.add(w.filter_updates);
  r.add(w.landing_calls);
  r.add(w.plans);
  r.add(w.replans);
  if (w.plans > 0) record_plan_work(r, w.plan);
  if (w.replans > 0) record_replan_work(r, w.replan);
}

void record_sample(Recorder& r, pavise::Status st, const pavise::TrajectorySample& s) {
  r.add(st);
  if (st != pavise::Status::kOk) return;
  r.add(s.position);
  r.add(s.velocity);
  r.add(s.acceleration);
}

// Kept out of the stack (Plan ~6.3 KiB, Trajectory ~4.9 KiB, Blocker ~11 KiB): the image's RAM budget is the
// product's.
pavise::Plan g_plan;
pavise::Trajectory g_trajectory;
pavise::GreedyChain g_chain;
pavise::Planner g_planner;
pavise::Replan g_replan;
pavise::Replan g_replan_again;
pavise::Blocker g_blocker;

}  // namespace

const char* op_name(Op op) {
  switch (op) {
    case Op::kEmpty:
      return "empty";
    case Op::kValidateTable:
      return "validate_table";
    case Op::kLanding:
      return "predict_landing";
    case Op::kIk:
      return "ik_selected";
    case Op::kLookup:
      return "table_lookup";
    case Op::kWalk:
      return "greedy_walk";
    case Op::kTiming:
      return "time_path";
    case Op::kPlan:
      return "plan_block";
    case Op::kTableIntegrity:
      return "check_table_integrity";
    case Op::kReplan:
      return "replan";
    case Op::kBlockerUpdate:
      return "blocker_update";
    case Op::kCount:
      break;
  }
  return "unknown";
}

void Recorder::add_u64(std::uint64_t v, char tag) {
  if (*perturb_) {
    v ^= 1u;
    *perturb_ = false;
  }
  if (dump_ != nullptr) {
    const char t[2] = {tag, '\0'};
    Line line;
    line.text("  ").text(section_).text(" #").dec(count_).text(" ").text(t).text(" ").hex(v);
    dump_(line.c_str());
  }
  for (int i = 0; i < 8; ++i) {
    hash_ ^= static_cast<std::uint8_t>(v >> (8 * i));
    hash_ *= 0x100000001B3ull;
  }
  ++count_;
}

void Recorder::add(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  // NaN payloads differ by ISA; the runtime must never return NaN anyway: count them, hash one canonical pattern.
  if (v != v) {
    bits = 0x7FF8000000000000ull;
    ++nans_;
  }
  add_u64(bits, 'd');
}

void Recorder::add(const pavise::Vec3& v) {
  for (int i = 0; i < 3; ++i) add(v[i]);
}

void Recorder::add(const pavise::Mat3& m) {
  for (int k = 0; k < 9; ++k) add(m(k % 3, k / 3));
}

void Recorder::add(const pavise::JointVector& q) {
  for (int j = 0; j < pavise::kArmJoints; ++j) add(q(j));
}

std::size_t run_batch(const Batch& batch, const Meter& meter, Recorder::Print print, const RunOptions& options,
                      SectionDigest (&out)[kSections]) {
  const pavise::Table& table = pavise::default_table();
  bool flip = options.perturb;
  std::size_t n_out = 0;
  auto dump_of = [&](const char* name) -> Recorder::Print {
    return options.dump != nullptr && std::strcmp(options.dump, name) == 0 ? print : nullptr;
  };
  auto wanted = [&](const char* name) { return options.only == nullptr || std::strcmp(options.only, name) == 0; };
  auto begin = [&](const char* name) {
    if (meter.section_begin != nullptr) meter.section_begin(name);
  };
  auto finish = [&](const Recorder& r) {
    if (meter.section_end != nullptr) meter.section_end(r.section());
    if (n_out < kSections) out[n_out++] = SectionDigest{r.section(), r.count(), r.nans(), r.hash()};
  };

  for (std::uint32_t i = 0; i < 4; ++i) {  // the measurement's own cost, through the same code path
    const std::uint64_t t0 = measure_start(meter);
    measure_end(meter, Op::kEmpty, i, t0, 0);
  }
  if (wanted("validate")) {  // The start-up check (its place in the image: qemu_main.cpp, before anything plans).
    begin("validate");
    Recorder r("validate", dump_of("validate"), &flip);
    const std::uint64_t t0 = measure_start(meter);
    const pavise::Status st = pavise::validate_table(table);
    measure_end(meter, Op::kValidateTable, 0, t0, 0);
    r.add(st);
    std::uint32_t crc = 0;
    const std::uint64_t t1 = measure_start(meter);
    const pavise::Status integrity = pavise::check_table_integrity(table, &crc);
    measure_end(meter, Op::kTableIntegrity, 0, t1, 0);
    r.add(integrity);
    r.add(crc);
    finish(r);
  }
  if (wanted("quartic")) {
    // The landing quartic and its roots (the solver uses only + - * / and sqrt), then the critical points.
    begin("quartic");
    Recorder r("quartic", dump_of("quartic"), &flip);
    const pavise::SphericalCap cap = pavise::default_surface();
    for (std::size_t i = 0; i < batch.throw_count; ++i) {  // bounded: batch size
      r.item(i);
      const std::array<double, 5> q = pavise::landing_quartic(object_of(batch.throws[i]), cap);
      for (double c : q) r.add(c);
      const pavise::PolynomialRoots roots = pavise::solve_quartic(q[4], q[3], q[2], q[1], q[0]);
      const pavise::PolynomialRoots crit = pavise::solve_cubic(4.0 * q[4], 3.0 * q[3], 2.0 * q[2], q[1]);
      for (const pavise::PolynomialRoots* p : {&roots, &crit}) {
        r.add(p->status);
        r.add(static_cast<std::uint32_t>(p->roots.size()));
        for (double x : p->roots) r.add(x);
      }
    }
    finish(r);
  }
  if (wanted("landing")) {
    begin("landing");
    Recorder r("landing", dump_of("landing"), &flip);
    for (std::size_t i = 0; i < batch.throw_count; ++i) {  // bounded: batch size
      r.item(i);
      const pavise::ObjectState s = object_of(batch.throws[i]);
      const std::uint64_t t0 = measure_start(meter);
      const pavise::LandingPrediction l = pavise::predict_landing(s);
      measure_end(meter, Op::kLanding, static_cast<std::uint32_t>(i), t0, 0);
      record_landing(r, l);
    }
    finish(r);
  }
  if (wanted("ik")) {
    begin("ik");
    Recorder r("ik", dump_of("ik"), &flip);
    pavise::IkSolutions sol;
    for (std::size_t i = 0; i < batch.pose_count; ++i) {  // bounded: batch size
      r.item(i);
      const pavise::Pose pose = pose_of(batch.poses[i]);
      const double fa = batch.poses[i].free_angle;
      pavise::JointVector q = pavise::JointVector::Zero();
      const std::uint64_t t0 = measure_start(meter);
      const pavise::Status st = pavise::ik_selected(pose, fa, &q);
      measure_end(meter, Op::kIk, static_cast<std::uint32_t>(i), t0, 0);
      r.add(st);
      r.add(q);
      // Every branch the solver keeps, not only the selected one.
      r.add(pavise::solve_ik(pose, fa, &sol));
      r.add(static_cast<std::uint32_t>(sol.solutions.size()));
      for (std::size_t k = 0; k < sol.solutions.size(); ++k) {
        r.add(sol.solutions[k]);
        r.add(static_cast<std::uint32_t>(sol.branch[k]));
      }
      r.add(static_cast<std::uint32_t>(sol.selected));
    }
    finish(r);
  }
  if (wanted("lookup")) {
    begin("lookup");
    Recorder r("lookup", dump_of("lookup"), &flip);
    for (std::size_t i = 0; i < batch.state_count; ++i) {  // bounded: batch size
      r.item(i);
      const pavise::LatticeState s = pavise::LatticeState::from_key(batch.states[i]);
      std::uint32_t region = 0;
      bool direct = false;
      const std::uint64_t t0 = measure_start(meter);
      const pavise::Status st = pavise::table_lookup(table, s, &region, &direct);
      measure_end(meter, Op::kLookup, static_cast<std::uint32_t>(i), t0, 0);
      r.add(st);
      r.add(region);
      r.add(direct);
    }
    finish(r);
  }
  if (wanted("walk")) {
    begin("walk");
    Recorder r("walk", dump_of("walk"), &flip);
    pavise::TableGoal goal;
    r.add(pavise::table_goal(table, &goal));
    const pavise::Heuristic h = pavise::table_heuristic(table);
    for (std::size_t i = 0; i < batch.state_count; ++i) {  // bounded: batch size
      const pavise::LatticeState s = pavise::LatticeState::from_key(batch.states[i]);
      std::uint32_t region = 0;
      if (pavise::table_lookup(table, s, &region) != pavise::Status::kOk) continue;
      r.item(i);
      const pavise::TableRegion& reg = table.regions[region];
      pavise::LatticeWork work;
      const std::uint64_t t0 = measure_start(meter);
      const pavise::Status st =
          pavise::greedy_walk(table.spec, h, goal.predicate(), s, pavise::LatticeState::from_key(reg.attractor),
                              reg.chain_bound, &g_chain, &work);
      const std::uint32_t steps = g_chain.empty() ? 0u : static_cast<std::uint32_t>(g_chain.size() - 1);
      measure_end(meter, Op::kWalk, static_cast<std::uint32_t>(i), t0, steps);
      r.add(st);
      r.add(static_cast<std::uint32_t>(g_chain.size()));
      for (const pavise::LatticeState& c : g_chain) r.add(c.key());
      r.add(work.heuristic_evals);
      r.add(work.joint_calls);
      r.add(work.goal_tests);
    }
    finish(r);
  }
  if (wanted("plan")) {
    // plan_block on every throw with its options, then time_path of each plan's waypoints on its own (the timing
    // stage alone, for the per-operation counts). One stack section for both.
    begin("plan");
    Recorder r("plan", dump_of("plan"), &flip);
    Recorder rt("timing", dump_of("timing"), &flip);
    pavise::JointLimits limits;
    limits.max_velocity = pavise::robot::moveit_max_velocity();
    limits.max_acceleration = pavise::robot::moveit_max_acceleration();
    for (std::size_t i = 0; i < batch.throw_count; ++i) {  // bounded: batch size
      r.item(i);
      const BatchThrow& t = batch.throws[i];
      pavise::PlanOptions opt;
      if ((t.options & kOptFirstCandidate) != 0) opt.choice = pavise::Choice::kFirstCandidate;
      if ((t.options & kOptPaperPath) != 0) opt.direct_segments = false;
      const pavise::ObjectState s = object_of(t);
      const std::uint64_t t0 = measure_start(meter);
      const pavise::Status st = pavise::plan_block(table, s, opt, &g_plan);
      measure_end(meter, Op::kPlan, static_cast<std::uint32_t>(i), t0, g_plan.work.ik_calls);
      r.add(st);
      record_plan(r, g_plan);
      if (!g_plan.has_plan) continue;
      rt.item(i);
      const pavise::Trajectory& path = g_plan.trajectory;
      const std::uint64_t t1 = measure_start(meter);
      const pavise::Status ts = pavise::time_path(path.waypoints.data(), path.waypoints.size(), limits,
                                                  pavise::TimingOptions{}, &g_trajectory);
      measure_end(meter, Op::kTiming, static_cast<std::uint32_t>(i), t1,
                  static_cast<std::uint32_t>(path.waypoints.size()));
      rt.add(ts);
      record_trajectory(rt, g_trajectory);
    }
    finish(r);
    if (n_out < kSections) out[n_out++] = SectionDigest{rt.section(), rt.count(), rt.nans(), rt.hash()};
  }
  if (wanted("replan")) {
    // Each replan: its throw planned (Planner::plan, pavise's choice), the estimate `fraction` of the execution time
    // later, the replan from the moving arm, and (short latencies) a replan of that replan 20 ms later.
    begin("replan");
    Recorder r("replan", dump_of("replan"), &flip);
    r.add(g_planner.setup(table));
    for (std::size_t i = 0; i < batch.replan_count; ++i) {  // bounded: batch size
      r.item(i);
      const BatchReplan& b = batch.replans[i];
      if (b.throw_index >= batch.throw_count) continue;
      const pavise::ObjectState first = object_of(batch.throws[b.throw_index]);
      r.add(g_planner.plan(first, &g_plan));
      if (!g_plan.has_plan) continue;
      const double g = pavise::kGravity, elapsed = b.fraction * g_plan.execution_time;
      pavise::ObjectState second;
      for (int k = 0; k < 3; ++k) {
        second.position[k] = first.position[k] + first.velocity[k] * elapsed;
        second.velocity[k] = first.velocity[k] + b.velocity[k];
      }
      second.position[2] -= 0.5 * g * elapsed * elapsed;
      second.velocity[2] -= g * elapsed;
      pavise::ReplanOptions replan_options;
      replan_options.reaction_latency = b.latency;
      const std::uint64_t t0 = measure_start(meter);
      const pavise::Status st = g_planner.replan(second, pavise::CurrentMotion{&g_plan.trajectory, nullptr, g_plan.arm},
                                                 elapsed, replan_options, &g_replan);
      measure_end(meter, Op::kReplan, static_cast<std::uint32_t>(2 * i), t0, g_replan.work.motion.samples);
      r.add(st);
      record_replan(r, g_replan);
      if (!g_replan.has_plan || b.latency > kChainedReplanLatency) continue;
      const double dt = kChainedReplanLatency;
      pavise::ObjectState later;
      for (int k = 0; k < 3; ++k) {
        later.position[k] = second.position[k] + second.velocity[k] * dt;
        later.velocity[k] = second.velocity[k];
      }
      later.position[2] -= 0.5 * g * dt * dt;
      later.velocity[2] -= g * dt;
      const std::uint64_t t1 = measure_start(meter);
      const pavise::Status st2 =
          g_planner.replan(later, pavise::CurrentMotion{nullptr, &g_replan.trajectory, g_replan.arm}, dt - b.latency,
                           pavise::ReplanOptions{}, &g_replan_again);
      measure_end(meter, Op::kReplan, static_cast<std::uint32_t>(2 * i + 1), t1, g_replan_again.work.motion.samples);
      r.add(st2);
      record_replan(r, g_replan_again);
    }
    finish(r);
  }
  if (wanted("blocker")) {
    // Each recorded stream through a Blocker (default options) on the planner: every update's answer, the motion
    // after each change, and the commanded state every kBlockerSampleStep from the throw's start. A grid instant
    // t <= now is sampled just before the update at `now`: a change made at now splices in at now + the reaction
    // latency or later, so that sample is what the arm executes (sample() serves only the current and the previous
    // motion, so sampling the whole flight after the stream would not reach back that far).
    begin("blocker");
    Recorder r("blocker", dump_of("blocker"), &flip);
    r.add(g_planner.setup(table));
    r.add(g_blocker.setup(&g_planner));
    std::uint32_t update_index = 0;
    for (std::size_t s = 0; s < batch.stream_count; ++s) {  // bounded: batch size
      r.item(s);
      g_blocker.reset();
      const std::uint32_t first = batch.stream_begin[s], last = batch.stream_begin[s + 1];
      std::uint32_t k = 0;  // next grid instant k * kBlockerSampleStep
      pavise::TrajectorySample q;
      auto sample_up_to = [&](double t_end) {
        for (; k < kMaxBlockerSamples; ++k) {  // bounded: kMaxBlockerSamples
          const double t = static_cast<double>(k) * kBlockerSampleStep;
          if (t > t_end) break;
          record_sample(r, g_blocker.sample(t, &q), q);
        }
      };
      double now = 0.0;
      for (std::uint32_t i = first; i < last && i < batch.measurement_count; ++i) {  // bounded: batch size
        const BatchMeasurement& b = batch.measurements[i];
        const pavise::Measurement m = measurement_of(b);
        now = b.now;
        sample_up_to(now);
        pavise::BlockerUpdate u;
        const std::uint64_t t0 = measure_start(meter);
        const pavise::Status st = g_blocker.update(m, now, &u);
        measure_end(meter, Op::kBlockerUpdate, update_index++, t0, u.work.plans + u.work.replans);
        r.add(st);
        record_blocker_update(r, u);
        if (!u.plan_changed) continue;
        const pavise::BlockerMotion motion = g_blocker.current();
        r.add(motion.motion.path != nullptr);
        r.add(motion.start);
        r.add(g_blocker.execution_time());
        r.add(g_blocker.goal_joints());
      }
      r.add(g_blocker.replans());
      r.add(static_cast<std::uint32_t>(g_blocker.phase()));
      sample_up_to((now > g_blocker.execution_time() ? now : g_blocker.execution_time()) + kBlockerSampleTail);
    }
    finish(r);
  }
  return n_out;
}

void print_digest(const SectionDigest* d, std::size_t n, Recorder::Print print) {
  Line head;
  head.text("pavise firmware batch digest format ").dec(kDigestFormat);
  print(head.c_str());
  std::uint64_t total = 0xCBF29CE484222325ull;
  for (std::size_t i = 0; i < n; ++i) {  // bounded: kSections
    const SectionDigest& s = d[i];
    Line line;
    line.text("section ").text(s.name).pad(24).text(" values=").dec(s.values).pad(48).text(" nan=").dec(s.nans);
    line.text(" fnv1a64=").hex(s.hash);
    print(line.c_str());
    total = (total ^ s.hash) * 0x100000001B3ull;
  }
  Line last;
  last.text("total fnv1a64=").hex(total);
  print(last.c_str());
}

}  // namespace pavise_fw
