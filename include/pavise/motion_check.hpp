#pragma once
//! @file motion_check.hpp
//! Runtime motion check: a conservative collision test of the moving arm (shoulder, upper arm, elbow, forearm,
//! wrist, gripper, shield disc) against the rest of the robot as the tables' collision world models it, for one
//! configuration and continuously along a timed trajectory. The world (MotionWorld) holds the left arm tucked, or
//! the other arm at rest at given joints with its shield; the moving arm is the right one, or the left one checked
//! in the mirror frame on the exact images of the true primitives. "Free" here implies free in the tables' world (the
//! FCL primitives of the URDF, the same allowed-collision list); "in collision" may be a false alarm within the margin.
//! The geometry is generated from the URDF into gen/pr2_motion_model.hpp (docs/collision.md, "Runtime motion
//! check"). Heap-free; every loop bounded by a named constant; bad input gets kInvalidInput.

#include <cstdint>
#include <pavise/status.hpp>
#include <pavise/trajectory.hpp>
#include <pavise/types.hpp>

#include <pavise/gen/pr2_motion_model.hpp>

namespace pavise {

//! Element pairs one configuration check examines at most: the tables' checked primitive pairs with the left arm
//! tucked, or those of the two-arm world (the other arm at rest with its shield), whichever is larger.
inline constexpr std::uint32_t kMotionPairs = static_cast<std::uint32_t>(
    motion_model::kPairCount > motion_model::kTwoArmPairCount ? motion_model::kPairCount
                                                              : motion_model::kTwoArmPairCount);
//! Iterations of one exact element test (GJK); a test that has not decided by then counts as a collision.
inline constexpr std::uint32_t kMaxGjkIterations = 32;
//! Pairs whose clearance a continuous check refines after a sample (capsules, then GJK) to lengthen the next step.
inline constexpr std::uint32_t kMaxStepRefinements = 8;
//! Configurations one continuous check may sample. A trajectory whose worst case (motion_sample_bound) exceeds it is
//! refused with kBudgetExhausted before any sampling.
inline constexpr std::uint32_t kMaxMotionSamples = 8192;
//! Worst-case element pair tests of one continuous check.
inline constexpr std::uint64_t kMaxMotionPairTests = static_cast<std::uint64_t>(kMaxMotionSamples) * kMotionPairs;
//! Longest trajectory a continuous check accepts [s] (keeps every time computation far from overflow).
inline constexpr double kMaxMotionDuration = 3600.0;
//! Largest clearance cap a continuous check accepts [m].
inline constexpr double kMaxClearanceCap = 1.0;
//! Largest joint speed bound a continuous check accepts [rad/s] (the PR2's limits are below 4).
inline constexpr double kMaxJointSpeed = 100.0;

//! The world a check tests the moving arm against (docs/collision.md, "Runtime motion check": the two-arm world).
//! 80 B. The configurations a check is given are always right-arm joints of the model; `mirrored` says whose.
struct MotionWorld {
  //! false: the configurations are the right arm's and the check tests the robot. true: they are the mirror image
  //! of the left arm's (mirror_joints of its joints), and the check tests the mirror image of the whole robot
  //! (body, resting right arm, the four boxes whose mesh bounds are 1 mm wider on one side at their mirrored
  //! places), so a free answer is a proof for the left arm in the real geometry. Needs other_arm_tucked = false.
  bool mirrored = false;
  //! true: the left arm tucked without its shield (the paper's robot, the compiled tucked world). false: the
  //! other arm at rest at other_arm_joints with its shield.
  bool other_arm_tucked = true;
  //! [rad] the resting arm's joints as the model's left arm: the left arm's joints (mirrored = false), or the
  //! mirror image of the resting right arm's (mirrored = true; for a two-arm table both are Table::other_arm_joints).
  JointVector other_arm_joints = JointVector::Zero();
};

//! Work done by a check: the quantities the worst-case bounds count (tests assert them, not time).
struct MotionWork {
  std::uint32_t samples = 0;     //!< configurations tested (<= kMaxMotionSamples per continuous check)
  std::uint32_t pair_tests = 0;  //!< element pairs examined (<= samples * kMotionPairs)
  //! Enclosing-capsule distances: pairs whose bounding spheres met, plus step refinements
  //! (<= samples * (kMotionPairs + kMaxStepRefinements)).
  std::uint32_t capsule_tests = 0;
  //! Exact GJK tests: pairs whose capsules met, plus step refinements (<= the same bound).
  std::uint32_t exact_tests = 0;
  std::uint32_t gjk_iterations = 0;  //!< <= exact_tests * kMaxGjkIterations
};

//! Options of the continuous check.
struct MotionCheckOptions {
  //! A sample's clearance is refined up to this much [m]: the step after a sample is (clearance + 2 margin) / V, so a
  //! larger cap gives longer steps far from contact at the price of more exact tests per sample. In [0, 1].
  double clearance_cap = 0.15;
};

//! The answer of a continuous check.
struct MotionCheckResult {
  //! kOk (free), kInCollision, kInvalidInput (bad arguments, or the sampler's own status), kBudgetExhausted.
  Status status = Status::kInvalidInput;
  double collision_time = -1.0;  //!< [s] the first sample found in collision (kInCollision), else -1
  //! its colliding pair (kInCollision), else -1: index into motion_model::kPairs (tucked world) or
  //! motion_model::kTwoArmPairs (the other arm at rest)
  std::int32_t pair = -1;
  double min_clearance = 0.0;      //!< [m] smallest sample clearance (each capped at clearance_cap)
  double speed_bound = 0.0;        //!< [m/s] V = sum_j R_j max_speed_j, the bound the steps were chosen from
  std::uint32_t sample_bound = 0;  //!< worst-case samples for this duration and V (motion_sample_bound)
  MotionWork work{};
};

//! A trajectory as the continuous check sees it: writes the joint positions at time t in [0, duration] [s] and
//! returns kOk, or a status that the check passes on. Must be deterministic in (context, t).
using MotionSampler = Status (*)(const void* context, double t, JointVector* q);

//! Every function below without a MotionWorld tests the tucked world (MotionWorld{}). Those with one refuse a
//! world that is mirrored with the other arm tucked, or whose other_arm_joints are NaN/Inf or beyond
//! robot::kMaxJointMagnitude, with kInvalidInput.

//! One configuration: kOk if the model is free, kInCollision if some checked pair's elements touch or may touch
//! (within the margin), kInvalidInput if a joint is NaN/Inf or beyond robot::kMaxJointMagnitude. Joint limits are
//! not checked (the caller's rule, as in the tables' world). `work`, if given, is added to.
Status check_configuration(const JointVector& q, MotionWork* work = nullptr) noexcept;
Status check_configuration(const MotionWorld& world, const JointVector& q, MotionWork* work = nullptr) noexcept;

//! Same, and on kOk a lower bound on the smallest distance between the elements of any checked pair, capped at `cap`
//! [m] (cap in [0, kMaxClearanceCap], else kInvalidInput). `pair` (if given) gets the colliding pair on kInCollision,
//! else -1. A free result means the real geometry is at least clearance + margin apart.
Status configuration_clearance(const JointVector& q, double cap, double* clearance, std::int32_t* pair = nullptr,
                               MotionWork* work = nullptr) noexcept;
Status configuration_clearance(const MotionWorld& world, const JointVector& q, double cap, double* clearance,
                               std::int32_t* pair = nullptr, MotionWork* work = nullptr) noexcept;

//! The speed bound a continuous check steps by [m/s]: the largest over the checked pairs of V_p, the speed at which
//! the two elements of pair p can approach each other while every |dq_j/dt| <= max_speed_j (the moving element's
//! reach about the joints between the two, times those joints' speeds; motion_model::Element::reach). At most
//! sum_j R_j max_speed_j with R_j = motion_model::kJointReach, the generator's motion bound.
double motion_speed_bound(const JointVector& max_speed) noexcept;
//! The same in `world` (its pairs; in the mirror frame the images' reach, motion_model::Element::mirror_reach).
//! 0 for a world the check refuses.
double motion_speed_bound(const MotionWorld& world, const JointVector& max_speed) noexcept;

//! Samples a continuous check needs at most for this duration [s] and speed bound V [m/s]:
//! floor(duration * V / (2 kMargin)) + 2 (every step at least 2 kMargin / V, plus the end); saturates at 2^32 - 1.
std::uint32_t motion_sample_bound(double duration, double speed_bound) noexcept;

//! Continuous check of q(t), t in [0, duration] [s], given by `sampler`, under the caller's guarantee that
//! |dq_j/dt| <= max_speed_j [rad/s] throughout. Samples t_0 = 0, t_{i+1} = min(duration, t_i + min_p (c_p + 2 m_p) /
//! V_p) with c_p the sample's clearance of pair p (capped at options.clearance_cap), m_p the margin (twice it when
//! both elements move) and V_p the pair's speed bound: the real geometry stays free between samples
//! (docs/collision.md). At most motion_sample_bound(duration, motion_speed_bound(max_speed)) samples. Stops at the
//! first colliding sample. kInvalidInput for a null sampler/out, a duration outside [0, kMaxMotionDuration], a
//! negative or non-finite speed, or a cap outside [0, kMaxClearanceCap]; kBudgetExhausted if the sample bound
//! exceeds kMaxMotionSamples.
Status check_motion(MotionSampler sampler, const void* context, double duration, const JointVector& max_speed,
                    const MotionCheckOptions& options, MotionCheckResult* out) noexcept;
Status check_motion(const MotionWorld& world, MotionSampler sampler, const void* context, double duration,
                    const JointVector& max_speed, const MotionCheckOptions& options, MotionCheckResult* out) noexcept;

//! The largest |cruise velocity| of each joint over a trajectory made by time_path (its blends only interpolate
//! between adjacent cruise velocities, and it starts and ends at rest) [rad/s]. kInvalidInput if malformed.
Status trajectory_max_speed(const Trajectory& trajectory, JointVector* max_speed) noexcept;

//! Continuous check of a trajectory made by time_path (sampled with pavise::sample, speed from
//! trajectory_max_speed). Same contract as check_motion.
Status check_trajectory(const Trajectory& trajectory, const MotionCheckOptions& options,
                        MotionCheckResult* out) noexcept;
Status check_trajectory(const MotionWorld& world, const Trajectory& trajectory, const MotionCheckOptions& options,
                        MotionCheckResult* out) noexcept;

}  // namespace pavise
