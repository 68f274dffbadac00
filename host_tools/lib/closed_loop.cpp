#include "closed_loop.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <pavise/kinematics.hpp>
#include <pavise/landing.hpp>
#include <pavise/robot.hpp>

#include <pavise/tables.hpp>
#include <sstream>
#include <stdexcept>
#include "limit_profile.hpp"

#include "hash.hpp"
#include "progress.hpp"

namespace pavise_host {

const char* policy_name(Policy p) {
  switch (p) {
    case Policy::kOracle:
      return "oracle";
    case Policy::kFirstEstimate:
      return "first_estimate";
    case Policy::kWaitConfident:
      return "wait_confident";
    case Policy::kBlocker:
      return "blocker";
  }
  return "unknown";
}

const char* policy_label(Policy p) {
  switch (p) {
    case Policy::kOracle:
      return "(a) oracle: true state at first detection, one plan";
    case Policy::kFirstEstimate:
      return "(b) one plan on the first estimate";
    case Policy::kWaitConfident:
      return "(c) wait for a confident landing, one plan";
    case Policy::kBlocker:
      return "(d) pavise Blocker (replanning)";
  }
  return "unknown";
}

pavise::CurrentMotion ExecutedMotion::motion() const {
  pavise::CurrentMotion m;
  m.arm = arm;
  if (is_plan)
    m.path = &plan;
  else
    m.transition = &transition;
  return m;
}

double ExecutedMotion::duration() const { return is_plan ? plan.duration : transition.duration; }

pavise::Status ExecutedChain::sample(double t, pavise::TrajectorySample* out) const {
  if (out == nullptr || !std::isfinite(t)) return pavise::Status::kInvalidInput;
  // The motion in force: the last one whose start <= t.
  for (std::size_t k = motions.size(); k-- > 0;) {
    if (motions[k].start <= t) return pavise::sample(motions[k].motion(), t - motions[k].start, out);
  }
  *out = pavise::TrajectorySample{};
  out->position = home;
  return pavise::Status::kOk;
}

double ExecutedChain::end_time() const {
  if (motions.empty()) return -std::numeric_limits<double>::infinity();
  return motions.back().start + motions.back().duration();
}

std::vector<ChainPiece> ExecutedChain::pieces() const {
  std::vector<ChainPiece> p;
  for (const ExecutedMotion& m : motions) p.push_back(ChainPiece{m.motion(), m.start});
  return p;
}

BlockScore score_block(const ExecutedChain& chain, const pavise::ObjectState& start, double t_begin, double t_end,
                       double step) {
  BlockScore s;
  s.crossing_distance = std::numeric_limits<double>::infinity();
  if (!(step > 0.0) || !(t_end >= t_begin)) return s;
  // Signed distance of the object from the disc plane at t, and its distance from the disc centre.
  auto side = [&](double t, double* radial) {
    pavise::TrajectorySample q;
    pavise::Pose disc;
    if (chain.sample(t, &q) != pavise::Status::kOk ||
        pavise::shield_pose(chain.arm, q.position, &disc) != pavise::Status::kOk) {
      throw std::runtime_error("score_block: the executed chain cannot be sampled");
    }
    const pavise::Vec3 d = object_position(start, t) - disc.position;
    if (radial != nullptr) *radial = d.norm();
    return disc.rotation.col(0).dot(d);
  };
  const std::size_t steps = static_cast<std::size_t>(std::ceil((t_end - t_begin) / step));
  double ta = t_begin, sa = side(ta, nullptr);
  for (std::size_t k = 1; k <= steps; ++k) {
    const double tb = std::fmin(t_begin + static_cast<double>(k) * step, t_end);
    const double sb = side(tb, nullptr);
    if ((sa < 0.0) != (sb < 0.0)) {
      ++s.crossings;
      double a = ta, b = tb, fa = sa;
      for (int i = 0; i < 60; ++i) {  // 1 ms / 2^60: below double resolution of t
        const double m = 0.5 * (a + b), fm = side(m, nullptr);
        if ((fa < 0.0) != (fm < 0.0)) {
          b = m;
        } else {
          a = m;
          fa = fm;
        }
      }
      const double tc = 0.5 * (a + b);
      double radial = 0.0;
      side(tc, &radial);
      if (radial < s.crossing_distance) {
        s.crossing_distance = radial;
        s.crossing_time = tc;
      }
      if (radial < pavise::robot::kShieldRadius) {
        s.blocked = true;
        s.crossing_distance = radial;
        s.crossing_time = tc;
        return s;
      }
    }
    ta = tb;
    sa = sb;
  }
  return s;
}

std::uint64_t sensor_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t state = seed ^ 0x53544552454f3031ULL;  // "STEREO01": a stream apart from the throw sampler's
  splitmix64(state);
  state += index * 0x9e3779b97f4a7c15ULL;
  return splitmix64(state);
}

