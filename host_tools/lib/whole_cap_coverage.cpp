// The whole cap's exhaustive coverage check with both arms (whole_cap_coverage.hpp).
#include "whole_cap_coverage.hpp"

#include <pavise/ctmp/lattice.hpp>
#include <pavise/ctmp/table_index.hpp>
#include <pavise/ik.hpp>
#include <pavise/mirror.hpp>
#include <pavise/planner.hpp>

#include <cmath>
#include <set>
#include <stdexcept>

#include "collision_world.hpp"
#include "generate_stages.hpp"
#include "progress.hpp"

namespace pavise_host {

using generate::kDeg;
using pavise::LatticeState;
using pavise::Status;

namespace {

// The paper's lattice with its y cells over both halves: [-0.70, 0.70) m.
pavise::LatticeSpec whole_cap_spec() {
  pavise::LatticeSpec spec = pavise::paper_lattice_spec();
  pavise::LatticeAxis& y = spec.axis[pavise::kAxisY];
  y.count = -2 * y.min_index;
  return spec;
}

pavise::Vec3 cell_centre(const pavise::LatticeSpec& spec, const WholeCapPair& p) {
  return pavise::Vec3(pavise::axis_value(spec.axis[pavise::kAxisX], p.ix),
                      pavise::axis_value(spec.axis[pavise::kAxisY], p.iy),
                      pavise::axis_value(spec.axis[pavise::kAxisZ], p.iz));
}

// The landing the planner sees for the pair: the cell centre, the object against the direction's normal.
pavise::LandingPrediction landing_of(const pavise::LatticeSpec& spec, const WholeCapPair& p) {
  pavise::LandingPrediction l;
  l.status = Status::kOk;
  l.has_landing = true;
  l.on_cap = true;
  l.point = cell_centre(spec, p);
  l.velocity = -pavise::rotation_zyx(0.0, p.pitch_deg * kDeg, p.yaw_deg * kDeg).col(0);
  return l;
}

bool covered_by(const pavise::Table& table, const pavise::LandingPrediction& landing) {
  LatticeState cand[pavise::kMaxCandidates];
  const std::size_t n = pavise::goal_candidates(table, landing, cand, pavise::kMaxCandidates);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t reg = 0;
    if (pavise::table_lookup(table, cand[i], &reg) == Status::kOk) return true;
  }
  return false;
}

// Exhaustive over roll and free angle for the half's arm, in that arm's own world.
WholeCapClass reach(const pavise::LatticeSpec& spec, const CollisionWorld& world, const WholeCapPair& p) {
  const bool left = p.half == CapHalf::kLeft;
  const pavise::LatticeAxis& fa = spec.axis[pavise::kAxisFree];
  pavise::Pose pose;
  pose.position = cell_centre(spec, p);
  bool any_ik = false;
  for (int r = 0; r < 36; ++r) {
    pose.rotation = pavise::rotation_zyx(r * 10.0 * kDeg, p.pitch_deg * kDeg, p.yaw_deg * kDeg);
    for (int f = 0; f < fa.count; ++f) {
      pavise::JointVector q;
      const double free = pavise::axis_value(fa, f);
      const Status st =
          left ? pavise::ik_selected(pavise::Arm::kLeft, pose, -free, &q) : pavise::ik_selected(pose, free, &q);
      if (st != Status::kOk) continue;
      any_ik = true;
      if (world.is_valid(q)) return WholeCapClass::kReachableOnly;
    }
  }
  return any_ik ? WholeCapClass::kInCollision : WholeCapClass::kUnreachable;
}

}  // namespace

