// Task-space coverage, measured independently of the search. Every 2 cm cell of the right half of the cap that
// holds a point of the surface, and every incoming direction of the §IV protocol on a 10 deg grid: is there a
// collision-free goal state at all (a lattice state: exhaustive over roll and free angle, each mapped to its one
// configuration by the IK rule), and does the table cover one of the planner's candidates for it (goal_candidates()
// of the runtime, extra states included)? Not reachable by the rule: whether another IK branch would be collision
// free is counted too (it never can be covered).
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/planner.hpp>

#include <cmath>
#include <set>

#include "generate_stages.hpp"

namespace pavise_host {
namespace generate {

using pavise::JointVector;
using pavise::LatticeState;
using pavise::Status;

// "Right half" by the same rule as G_S (cell centre y < 0).
std::vector<std::array<int, 3>> surface_cells(const pavise::CapGoalParams& goal, const pavise::LatticeSpec& spec) {
  std::set<std::array<int, 3>> cells;
  const pavise::SphericalCap cap = goal.surface;
  for (int a = 0; a <= 800; ++a) {  // polar angle about the axis, 0 .. half_angle
    const double th = cap.half_angle * a / 800.0;
    const int n_az = std::max(1, static_cast<int>(2400 * std::sin(th)));
    for (int b = 0; b < n_az; ++b) {
      const double ph = 2.0 * kPi * b / n_az;
      const pavise::Vec3 p = cap.centre + cap.radius * pavise::Vec3(std::cos(th), std::sin(th) * std::cos(ph),
                                                                    std::sin(th) * std::sin(ph));
      std::array<int, 3> idx;
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        const pavise::LatticeAxis& axk = spec.axis[static_cast<std::size_t>(k)];
        idx[static_cast<std::size_t>(k)] = static_cast<int>(std::floor((p(k) - axk.origin) / axk.res));
        if (idx[static_cast<std::size_t>(k)] < axk.min_index ||
            idx[static_cast<std::size_t>(k)] >= axk.min_index + axk.count) {
          inside = false;
        }
      }
      if (!inside) continue;
      if (goal.right_half && !(pavise::axis_value(spec.axis[pavise::kAxisY], idx[1]) < 0.0)) continue;
      cells.insert(idx);
    }
  }
  return std::vector<std::array<int, 3>>(cells.begin(), cells.end());
}

std::vector<CoverageCell> coverage_pairs(const std::vector<std::array<int, 3>>& cells) {
  std::vector<CoverageCell> jobs;
  for (const auto& cell : cells) {
    for (int yaw = 0; yaw >= -20; yaw -= 10) {
      for (int pitch = -50; pitch <= 50; pitch += 10) {
        CoverageCell cc;
        cc.ix = cell[0];
        cc.iy = cell[1];
        cc.iz = cell[2];
        cc.yaw_deg = yaw;
        cc.pitch_deg = pitch;
        jobs.push_back(cc);
      }
    }
  }
  return jobs;
}

// goal_candidates() of it are exactly the planner's candidates for any throw landing in that cell from a direction
// that snaps to that lattice orientation.
pavise::LandingPrediction pair_landing(const pavise::LatticeSpec& spec, const CoverageCell& cc) {
  pavise::LandingPrediction l;
  l.status = Status::kOk;
  l.has_landing = true;
  l.on_cap = true;
  l.point = pavise::Vec3(pavise::axis_value(spec.axis[pavise::kAxisX], cc.ix),
                         pavise::axis_value(spec.axis[pavise::kAxisY], cc.iy),
                         pavise::axis_value(spec.axis[pavise::kAxisZ], cc.iz));
  const pavise::Mat3 r = pavise::rotation_zyx(0.0, cc.pitch_deg * kDeg, cc.yaw_deg * kDeg);
  l.velocity = -r.col(0);
  return l;
}

namespace {

bool covered_by_table(const pavise::Table& view, const pavise::LatticeSpec& spec, const CoverageCell& cc) {
  LatticeState cand[pavise::kMaxCandidates];
  const std::size_t n = pavise::goal_candidates(view, pair_landing(spec, cc), cand, pavise::kMaxCandidates);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t reg;
    if (pavise::table_lookup(view, cand[i], &reg) == Status::kOk) return true;
  }
  return false;
}

void classify(const pavise::Table& view, const pavise::LatticeSpec& spec, const CollisionWorld& world,
              CoverageCell& cc) {
  if (covered_by_table(view, spec, cc)) {
    cc.cls = CoverageClass::kCovered;
    return;
  }
  const pavise::LatticeAxis& fa_axis = spec.axis[pavise::kAxisFree];
  pavise::Pose pose;
  pose.position = pavise::Vec3(pavise::axis_value(spec.axis[pavise::kAxisX], cc.ix),
                               pavise::axis_value(spec.axis[pavise::kAxisY], cc.iy),
                               pavise::axis_value(spec.axis[pavise::kAxisZ], cc.iz));
  bool any_ik = false;
  for (int r = 0; r < 36; ++r) {
    pose.rotation = pavise::rotation_zyx(r * 10.0 * kDeg, cc.pitch_deg * kDeg, cc.yaw_deg * kDeg);
    for (int f = 0; f < fa_axis.count; ++f) {
      pavise::IkSolutions sol;
      if (pavise::solve_ik(pose, pavise::axis_value(fa_axis, f), &sol) != Status::kOk) continue;
      any_ik = true;
      if (world.is_valid(sol.solutions[sol.selected])) {
        cc.cls = CoverageClass::kReachableOnly;
        return;
      }
    }
  }
  cc.cls = any_ik ? CoverageClass::kInCollision : CoverageClass::kUnreachable;
  for (int r = 0; r < 36 && any_ik && !cc.other_branch; ++r) {
    pose.rotation = pavise::rotation_zyx(r * 10.0 * kDeg, cc.pitch_deg * kDeg, cc.yaw_deg * kDeg);
    for (int f = 0; f < fa_axis.count && !cc.other_branch; ++f) {
      pavise::IkSolutions sol;
      if (pavise::solve_ik(pose, pavise::axis_value(fa_axis, f), &sol) != Status::kOk) continue;
      for (const JointVector& q : sol.solutions) {
        if (world.is_valid(q)) {
          cc.other_branch = true;
          break;
        }
      }
    }
  }
}

nlohmann::json coverage_stats(const std::vector<CoverageCell>& coverage, std::size_t surface_cell_count) {
  std::size_t n_cls[4] = {0, 0, 0, 0}, n_other_branch = 0;
  std::set<std::array<int, 3>> cells_with_goal, cells_covered;
  for (const CoverageCell& cc : coverage) {
    n_cls[static_cast<int>(cc.cls)]++;
    n_other_branch += cc.other_branch ? 1 : 0;
    const std::array<int, 3> key{cc.ix, cc.iy, cc.iz};
    if (cc.cls == CoverageClass::kCovered || cc.cls == CoverageClass::kReachableOnly) cells_with_goal.insert(key);
    if (cc.cls == CoverageClass::kCovered) cells_covered.insert(key);
  }
  const double reach = static_cast<double>(n_cls[0] + n_cls[1]);
  return {
      {"surface_cells", surface_cell_count},
      {"collision_free_on_another_ik_branch_only", n_other_branch},
      {"directions", 33},
      {"cell_directions", coverage.size()},
      {"covered", n_cls[0]},
      {"reachable_not_covered", n_cls[1]},
      {"unreachable", n_cls[2]},
      {"in_collision", n_cls[3]},
      {"reachable_fraction", static_cast<double>(reach) / static_cast<double>(coverage.size())},
      {"covered_of_reachable", reach > 0 ? static_cast<double>(n_cls[0]) / reach : 0.0},
      {"cells_with_a_goal_state", cells_with_goal.size()},
      {"cells_covered_for_some_direction", cells_covered.size()},
  };
}

}  // namespace

void measure_coverage(const GeneratorConfig& c, const CollisionWorld& world, bool show_progress, GeneratedTable* out) {
  if (!c.coverage) return;
  const pavise::Table view = out->view();
  const std::vector<std::array<int, 3>> cells_list = surface_cells(out->goal, out->spec);
  std::vector<CoverageCell> jobs = coverage_pairs(cells_list);
  ProgressBar cov_bar("coverage " + c.name, jobs.size(), show_progress);
  SharedProgress cov_progress(cov_bar, 256);
  parallel_for(jobs.size(), c.threads, [&](std::size_t k) {
    classify(view, out->spec, world, jobs[k]);
    cov_progress.tick();
  });
  cov_bar.finish();
  out->coverage = std::move(jobs);
  out->stats["coverage"] = coverage_stats(out->coverage, cells_list.size());
}

}  // namespace generate
}  // namespace pavise_host
