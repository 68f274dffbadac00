#pragma once
//! @file collision_world.hpp
//! Host-side collision world of the PR2 right arm + shield (FCL primitives loaded from the project URDF).
//! Configuration checks (fast boolean and full report), straight joint-space segment checks at a proven resolution
//! bound, and the allowed-collision list (ACM). See docs/collision.md.
//!
//! Thread safety: after construction every const member is safe to call from several threads at once (no mutable
//! state; scratch lives on the caller's stack).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace fcl {
template <typename S>
class CollisionGeometry;
}  // namespace fcl

namespace pavise_host {

//! Number of arm joints the world is parameterised by (the right arm's, or the left arm's: left_arm_moves).
constexpr int kArmJoints = 7;
//! A right-arm configuration in URDF order (pan, lift, upper-arm roll, elbow, forearm roll, wrist flex, wrist roll)
//! [rad].
using ArmConfig = Eigen::Matrix<double, kArmJoints, 1>;
//! Hard cap on primitives in the model (scratch arrays are sized by it).
constexpr int kMaxCollisionGeoms = 96;

//! The right-arm joint names, in the order of ArmConfig.
extern const std::array<const char*, kArmJoints> kRightArmJointNames;
//! The left-arm joint names, same order (the moving arm of a world with left_arm_moves).
extern const std::array<const char*, kArmJoints> kLeftArmJointNames;
//! The left arm's tucked configuration (pr2.md §2, [TUCK]), used for l_* joints the URDF leaves movable [rad].
extern const std::array<double, kArmJoints> kLeftTucked;
//! The left arm's shield link: in the world only when the left arm is not tucked.
inline constexpr const char* kLeftShieldLink = "l_shield_link";
//! The right arm's shield link.
inline constexpr const char* kRightShieldLink = "shield_link";

//! Why a link pair is never checked.
enum class AcmReason {
  kAdjacent,  //!< joined by one joint (links without geometry are transparent)
  kRigid,     //!< both links move with the same arm joint: their distance never changes (checked at load)
  kStatic,    //!< neither link moves with the right arm
  kAlways,    //!< in collision in every sample (overlapping by construction)
  kNever,     //!< never within the margin in any sample (nor in the local refinement)
};
const char* to_string(AcmReason r);

//! One allowed (skipped) link pair; a < b lexicographically.
struct AcmEntry {
  std::string a, b;
  AcmReason reason;
  double min_distance;  //!< smallest distance seen while deriving, for kNever/kRigid [m]; NaN otherwise
};

//! The allowed-collision list and the parameters it was derived for.
struct AllowedCollisions {
  std::vector<AcmEntry> entries;  //!< sorted by (a, b)
  std::string key;                //!< fingerprint of URDF bytes + resolved fixed joints + overrides + padding
  std::uint64_t samples = 0;
  std::uint64_t seed = 0;
  double never_margin = 0.0;  //!< [m]
  bool contains(const std::string& a, const std::string& b) const;
};

//! How the world obtains its ACM.
enum class AcmSource {
  kFileOrDerive,  //!< use acm_path if its key matches this world, otherwise derive in memory (stderr note)
  kFile,          //!< use acm_path; throw if missing or its key does not match
  kDerive,        //!< always derive in memory (acm_samples, acm_seed)
  kNone,          //!< only the structural reasons (adjacent, rigid, static); no sampling
};

struct CollisionWorldOptions {
  //! URDF path; empty = PAVISE_SOURCE_DIR/host_tools/robot/pr2_shield.urdf.
  std::string urdf_path;
  //! ACM file; empty = PAVISE_SOURCE_DIR/host_tools/robot/allowed_collisions.json.
  std::string acm_path;
  //! Robot parameters (torso_lift default); empty = PAVISE_SOURCE_DIR/host_tools/robot/pr2_default.json.
  std::string robot_params_path;
  AcmSource acm_source = AcmSource::kFileOrDerive;
  std::uint64_t acm_samples = 100000;
  std::uint64_t acm_seed = 1;
  double acm_never_margin = 0.05;  //!< [m]
  //! Values for movable non-arm joints (torso_lift_joint [m], l_* [rad], head ...). Unlisted ones get: l_* arm
  //! joints the tucked pose, torso_lift_joint the robot parameters' "torso_lift", others 0 clamped into their limits.
  //! Fixed URDF joints are left as written.
  std::map<std::string, double> joint_positions;
  //! The left arm: tucked (kLeftTucked, without the left shield: the paper's robot carries one shield) or, when
  //! this holds a value, at these joint values (pan, lift, upper-arm roll, elbow, forearm roll, wrist flex, wrist
  //! roll) [rad] with its shield. Values outside the URDF's hard limits are refused (std::runtime_error), not
  //! clamped. Mirror images of right-arm configurations come from pavise::mirror_joints (or its host twin).
  bool left_arm_at_joints = false;
  std::array<double, kArmJoints> left_arm_joints{};
  //! The arm the world's configurations move: false, the right arm (every table); true, the LEFT arm (l_* joints,
  //! its own URDF chain and primitives, with its shield), the right arm then resting at right_arm_joints with its
  //! shield (the generator's direct left-arm patch, which proves the mirror: docs/tables.md, "The left patch"). The
  //! left_arm_* fields are then unused; right_arm_joints outside the URDF's hard limits are refused.
  bool left_arm_moves = false;
  std::array<double, kArmJoints> right_arm_joints{};
  //! With left_arm_moves: false leaves the resting right arm's shield out, as a tucked left arm's is (the mirror
  //! image of the tucked world the right tables choose their home in).
  bool right_arm_shield = true;
  //! Replacement origins (parent->child transform) for named joints, e.g. the shield mount.
  std::map<std::string, Eigen::Isometry3d> joint_origins;
  //! Inflation of every primitive [m] (radii and half extents), on top of the URDF's own padding.
  double padding = 0.0;
  //! Motion-check resolution: no point of the arm/shield moves more than this between checked states [m].
  double motion_resolution = 0.01;
  //! Bounding-capsule prefilter before FCL's narrow phase (exact either way; off only to test that claim).
  bool prefilter = true;
};

//! Full result of one configuration check.
struct CollisionReport {
  bool valid = true;
  //! Minimum signed distance over all checked pairs [m]; negative = penetration depth of the worst pair.
  double min_distance = 0.0;
  std::pair<std::string, std::string> closest_pair;
  //! Colliding link pairs (a < b), sorted, unique.
  std::vector<std::pair<std::string, std::string>> colliding_pairs;
};

//! Shape of one collision primitive.
enum class PrimitiveShape { kBox, kCylinder, kSphere };

//! One collision primitive as the world checks it: after the load-time simplifications (symmetric primitives moved to
//! the parent body, nested cylinders dropped) and with the padding applied.
struct PrimitiveInfo {
  std::string name;  //!< "link/collision-name", the ACM's unit
  std::string link;
  int body = -1;  //!< -1 static (pose in the root frame), else the arm joint whose child frame carries it (0..6)
  PrimitiveShape shape = PrimitiveShape::kBox;
  //! Box: full side lengths (x, y, z); cylinder: (radius, radius, length) along its z axis; sphere: (r, r, r) [m].
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  //!< body frame (or root) -> primitive frame
  //! Largest distance of this primitive from joint j's axis over all configurations (its share of joint_reach(); 0
  //! for the joints that do not move it) [m].
  ArmConfig reach = ArmConfig::Zero();
};

//! Result of a segment check.
struct SegmentReport {
  bool valid = true;
  int steps = 0;                  //!< N: states t = i/N, i = 0..N
  int states_checked = 0;         //!< until the first collision (bisection order)
  double first_invalid_t = -1.0;  //!< parameter of the first colliding state found (in check order), -1 if none
  double motion_bound = 0.0;      //!< sum_j |dq_j| R_j [m]
};

class CollisionWorld {
 public:
  //! Loads the URDF and builds the model. Throws std::runtime_error on a malformed model.
  explicit CollisionWorld(const CollisionWorldOptions& options = {});
  ~CollisionWorld();
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  // ---- configuration checks --------------------------------------------------------------------------------
  //! Fast path: true iff no checked pair collides (early exit; no distances).
  bool is_valid(const ArmConfig& q) const;
  //! Full check: validity, all colliding link pairs, minimum signed distance.
  CollisionReport check(const ArmConfig& q) const;
  //! Minimum signed distance only (pruned by bounding capsules) [m].
  double min_distance(const ArmConfig& q) const;

