#pragma once
// The exhaustive coverage check of the WHOLE cap with both arms (docs/tables.md, "Task-space coverage" and "The
// whole cap"): the right half's check (generate_coverage.cpp) extended to the left half, the left half served
// through the mirror. Every 2 cm cell of the cap that holds a surface point x the §IV directions on the 10 deg grid
// of its half (right half: yaw 0, -10, -20; left half: their mirror images 0, 10, 20; pitch -50 .. 50):
//   covered    the two-arm planner's candidates for it (the right arm's goal_candidates of the landing, and the
//              left arm's: those of the landing's mirror image, on the same table) hold a covered state;
//   reachable  the arm of its half has a collision-free lattice state there, exhaustive over the 36 rolls and the
//              102 free angles, each mapped to its one configuration by the IK rule: the right arm in the table's
//              world (the left arm resting at the home's mirror), the left arm in its OWN FCL world (the left arm's
//              primitives moving, the right arm resting at the table's home), with the left arm's IK at the left
//              free angles (the right lattice's negated). Nothing of the left half's reachability goes through the
//              mirror map.
// Host only.
#include <pavise/table.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pavise_host {

enum class CapHalf : std::uint8_t { kRight = 0, kLeft = 1 };

enum class WholeCapClass : std::uint8_t {
  kCovered = 0,        //!< a covered candidate of either arm
  kReachableOnly = 1,  //!< the half's arm reaches it collision free, no candidate is covered (a coverage hole)
  kUnreachable = 2,    //!< no IK solution of the half's arm for any roll and free angle
  kInCollision = 3,    //!< IK solutions exist, each in collision
};

struct WholeCapPair {
  int ix = 0, iy = 0, iz = 0;  //!< cell indices (0.02 m cells, origin 0)
  int yaw_deg = 0, pitch_deg = 0;
  CapHalf half = CapHalf::kRight;
  WholeCapClass cls = WholeCapClass::kUnreachable;
  bool covered_by_right = false, covered_by_left = false;
};

struct WholeCapCounts {
  std::size_t pairs = 0, covered = 0, reachable_not_covered = 0, unreachable = 0, in_collision = 0;
  std::size_t covered_by_right = 0, covered_by_left = 0;  //!< pairs with a covered candidate of that arm
  std::size_t cells = 0;
};

struct WholeCapOptions {
  int threads = 2;
  bool show_progress = false;
  //! Only cells whose centre lies in this box (x0, x1, y0, y1, z0, z1) [m], and, unless empty, only the
  //! directions of each half's mirror image of the table's yaw window and its pitch window; empty = the whole cap.
  std::vector<double> box;
  bool table_window_only = false;
};

struct WholeCapResult {
  std::vector<WholeCapPair> pairs;       //!< cells in index order, then directions
  std::array<WholeCapCounts, 2> half{};  //!< indexed by CapHalf
};

//! Runs the check for a table that serves both arms (other_arm "mirrored_home"; std::runtime_error otherwise).
WholeCapResult measure_whole_cap(const pavise::Table& table, const WholeCapOptions& options);

}  // namespace pavise_host
