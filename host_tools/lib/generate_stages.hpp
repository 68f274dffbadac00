#pragma once
// Private to the table generator: the stages generate_table() runs in order, one file each, and what they share.
//   generate_robot_oracle.cpp   the robot oracle (runtime IK + FCL) and the home configuration
//   generate_left_arm.cpp       the direct left-arm patch: a label's left state, its configuration (left IK, KDL FK)
//   generate_goal_set.cpp       lattice, cap window, heuristic, window validity, G_S and its membership margins
//   generate_extra_goals.cpp    extra goal states E for the (cell, direction) pairs the window cannot serve
//   generate_preprocess.cpp     CTMP preprocessing over G_S (ctmp_preprocess.hpp)
//   generate_direct_segments.cpp  which covered states a straight segment from home reaches
//   generate_index.cpp          regions, stored paths, the per-cell directory and the extra-state index
//   generate_reverify.cpp       every covered state re-verified through the runtime's lookup and greedy walk
//   generate_coverage.cpp       the task-space coverage map, measured independently of the search
//   generate_report.cpp         statistics and gen/table_<name>.report.md
//   generate_emit.cpp           gen/table_<name>.cpp and the coverage SVG
// generator.cpp holds the configuration, the inputs hash and generate_table() itself.
#include <pavise/ctmp/lattice.hpp>
#include <pavise/ctmp/table_index.hpp>
#include <pavise/table.hpp>
#include <pavise/types.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "collision_world.hpp"
#include "ctmp_preprocess.hpp"
#include "generator.hpp"
#include "home_planner_hook.hpp"
#include "progress.hpp"

namespace pavise_host {
namespace generate {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;
inline constexpr const char* kGeneratorVersion = "pavise-generate 1";

// ---- shared machinery (generate_robot_oracle.cpp) ---------------------------------------------------------------

//! The configuration of a lattice state by the runtime IK rule: the runtime's own codec (ctmp/table_index.hpp).
using pavise::state_joints;

//! f(k) for k in [0, n) on `threads` threads, interleaved: each index is computed by exactly one thread, into its
//! own slot, so results do not depend on the thread count. Small jobs stay on the calling thread. An exception
//! thrown by f (a failed proof) stops its thread and is rethrown here after the join, the one of the lowest
//! failing index, so a failure ends the run with its message (not std::terminate) whatever the thread count.
template <typename F>
void parallel_for(std::size_t n, int threads, F f) {
  threads = std::max(1, threads);
  if (threads == 1 || n < 256) {
    for (std::size_t k = 0; k < n; ++k) f(k);
    return;
  }
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> failure(static_cast<std::size_t>(threads));
  std::vector<std::size_t> failed_at(static_cast<std::size_t>(threads), n);
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t]() {
      const auto slot = static_cast<std::size_t>(t);
      for (std::size_t k = slot; k < n; k += static_cast<std::size_t>(threads)) {
        try {
          f(k);
        } catch (...) {
          failure[slot] = std::current_exception();
          failed_at[slot] = k;
          return;
        }
      }
    });
  }
  for (auto& th : pool) th.join();
  std::size_t first = 0;
  for (std::size_t t = 1; t < failed_at.size(); ++t) {
    if (failed_at[t] < failed_at[first]) first = t;
  }
  if (failure[first]) std::rethrow_exception(failure[first]);
}

//! Counts finished jobs across threads and redraws a progress bar every `every` of them.
class SharedProgress {
 public:
  SharedProgress(ProgressBar& bar, std::size_t every) : bar_(bar), every_(every) {}
  void tick() {
    const std::size_t n = done_.fetch_add(1) + 1;
    if (n % every_ == 0) {
      std::lock_guard<std::mutex> lock(mutex_);
      bar_.update(n);
    }
  }

 private:
  ProgressBar& bar_;
  std::size_t every_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
};

// ---- the arm (generate_left_arm.cpp) ----------------------------------------------------------------------------

//! True for the direct left-arm patch (config arm "left").
bool left_arm(const GeneratorConfig& c);

//! The left-half state a label of the left patch stands for: the shield pose and free angle of the left lattice,
//! whose values are the right lattice's with y, roll, yaw and the free angle negated (the lattice's own
//! rotation_zyx of those angles, not a reflected matrix). kInvalidInput outside the spec.
pavise::Status left_state_pose(const pavise::LatticeSpec& spec, const pavise::LatticeState& s, pavise::Pose* shield,
                               double* free_angle);