namespace {

// The true object state at absolute time t (the throw starts at 0).
pavise::ObjectState true_state(const Throw& th, double t) {
  pavise::ObjectState s;
  s.position = object_position(th.start, t);
  s.velocity = th.start.velocity - pavise::Vec3(0.0, 0.0, pavise::kGravity * t);
  return s;
}

double larger_tangent_std(const pavise::LandingEstimate& l) {
  const Eigen::SelfAdjointEigenSolver<pavise::Mat2> es(l.tangent_covariance, Eigen::EigenvaluesOnly);
  return std::sqrt(std::fmax(0.0, es.eigenvalues()(1)));
}

void finish(const ExecutedChain& chain, const CollisionWorld* world, const ClosedLoopThrow& r,
            const ClosedLoopOptions& o, PolicyOutcome& out) {
  out.moved = chain.moved();
  out.arm = chain.arm;
  if (out.moved) {
    out.start_time = chain.motions.front().start;
    out.end_time = chain.end_time();
    out.in_time = out.end_time <= r.arrival;
    if (o.verify && world != nullptr) {
      const VerifyResult v = verify_chain(*world, chain.pieces());
      out.verified = v.ok;
      out.verify_failure = v.failure;
    }
  }
  const BlockScore s = score_block(chain, r.th.start, std::fmax(0.0, r.arrival - o.score_window),
                                   r.arrival + o.score_window, o.score_step);
  out.blocked = s.blocked;
  out.crossing_distance = s.crossing_distance;
  out.crossing_time = s.crossing_time;
}

// Plans once from home: the plan starts at `t0` for the object state `object` (at t0).
bool plan_once(const pavise::Planner& planner, const pavise::ObjectState& object, double t0, ExecutedChain& chain,
               PolicyOutcome& out) {
  auto plan = std::make_unique<pavise::Plan>();
  planner.plan(object, plan.get());
  out.status = plan->status;
  if (!plan->has_plan) return false;
  ExecutedMotion m;
  m.start = t0;
  m.is_plan = true;
  m.plan = plan->trajectory;
  m.arm = plan->arm;
  chain.arm = plan->arm;
  chain.home = planner.home(plan->arm);
  chain.motions.push_back(m);
  return true;
}

// Policies (b) and (c): one filter over the stream, one plan on the first estimate that passes `ready`.
template <class Ready>
void plan_on_estimate(const pavise::Planner& planner, const std::vector<StereoMeasurement>& ms,
                      const ClosedLoopOptions& o, Ready ready, ExecutedChain& chain, PolicyOutcome& out) {
  pavise::BallisticFilter f;
  if (f.configure(o.blocker.filter) != pavise::Status::kOk) throw std::runtime_error("invalid filter options");
  const pavise::SphericalCap surface = pavise::default_surface();
  for (const StereoMeasurement& m : ms) {
    f.update(m.measurement);
    if (f.phase() != pavise::TrackPhase::kTracking) continue;
    pavise::LandingEstimate l;
    pavise::predict_landing(f, surface, &l);
    if (l.status != pavise::Status::kOk || !l.on_cap || !ready(l)) continue;
    const double t0 = m.arrival_time + o.blocker.reaction_latency;
    pavise::ObjectState mean;
    pavise::Mat6 cov;
    if (f.state(t0, &mean, &cov) != pavise::Status::kOk) continue;
    if (plan_once(planner, mean, t0, chain, out)) return;
  }
}

}  // namespace

