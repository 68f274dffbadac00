#pragma once
//! @file table.hpp
//! The constant tables the generator emits into gen/ (docs/tables.md). A table belongs to one home configuration:
//! the subregions that cover the goal region G_S, each with its attractor and the intermediate waypoints of its
//! stored home path, and an exact index from every covered lattice state to the subregion that verified it.
//! Plain aggregates of integers, doubles and pointers to const arrays: a table is constant-initialised and lives
//! in flash (.rodata), never in RAM.
//!
//! Index: G_S is a box of orientation cells (yaw window x pitch window x allowed rolls x free-angle range), each
//! holding the covered position cells sorted by a 16-bit position code. Lookup = one directory read plus a binary
//! search of at most kTableMaxSearchSteps steps. Footprint: 4 bytes per covered state, 4 per orientation cell,
//! 16 per region, 56 per stored waypoint.
//!
//! Extra goal states E: G_S = the cap window above OR one of a short, explicit list of states of the same
//! position/orientation window at free angles outside the window (roll in the mask), chosen by the generator for
//! the (surface cell, incoming direction) pairs whose window states are all in collision or out of reach
//! (docs/tables.md). They are sorted by extra_order_key (orientation, position, then roll and free angle), so the
//! planner finds the extra states of one landing cell and orientation with one bounded binary search. 10 bytes
//! per extra state.

#include <pavise/ctmp/greedy_search.hpp>
#include <pavise/ctmp/lattice.hpp>
#include <pavise/status.hpp>

#include <cstddef>
#include <cstdint>

