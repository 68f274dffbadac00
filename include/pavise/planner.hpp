#pragma once
//! @file planner.hpp
//! BlockObject (paper Algorithm 1) on a generated table: predict the landing, enumerate goal candidates, find
//! each candidate's subregion, walk greedily to its attractor, join the stored home path, time the result, and
//! return the plan whose shield arrives earliest. Heap-free; every loop bounded by a named constant, so the work
//! of one call is bounded by the table's proven bounds (docs/planner.md).
//!
//! Footprint: Plan is ~6.3 KiB; Planner ~1 KiB; Planner::plan uses one further Trajectory and GreedyChain of
//! scratch (~6 KiB stack).

#include <pavise/ctmp/greedy_search.hpp>
#include <pavise/ctmp/lattice.hpp>
#include <pavise/ctmp/table_index.hpp>
#include <pavise/direct_goals.hpp>
#include <pavise/landing.hpp>
#include <pavise/mirror.hpp>
#include <pavise/replan.hpp>
#include <pavise/status.hpp>
#include <pavise/table.hpp>
#include <pavise/trajectory.hpp>
#include <pavise/types.hpp>

#include <cstddef>
#include <cstdint>

namespace pavise {

//! Orientation candidates per landing: the snapped best orientation and its +-1 lattice neighbours in yaw and pitch.
inline constexpr std::size_t kOrientationCandidates = 9;
//! Goal candidates examined per call (orientations x (the table's rolls x its free angles, or those of its direct
//! goal states' wider window, + its extra goal states per orientation, <= max_extra_per_pose)); validate_table and
//! validate_direct_goals refuse what would exceed it. 126 = 9 x (11 free angles + 3).
inline constexpr std::size_t kMaxCandidates = 126;
//! Plan::region of a plan to a direct goal state (direct_goals.hpp): it has no subregion.
inline constexpr std::uint32_t kNoRegion = 0xFFFFFFFFu;
//! Goal candidates of one call over both arms: kMaxCandidates per arm (docs/planner.md, "Two arms").
inline constexpr std::size_t kMaxArmCandidates = 2 * kMaxCandidates;
//! Goal IK solves of direct goal states in one earliest-arrival call (those whose cheap screen came up first;
//! docs/planner.md, "Earliest arrival"): the rest of them are not planned, which bounds the worst case when the
//! screen cannot separate them. The table's own candidates are always solved.
inline constexpr std::size_t kMaxGoalSolves = 16;
//! Largest PlanOptions::shield_offset [m]: half the disc radius, so the object still crosses the disc 4 cm
//! inside its rim.
inline constexpr double kMaxShieldOffset = 0.04;
//! Offset goal positions are the cells within +-kOffsetReach cells of the landing cell on each axis (setup
//! requires shield_offset <= (kOffsetReach - 1) cells, so every disc the path crosses within shield_offset of its
//! centre near the landing point is among them).
inline constexpr std::int32_t kOffsetReach = 3;
//! Offset poses (orientation x position) examined per arm and call, least bound first (their direct states get
//! screens, goal IK and a timing; docs/planner.md, "Shield-centre offsets"): the worst case of the offset stage,
//! whatever the screen and the bounds do.
inline constexpr std::size_t kMaxOffsetExpansions = 6;
//! Plan::candidate of a plan to an offset goal (not one of its arm's candidates).
inline constexpr std::uint8_t kOffsetGoalCandidate = 0xFF;
static_assert(kMaxCandidates < kOffsetGoalCandidate, "candidate indices must fit below the offset marker");
static_assert(kOffsetBoundJoints == kArmJoints, "offset bounds hold one limit per arm joint");

//! How the candidate is chosen among those that plan.
enum class Choice : std::uint8_t {
  kEarliestArrival = 0,  //!< the plan whose shield reaches the goal first (pavise)
  kFirstCandidate = 1,   //!< the first candidate that plans, in candidate order (the paper's Algorithm 1)
};

//! Named sets of the velocity and acceleration limits a plan is timed with (docs/planner.md, "Limit profiles").
enum class LimitProfile : std::uint8_t {
  kMoveIt = 0,  //!< the PR2 MoveIt joint_limits.yaml velocities and accelerations (the default)
  //! the PR2 URDF velocity limits (0.6 x the alpha-tested values) with the MoveIt accelerations: the URDF states no
  //! acceleration limits
  kUrdf = 1,
  kCustom = 2,  //!< PlanOptions::limits as given (e.g. read from a user file by the host tools)
};

//! "moveit", "urdf", "custom"; "unknown" for a value outside the enum.
const char* to_string(LimitProfile profile) noexcept;
//! The profile named `name` ("moveit", "urdf" or "custom", exact and case-sensitive). kOk; kInvalidInput for a null
//! name or out, or any other string (including one longer than kMaxLimitProfileName (table.hpp)); *out is then
//! untouched.
Status limit_profile_from_name(const char* name, LimitProfile* out) noexcept;
//! The limits of a named profile for the right arm. kOk; kInvalidInput for kCustom (its limits are the caller's), a
//! value outside the enum or a null out (*out untouched).
Status limit_profile_limits(LimitProfile profile, JointLimits* out) noexcept;
//! The same for `arm`: the MoveIt limits differ between the arms (mirror.hpp); the URDF velocities do not. Also
//! kInvalidInput for an arm outside the enum.
Status limit_profile_limits(LimitProfile profile, Arm arm, JointLimits* out) noexcept;

struct PlanOptions {
  TimingOptions timing{};  //!< blend deviation bound
  Choice choice = Choice::kEarliestArrival;
  //! Velocity and acceleration limits the plan is timed with; default: the PR2 MoveIt limits (pr2.md §5).
  LimitProfile limit_profile = LimitProfile::kMoveIt;
  JointLimits limits{};  //!< used when limit_profile is kCustom [rad/s], [rad/s^2]
  //! Use the verified straight segment home -> goal where the table has one. false: always the paper's path, the
  //! greedy walk to the attractor joined to its stored home path (for comparisons with the paper).
  bool direct_segments = true;
  //! Plan with the left arm as well where the table serves both arms (table_serves_both_arms): the landing's mirror
  //! image is planned on the same table and the plan mirrored back; the candidates of both arms compete under
  //! `choice`. false: the right arm only (the paper's setting).
  bool both_arms = true;
  //! Direct goal states that widen the table's goal set in free angle (direct_goals.hpp; e.g. the registry's
  //! find_direct_goals(table)); nullptr: the table's own window. Used only with direct_segments (they are
  //! direct plans by construction); setup refuses an object that belongs to another table. Must outlive the
  //! planner (the generated ones are constants).
  const DirectGoals* direct_goals = nullptr;
  //! Shield-centre offsets [m] (docs/planner.md, "Shield-centre offsets"): besides the goal centred on the
  //! landing cell, direct goal states at neighbouring cells whose disc plane the object's path (the tangent line
  //! at the landing point) crosses within this distance of the disc centre; the plan then arrives by that
  //! crossing's time. 0: centred goals only. Needs earliest arrival and direct goals with offset bounds; setup
  //! refuses otherwise (kInvalidInput), and above kMaxShieldOffset.
  double shield_offset = 0.0;
};

//! Work done by one call: the quantities the worst-case bound counts (tests assert them, not time). With two arms
//! each count is the sum over both (at most twice the one-arm bound).
struct PlanWork {
  std::uint32_t candidates = 0;    //!< goal candidates enumerated
  std::uint32_t lookups = 0;       //!< table lookups
  std::uint32_t covered = 0;       //!< candidates whose state the table covers
  std::uint32_t greedy_steps = 0;  //!< greedy successor steps walked
  std::uint32_t ik_calls = 0;      //!< analytic IK solves (joint vectors of chain states)
  std::uint32_t arm_screens = 0;   //!< cheap bounds of earliest-arrival candidates (ik_arm_angles: no wrist stage)
  //! direct goal states not solved past kMaxGoalSolves, and offset poses that might have won but were not examined
  //! past kMaxOffsetExpansions (0: the answer is exact, within one offset bound quantum for offset goals)
  std::uint32_t left_out = 0;
  std::uint32_t offset_poses = 0;       //!< offset poses whose bound beat the plan found so far (both arms)
  std::uint32_t offset_expansions = 0;  //!< of them examined (<= kMaxOffsetExpansions)
  std::uint32_t timings = 0;            //!< trajectories timed
  LatticeWork lattice{};                //!< heuristic evaluations, goal tests
};

//! The answer of plan_block.
struct Plan {
  Status status = Status::kInvalidInput;  //!< kOk, kLate (plan present but late), or why there is none
  bool has_plan = false;                  //!< kOk or kLate
  LandingPrediction landing{};            //!< always filled when the input was valid
  Arm arm = Arm::kRight;                  //!< the arm that moves (valid iff has_plan)
  //! The chosen goal cell (lattice state of the table). For the left arm it is the cell of the mirror image: the
  //! table's lattice is the right arm's, and the left arm's goal is the mirror image of this state.
  LatticeState goal_state{};
  Pose goal_pose{};                               //!< its shield pose (cell centre) for `arm` [m]
  JointVector goal_joints = JointVector::Zero();  //!< [rad] of `arm`, as executed (continuous joints unwrapped)
  std::uint32_t region = 0;                       //!< subregion of the table used (kNoRegion for a direct goal state)
  std::uint8_t candidate = 0;                     //!< index of the chosen candidate in its arm's candidate order
  bool direct = false;                            //!< the plan is the verified straight segment home -> goal
  GreedyChain chain;      //!< goal ... attractor (just the goal when direct); table states, as goal_state
  Trajectory trajectory;  //!< home ... goal of `arm`, timed with its limits; its waypoints are the plan's waypoints
  double execution_time = 0.0;  //!< [s] trajectory duration: the shield is at the goal then
  //! [s] when the object reaches the goal: landing.time, or for an offset goal (offset > 0) when it crosses the
  //! disc's plane
  double arrival_time = 0.0;
  double offset = 0.0;  //!< [m] where the path crosses the disc plane, from its centre (0: centred goal)
  double margin = 0.0;  //!< [s] arrival_time - execution_time (negative: late)
  PlanWork work{};
};

//! The planner (paper Algorithm 1 on one table), in the style of a solver workspace: set up once with a table and
//! options (the table validated once, its goal region, heuristic, home and limits built once), then plan many
//! times. Holds no pointer into itself, so it may be copied; it refers to the table, which must outlive it (the
//! generated tables are constants with static storage). Footprint: about 1 KiB. plan() is const and reentrant.
class Planner {
 public:
  //! Sets the planner up for `table` and `options`. kOk; kTableMismatch (a table from another schema or robot
  //! model, or one that exceeds the planner's capacities); kInvalidInput (a limit profile outside the enum,
  //! non-positive or non-finite custom limits, or a bad blend deviation: nothing is clamped). On failure the planner is
  //! not ready and plan() returns kNotReady.
  Status setup(const Table& table, const PlanOptions& options = PlanOptions{}) noexcept;