ClosedLoopThrow run_closed_loop_throw(const pavise::Planner& planner, const CollisionWorld* world, const Throw& th,
                                      const ClosedLoopOptions& o) {
  ClosedLoopThrow r;
  r.th = th;
  const pavise::LandingPrediction truth = pavise::predict_landing(th.start, pavise::default_surface());
  r.on_cap = truth.status == pavise::Status::kOk;
  if (!r.on_cap) return r;
  r.arrival = truth.time;
  r.landing = truth.point;
  StereoSensorOptions so = o.sensor;
  so.seed = sensor_seed(o.seed, th.index);
  const std::vector<StereoMeasurement> ms = stereo_measurements(so, th.start, truth.time);
  r.measurements = ms.size();
  std::array<ExecutedChain, kPolicyCount> chains;
  for (ExecutedChain& c : chains) c.home = planner.home();
  if (!ms.empty()) {
    r.detection_time = ms.front().measurement.time;
    // (a) the oracle: the truth at first detection, planned when that frame arrives.
    const double t0 = ms.front().arrival_time + o.blocker.reaction_latency;
    plan_once(planner, true_state(th, t0), t0, chains[0], r.policy[0]);
    // (b) and (c)
    plan_on_estimate(
        planner, ms, o, [](const pavise::LandingEstimate&) { return true; }, chains[1], r.policy[1]);
    plan_on_estimate(
        planner, ms, o,
        [&](const pavise::LandingEstimate& l) { return l.has_covariance && larger_tangent_std(l) <= o.wait_std; },
        chains[2], r.policy[2]);
    // (d) the blocker: every motion it commands, kept from its start (plan) or splice (transition).
    auto blocker = std::make_unique<pavise::Blocker>();
    if (blocker->setup(&planner, o.blocker) != pavise::Status::kOk) throw std::runtime_error("blocker setup failed");
    bool first_plan = true;
    for (const StereoMeasurement& m : ms) {
      pavise::BlockerUpdate u;
      blocker->update(m.measurement, m.arrival_time, &u);
      if (u.action == pavise::BlockerAction::kStarted || (first_plan && u.action == pavise::BlockerAction::kPlanFailed))
        r.policy[3].status = u.plan_status;
      if (u.action == pavise::BlockerAction::kReplanned) r.replan_times.push_back(m.arrival_time);
      if (u.plan_changed) {
        first_plan = false;
        const pavise::BlockerMotion bm = blocker->current();
        ExecutedMotion em;
        em.start = bm.start;
        em.is_plan = bm.motion.path != nullptr;
        if (em.is_plan)
          em.plan = *bm.motion.path;
        else if (bm.motion.transition != nullptr)
          em.transition = *bm.motion.transition;
        else
          throw std::runtime_error("the blocker changed its plan to no motion");
        em.arm = bm.motion.arm;
        if (chains[3].motions.empty()) {
          chains[3].arm = em.arm;
          chains[3].home = planner.home(em.arm);
        }
        chains[3].motions.push_back(em);
      }
      if (o.record_estimates && u.landing.has_covariance) {
        EstimateSample e;
        e.now = m.arrival_time;
        e.time_to_impact = r.arrival - m.arrival_time;
        e.error = (u.landing.point - truth.point).norm();
        e.sigma = std::sqrt(std::fmax(0.0, u.landing.point_covariance.trace()));
        e.time_error = u.landing.time - truth.time;
        e.time_std = u.landing.time_std;
        e.point = u.landing.point;
        const Eigen::SelfAdjointEigenSolver<pavise::Mat2> es(u.landing.tangent_covariance);
        for (int k = 0; k < 2; ++k) {
          const int i = 1 - k;  // eigenvalues ascending: the major axis first
          const Eigen::Vector2d d = es.eigenvectors().col(i);
          e.axes[k] = std::sqrt(std::fmax(0.0, es.eigenvalues()(i))) *
                      (d(0) * u.landing.tangent_u + d(1) * u.landing.tangent_v);
        }
        r.estimates.push_back(e);
      }
    }
    r.policy[3].replans = blocker->replans();
  }
  for (int p = 0; p < kPolicyCount; ++p) finish(chains[p], world, r, o, r.policy[p]);
  if (o.keep_chains) r.blocker_chain = chains[3];
  return r;
}

std::vector<ClosedLoopThrow> run_closed_loop(const pavise::Table& table, const ClosedLoopOptions& o) {
  static pavise::Planner planner;  // ~1 KiB
  pavise::PlanOptions po;
  if (o.direct_goals) po.direct_goals = pavise::find_direct_goals(table);
  apply_shield_offset(o.shield_offset, &po);
  if (planner.setup(table, po) != pavise::Status::kOk) throw std::runtime_error("the table does not set up");
  std::unique_ptr<CollisionWorld> world;
  if (o.verify) world = std::make_unique<CollisionWorld>(verification_world_options(table));
  ThrowSampler sampler(o.seed, o.distribution);
  std::vector<ClosedLoopThrow> out;
  ProgressBar bar("closed loop", o.throws, o.progress);
  for (std::size_t i = 0; i < o.throws; ++i) {
    out.push_back(run_closed_loop_throw(planner, world.get(), sampler.next(), o));
    bar.update(i + 1);
  }
  bar.finish();
  return out;
}

