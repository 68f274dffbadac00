// The streaming blocker (blocker.hpp, docs/blocker.md): filter -> landing estimate -> start / replan decision.
#include <cmath>
#include <pavise/blocker.hpp>
#include <pavise/robot.hpp>

#include "detail/fixed_order.hpp"

namespace pavise {
namespace {

bool finite_in(double x, double lo, double hi) noexcept { return x >= lo && x <= hi; }  // false for NaN

//! The estimate's standard deviation along the unit tangent direction d of its cap point [m]: sqrt(d^T C d) with C
//! the point covariance (rank 2, in the tangent plane).
double std_along(const LandingEstimate& l, const Vec3& d) noexcept {
  const Vec3 cd = detail::mul(l.point_covariance, d);
  const double v = detail::dot3(d, cd);
  return v > 0.0 ? std::sqrt(v) : 0.0;
}

}  // namespace

Status validate(const BlockerOptions& o) noexcept {
  if (validate(o.filter) != Status::kOk) return Status::kInvalidInput;
  if (!finite_in(o.reaction_latency, 0.0, kMaxReactionLatency)) return Status::kInvalidInput;
  if (!finite_in(o.replan_radius_fraction, 0.0, 1.0)) return Status::kInvalidInput;
  if (!finite_in(o.replan_sigma, 0.0, 10.0)) return Status::kInvalidInput;
  if (!finite_in(o.stop_before_arrival, 0.0, 1.0)) return Status::kInvalidInput;
  if (!(o.start_time_std > 0.0 && o.start_time_std <= 10.0)) return Status::kInvalidInput;
  if (!finite_in(o.side_sigma, 0.0, 10.0)) return Status::kInvalidInput;
  if (!finite_in(o.side_slack, -3.0, 1.0)) return Status::kInvalidInput;
  return Status::kOk;
}

Status Blocker::setup(const Planner* planner, const BlockerOptions& options) noexcept {
  if (planner == nullptr || !planner->ready()) return Status::kNotReady;
  if (validate(options) != Status::kOk) return Status::kInvalidInput;
  if (filter_.configure(options.filter) != Status::kOk) return Status::kInvalidInput;
  planner_ = planner;
  options_ = options;
  reset();
  return Status::kOk;
}

void Blocker::reset() noexcept {
  filter_.reset();
  phase_ = BlockerPhase::kWaiting;
  current_ = Motion::kNone;
  previous_ = Motion::kNone;
  plan_start_ = 0.0;
  transition_start_[0] = transition_start_[1] = 0.0;
  goal_landing_ = Vec3::Zero();
  goal_offset_ = 0.0;
  execution_time_ = 0.0;
  goal_joints_ = planner_ != nullptr ? planner_->home() : JointVector::Zero();
  last_now_ = 0.0;
  has_now_ = false;
  replans_ = 0;
}

CurrentMotion Blocker::motion_of(Motion m) const noexcept {
  switch (m) {
    case Motion::kPlan:
      return CurrentMotion{&plan_.trajectory, nullptr, plan_.arm};
    case Motion::kTransition0:
      return CurrentMotion{nullptr, &transitions_[0].trajectory, transitions_[0].arm};
    case Motion::kTransition1:
      return CurrentMotion{nullptr, &transitions_[1].trajectory, transitions_[1].arm};
    case Motion::kNone:
      break;
  }
  return CurrentMotion{};
}

double Blocker::start_of(Motion m) const noexcept {
  switch (m) {
    case Motion::kPlan:
      return plan_start_;
    case Motion::kTransition0:
      return transition_start_[0];
    case Motion::kTransition1:
      return transition_start_[1];
    case Motion::kNone:
      break;
  }
  return 0.0;
}

BlockerMotion Blocker::current() const noexcept { return BlockerMotion{motion_of(current_), start_of(current_)}; }

Status Blocker::sample(double t, TrajectorySample* out) const noexcept {
  if (out == nullptr || !std::isfinite(t)) return Status::kInvalidInput;
  if (current_ == Motion::kNone || (current_ == Motion::kPlan && t < plan_start_)) {
    if (planner_ == nullptr) return Status::kNotReady;
    *out = TrajectorySample{};
    out->position = planner_->home();
    return Status::kOk;
  }
  // The motion that holds at t: the current one from its start, before that the previous one from its start.
  Motion m = current_;
  if (t < start_of(m)) {
    if (previous_ == Motion::kNone || t < start_of(previous_)) return Status::kInvalidInput;
    m = previous_;
  }
  return pavise::sample(motion_of(m), t - start_of(m), out);
}

// Starts the arm: a plan of the estimated state at the moment the arm can start (now + the reaction latency).
Status Blocker::start(const LandingEstimate& l, double now, BlockerUpdate& out) noexcept {
  const double t0 = now + options_.reaction_latency;
  ObjectState object;
  Mat6 covariance;
  if (filter_.state(t0, &object, &covariance) != Status::kOk) return Status::kOk;  // beyond the horizon: wait
  ++out.work.plans;
  const Status st = planner_->plan(object, &plan_);
  out.work.plan = plan_.work;
  out.plan_status = st;
  if (!plan_.has_plan) {
    out.action = BlockerAction::kPlanFailed;
    return Status::kOk;
  }
  if (planner_->two_arms()) {
    // A replan never switches arms: while the estimate cannot tell which half the object lands on, an arm started
    // now may be the wrong one for good. Wait for a better estimate as long as the plan still leaves slack.
    // Once the spread is within half the disc radius the planner's arm choice is made on an estimate good enough to
    // block with (a 2-sigma error still hits the disc): a landing next to the middle must not wait for ever.
    const bool side_unclear =
        std::fabs(l.point.y()) < options_.side_sigma * out.side_std && out.side_std > 0.5 * robot::kShieldRadius;
    const bool slack = t0 + plan_.execution_time + options_.side_slack < l.time;
    if (side_unclear && slack) {
      out.action = BlockerAction::kDeferred;
      return Status::kOk;
    }
  }
  plan_start_ = t0;
  previous_ = Motion::kNone;
  current_ = Motion::kPlan;
  goal_landing_ = l.point;
  goal_offset_ = plan_.offset;
  execution_time_ = t0 + plan_.execution_time;
  goal_joints_ = plan_.goal_joints;
  phase_ = BlockerPhase::kMoving;
  out.action = BlockerAction::kStarted;
  out.plan_changed = true;
  return Status::kOk;
}

// Replans from the moving arm into the free transition slot; on success that slot becomes the current motion.
Status Blocker::change_course(double now, BlockerUpdate& out) noexcept {
  ObjectState object;
  Mat6 covariance;
  if (filter_.state(now, &object, &covariance) != Status::kOk) return Status::kOk;
  const int slot = current_ == Motion::kTransition0 ? 1 : 0;
  Replan& next = transitions_[slot];
  ReplanOptions ro;
  ro.reaction_latency = options_.reaction_latency;
  ++out.work.replans;
  const Status st = planner_->replan(object, motion_of(current_), now - start_of(current_), ro, &next);
  out.work.replan = next.work;
  out.plan_status = st;
  if (!next.has_plan) {
    out.action = BlockerAction::kPlanFailed;
    return Status::kOk;
  }
  previous_ = current_;
  current_ = slot == 0 ? Motion::kTransition0 : Motion::kTransition1;
  transition_start_[slot] = now + next.splice_time;
  goal_landing_ = next.landing.point;
  goal_offset_ = 0.0;  // a replan's goal is centred on its landing cell
  execution_time_ = now + next.execution_time;
  goal_joints_ = next.goal_joints;
  ++replans_;
  out.action = BlockerAction::kReplanned;
  out.plan_changed = true;
  return Status::kOk;
}

Status Blocker::update(const Measurement& m, double now, BlockerUpdate* out_ptr) noexcept {
  if (out_ptr == nullptr) return Status::kInvalidInput;
  BlockerUpdate& out = *out_ptr;
  out = BlockerUpdate{};
  out.phase = phase_;
  if (planner_ == nullptr) return out.status = Status::kNotReady;
  // now must be finite, not before the capture and not before the previous update (nothing is reordered here).
  if (!std::isfinite(now) || !(now >= m.time) || (has_now_ && now < last_now_) ||
      !(std::fabs(now) <= kMaxMeasurementTime))
    return out.status = Status::kInvalidInput;

  ++out.work.filter_updates;
  const Status fs = filter_.update(m);
  out.filter_status = fs;
  if (fs == Status::kInvalidInput || fs == Status::kOutOfOrder) return out.status = fs;  // nothing changed
  has_now_ = true;
  last_now_ = now;
  if (fs != Status::kOk) {
    // A gated measurement or a restarted track: no new estimate to act on.
    out.status = fs;
    out.landing.status = Status::kNoTrack;
    return fs;
  }
  if (filter_.phase() != TrackPhase::kTracking) {
    out.landing.status = Status::kNoTrack;
    return out.status = Status::kOk;
  }
  predict_landing(filter_, planner_->goal().cap.params.surface, &out.landing);
  out.work.landing_calls = out.landing.landing_calls;
  const LandingEstimate& l = out.landing;
  if (l.status != Status::kOk || !l.has_covariance) return out.status = Status::kOk;  // off the cap or no estimate

  const double to_arrival = l.time - now;
  if (phase_ == BlockerPhase::kWaiting) {
    // The first estimate good enough to move on starts the arm; a poorer one waits for the next measurement.
    out.side_std = std_along(l, Vec3::UnitY());
    if (l.time_std <= options_.start_time_std && to_arrival > 0.0) start(l, now, out);
  } else {
    // Not sticky: a poor estimate can put the arrival too early for a moment, and a later, better one must still be
    // able to change course. Too late for a new motion to move the shield in time: keep this one.
    phase_ = to_arrival < options_.stop_before_arrival ? BlockerPhase::kFinal : BlockerPhase::kMoving;
    if (phase_ == BlockerPhase::kMoving && now >= start_of(current_)) {  // a transition replans once it has begun
      const Vec3 d = l.point - goal_landing_;
      const double change = detail::norm3(d);
      out.landing_change = change;
      out.change_std = change > 0.0 ? std_along(l, d / change) : 0.0;
      // An offset goal's disc centre is goal_offset_ from where the path crossed it: the new crossing is at most
      // change + goal_offset_ from the centre.
      const bool outside_disc = change + goal_offset_ > options_.replan_radius_fraction * robot::kShieldRadius;
      const bool beyond_noise = change > options_.replan_sigma * out.change_std;
      if (outside_disc && beyond_noise) change_course(now, out);
    }
  }
  out.phase = phase_;
  return out.status = Status::kOk;
}

}  // namespace pavise