  //! True after a successful setup.
  bool ready() const noexcept { return table_ != nullptr; }

  //! Plans a block of `object` with the right arm, and with the left arm too when two_arms(). Statuses: kOk; kLate
  //! (a plan, but the shield arrives after the object); kMissesSphere / kOutsideCap / kStartsInside (nothing to
  //! block); kNotCovered (no candidate of an arm the planner uses is covered); kLeftArmUnavailable (none covered, the
  //! landing is on the left half, and the planner uses the right arm only);
  //! kInvalidInput (NaN, Inf, absurd magnitudes, null out); kNotReady (no successful setup); kTableCorrupt /
  //! kCapacityExceeded (the table's data broke its own proven bounds: never for an unaltered table).
  Status plan(const ObjectState& object, Plan* out) const noexcept;

  //! Replans from a moving arm (replan.hpp): `start` is the arm's state when the new motion takes over, which is
  //! options.reaction_latency after the instant of `object`. Statuses: see Replan::status. On kNoSafeMotion (and
  //! every other status without a plan) the caller keeps its current motion.
  Status replan(const ObjectState& object, const ArmState& start, const ReplanOptions& options,
                Replan* out) const noexcept;

  //! Replans while the arm follows `current`, `elapsed` [s] after that motion's start (the instant of `object`):
  //! the arm goes on along `current` for options.reaction_latency, and the transition starts from its state there.
  Status replan(const ObjectState& object, const CurrentMotion& current, double elapsed, const ReplanOptions& options,
                Replan* out) const noexcept;