namespace pavise {

//! Version of the layout below. A generated table static_asserts it equals the one it was written for.
inline constexpr std::uint32_t kTableSchemaVersion = 4;
//! Binary search steps that cover the largest possible cell (65536 position codes).
inline constexpr int kTableMaxSearchSteps = 17;

//! state_region bit: the plan may be the single verified segment home -> goal (no stored path, no greedy chain).
inline constexpr std::uint16_t kDirectHomePath = 0x8000u;
//! Regions a table can index next to that bit (region index 0x7FFF is kExtraNotCovered).
inline constexpr std::uint32_t kMaxTableRegions = 0x7FFFu;
//! extra_region value of an extra goal state that belongs to G_S but is not covered (its home plan failed).
inline constexpr std::uint16_t kExtraNotCovered = 0x7FFFu;
//! Extra goal states of one (position cell, yaw, pitch): the planner tries at most this many per orientation.
inline constexpr std::uint32_t kMaxExtraPerPose = 3;
//! Extra goal states a table can hold (kTableMaxSearchSteps probes find any of them).
inline constexpr std::uint32_t kMaxExtraStates = 65536;
//! Orientation cells a table can hold (Table::cell_count; the shipped tables have 195). validate_table refuses more,
//! which bounds the integrity check's pass over the directory.
inline constexpr std::uint32_t kMaxTableCells = 1u << 20;
//! Covered states a table can hold (Table::state_count; 4 bytes each: 64 MiB, far beyond any flash this runs from).
inline constexpr std::uint32_t kMaxTableStates = 1u << 24;
//! Stored waypoints a table can hold (Table::waypoint_count; 56 bytes each).
inline constexpr std::uint32_t kMaxTableWaypoints = 1u << 20;

//! The region word of a covered state (Table::state_region, Table::extra_region): region index | kDirectHomePath.
constexpr std::uint16_t region_word(std::uint32_t region, bool direct) noexcept {
  return static_cast<std::uint16_t>((region & kMaxTableRegions) | (direct ? kDirectHomePath : 0u));
}
//! The region index of a region word.
constexpr std::uint32_t region_of_word(std::uint16_t word) noexcept { return word & kMaxTableRegions; }
//! Whether a region word marks the verified straight segment home -> state.
constexpr bool direct_of_word(std::uint16_t word) noexcept { return (word & kDirectHomePath) != 0; }

//! One subregion. Footprint: 16 bytes.
struct TableRegion {
  std::uint64_t attractor;   //!< LatticeState key of the attractor
  std::uint32_t path_first;  //!< first intermediate waypoint of the home path in Table::waypoints
  //! Stored waypoints after home, the last one being the attractor's configuration (continuous joints unwrapped
  //! along the path). 0: the path is the straight segment from home to the attractor's IK, continuous joints
  //! taking the short way.
  std::uint16_t path_count;
  std::uint16_t chain_bound;  //!< longest greedy chain (steps) from a state this region answers for
};

//! The goal region's parameters in plain numbers (CapGoalParams without Eigen, so the table stays POD).
struct TableGoalRegion {
  double centre[3];     //!< [m]
  double radius;        //!< [m]
  double axis[3];       //!< unit
  double half_angle;    //!< [rad]
  double shell;         //!< [m]
  double angle_margin;  //!< [rad]
  std::uint32_t right_half;
  std::int32_t yaw_first, yaw_length, pitch_min, pitch_max;
  std::uint64_t roll_mask;
  std::int32_t free_min, free_max;
};

//! One generated table. The struct itself is ~1 KiB; its arrays are what the report's "bytes" counts.
//! Where the other (left) arm rests in the world a table was verified in.
enum class OtherArm : std::uint8_t {
  kTucked = 0,        //!< the PR2's tucked pose, no left shield: the paper's one-arm robot (right half only)
  kMirroredHome = 1,  //!< the mirror image of home_joints, with its shield: either arm can be served by the table
};

//! Longest Table::limit_profile name the runtime accepts (validate_table), terminator excluded.
inline constexpr std::size_t kMaxLimitProfileName = 31;

struct Table {
  std::uint32_t schema_version;     //!< == kTableSchemaVersion
  const char* name;                 //!< e.g. "home_050"
  std::uint64_t inputs_hash;        //!< FNV-1a 64 over every generator input (config, URDF, ACM, robot params)
  std::uint64_t urdf_hash;          //!< pr2::kUrdfHash the table was built for
  std::uint64_t robot_config_hash;  //!< pr2::kConfigHash the table was built for
  double home_shield[6];            //!< home shield pose x, y, z [m], roll, pitch, yaw [rad]
  double home_joints[kArmJoints];   //!< [rad] the start of every stored path
  OtherArm other_arm;               //!< the left arm in the verified world
  //! [rad] the left arm's joints in that world (l_* joints, same order as the right arm's)
  double other_arm_joints[kArmJoints];
  //! Name of the velocity/acceleration limit profile the generator timed motions with for its report ("moveit"
  //! unless the config says otherwise); at most kMaxLimitProfileName characters.
  const char* limit_profile;
  LatticeSpec spec;
  Metric metric;  //!< kLattice or kJoint (the joint map is the runtime IK rule)
  std::uint32_t weights[kLatticeDims];
  double tie_tolerance;  //!< [h units]
  double r_max;          //!< the cap used while generating [h units]
  TableGoalRegion goal;
  // Directory: cell c's states are states[cell_begin[c] .. cell_begin[c+1]), sorted by position code.
  const std::uint32_t* cell_begin;     //!< cell_count + 1 entries
  std::uint32_t cell_count;            //!< yaw_length * pitch count * popcount(roll_mask) * free count
  const std::uint16_t* position_code;  //!< per covered state: (ix-x0) * ny*nz + (iy-y0) * nz + (iz-z0)
  //! Per covered state: index into regions (low 15 bits) | kDirectHomePath if the straight segment home -> the
  //! state's configuration (continuous joints the short way) was verified collision free.
  const std::uint16_t* state_region;
  std::uint32_t state_count;  //!< covered states
  const TableRegion* regions;
  std::uint32_t region_count;
  const double* waypoints;  //!< kArmJoints doubles per waypoint [rad], continuous joints unwrapped
  std::uint32_t waypoint_count;
  // Extra goal states E (see above): extra_key ascending (extra_order_key), extra_region parallel to it (format of
  // state_region, or kExtraNotCovered).
  const std::uint64_t* extra_key;
  const std::uint16_t* extra_region;
  std::uint32_t extra_count;
  // Proven bounds, checked by the generator over every state the table answers for.
  std::uint32_t max_chain;           //!< <= kMaxGreedySteps
  std::uint32_t max_path_count;      //!< longest stored intermediate path
  std::uint32_t max_cell_states;     //!< largest cell (binary search length)
  std::uint32_t max_extra_per_pose;  //!< most extra states sharing one (position, yaw, pitch), <= kMaxExtraPerPose
  //! CRC-32/ISO-HDLC of the table's constant data in the serialisation of docs/tables.md ("Integrity"), computed by
  //! the generator (zlib) and checked by check_table_integrity. Not itself covered.
  std::uint32_t data_crc32;
};

//! Checks a table against this build: schema, robot model hashes, array sizes (kMaxTableCells, kMaxTableStates,
//! kMaxTableRegions, kMaxTableWaypoints, kMaxExtraStates) and the planner's capacities. kOk, or kTableMismatch. This
//! checks the table's shape, not every entry: a table whose data contradicts its own proofs (it cannot, unless its
//! flash was altered) makes a planning call return kTableCorrupt.
Status validate_table(const Table& table) noexcept;

//! Bytes crc32() accepts in one call (64 MiB: more than any table's constant data).
inline constexpr std::size_t kMaxCrcBytes = std::size_t{1} << 26;

//! CRC-32/ISO-HDLC (the CRC of zlib, Ethernet and PNG: reflected polynomial 0xEDB88320, initial value and final
//! xor 0xFFFFFFFF) of size bytes at data into *out; "123456789" gives 0xCBF43926. kOk; kInvalidInput for a null
//! out, a null data with size > 0, or size > kMaxCrcBytes.
Status crc32(const std::uint8_t* data, std::size_t size, std::uint32_t* out) noexcept;

//! The start-up integrity check: the CRC-32 of the table's constant data (every array and the header scalars
//! planning depends on, serialised as docs/tables.md "Integrity" states) against Table::data_crc32, which the
//! generator computed. kOk; kTableMismatch if validate_table refuses the table (its sizes bound this check's
//! loops, so they are checked first); kTableCorrupt if the CRCs differ (altered flash, or a table edited by hand).
//! If computed is not null it receives the CRC of the data as it is now (0 if validate_table refused it).
//!
//! A separate call, not part of Planner::setup: it reads every byte of the table (1.67 MB for the default table:
//! about 4 ms on an x86-64 core, 11.4 M instructions on the Cortex-M7, docs/results.md), which a firmware
//! schedules once at boot before anything plans (and may repeat as a background flash scrub), while setup stays
//! cheap (no pass over the data) and can be called again to change options. Heap-free; the work is linear in the
//! table's size, bounded by the capacities validate_table enforces.
Status check_table_integrity(const Table& table, std::uint32_t* computed = nullptr) noexcept;

//! The table's home configuration (Table::home_joints) as a joint vector [rad].
JointVector table_home(const Table& table) noexcept;

}  // namespace pavise
