#pragma once
// The table generator (issue 4): covers the goal region G_S with verified subregions for one home configuration
// and emits the result as a constant C++ table into gen/ (docs/tables.md). Host only.
#include <pavise/ctmp/lattice.hpp>
#include <pavise/direct_goals.hpp>
#include <pavise/table.hpp>
#include <pavise/types.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace pavise_host {

//! Every parameter of one table. `pavise generate --config FILE` reads it from JSON; to_json() writes all of them,
//! defaults included, so a report names exactly what produced a table.
struct GeneratorConfig {
  std::string name = "home_050";  //!< C++ identifier part and file stem: gen/table_<name>.cpp
  std::array<double, 6> home_shield{{0.5, 0.0, 0.9, 0.0, 0.0, 0.0}};  //!< x, y, z [m], roll, pitch, yaw [deg]
  //! What home_shield places (docs/tables.md, "Homes"): "disc", the shield disc's centre and normal (the shipped
  //! tables; an unreachable pose moves forward along +x until reachable), or "wrist", the wrist centre
  //! (r_gripper_palm_link = r_wrist_roll_link origin) and the wrist frame's orientation, as SMPL's PR2 planner reads
  //! a pose; the disc then sits 0.22 m ahead along the wrist x axis, and an unreachable pose is an error.
  std::string home_point = "disc";
  //! "source": gen/table_<name>.cpp, compiled into pavise::tables; "table_file": gen/table_<name>.pvtable, a
  //! host-side table file (table_file.hpp) that host tools load with --table-file, nothing compiled.
  std::string output = "source";
  //! The home configuration itself [rad], instead of the IK of home_shield (then home_shield is ignored and the
  //! table records the shield pose of this configuration). It must be collision free with kHomeMinClearance.
  std::vector<double> home_joints;  //!< empty, or 7 values
  //! The left arm in the tables' world: "tucked" (the paper's one-arm robot) or "mirrored_home" (the mirror image
  //! of the home, with its shield, so that either arm can be served by this table through the mirror).
  std::string other_arm = "tucked";
  //! The arm the table is generated for. "right": every table the runtime uses. "left": the direct left-arm patch
  //! that proves the mirror (docs/tables.md, "The left patch"): home_shield is the left arm's pose, the left arm
  //! moves in the FCL world with the right arm resting at the home's mirror image (other_arm must be
  //! "mirrored_home"), a state's configuration is the left arm's (runtime left IK, checked by KDL's FK on the
  //! URDF's left chain), and each lattice state of the table is the label of the left-half state that is its mirror
  //! image, so the table compares state for state with the right patch. Not a table to plan with.
  std::string arm = "right";
  //! Name of the limit profile the report's timings use ("moveit": the PR2 MoveIt limits).
  std::string limit_profile = "moveit";
  // Heuristic (lattice.hpp). The shipped tables use the weighted lattice metric; "joint" is the paper's.
  std::string metric = "lattice";
  std::array<std::uint32_t, 7> weights{{1, 1, 1, 1, 1, 1, 1}};
  double r_max = 3.0;          //!< [h units]
  double tie_tolerance = 0.0;  //!< [h units]; "joint" needs > 0 (1e-9)
  // Goal region (lattice.hpp CapGoalParams), angles in degrees on the lattice's 10 deg grid.
  double shell = 0.02;                          //!< [m]
  double angle_margin = 0.0125;                 //!< [rad]
  int yaw_min_deg = -30, yaw_max_deg = 10;      //!< shield yaw window (normal azimuth) [deg]
  int pitch_min_deg = -60, pitch_max_deg = 60;  //!< shield pitch window [deg]
  std::vector<int> roll_indices{0};             //!< allowed roll indices (10 deg each); the disc is symmetric
  int free_min = 64, free_max = 66;             //!< free-angle index range of the paper lattice (inclusive)
  //! Direct goal states (docs/tables.md): the wider free-angle window [lo, hi] (containing free_min..free_max)
  //! whose states outside the table's window are kept when their straight segment from home verifies; written to
  //! gen/direct_<name>.cpp. -1: none (config key "direct_free_indices").
  int direct_free_min = -1, direct_free_max = -1;
  //! Optional patch of the surface (cell centres inside [lo, hi] per axis) [m]; empty = the whole region.
  std::vector<double> patch;  //!< x0, x1, y0, y1, z0, z1
  std::uint64_t seed = 1;     //!< order of the component seeds
  int threads = 2;            //!< validity/edge batches; output is identical for any count
  // Home paths: straight segment, else OMPL RRTConnect (count-bounded, seeded) with shortcutting.
  std::uint64_t planner_seed = 1;
  std::uint32_t planner_max_iterations = 20000;
  bool coverage = true;  //!< compute the task-space coverage map for the report
  //! Add extra goal states (free angles outside the window) for the (surface cell, direction) pairs whose window
  //! states are all invalid (table.hpp, docs/tables.md).
  bool extra_goal_states = true;

