#pragma once
//! @file direct_goals.hpp
//! Direct goal states: a table's goal set widened in free angle (docs/tables.md, "Direct goal states"). Every
//! state of the wider window that the generator found reachable (runtime IK rule, collision free in the table's
//! world) and whose straight segment home -> goal it verified collision free is planned as that one segment: no
//! subregion, no greedy chain, so a state needs one bit, not the 4 bytes of the table's index.
//!
//! Encoding: one ascending list of the 16-bit position codes that any direct state uses, shared by every
//! orientation, and per (orientation group, free angle outside the table's own window) a bitset over that list.
//! An orientation group is a table cell without its free angle: (yaw, pitch, roll) of the table's goal window.
//! Lookup = a binary search of at most kDirectMaxSearchSteps steps in the shared list plus one bit test.
//! Footprint: 2 bytes per listed position + ceil(positions / 8) bytes per (group, free angle).
//!
//! Shield-centre offsets (docs/planner.md, "Shield-centre offsets") need, per (orientation group, listed position),
//! a lower bound on the motion time from the table's home to any direct plan of that pose: the planner then
//! examines the few poses whose bound beats its best plan instead of every state around the landing. One byte per
//! pair, in units of offset_bound_quantum, rounded down; valid for any limits no faster, joint by joint, than the
//! ones it was computed with (offset_max_velocity/acceleration).
//!
//! A DirectGoals object extends exactly one table (its name and Table::data_crc32); PlanOptions::direct_goals
//! hands it to the planner, which refuses one that belongs to another table. The generator writes it as
//! gen/direct_<table>.cpp next to the table (config key "direct_free_indices").

#include <pavise/ctmp/lattice.hpp>
#include <pavise/status.hpp>
#include <pavise/table.hpp>

#include <cstdint>