//! The configuration of a lattice state for the table's arm: the runtime IK rule (right), or the left arm's
//! configuration of the label's left state: the runtime's left IK (pavise::ik_selected(Arm::kLeft), which
//! test_mirror_kdl checks against KDL on the left chain), proven by KDL's FK on the URDF's left chain to reach the
//! state's pose within kLeftFkTolerance (std::runtime_error otherwise: a failed proof).
pavise::Status arm_state_joints(const pavise::LatticeSpec& spec, bool left, const pavise::LatticeState& s,
                                pavise::JointVector* q);
inline constexpr double kLeftFkTolerance = 1e-9;  //!< [m] and rotation entries

//! The shield pose of the left arm at q by KDL's FK on the left chain, as x, y, z [m], roll, pitch, yaw [rad].
std::array<double, 6> left_shield_pose_xyzrpy(const pavise::JointVector& q);

//! The proof that the left patch's goal region is the left half: the left state of every G_S label, on a lattice
//! whose y cells are the left half's, is in the cap goal region (tested with right_half off) at y > 0, at least
//! 1e-9 m from both thresholds. Throws otherwise; returns the states checked.
std::size_t prove_left_half(const pavise::LatticeSpec& spec, const pavise::CapGoalParams& goal,
                            const std::vector<pavise::LatticeState>& goal_states);

//! The robot oracle. valid() and edge_ok() are pure functions of the states (IK is deterministic, the collision
//! world immutable), so batches can be split over threads without changing any answer.
class RobotOracle final : public CtmpOracle {
 public:
  //! `left`: the left patch (arm_state_joints); world must then be one with left_arm_moves.
  RobotOracle(const pavise::LatticeSpec& spec, const CollisionWorld& world, const pavise::JointVector& home,
              int threads, const HomePlannerHook& planner, bool left = false);

  bool valid(const pavise::LatticeState& s) override;
  bool edge_ok(const pavise::LatticeState& s, const pavise::LatticeState& t) override;
  bool plan_home(const pavise::LatticeState& attractor, std::vector<pavise::JointVector>* path) override;
  void valid_batch(const std::vector<pavise::LatticeState>& states, std::vector<std::uint8_t>* out) override;
  void edge_batch(const std::vector<std::pair<pavise::LatticeState, pavise::LatticeState>>& edges,
                  std::vector<std::uint8_t>* out) override;

  //! valid() of these states (keys ascending), computed before the preprocessing: valid_batch answers from it
  //! (valid() itself always asks FCL afresh, as the re-verification wants).
  void set_validity_cache(const std::vector<std::uint64_t>* keys, const std::vector<std::uint8_t>* valid);

  int threads() const { return threads_; }

  std::size_t home_calls_ = 0, straight_ = 0, planned_ = 0;

 private:
  const pavise::LatticeSpec& spec_;
  const CollisionWorld& world_;
  pavise::JointVector home_;
  bool left_ = false;
  int threads_;
  HomePlannerHook planner_;
  const std::vector<std::uint64_t>* cache_keys_ = nullptr;
  const std::vector<std::uint8_t>* cache_valid_ = nullptr;
};

//! The home configuration of the config's home shield pose (generate_robot_oracle.cpp says how it is chosen);
//! `clearance` [m] and `used_x` [m] (the shield x actually used) are reported.
//! The shield (disc) pose of the configured home: home_shield itself ("disc"), or the disc ahead of the wrist pose
//! home_shield describes ("wrist"), in base_footprint.
pavise::Pose home_shield_pose(const GeneratorConfig& c);
pavise::JointVector choose_home(const GeneratorConfig& c, const pavise::LatticeSpec& spec, const CollisionWorld& world,
                                double* clearance, double* used_x);

//! The config's explicit home_joints, checked: finite, within the soft limits, collision free in `world` with at
//! least the home clearance (std::runtime_error otherwise; nothing is clamped). `clearance` [m] is reported.
pavise::JointVector explicit_home(const GeneratorConfig& c, const CollisionWorld& world, double* clearance);

