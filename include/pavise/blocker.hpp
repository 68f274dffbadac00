#pragma once
//! @file blocker.hpp
//! The streaming blocker: measurements of a thrown object in, the motion the arm should follow out (docs/blocker.md).
//!
//! Each update() feeds one measurement to a BallisticFilter and estimates the landing with its uncertainty. Before
//! the arm moves, the first estimate whose landing the table covers starts it (Planner::plan); with two arms, a start
//! whose landing side (left or right of y = 0) the estimate cannot yet tell apart is deferred while waiting leaves
//! slack (`side_sigma`, `side_slack`), since a replan never switches arms. While it moves, the
//! blocker replans from the moving arm (Planner::replan) when the new estimate means the current goal would no
//! longer block: the estimated landing has moved from the landing the current goal was chosen for by more than
//! `replan_radius_fraction` of the disc radius AND by more than `replan_sigma` standard deviations of the estimate
//! along that change (a change the noise explains is not acted on). It does not replan while the estimate has the
//! object due in less than `stop_before_arrival` (a new motion could no longer change where the shield is).
//!
//! Times are absolute, in the measurements' epoch [s]. The motion is the plan (its t = 0 at plan_start) followed by
//! at most one transition at a time (its t = 0 at its splice); sample() gives the commanded state at any time from
//! the previous motion's start on. Heap-free, fixed memory (~11 KiB), bounded work per update: one filter update,
//! one landing estimate (kLandingCallsPerEstimate predict_landing calls) and at most one plan or replan.

#include <cstdint>
#include <pavise/estimator.hpp>
#include <pavise/planner.hpp>
#include <pavise/replan.hpp>
#include <pavise/status.hpp>
#include <pavise/trajectory.hpp>
#include <pavise/types.hpp>

namespace pavise {

//! Options of the blocker. Defaults: docs/blocker.md.
struct BlockerOptions {
  EstimatorOptions filter{};  //!< the ballistic filter's options
  //! [s] a plan starts, and every transition splices in, this long after the update that made it (the time the
  //! controller needs to switch). In [0, kMaxReactionLatency].
  double reaction_latency = 0.01;
  //! A landing change smaller than this fraction of the disc radius (kShieldRadius), less the goal's shield-centre
  //! offset (Plan::offset), never triggers a replan: the current goal still blocks it. In [0, 1].
  double replan_radius_fraction = 0.5;
  //! A landing change smaller than this many standard deviations of the estimate (along the change) never
  //! triggers a replan: the noise explains it. In [0, 10]. 0.5 measured best of {0, 0.25, 0.5, 1, 2} in the
  //! closed-loop evaluation (docs/blocker.md): acting early on a likely change beats waiting for a certain one.
  double replan_sigma = 0.5;
  //! [s] no replans once the estimated arrival is less than this after the update (0.09 s is where Kim, Shukla and
  //! Billard (T-RO 2014) stop re-predicting). In [0, 1].
  double stop_before_arrival = 0.09;
  //! Only measurements whose landing estimate has a time standard deviation below this start the arm [s]: the
  //! first estimates of a track can be too poor to be worth a motion. In (0, 10]. 1 s (measured best of {0.1, 0.25,
  //! 0.5, 1, 10} with the replan rule above): starting early on a rough estimate and replanning wins.
  double start_time_std = 1.0;
  //! With two arms (Planner::two_arms), the landing's side is trusted once its lateral position y is more than this
  //! many standard deviations of the estimate's y from the middle (y = 0, where the arms' halves meet), or once that
  //! standard deviation is within half the disc radius (the plan's arm is then chosen on a landing good enough to
  //! block). Until then a start is deferred while waiting leaves slack (side_slack): a replan never switches arms, so
  //! an arm started on the wrong half rarely recovers. 0 never defers. In [0, 10]. 1.5 measured best of {0.5, 1,
  //! 1.5, 2} with side_slack in {0.1 .. -2} s (docs/blocker.md, "Two arms").
  double side_sigma = 1.5;
  //! [s] a start on an untrusted side is deferred only while the plan has the shield at its goal at rest more than
  //! this before the estimated arrival (start + execution time + side_slack < estimated landing time); with less
  //! slack the arm starts on the best plan it has. Negative: a plan late by less than -side_slack is deferred too
  //! (a late shield still blocks while it crosses the path; the wrong arm rarely does). In [-3, 1]. -2 s measured
  //! best (with a first detection at 6 m or 30 m every plan of an early estimate is already late: a positive slack
  //! almost never defers); it defers nearly until the side is trusted.
  double side_slack = -2.0;
};

//! kOk, or kInvalidInput for a field outside its documented range (the filter's options: validate()).
Status validate(const BlockerOptions& options) noexcept;

//! Where the blocker is.
enum class BlockerPhase : std::uint8_t {
  kWaiting = 0,  //!< the arm rests at home: no estimate has started it yet
  kMoving = 1,   //!< the arm follows a plan or a transition; replans may follow
  kFinal = 2,    //!< the latest estimate has the object due within stop_before_arrival: no replan now (re-decided
                 //!< at every update, so that a momentarily poor estimate does not end the replanning)
};

//! What one update did.
enum class BlockerAction : std::uint8_t {
  kNone = 0,        //!< the motion is unchanged (no decision to make, or the estimate still agrees)
  kStarted = 1,     //!< a plan started the arm
  kReplanned = 2,   //!< a replan replaced the motion
  kPlanFailed = 3,  //!< a plan or replan was tried and gave no motion (plan_status says why): motion unchanged
  //! a plan was made but not started: two arms, the landing's side not yet trusted (side_sigma) and waiting still
  //! leaves slack (side_slack). The arm rests at home; the next estimate decides again.
  kDeferred = 4,
};

//! Work of one update: what its worst case counts.
struct BlockerWork {
  std::uint32_t filter_updates = 0;  //!< <= 1
  std::uint32_t landing_calls = 0;   //!< predict_landing calls (<= kLandingCallsPerEstimate)
  std::uint32_t plans = 0;           //!< Planner::plan calls (<= 1; plans + replans <= 1)
  std::uint32_t replans = 0;         //!< Planner::replan calls (<= 1)
  PlanWork plan{};                   //!< the plan's work, when one ran
  ReplanWork replan{};               //!< the replan's work, when one ran
};

//! The answer of one update.
struct BlockerUpdate {
  //! kOk (the measurement was processed; see action), the filter's status for a measurement it did not use
  //! (kInvalidInput, kOutOfOrder, kRejectedByGate) or restarted on (kTrackLost), kNotReady (no setup), kInvalidInput
  //! (null out, now not finite or before the measurement's time, or before the previous update's now).
  Status status = Status::kNotReady;
  Status filter_status = Status::kNotReady;  //!< BallisticFilter::update's status
  BlockerAction action = BlockerAction::kNone;
  Status plan_status = Status::kOk;  //!< status of the plan or replan this update ran (kOk if none)
  BlockerPhase phase = BlockerPhase::kWaiting;
  LandingEstimate landing{};  //!< the landing estimate after this measurement (status kNoTrack without a track)
  //! [m] distance of the estimated landing from the landing the current goal was chosen for (0 before a motion)
  double landing_change = 0.0;
  //! [m] the estimate's standard deviation along that change
  double change_std = 0.0;
  //! [m] the estimate's standard deviation of the landing's lateral position y (set while waiting with two arms)
  double side_std = 0.0;
  bool plan_changed = false;  //!< action is kStarted or kReplanned
  BlockerWork work{};
};

//! The commanded motion, for an executor: the plan or a transition, and its start in absolute time.
struct BlockerMotion {
  CurrentMotion motion{};  //!< neither set: resting at home
  double start = 0.0;      //!< [s] absolute time of the motion's t = 0
};

class Blocker {
 public:
  //! Binds a ready planner (kept by pointer: it must outlive the blocker) and the options; resets.
  //! kOk; kNotReady (the planner is not set up); kInvalidInput (options).
  Status setup(const Planner* planner, const BlockerOptions& options = BlockerOptions{}) noexcept;