  //! The goal candidates for a landing, in examination order (best orientation first): returns the number written
  //! to out[0 .. capacity) (<= kMaxCandidates; 0 when not ready). Exposed for tests and coverage measurements.
  std::size_t goal_candidates(const LandingPrediction& landing, LatticeState* out, std::size_t capacity) const noexcept;

  const Table* table() const noexcept { return table_; }  //!< nullptr when not ready
  const PlanOptions& options() const noexcept { return options_; }
  const JointLimits& limits() const noexcept { return limits_; }  //!< the limits right-arm plans are timed with
  //! The limits plans of `arm` are timed with (the left arm's own limits of a named profile).
  const JointLimits& limits(Arm arm) const noexcept { return arm == Arm::kLeft ? limits_left_ : limits_; }
  //! True if plan() uses the left arm as well: options.both_arms, a table that serves both arms, a symmetric cap.
  bool two_arms() const noexcept { return two_arms_; }
  const JointVector& home() const noexcept { return home_; }  //!< [rad] where every right-arm plan starts
  //! [rad] where every plan of `arm` starts (the left home is the mirror image of the right one).
  JointVector home(Arm arm) const noexcept;
  const TableGoal& goal() const noexcept { return goal_; }  //!< the table's G_S
  //! The direct goal states in use (options.direct_goals when direct_segments), or nullptr.
  const DirectGoals* direct_goals() const noexcept { return direct_goals_; }
  //! Whether the planner can plan to state s: the table covers it (*region its subregion, *direct whether the
  //! table verified its straight segment from home), or it is a direct goal state (*region = kNoRegion, *direct =
  //! true). kOk; kNotCovered; kInvalidInput (outside the lattice, a null region, or not ready).
  Status lookup(const LatticeState& s, std::uint32_t* region, bool* direct = nullptr) const noexcept;
  const Heuristic& heuristic() const noexcept { return heuristic_; }  //!< the table's greedy heuristic
  //! True if the search starts direct candidates from their pose's offset bound (the direct goal states carry
  //! offset bounds, earliest arrival): fewer cheap screens, the same answer unless kMaxGoalSolves binds.
  bool pose_bounds() const noexcept { return pose_bounds_; }
  //! The factor of the offset bounds for `arm`'s limits (offset_bound_scale), when pose_bounds().
  double pose_bound_scale(Arm arm) const noexcept { return arm == Arm::kLeft ? bound_scale_left_ : bound_scale_; }