//! A pose as x, y, z [m], roll, pitch, yaw [rad] (rotation = Rz(yaw) Ry(pitch) Rx(roll), the lattice's convention).
std::array<double, 6> pose_xyzrpy(const pavise::Pose& p);
//! The shield pose of q as pose_xyzrpy.
std::array<double, 6> shield_pose_xyzrpy(const pavise::JointVector& q);

//! The mirror image of a right-arm configuration through the x-z plane as left-arm joint values: the pan, the
//! upper-arm roll, the forearm roll and the wrist roll change sign (rotations about z and x axes flip; about y not).
std::array<double, 7> mirror_arm_joints(const pavise::JointVector& q);

//! The tables' collision world for a config and its home: the left arm tucked, or at the mirror of the home with
//! its shield (config `other_arm`); in the latter case the home must keep its clearance against the left arm.
//! For the left patch: the left arm moving, the right arm at the home's mirror image with its shield.
CollisionWorldOptions world_options(const GeneratorConfig& c, const pavise::JointVector& home);
//! The world the home is chosen in: the left arm tucked (right tables), or for the left patch the left arm moving
//! and the right arm at the mirror image of the left arm's tucked pose without its shield (so both choices see
//! mirror-image worlds).
CollisionWorldOptions home_choice_world_options(const GeneratorConfig& c);

// ---- goal set (generate_goal_set.cpp) ---------------------------------------------------------------------------

//! The lattice, narrowed to the config's patch, and the cap window's parameters (out->spec, out->goal); the
//! window as a region. Throws on a malformed configuration.
pavise::CapGoalRegion make_goal_window(const GeneratorConfig& c, GeneratedTable* out);

//! The configured heuristic over `spec` (which must outlive it: the joint metric keeps a pointer).
pavise::Heuristic make_heuristic(const GeneratorConfig& c, const pavise::LatticeSpec& spec);

//! The window's states in key order and their validity, computed once (the extra-state search and the
//! preprocessing's prefetch both use it).
struct WindowStates {
  std::vector<pavise::LatticeState> states;
  std::vector<std::uint64_t> keys;  //!< states[k].key(), ascending
  std::vector<std::uint8_t> valid;  //!< oracle.valid(states[k])
  //! A window state whose validity is 1.
  bool valid_member(const pavise::LatticeState& s) const;
};
WindowStates window_validity(const pavise::CapGoalRegion& region, RobotOracle& oracle, const std::string& name,
                             bool show_progress);

//! G_S = window + E, in key order.
std::vector<pavise::LatticeState> goal_set(const WindowStates& window, const std::vector<std::uint64_t>& extra_keys);

//! The proof that no membership decision hinges on the last bits of sqrt/cos on any platform: every state of G_S
//! and every lattice neighbour of one is at least 1e-9 m from both thresholds. Returns the checks made.
std::size_t prove_membership_margins(const pavise::LatticeSpec& spec, const pavise::CapGoalRegion& region,
                                     const std::vector<pavise::LatticeState>& goal_states);

// ---- extra goal states (generate_extra_goals.cpp) ---------------------------------------------------------------

struct ExtraGoals {
  std::vector<std::uint64_t> keys;  //!< canonical keys, ascending
  std::size_t pairs_needing = 0, pairs_shared = 0, pairs_unrescued = 0;
  std::map<int, std::size_t> distance_hist;  //!< free-angle distance from the window -> extra states
};
//! E (empty unless config.extra_goal_states). `out` gives the lattice and the window (its arrays are still empty).
ExtraGoals choose_extra_goals(const GeneratorConfig& c, const GeneratedTable& out, const pavise::CapGoalRegion& region,
                              const WindowStates& window, RobotOracle& oracle);

//! E in the runtime's order (extra_order_key, ascending), for the shared G_S predicate.
std::vector<std::uint64_t> extra_order_keys(const std::vector<std::uint64_t>& extra_keys);

// ---- preprocessing (generate_preprocess.cpp) --------------------------------------------------------------------

//! CTMP over G_S with component seeds: the window in a seeded random order, then E in key order.
CtmpResult preprocess(const GeneratorConfig& c, const pavise::LatticeSpec& spec, const pavise::Heuristic& h,
                      const pavise::TableGoal& goal, RobotOracle& oracle, const WindowStates& window,
                      const std::vector<std::uint64_t>& extra_keys,
                      const std::vector<pavise::LatticeState>& goal_states, bool show_progress);