  // ---- motion checks ---------------------------------------------------------------------------------------
  //! Checks q0 -> q1 (straight in joint space, no angle wrapping) at N = max(1, ceil(bound / resolution)) steps;
  //! endpoints first, then the interior in bisection order; stops at the first collision.
  bool is_segment_valid(const ArmConfig& q0, const ArmConfig& q1) const;
  SegmentReport check_segment(const ArmConfig& q0, const ArmConfig& q1, bool check_endpoints = true) const;
  //! sum_j |q1_j - q0_j| * R_j: an upper bound on the path length of any point of the arm+shield [m].
  double motion_bound(const ArmConfig& q0, const ArmConfig& q1) const;
  //! The number of steps N for q0 -> q1.
  int segment_steps(const ArmConfig& q0, const ArmConfig& q1) const;
  //! R_j: the largest distance of any arm point distal of joint j from joint j's axis, over all configurations [m].
  const ArmConfig& joint_reach() const;

  // ---- two arms through the mirror plane ------------------------------------------------------------------
  // The left arm served from the right arm's table through the mirror y -> -y of the root frame (pr2.md §2: the
  // left arm's joint origins are the right arm's with y negated, so the left arm at (pan, roll, forearm roll, wrist
  // roll) negated is the mirror image of the right arm), each arm carrying a shield. These checks take the left
  // arm + shield as exactly that mirror image of the right arm's primitives (boxes, cylinders and spheres are
  // symmetric, so the image of each is the same shape at the mirrored pose); the rest of the world is not involved.
  //! True iff every moving primitive of the right arm + shield at q is more than `margin` [m] (signed distance)
  //! from every mirrored moving primitive at `mirrored`.
  bool is_mirror_clear(const ArmConfig& q, const ArmConfig& mirrored, double margin) const;
  //! The smallest signed distance between those two sets [m]; pairs whose bounding capsules are `cap` [m] or more
  //! apart are not measured, so a result >= cap only says "at least cap".
  double mirror_distance(const ArmConfig& q, const ArmConfig& mirrored, double cap = 0.2) const;
  //! q0 -> q1 (straight in joint space) against the fixed mirror image at `mirrored`, at the states
  //! check_segment() checks (the same N, so the same resolution bound), endpoints included.
  bool is_segment_mirror_clear(const ArmConfig& q0, const ArmConfig& q1, const ArmConfig& mirrored,
                               double margin) const;