  static GeneratorConfig from_json(const nlohmann::json& j);
  nlohmann::json to_json() const;
};

//! Task-space coverage of one (surface cell, incoming direction), measured independently of the search.
enum class CoverageClass : std::uint8_t {
  kCovered = 0,  //!< the table covers one of the planner's candidate goal states for it
  //! a collision-free goal state exists (a lattice state: any roll and free angle, the IK rule), none covered
  kReachableOnly = 1,
  kUnreachable = 2,  //!< no IK solution for any roll and free angle
  kInCollision = 3,  //!< IK solutions exist, the rule's configuration is in collision for every one
};

struct CoverageCell {
  int iy = 0, iz = 0, ix = 0;  //!< position indices of the surface cell
  int yaw_deg = 0, pitch_deg = 0;
  CoverageClass cls = CoverageClass::kUnreachable;
  bool other_branch = false;  //!< not reachable by the IK rule, but a non-selected IK branch is collision free
};

//! The table in memory, ready to emit, plus everything the report needs.
struct GeneratedTable {
  GeneratorConfig config;
  pavise::LatticeSpec spec{};
  pavise::CapGoalParams goal{};
  std::uint64_t inputs_hash = 0;
  pavise::JointVector home_q = pavise::JointVector::Zero();
  double home_clearance = 0.0;  //!< [m]
  double home_x = 0.0;          //!< [m] home shield x actually used (see choose_home)
  //! The left arm's joints in the tables' world [rad] (tucked, or the mirror of home_q).
  std::array<double, 7> other_arm_q{};
  //! The home shield pose recorded in the table: x, y, z [m], roll, pitch, yaw [rad].
  std::array<double, 6> home_shield{};
  std::vector<std::uint32_t> cell_begin;
  std::vector<std::uint16_t> position_code, state_region;
  std::vector<pavise::TableRegion> regions;
  std::vector<double> waypoints;
  std::vector<std::uint64_t> extra_key;  //!< extra goal states, ascending extra_order_key
  std::vector<std::uint16_t> extra_region;
  std::uint32_t max_chain = 0, max_path_count = 0, max_cell_states = 0, max_extra_per_pose = 0;
  // direct goal states (config.direct_free_min >= 0): the shared position list and the bitsets (direct_goals.hpp)
  std::vector<std::uint16_t> direct_position;
  std::vector<std::uint8_t> direct_bits;
  std::uint32_t direct_states = 0;
  //! Offset bounds (DirectGoals::offset_bound) and the limits they were computed with.
  std::vector<std::uint8_t> direct_offset_bound;
  double direct_offset_quantum = 0.0;
  std::array<double, pavise::kArmJoints> direct_offset_velocity{}, direct_offset_acceleration{};
  // report
  nlohmann::json stats;
  std::vector<CoverageCell> coverage;
  double seconds = 0.0;  //!< wall time of this run [s]: `pavise generate` prints it, no committed file holds it
  //! A Table view of the vectors above (valid while this object lives), for verification and tests.
  pavise::Table view() const;
  //! A DirectGoals view of the direct goal vectors for `table` (this table's view, its data_crc32 set), with
  //! data_crc32 computed; valid while this object and `table` live.
  pavise::DirectGoals direct_view(const pavise::Table& table) const;
};

//! The table's inputs hash (Table::inputs_hash, the banner of gen/table_<name>.cpp): FNV-1a 64 over the config as
//! to_json() writes it, the URDF, the allowed-collision list, the robot parameters and the generator's version
//! string. A committed table whose hash differs from this was made from other inputs (tests/host/test_tables_fresh).
std::uint64_t table_inputs_hash(const GeneratorConfig& config);

//! Runs the whole generation. Throws std::runtime_error on an impossible configuration or a failed proof.
GeneratedTable generate_table(const GeneratorConfig& config, bool show_progress);

//! The C++ source of gen/table_<name>.cpp (deterministic; banner with inputs hash and how to regenerate).
std::string emit_table_source(const GeneratedTable& t, const std::string& config_path);
//! The C++ source of gen/direct_<name>.cpp (config.direct_free_min >= 0).
std::string emit_direct_source(const GeneratedTable& t, const std::string& config_path);
//! gen/table_<name>.report.md.
std::string emit_report(const GeneratedTable& t, const std::string& config_path);
//! gen/table_<name>.coverage.svg: the task-space coverage map.
std::string emit_coverage_svg(const GeneratedTable& t);

}  // namespace pavise_host