 private:
  const Table* table_ = nullptr;
  const DirectGoals* direct_goals_ = nullptr;
  PlanOptions options_{};
  JointLimits limits_{};
  JointLimits limits_left_{};
  bool two_arms_ = false;
  bool pose_bounds_ = false;
  double bound_scale_ = 0.0, bound_scale_left_ = 0.0;
  JointVector home_ = JointVector::Zero();
  TableGoal goal_{};
  Heuristic heuristic_{};
};

//! True if the table serves both arms: its world holds the other arm at the mirror image of the table's home, so the
//! left arm's problem is the mirror image of the right arm's (docs/planner.md, "Two arms"). A table whose world keeps
//! the left arm tucked serves the right arm only.
bool table_serves_both_arms(const Table& table) noexcept;

//! The goal candidates of a landing on a table, in examination order (Planner::goal_candidates without the setup:
//! the generator calls it on a table it is still building). Returns the number written (<= kMaxCandidates).
//! With direct goals (validated for this table), each orientation's free angles span their wider window.
std::size_t goal_candidates(const Table& table, const LandingPrediction& landing, LatticeState* out,
                            std::size_t capacity, const DirectGoals* direct_goals = nullptr) noexcept;

//! A lower bound on the motion time [s] from `from` to `to` at rest at both ends: the largest over the joints of
//! the rest-to-rest minimum time within `limits`: no path can be faster (segment_time_bound is the straight one's).
double motion_time_bound(const JointVector& from, const JointVector& to, const JointLimits& limits) noexcept;

//! The least time [s] of the straight segment from `from` to `to` at rest at both ends within `limits`: along the
//! line every joint moves in proportion, so the path speed is capped by the joint with the least v_j / |dq_j| and
//! its acceleration by the least a_j / |dq_j| (rest to rest over a unit path). >= motion_time_bound; no timing of
//! that segment (time_path) is faster, and slower limits never make it shorter.
double segment_time_bound(const JointVector& from, const JointVector& to, const JointLimits& limits) noexcept;

//! One pose (orientation and position) of shield-centre offset goal states (docs/planner.md).
struct OffsetPose {
  LatticeState state{};        //!< its position and orientation (free angle: dg.free_min)
  double bound = 0.0;          //!< [s] dg's lower bound on the motion time to its direct plans
  double crossing_time = 0.0;  //!< [s] when the object's path crosses its disc plane
  double offset = 0.0;         //!< [m] where, from the disc centre
  std::int32_t group = 0;      //!< its orientation group in dg (direct_goal_group)
  std::int32_t position = 0;   //!< its position's index in dg's shared list
};

//! The offset poses of a landing: the listed positions within +-kOffsetReach cells of the landing cell but that
//! cell x the landing's candidate orientations (goal_candidates' order) x the table's rolls, those whose disc faces
//! the object and whose plane the tangent line of the landing crosses within `radius` of the centre, with a stored
//! bound below `max_bound` [s] (INFINITY: all). Returns how many there are; the `capacity` of them with the least
//! bounds are written to out[0 ..), ascending (ties: in (position cell, orientation, roll) order). For dg validated
//! for the table; 0 for a landing without a point, radius <= 0 or no bounds.
std::size_t offset_goal_poses(const Table& table, const DirectGoals& dg, const LandingPrediction& landing,
                              double radius, double max_bound, OffsetPose* out, std::size_t capacity) noexcept;

//! The factor that makes dg's offset bounds lower bounds for `limits` [1], in (0, 1]: 1 for limits no faster,
//! joint by joint, than those the bounds were computed with; else 1 / c with c the largest ratio over the joints of
//! the velocity limits and of the square roots of the acceleration limits (time scales as 1 / c when every velocity
//! limit grows by c and every acceleration limit by c^2). 0 if dg has no offset bounds.
double offset_bound_scale(const DirectGoals& dg, const JointLimits& limits) noexcept;

//! One-shot convenience: Planner::setup then Planner::plan (sets the table up on every call: a loop should keep a
//! Planner). Statuses: those of both; a setup failure is also written to out->status.
Status plan_block(const Table& table, const ObjectState& object, const PlanOptions& options, Plan* out) noexcept;

}  // namespace pavise