  //! Forgets the throw: the filter, the motion and the counters (the arm is back at home, at rest).
  void reset() noexcept;

  //! One measurement, processed at `now` [s] (its arrival: capture time + the camera's latency, now >= m.time).
  Status update(const Measurement& m, double now, BlockerUpdate* out) noexcept;

  //! The commanded arm state at absolute time t [s]: at home at rest before the first motion starts, else the motion
  //! that holds at t. Valid for t from the previous motion's start on (a transition's splice is then covered);
  //! kInvalidInput for an earlier t, NaN, or a null out.
  Status sample(double t, TrajectorySample* out) const noexcept;

  BlockerPhase phase() const noexcept { return phase_; }
  //! The motion now in force (after the last update).
  BlockerMotion current() const noexcept;
  //! [s] absolute time at which the current motion has the shield at its goal at rest (0 while waiting).
  double execution_time() const noexcept { return execution_time_; }
  //! The goal configuration of the current motion [rad] (the home while waiting).
  const JointVector& goal_joints() const noexcept { return goal_joints_; }
  //! Replans done since reset().
  std::uint32_t replans() const noexcept { return replans_; }
  const BallisticFilter& filter() const noexcept { return filter_; }

 private:
  enum class Motion : std::uint8_t { kNone, kPlan, kTransition0, kTransition1 };
  Status start(const LandingEstimate& l, double now, BlockerUpdate& out) noexcept;
  Status change_course(double now, BlockerUpdate& out) noexcept;
  CurrentMotion motion_of(Motion m) const noexcept;
  double start_of(Motion m) const noexcept;

  const Planner* planner_ = nullptr;
  BlockerOptions options_{};
  BallisticFilter filter_{};
  BlockerPhase phase_ = BlockerPhase::kWaiting;
  Plan plan_{};
  Replan transitions_[2]{};  // the current transition and the scratch of the next replan
  Motion current_ = Motion::kNone;
  Motion previous_ = Motion::kNone;
  double plan_start_ = 0.0;           // [s] absolute
  double transition_start_[2] = {};   // [s] absolute time of each transition's t = 0 (its splice)
  Vec3 goal_landing_ = Vec3::Zero();  // [m] the landing the current goal was chosen for
  double goal_offset_ = 0.0;          // [m] Plan::offset of the current goal (0 after a replan)
  double execution_time_ = 0.0;       // [s] absolute
  JointVector goal_joints_ = JointVector::Zero();
  double last_now_ = 0.0;
  bool has_now_ = false;
  std::uint32_t replans_ = 0;
};

}  // namespace pavise