namespace pavise {

//! Version of the layout below. A generated object static_asserts it equals the one it was written for.
inline constexpr std::uint32_t kDirectGoalsSchemaVersion = 2;
//! Positions the shared list can hold (16-bit position codes).
inline constexpr std::uint32_t kMaxDirectPositions = 1u << 16;
//! Binary search steps that cover the largest possible list (kMaxDirectPositions entries).
inline constexpr int kDirectMaxSearchSteps = 17;
//! Bytes of bitsets an object can hold (validate_direct_goals refuses more; 16 MiB, beyond any flash).
inline constexpr std::uint32_t kMaxDirectBitBytes = 1u << 24;
//! Longest table name the binding check compares, terminator excluded.
inline constexpr std::uint32_t kMaxDirectTableName = 63;
//! DirectGoals::offset_bound of a pose without any direct plan (no direct goal state, no direct table state).
inline constexpr std::uint8_t kNoOffsetBound = 0xFF;
//! Joints of the limits the offset bounds hold for (the arm's; kArmJoints, spelled out for a plain array).
inline constexpr int kOffsetBoundJoints = 7;

struct DirectGoals {
  std::uint32_t schema_version;  //!< == kDirectGoalsSchemaVersion
  const char* table_name;        //!< Table::name of the table it extends
  std::uint32_t table_crc32;     //!< Table::data_crc32 of that table
  //! The wider free-angle window (indices of the lattice's free axis); it contains the table's window
  //! [goal.free_min, goal.free_max], whose states stay in the table's own index.
  std::int32_t free_min, free_max;
  const std::uint16_t* position_code;  //!< ascending position codes (the table's position_code encoding)
  std::uint32_t position_count;
  //! Bitsets: for group g (the table's cell order without the free angle) and slot f (the free angles free_min ..
  //! free_max outside the table's window, ascending), byte (g * slots + f) * stride + i / 8, bit i % 8 says
  //! whether the state at position_code[i] is a direct goal state; stride = ceil(position_count / 8).
  const std::uint8_t* bits;
  std::uint32_t bit_bytes;    //!< groups * slots * stride
  std::uint32_t state_count;  //!< set bits (direct goal states)
  //! Offset bounds: entry g * position_count + i bounds, from below, the motion time [offset_bound_quantum]
  //! from the table's home to every state of group g at position_code[i] with a free angle in free_min ..
  //! free_max that the planner plans as one direct segment (a direct goal state, or a table state whose direct
  //! segment the table verified); kNoOffsetBound if there is none. Null with offset_bound_count 0: no offsets.
  const std::uint8_t* offset_bound;
  std::uint32_t offset_bound_count;  //!< groups * position_count, or 0
  double offset_bound_quantum;       //!< [s] per unit, > 0 when offset_bound_count > 0
  //! The limits the bounds were computed with (rest-to-rest per joint, both arms' fastest of the table's profile)
  double offset_max_velocity[kOffsetBoundJoints];      //!< [rad/s]
  double offset_max_acceleration[kOffsetBoundJoints];  //!< [rad/s^2]
  //! CRC-32/ISO-HDLC of the object's data in the serialisation of docs/tables.md ("Direct goal states"), computed
  //! by the generator and checked by check_direct_goals_integrity. Not itself covered.
  std::uint32_t data_crc32;
};

//! Checks that `dg` extends `table` and fits this build: schema, table name and CRC, the window (inside the free
//! axis and containing the table's), sizes and the planner's candidate capacity (kMaxCandidates) for the widened
//! window. kOk, or kTableMismatch. Constant time (Planner::setup calls it): the shape, not every entry; a list
//! that is not ascending (altered flash) only makes lookups miss, and check_direct_goals_integrity finds it.
Status validate_direct_goals(const Table& table, const DirectGoals& dg) noexcept;

//! The start-up integrity check of the object's data (see check_table_integrity): kOk; kTableMismatch if
//! validate_direct_goals refuses it or its position codes are not ascending inside the lattice; kTableCorrupt if
//! the CRCs differ. `computed` (optional) receives the CRC of
//! the data as it is now (0 if refused). Linear in the object's size.
Status check_direct_goals_integrity(const Table& table, const DirectGoals& dg,
                                    std::uint32_t* computed = nullptr) noexcept;

//! Whether s is one of dg's direct goal states: its free angle in dg's window but outside the table's, its
//! (yaw, pitch, roll) in the table's goal window, its position listed and its bit set. For a dg that
//! validate_direct_goals accepted for this table.
bool direct_goal_covered(const Table& table, const DirectGoals& dg, const LatticeState& s) noexcept;

//! Index of position code `code` in dg's shared list (a bounded binary search), or -1 if it is not listed.
std::int32_t direct_position_index(const DirectGoals& dg, std::uint32_t code) noexcept;

//! The orientation group of s's (yaw, pitch, roll) in the table's goal window (the bitsets' and offset bounds'
//! group index), or -1 outside it.
std::int32_t direct_goal_group(const Table& table, const LatticeState& s) noexcept;

//! direct_goal_covered for a state given by its group (direct_goal_group), free-angle index and position index
//! (direct_position_index), when the caller has them already: no search. False for any out of range.
bool direct_goal_bit(const Table& table, const DirectGoals& dg, std::int32_t group, std::int32_t fa,
                     std::int32_t position) noexcept;

//! The offset bound of (group, position index) [s] in *bound (its byte times offset_bound_quantum): true, or false
//! when dg has none for that pose (kNoOffsetBound, no offset bounds, or out of range).
bool direct_offset_bound(const DirectGoals& dg, std::int32_t group, std::int32_t position, double* bound) noexcept;

//! Whether dg's position codes ascend strictly and lie inside the table's lattice (one pass over the list).
bool direct_positions_ascending(const Table& table, const DirectGoals& dg) noexcept;

//! The free-angle slot of index fa in dg's bitsets (-1 if fa is outside dg's window or inside the table's).
std::int32_t direct_goal_slot(const Table& table, const DirectGoals& dg, std::int32_t fa) noexcept;

}  // namespace pavise