  // ---- model -----------------------------------------------------------------------------------------------
  //! World (URDF root) pose of a link at q. Throws for an unknown link.
  Eigen::Isometry3d link_pose(const ArmConfig& q, const std::string& link) const;
  //! Soft limits of the arm joints (safety controller where present; continuous joints [-pi, pi]) [rad].
  const ArmConfig& lower_limits() const;
  const ArmConfig& upper_limits() const;
  //! Every primitive of the model, in load order (the FCL shapes the checks use, padding included).
  std::vector<PrimitiveInfo> primitives() const;
  //! The primitive pairs checked per configuration (names as in PrimitiveInfo::name, a < b), sorted.
  std::vector<std::pair<std::string, std::string>> checked_primitive_pair_names() const;
  //! True if the link moves with the right arm.
  bool link_moves(const std::string& link) const;
  //! The link pairs checked at run time (a < b), sorted.
  std::vector<std::pair<std::string, std::string>> checked_pairs() const;
  //! Number of primitive pairs checked per configuration (after the ACM).
  std::size_t checked_primitive_pairs() const;
  const AllowedCollisions& acm() const;
  const CollisionWorldOptions& options() const;
  //! The resolved values of every movable non-arm joint.
  const std::map<std::string, double>& fixed_joint_values() const;

  //! Derives the ACM for this world by sampling (does not install it). Deterministic for (samples, seed).
  AllowedCollisions derive_acm(std::uint64_t samples, std::uint64_t seed, double never_margin) const;
  //! Replaces the ACM (rebuilds the pair list).
  void set_acm(const AllowedCollisions& acm);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

//! ACM <-> JSON text (deterministic: sorted, fixed formatting).
std::string acm_to_json(const AllowedCollisions& acm, const std::string& urdf_display_path);
AllowedCollisions acm_from_json(const std::string& text);

//! Default file locations (PAVISE_SOURCE_DIR based).
std::string default_urdf_path();
std::string default_acm_path();
std::string default_robot_params_path();

//! Deterministic uniform sample in [lo, hi] per joint from a 64-bit state (splitmix64); portable.
ArmConfig sample_config(std::uint64_t& state, const ArmConfig& lo, const ArmConfig& hi);

}  // namespace pavise_host
