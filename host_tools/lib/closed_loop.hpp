#pragma once
// The closed-loop evaluation (docs/blocker.md, "Closed-loop evaluation"): the §IV protocol's throws seen by the
// stereo sensor model, fed to four policies on the same throws and the same noise draws, each executed motion chain
// verified independently (verify_chain: FCL every 2 ms, limits, continuity at every splice) and scored against the
// true object: blocked (the object's path crosses the shield disc as the executed chain holds it at that instant),
// in time (the shield at its final goal at rest before the object arrives), replans. Host only.
#include <pavise/blocker.hpp>
#include <pavise/estimator.hpp>
#include <pavise/planner.hpp>
#include <pavise/replan.hpp>
#include <pavise/table.hpp>
#include <pavise/trajectory.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "collision_world.hpp"
#include "plan_verify.hpp"
#include "stereo_sensor.hpp"
#include "throws.hpp"

namespace pavise_host {

//! The policies compared. kOracle: the true object state at first detection, one Planner::plan (the paper's pipeline
//! with perfect perception). kFirstEstimate: one plan on the filter's first tracked estimate whose landing is on the
//! cap (the next estimate if that one gives no plan). kWaitConfident: one plan on the first such estimate whose larger
//! tangent-plane standard deviation of the landing is <= ClosedLoopOptions::wait_std. kBlocker: pavise::Blocker.
enum class Policy : int { kOracle = 0, kFirstEstimate = 1, kWaitConfident = 2, kBlocker = 3 };
inline constexpr int kPolicyCount = 4;
const char* policy_name(Policy p);   //!< "oracle", "first_estimate", "wait_confident", "blocker"
const char* policy_label(Policy p);  //!< "(a) oracle", ... for tables

//! One commanded motion: a plan's trajectory or a transition, and the absolute time of its t = 0 [s].
struct ExecutedMotion {
  double start = 0.0;
  bool is_plan = true;
  pavise::Trajectory plan{};
  pavise::RetimedTrajectory transition{};
  pavise::Arm arm = pavise::Arm::kRight;  //!< the arm that executes it (its joints are that arm's)
  pavise::CurrentMotion motion() const;   //!< points into this object
  double duration() const;                //!< [s]
};

//! The motion an arm executed: at `home` at rest until the first motion starts, then always the motion in force (the
//! last one whose start <= t). A copy keeps working (pieces are values).
struct ExecutedChain {
  //! The arm that moves (the first motion's: a replan never switches arms) and its home.
  pavise::Arm arm = pavise::Arm::kRight;
  pavise::JointVector home = pavise::JointVector::Zero();
  std::vector<ExecutedMotion> motions;
  //! The commanded state at absolute time t [s]; kInvalidInput for a non-finite t.
  pavise::Status sample(double t, pavise::TrajectorySample* out) const;
  bool moved() const { return !motions.empty(); }
  //! [s] when the last motion has the shield at its goal at rest (-inf when it never moved).
  double end_time() const;
  //! The chain as pieces for verify_chain.
  std::vector<ChainPiece> pieces() const;
};

//! How the true object met the executed shield.
struct BlockScore {
  bool blocked = false;            //!< the path crossed the disc within kShieldRadius of its centre
  double crossing_time = 0.0;      //!< [s] absolute, of the block (or of the closest crossing when not blocked)
  double crossing_distance = 0.0;  //!< [m] from the disc centre at that crossing (inf: no crossing at all)
  std::uint32_t crossings = 0;     //!< sign changes of the distance to the disc plane in the window
};

//! Scores `chain` against the object `start` (its state at absolute time 0) over [t_begin, t_end]: on a grid of
//! `step` [s] the signed distance of the object from the plane of the disc (pavise::shield_pose(q(t)), normal = the
//! tool x axis, as plan_verify decides a block), each sign change refined by bisection with the disc pose at each
//! instant; blocked at the first crossing within kShieldRadius of the disc centre.
BlockScore score_block(const ExecutedChain& chain, const pavise::ObjectState& start, double t_begin, double t_end,
                       double step = 0.001);

//! What one policy did with one throw.
struct PolicyOutcome {
  bool moved = false;                     //!< the arm got a motion
  pavise::Arm arm = pavise::Arm::kRight;  //!< the arm of its first motion (when moved)
  bool blocked = false, in_time = false;
  std::uint32_t replans = 0;
  bool verified = true;  //!< verify_chain passed (true when it never moved: nothing to verify)
  std::string verify_failure;
  double start_time = 0.0;                              //!< [s] when its first motion starts (absolute)
  double end_time = 0.0;                                //!< [s] ExecutedChain::end_time
  double crossing_distance = 0.0, crossing_time = 0.0;  //!< of the score
  pavise::Status status = pavise::Status::kNotReady;    //!< its (first) plan's status; kNotReady: never planned
};

//! One update of the blocker: its landing estimate against the truth (for the landing-error plot).
struct EstimateSample {
  double now = 0.0;                           //!< [s] absolute
  double time_to_impact = 0.0;                //!< [s] true arrival - now
  double error = 0.0;                         //!< [m] |estimated landing point - true landing point|
  double sigma = 0.0;                         //!< [m] sqrt(trace(point_covariance)): the predicted RMS of that error
  double time_error = 0.0, time_std = 0.0;    //!< [s]
  pavise::Vec3 point = pavise::Vec3::Zero();  //!< [m] the estimated landing point
  //! [m] the 1-sigma semi-axes of the landing point's tangent-plane ellipse (major first): the eigenvectors of
  //! LandingEstimate::tangent_covariance in (tangent_u, tangent_v), scaled by the square roots of its eigenvalues
  std::array<pavise::Vec3, 2> axes{{pavise::Vec3::Zero(), pavise::Vec3::Zero()}};
};

struct ClosedLoopThrow {
  Throw th;
  bool on_cap = false;   //!< the true throw lands on the cap: something to block
  double arrival = 0.0;  //!< [s] true landing time (absolute; the throw starts at 0)
  pavise::Vec3 landing = pavise::Vec3::Zero();
  std::size_t measurements = 0;  //!< stereo measurements up to the arrival
  double detection_time = 0.0;   //!< [s] capture time of the first one
  std::array<PolicyOutcome, kPolicyCount> policy{};
  std::vector<EstimateSample> estimates;  //!< the blocker's updates with a covariance (record_estimates)
  std::vector<double> replan_times;       //!< [s] absolute: the updates whose action was kReplanned
  ExecutedChain blocker_chain;            //!< kept only with keep_chains
};

struct ClosedLoopOptions {
  std::size_t throws = 200;
  std::uint64_t seed = 1;            //!< of the throw sequence (the same throws as `pavise simulate`)
  ThrowDistribution distribution{};  //!< the §IV protocol (default: the right half of the arc)
  StereoSensorOptions sensor{};      //!< its seed is replaced per throw by a mix of `seed` and the throw index
  pavise::BlockerOptions blocker{};
  //! [m] policy (c) plans once the larger tangent-plane standard deviation of the landing is at most this: half the
  //! disc radius, so that a 2-sigma error still hits the disc.
  double wait_std = pavise::robot::kShieldRadius / 2.0;
  double score_step = 0.001;  //!< [s] grid of score_block
  //! [s] the scoring window is [arrival - window, arrival + window] (the window plan_verify's block check uses: the
  //! goal's disc is a lattice cell centre, a little off the sphere)
  double score_window = 0.3;
  bool verify = true;
  bool record_estimates = false;
  bool keep_chains = false;
  bool progress = true;
  //! Plan with the table's committed direct goal states (pavise::find_direct_goals).
  bool direct_goals = true;
  //! Shield-centre offsets up to this radius [m] where they allow them (apply_shield_offset; 0: centred only).
  double shield_offset = pavise::kMaxShieldOffset;
};

//! The sensor seed of throw `index`: the same draws for every policy and every noise scale.
std::uint64_t sensor_seed(std::uint64_t seed, std::uint64_t index);

//! Runs the protocol on `table`. Throws std::runtime_error if the table does not set up.
std::vector<ClosedLoopThrow> run_closed_loop(const pavise::Table& table, const ClosedLoopOptions& o);

//! Runs one throw (exposed for tests and `--export-measurements`).
ClosedLoopThrow run_closed_loop_throw(const pavise::Planner& planner, const CollisionWorld* world, const Throw& th,
                                      const ClosedLoopOptions& o);

//! Per-policy aggregates over the on-cap throws.
struct PolicySummary {
  std::size_t throws = 0;  //!< on-cap throws (the denominator)
  std::size_t moved = 0, blocked = 0, in_time = 0, verify_failures = 0;
  //! Moved with the left arm / of them blocked; moved with the arm of the other half than the true landing's (y < 0:
  //! the right arm's half) / of them blocked.
  std::size_t left = 0, left_blocked = 0, wrong_half = 0, wrong_half_blocked = 0;
  double mean_replans = 0.0;
  double blocked_share() const { return throws ? static_cast<double>(blocked) / static_cast<double>(throws) : 0.0; }
  double in_time_share() const { return throws ? static_cast<double>(in_time) / static_cast<double>(throws) : 0.0; }
};
std::array<PolicySummary, kPolicyCount> summarise(const std::vector<ClosedLoopThrow>& r);

//! Markdown: the per-policy table and the two bars ((d) >= 95 % of (a), (d) >= 2x (b)).
std::string closed_loop_markdown(const std::vector<ClosedLoopThrow>& r, const ClosedLoopOptions& o,
                                 const std::string& table_name);

}  // namespace pavise_host
