#pragma once
//! @file replan.hpp
//! Replanning from a moving arm (docs/planner.md, "Replanning"): a new object estimate and the arm's current state
//! give a motion that starts from that state. The same goal candidates as Planner::plan (the table's covered goal
//! states for the new landing), each reached by the time-optimal synchronised transition from the arm's state
//! (retiming.hpp), accepted only if it stays within the soft joint limits and the runtime motion check passes along
//! all of it (motion_check.hpp). The earliest-arriving accepted candidate wins. When none is accepted the answer says
//! so (kNoSafeMotion) and the caller keeps its current motion: replan never returns an unchecked motion.
//!
//! Work per call: <= kMaxCandidates lookups, goal IK calls and transition durations, then at most
//! kMaxReplanChecks transitions retimed and motion-checked (each <= kMaxMotionSamples samples; each examined goal's
//! IK is solved once more: <= kMaxCandidates + kMaxReplanChecks IK calls in all). Heap-free.
//! Footprint: Replan 1.5 KiB; Planner::replan ~2.9 KiB of stack (x86-64), plus the motion check's own.

#include <cstdint>
#include <pavise/ctmp/lattice.hpp>
#include <pavise/landing.hpp>
#include <pavise/mirror.hpp>
#include <pavise/motion_check.hpp>
#include <pavise/retiming.hpp>
#include <pavise/status.hpp>
#include <pavise/table.hpp>
#include <pavise/trajectory.hpp>
#include <pavise/types.hpp>

namespace pavise {

//! Transitions one replan retimes and motion-checks at most, in ascending duration: a candidate that fails is
//! followed by the next-fastest, and after this many failures the replan gives up with kNoSafeMotion (the bound
//! keeps the worst case a small multiple of one motion check).
inline constexpr std::uint32_t kMaxReplanChecks = 4;
//! The world the motion check of a replan of `arm` on `table` runs in (the table's frame): the left arm tucked, or
//! the other arm at rest at Table::other_arm_joints with its shield, mirrored for the left arm (MotionWorld). A
//! configuration of `arm` is checked as itself (right) or as mirror_joints of it (left). kMotionModelMismatch for a
//! table whose other arm the model cannot represent; kLeftArmUnavailable for the left arm on a one-arm table;
//! kInvalidInput for a null out or an unknown arm.
Status replan_motion_world(const Table& table, Arm arm, MotionWorld* out) noexcept;

//! Longest reaction latency a replan accepts [s].
inline constexpr double kMaxReactionLatency = 1.0;

//! The moving arm's joint state: positions [rad] and velocities [rad/s] of `arm`'s joints.
struct ArmState {
  JointVector position = JointVector::Zero();
  JointVector velocity = JointVector::Zero();
  Arm arm = Arm::kRight;  //!< the arm in motion (a replan moves this arm; the other one rests at its home)
};

//! The motion the arm follows now: a plan's trajectory (Plan::trajectory) or a replan's transition
//! (Replan::trajectory); exactly one of the two is set. Its time 0 is its own start.
struct CurrentMotion {
  const Trajectory* path = nullptr;
  const RetimedTrajectory* transition = nullptr;
  Arm arm = Arm::kRight;  //!< the arm following it (Plan::arm, Replan::arm); its joints are that arm's
};

//! The state of a current motion at time t >= 0 [s] after its start; past its end the arm rests at its last
//! configuration. kInvalidInput for a null out, a motion with neither or both set, or t < 0 / non-finite.
Status sample(const CurrentMotion& motion, double t, TrajectorySample* out) noexcept;

//! Relative rounding a sampled splice velocity may exceed its limit by: the timing law's own samples can land one
//! rounding step above max_velocity; a splice within this much is taken at the limit (anything more is refused).
inline constexpr double kSpliceVelocityRounding = 1.0e-12;

//! Clearance cap of the motion checks of a replan [m] (MotionCheckOptions::clearance_cap). Measured on seeded
//! mid-motion replans of the default table (docs/planner.md, "Replanning"): 0.1 m takes ~24 samples per transition
//! against ~32 at the check's default 0.05 m, and any larger cap costs more in exact tests per sample than it saves
//! in samples. The cap changes the work (and rarely which sample raises a false alarm), never the safety of an accepted
//! transition.
inline constexpr double kReplanClearanceCap = 0.1;

//! Options of a replan.
struct ReplanOptions {
  //! [s] the arm goes on following its current motion for this long before the new one takes over (the time the
  //! controller needs to switch); the splice point is on the current motion. In [0, kMaxReactionLatency].
  double reaction_latency = 0.0;
  MotionCheckOptions motion{kReplanClearanceCap};  //!< of the motion check of each transition
};

//! Work done by one replan: the quantities its worst case counts (tests assert them, not time).
struct ReplanWork {
  std::uint32_t candidates = 0;            //!< goal candidates enumerated (<= kMaxCandidates)
  std::uint32_t lookups = 0;               //!< table lookups
  std::uint32_t covered = 0;               //!< candidates the table covers
  std::uint32_t ik_calls = 0;              //!< goal IK solves (<= kMaxCandidates + kMaxReplanChecks)
  std::uint32_t durations = 0;             //!< transition durations computed (minimum_retime_duration)
  std::uint32_t retimes = 0;               //!< transitions retimed (<= kMaxReplanChecks)
  std::uint32_t limit_rejections = 0;      //!< transitions that would leave the soft joint limits
  std::uint32_t motion_checks = 0;         //!< transitions motion-checked (<= kMaxReplanChecks)
  std::uint32_t collision_rejections = 0;  //!< transitions the motion check found in collision (or may be)
  //! transitions refused unchecked: their worst-case sample count exceeds kMaxMotionSamples (kBudgetExhausted)
  std::uint32_t budget_rejections = 0;
  MotionWork motion{};  //!< summed over the motion checks
};

//! The answer of a replan. Times are measured from the instant of the object state (the replan's "now").
struct Replan {
  //! kOk; kLate (a checked transition, but the shield arrives after the object); kNoSafeMotion (covered candidates,
  //! none reachable within the limits and the motion check: keep the current motion); the landing statuses;
  //! kNotCovered; kInvalidInput; kNotReady; kTableCorrupt; kLeftArmUnavailable (the left arm moves, but the
  //! planner uses the right arm only). A replan moves the arm that is moving: it never switches arms.
  Status status = Status::kInvalidInput;
  bool has_plan = false;                          //!< kOk or kLate: `trajectory` is a checked motion from `start`
  LandingPrediction landing{};                    //!< filled when the object state was valid
  Arm arm = Arm::kRight;                          //!< the arm that moves: always the start state's
  LatticeState goal_state{};                      //!< the chosen goal cell (of the table: as Plan::goal_state)
  Pose goal_pose{};                               //!< its shield pose [m]
  JointVector goal_joints = JointVector::Zero();  //!< [rad], unwrapped toward the start
  std::uint8_t candidate = 0;                     //!< index of the chosen candidate in candidate order
  ArmState start{};                               //!< the arm's state where the transition begins
  double splice_time = 0.0;                       //!< [s] when the transition begins (the reaction latency)
  RetimedTrajectory trajectory{};                 //!< start -> goal at rest; its t = 0 is splice_time
  double execution_time = 0.0;  //!< [s] splice_time + trajectory.duration: the shield is at the goal then
  double arrival_time = 0.0;    //!< [s] when the object reaches the surface (landing.time)
  double margin = 0.0;          //!< [s] arrival_time - execution_time (negative: late)
  MotionCheckResult check{};    //!< the motion check of the chosen transition
  ReplanWork work{};
};

}  // namespace pavise
