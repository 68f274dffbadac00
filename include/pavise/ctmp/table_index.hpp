#pragma once
//! @file ctmp/table_index.hpp
//! Inside a table (internal: the planner, the generator and the tests use it; applications use planner.hpp): the
//! codecs of every encoding the tables use, each written once, and the lookups built on them.
//!
//! Encodings (docs/tables.md):
//!  - lattice-state key: LatticeState::key() / from_key() (ctmp/lattice.hpp);
//!  - extra-goal-state key: extra_order_key() / extra_key_state(), prefix extra_pose_prefix();
//!  - position code: position_code() / position_from_code();
//!  - region word: region_word() / region_of_word() / direct_of_word() (table.hpp);
//!  - roll mask: roll_mask_has() / roll_mask_rank() / roll_mask_count();
//!  - state -> joints: state_joints(), the one IK rule of every stored path, goal and joint-metric heuristic.

#include <pavise/ctmp/lattice.hpp>
#include <pavise/status.hpp>
#include <pavise/table.hpp>
#include <pavise/types.hpp>

#include <cstddef>
#include <cstdint>

namespace pavise {

// ---- position codes --------------------------------------------------------------------------------------------

//! Position codes a table can hold: 16 bits (Table::position_code is std::uint16_t).
inline constexpr std::uint32_t kMaxPositionCodes = 65536;

//! Number of position cells of the spec's x, y, z axes (the codes 0 .. count-1), as 64 bits so that a malformed
//! spec cannot overflow it.
std::uint64_t position_code_count(const LatticeSpec& spec) noexcept;

//! The position code of s within the spec's position box: (ix - x0) * ny * nz + (iy - y0) * nz + (iz - z0).
//! Requires state_in_spec(spec, s).
std::uint32_t position_code(const LatticeSpec& spec, const LatticeState& s) noexcept;

//! Inverse of position_code: sets x, y, z of *s (the other indices are left as they are).
void position_from_code(const LatticeSpec& spec, std::uint32_t code, LatticeState* s) noexcept;

// ---- extra goal state keys -------------------------------------------------------------------------------------

//! Bits of an extra key below its (position, yaw, pitch) prefix: roll 6 | free angle 8.
inline constexpr int kExtraPoseShift = 14;

//! Sort key of an extra goal state, most significant first: yaw 6 | pitch 6 | x+512 10 | y+512 10 | z+512 10 |
//! roll 6 | free angle 8 (56 bits). The states of one (position, yaw, pitch) are contiguous.
std::uint64_t extra_order_key(const LatticeState& s) noexcept;

//! Inverse of extra_order_key.
LatticeState extra_key_state(std::uint64_t key) noexcept;

//! The (position, yaw, pitch) part of an extra key: equal for the extra states of one landing cell and orientation.
constexpr std::uint64_t extra_pose_prefix(std::uint64_t key) noexcept { return key >> kExtraPoseShift; }

// ---- roll masks --------------------------------------------------------------------------------------------------

//! Roll indices a roll mask names (bit r = roll index r).
inline constexpr std::int32_t kRollMaskBits = 64;

//! True when the mask allows roll index r (false for r outside [0, kRollMaskBits)).
bool roll_mask_has(std::uint64_t mask, std::int32_t roll) noexcept;
//! Rank of roll index r among the allowed ones (0 for the lowest), or -1 if the mask does not allow it.
std::int32_t roll_mask_rank(std::uint64_t mask, std::int32_t roll) noexcept;
//! Number of allowed roll indices.
std::int32_t roll_mask_count(std::uint64_t mask) noexcept;

// ---- state -> joints ---------------------------------------------------------------------------------------------

//! The configuration of a lattice state by the runtime IK rule: state_to_pose, then ik_selected. Deterministic;
//! kInvalidInput outside the spec or for a null output, else ik_selected's status.
Status state_joints(const LatticeSpec& spec, const LatticeState& s, JointVector* q) noexcept;

// ---- lookups -----------------------------------------------------------------------------------------------------

//! G_S of a table: its cap window plus its extra goal states. The generator's preprocessing and the runtime's
//! query use this one predicate. Footprint: ~460 bytes.
struct TableGoal {
  CapGoalRegion cap{};
  const std::uint64_t* extra_key = nullptr;  //!< ascending extra_order_key values
  std::uint32_t extra_count = 0;
  //! The predicate view (context = this; the object must outlive it).
  GoalPredicate predicate() const noexcept;
};

//! Membership of G_S: cap_goal_contains, or s is one of the extra states (a bounded binary search).
bool table_goal_contains(const TableGoal& goal, const LatticeState& s) noexcept;

//! The G_S of a table, rebuilt from its plain numbers (kInvalidInput if they are malformed).
Status table_goal_region(const Table& table, CapGoalRegion* out) noexcept;

//! The full G_S of a table (cap window + extra states): kOk, or kInvalidInput if the table is malformed.
Status table_goal(const Table& table, TableGoal* out) noexcept;

//! The joint map of the kJoint metric: state_joints as a JointMap. `spec` must outlive the map. The generator builds
//! its joint-metric tables with this same function.
JointMap ik_joint_map_of(const LatticeSpec& spec) noexcept;

//! The heuristic of a table. The kJoint metric maps states with the runtime IK rule (ik_selected).
Heuristic table_heuristic(const Table& table) noexcept;

//! The orientation cell of a state in the table's directory, or -1 if the state lies outside the table's window.
std::int32_t table_cell(const Table& table, const LatticeState& s) noexcept;

//! The subregion that verified state s: kOk with *region set (and *direct, if given, telling whether the straight
//! segment home -> s was verified), kNotCovered if the table does not cover s, or kInvalidInput for a state
//! outside the lattice. At most kTableMaxSearchSteps probes (the window index, or the extra states for a state
//! outside the window).
Status table_lookup(const Table& table, const LatticeState& s, std::uint32_t* region, bool* direct = nullptr) noexcept;

//! The extra goal states with the position, yaw and pitch of s (any roll and free angle): returns how many there
//! are (<= kMaxExtraPerPose) and sets *first to the index of the first one in extra_key. One bounded binary search.
std::uint32_t table_extra_states(const Table& table, const LatticeState& s, std::uint32_t* first) noexcept;

}  // namespace pavise