std::array<PolicySummary, kPolicyCount> summarise(const std::vector<ClosedLoopThrow>& r) {
  std::array<PolicySummary, kPolicyCount> s{};
  for (const ClosedLoopThrow& t : r) {
    if (!t.on_cap) continue;
    for (int p = 0; p < kPolicyCount; ++p) {
      const PolicyOutcome& o = t.policy[p];
      ++s[p].throws;
      s[p].moved += o.moved;
      s[p].blocked += o.blocked;
      s[p].in_time += o.in_time;
      s[p].verify_failures += o.moved && !o.verified;
      const bool left = o.moved && o.arm == pavise::Arm::kLeft;
      const bool wrong = o.moved && left != (t.landing.y() > 0.0);
      s[p].left += left;
      s[p].left_blocked += left && o.blocked;
      s[p].wrong_half += wrong;
      s[p].wrong_half_blocked += wrong && o.blocked;
      s[p].mean_replans += o.replans;
    }
  }
  for (PolicySummary& p : s)
    if (p.throws) p.mean_replans /= static_cast<double>(p.throws);
  return s;
}

std::string closed_loop_markdown(const std::vector<ClosedLoopThrow>& r, const ClosedLoopOptions& o,
                                 const std::string& table_name) {
  const std::array<PolicySummary, kPolicyCount> s = summarise(r);
  std::ostringstream md;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Closed loop on %s: %zu throws (seed %llu), %zu on the cap; stereo %.0f Hz, latency %.0f ms, noise "
                "scale %g, outlier rate %g, detection range %g m\n\n",
                table_name.c_str(), r.size(), static_cast<unsigned long long>(o.seed), s[0].throws, o.sensor.rate,
                o.sensor.latency * 1e3, o.sensor.noise_scale, o.sensor.outlier_rate, o.sensor.detection_range);
  md << buf;
  md << "| policy | moved | blocked | in time | mean replans | verification failures |\n";
  md << "|---|---|---|---|---|---|\n";
  for (int p = 0; p < kPolicyCount; ++p) {
    std::snprintf(buf, sizeof buf, "| %s | %zu | %.1f %% (%zu) | %.1f %% (%zu) | %.2f | %zu |\n",
                  policy_label(static_cast<Policy>(p)), s[p].moved, 100.0 * s[p].blocked_share(), s[p].blocked,
                  100.0 * s[p].in_time_share(), s[p].in_time, s[p].mean_replans, s[p].verify_failures);
    md << buf;
  }
  md << "\n| policy | right-arm starts (blocked) | left-arm starts (blocked) | starts on the other half than the true "
        "landing's (blocked) |\n|---|---|---|---|\n";
  for (int p = 0; p < kPolicyCount; ++p) {
    std::snprintf(buf, sizeof buf, "| %s | %zu (%zu) | %zu (%zu) | %zu (%zu) |\n", policy_label(static_cast<Policy>(p)),
                  s[p].moved - s[p].left, s[p].blocked - s[p].left_blocked, s[p].left, s[p].left_blocked,
                  s[p].wrong_half, s[p].wrong_half_blocked);
    md << buf;
  }
  const double a = s[0].blocked_share(), b = s[1].blocked_share(), d = s[3].blocked_share();
  std::size_t failures = 0;
  for (const PolicySummary& p : s) failures += p.verify_failures;
  const double da = a > 0 ? d / a : 0.0, db = b > 0 ? d / b : std::numeric_limits<double>::infinity();
  std::snprintf(buf, sizeof buf,
                "\n| bar | measured | met |\n|---|---|---|\n| blocked (d) / (a) >= 0.95 | %.3f | %s |\n"
                "| blocked (d) / (b) >= 2 | %.3f | %s |\n| executed chains failing verification = 0 | %zu | %s |\n",
                da, da >= 0.95 ? "yes" : "no", db, db >= 2.0 ? "yes" : "no", failures,
                o.verify ? (failures == 0 ? "yes" : "no") : "not verified");
  md << buf;
  return md.str();
}

}  // namespace pavise_host