WholeCapResult measure_whole_cap(const pavise::Table& table, const WholeCapOptions& o) {
  if (!pavise::table_serves_both_arms(table))
    throw std::runtime_error("whole-cap coverage: the table does not serve both arms (other_arm \"mirrored_home\")");
  pavise::CapGoalRegion region;
  if (pavise::table_goal_region(table, &region) != Status::kOk) throw std::runtime_error("table goal region");
  if (!pavise::surface_is_symmetric(region.params.surface))
    throw std::runtime_error("whole-cap coverage: the cap is not its own mirror image");
  const pavise::LatticeSpec spec = whole_cap_spec();
  pavise::CapGoalParams goal = region.params;
  goal.right_half = false;
  if (!o.box.empty() && o.box.size() != 6) throw std::runtime_error("whole-cap coverage: box needs 6 values");

  // The two arms' real worlds.
  CollisionWorldOptions right_opt;
  right_opt.left_arm_at_joints = true;
  CollisionWorldOptions left_opt;
  left_opt.left_arm_moves = true;
  for (int j = 0; j < 7; ++j) {
    right_opt.left_arm_joints[static_cast<std::size_t>(j)] = table.other_arm_joints[j];
    left_opt.right_arm_joints[static_cast<std::size_t>(j)] = table.home_joints[j];
  }
  const CollisionWorld right_world(right_opt), left_world(left_opt);

  // Directions per half: the §IV grid or the table's own window, mirrored for the left half.
  std::vector<int> yaws, pitches;
  if (o.table_window_only) {
    for (std::int32_t k = 0; k < table.goal.yaw_length; ++k) {
      const int idx = (table.goal.yaw_first + k) % 36;
      yaws.push_back(idx > 18 ? 10 * idx - 360 : 10 * idx);
    }
    for (std::int32_t k = table.goal.pitch_min; k <= table.goal.pitch_max; ++k) pitches.push_back(10 * k - 90);
  } else {
    yaws = {0, -10, -20};
    for (int pitch = -50; pitch <= 50; pitch += 10) pitches.push_back(pitch);
  }

  // The cells that hold a surface point, made symmetric: the cap is its own mirror image, so a cell holds a surface
  // point iff its mirror image does, but the sampled search can miss a cell that the surface only grazes on one side.
  std::set<std::array<int, 3>> cells;
  for (const std::array<int, 3>& cell : generate::surface_cells(goal, spec)) {
    cells.insert(cell);
    cells.insert({cell[0], -1 - cell[1], cell[2]});
  }
  WholeCapResult out;
  for (const std::array<int, 3>& cell : cells) {
    WholeCapPair p;
    p.ix = cell[0];
    p.iy = cell[1];
    p.iz = cell[2];
    const pavise::Vec3 c = cell_centre(spec, p);
    if (!o.box.empty() && !(c.x() >= o.box[0] && c.x() <= o.box[1] && c.y() >= o.box[2] && c.y() <= o.box[3] &&
                            c.z() >= o.box[4] && c.z() <= o.box[5]))
      continue;
    // The half by G_S's own rule: cell centre y < 0 is the right half.
    p.half = c.y() < 0.0 ? CapHalf::kRight : CapHalf::kLeft;
    out.half[static_cast<std::size_t>(p.half)].cells++;
    for (int yaw : yaws) {
      for (int pitch : pitches) {
        p.yaw_deg = p.half == CapHalf::kRight ? yaw : -yaw;
        p.pitch_deg = pitch;
        out.pairs.push_back(p);
      }
    }
  }

  ProgressBar bar("whole-cap coverage", out.pairs.size(), o.show_progress);
  generate::SharedProgress progress(bar, 256);
  generate::parallel_for(out.pairs.size(), o.threads, [&](std::size_t k) {
    WholeCapPair& p = out.pairs[k];
    const pavise::LandingPrediction landing = landing_of(spec, p);
    pavise::LandingPrediction mirrored;
    p.covered_by_right = covered_by(table, landing);
    p.covered_by_left = pavise::mirror_landing(landing, &mirrored) == Status::kOk && covered_by(table, mirrored);
    p.cls = p.covered_by_right || p.covered_by_left
                ? WholeCapClass::kCovered
                : reach(spec, p.half == CapHalf::kLeft ? left_world : right_world, p);
    progress.tick();
  });
  bar.finish();

  for (const WholeCapPair& p : out.pairs) {
    WholeCapCounts& h = out.half[static_cast<std::size_t>(p.half)];
    h.pairs++;
    h.covered += p.cls == WholeCapClass::kCovered;
    h.reachable_not_covered += p.cls == WholeCapClass::kReachableOnly;
    h.unreachable += p.cls == WholeCapClass::kUnreachable;
    h.in_collision += p.cls == WholeCapClass::kInCollision;
    h.covered_by_right += p.covered_by_right;
    h.covered_by_left += p.covered_by_left;
  }
  return out;
}

}  // namespace pavise_host