// ---- direct segments (generate_direct_segments.cpp) ------------------------------------------------------------

struct DirectSegments {
  std::map<std::uint64_t, bool> is_direct;  //!< covered key -> a verified straight segment from home reaches it
  std::size_t count = 0;                    //!< states with one
};
DirectSegments direct_segments(const GeneratorConfig& c, const GeneratedTable& out, const CollisionWorld& world,
                               const CtmpResult& result, bool show_progress);

// ---- index (generate_index.cpp) ---------------------------------------------------------------------------------

//! Fills the table's arrays (regions, waypoints, directory, extra states) and its bounds from the preprocessing.
void build_index(const CtmpResult& result, const DirectSegments& direct, const std::vector<std::uint64_t>& extra_keys,
                 const std::vector<std::uint64_t>& extra_order, GeneratedTable* out);

// ---- re-verification (generate_reverify.cpp) -------------------------------------------------------------------

//! Every covered state through the runtime's own lookup and greedy walk, each state and edge of the walk asked
//! afresh of the oracle. Throws on any failure; returns the states verified.
std::size_t reverify(const GeneratorConfig& c, const GeneratedTable& out, const CtmpResult& result,
                     const DirectSegments& direct, RobotOracle& oracle, bool show_progress);

// ---- coverage (generate_coverage.cpp) ---------------------------------------------------------------------------

//! Every 2 cm cell of the right half of the cap that holds a point of the surface, in index order.
std::vector<std::array<int, 3>> surface_cells(const pavise::CapGoalParams& goal, const pavise::LatticeSpec& spec);
//! (cell, direction) pairs: the §IV directions on a 10 deg grid (yaw 0, -10, -20; pitch -50 .. 50), cells in order.
std::vector<CoverageCell> coverage_pairs(const std::vector<std::array<int, 3>>& cells);
//! The landing the planner would see for a pair (the cell centre, the object against the direction's normal).
pavise::LandingPrediction pair_landing(const pavise::LatticeSpec& spec, const CoverageCell& cc);
//! out->coverage and out->stats["coverage"].
void measure_coverage(const GeneratorConfig& c, const CollisionWorld& world, bool show_progress, GeneratedTable* out);

// ---- direct goal states (generate_direct_goals.cpp) ---------------------------------------------------------------

//! What the report says of the direct goal states.
struct DirectGoalFacts {
  std::size_t goal_states = 0;   //!< G_S states of the wider window outside the table's
  std::size_t valid = 0;         //!< of those, IK + collision free
  std::size_t verified = 0;      //!< of those, a verified straight segment from home (the direct goal states)
  std::size_t reverified = 0;    //!< states checked through the runtime's direct_goal_covered
  std::size_t offset_pairs = 0;  //!< (group, position) pairs with an offset bound (some direct plan)
};
//! The wider window's states outside the table's window: validity and the straight segment home -> state in the
//! table's world, each in parallel into its own slot; then out's direct goal vectors, and every enumerated state
//! re-checked through the runtime lookup (throws on any disagreement).
DirectGoalFacts direct_goal_states(const GeneratorConfig& c, const CollisionWorld& world, RobotOracle& oracle,
                                   bool show_progress, GeneratedTable* out);

// ---- report (generate_report.cpp) -------------------------------------------------------------------------------

//! What the statistics need besides the table itself.
struct RunFacts {
  const CtmpResult* result = nullptr;
  const ExtraGoals* extra = nullptr;
  const DirectSegments* direct = nullptr;
  const RobotOracle* oracle = nullptr;
  DirectGoalFacts direct_goals;
  std::size_t margin_checks = 0;
  std::size_t left_half_checks = 0;  //!< the left patch: goal states proven in the left half (prove_left_half)
  std::size_t reverified = 0;
};
//! out->stats (the coverage entry excepted).
void record_statistics(const RunFacts& f, GeneratedTable* out);

// ---- emission (generate_emit.cpp) -------------------------------------------------------------------------------

//! The shortest decimal that reads back as the same double, always a double literal.
std::string num(double v);
//! "0x%016llxull".
std::string hex64(std::uint64_t v);

}  // namespace generate
}  // namespace pavise_host
