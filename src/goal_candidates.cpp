// Goal candidates of a landing (docs/planner.md): the shield centred on the landing point, its normal against the
// incoming velocity snapped to the lattice and its +-1 neighbours in yaw and pitch (closest normal first), each with
// the table's rolls x free angles (with direct goal states: their wider free-angle window, the table's own angles
// first), then that orientation's extra goal states. And the poses of shield-centre offsets around it.
#include <pavise/planner.hpp>
#include <pavise/portable_math.hpp>

#include "detail/fixed_order.hpp"

#include <cmath>

namespace pavise {
namespace {

std::int32_t wrap_index(std::int32_t i, std::int32_t count) noexcept {
  const std::int32_t m = i % count;
  return m < 0 ? m + count : m;
}

struct Orientation {
  std::int32_t yaw, pitch;
  double cos_angle;  // between the orientation's normal and the ideal one
};

// The snapped orientation and its lattice neighbours, ordered by angle to n (insertion sort; ties keep offset order).
std::size_t orientations(const LatticeSpec& spec, const LatticeState& base, const Vec3& n,
                         Orientation (&o)[kOrientationCandidates]) noexcept {
  std::size_t no = 0;
  const std::int32_t yaw_count = spec.axis[kAxisYaw].count;
  for (std::int32_t dy = -1; dy <= 1; ++dy) {    // bounded: 3
    for (std::int32_t dp = -1; dp <= 1; ++dp) {  // bounded: 3
      const std::int32_t yi = wrap_index(base.i[kAxisYaw] + dy, yaw_count);
      const std::int32_t pi = base.i[kAxisPitch] + dp;
      if (pi < 0 || pi >= spec.axis[kAxisPitch].count) continue;
      const Mat3 r = rotation_zyx(0.0, axis_value(spec.axis[kAxisPitch], pi), axis_value(spec.axis[kAxisYaw], yi));
      o[no++] = Orientation{yi, pi, detail::dot3(r.col(0), n)};
    }
  }
  for (std::size_t a = 1; a < no; ++a) {  // bounded: kOrientationCandidates
    for (std::size_t b = a; b > 0 && o[b].cos_angle > o[b - 1].cos_angle; --b) {
      const Orientation tmp = o[b];
      o[b] = o[b - 1];
      o[b - 1] = tmp;
    }
  }
  return no;
}

// The table's roll indices, ascending, read from its mask once per call (not one mask test per possible roll).
struct Rolls {
  std::int16_t index[kRollMaskBits];
  std::size_t count = 0;
};
void table_rolls(const Table& t, Rolls* out) noexcept {
  out->count = 0;
  for (std::int32_t roll = 0; roll < kRollMaskBits; ++roll) {  // bounded: kRollMaskBits
    if (((t.goal.roll_mask >> roll) & 1u) != 0) out->index[out->count++] = static_cast<std::int16_t>(roll);
  }
}

// The landing's ideal shield pose snapped to the lattice (at free-angle index `free_index`) and the ideal normal n
// (against the incoming velocity): false for a landing without a point or speed, or a pose outside the lattice.
bool snapped_ideal(const Table& t, const LandingPrediction& landing, std::int32_t free_index, Vec3* n,
                   LatticeState* base) noexcept {
  if (!landing.has_landing) return false;
  const double speed = detail::norm3(landing.velocity);
  if (!(speed > 0.0) || !std::isfinite(speed)) return false;
  // The best shield pose: centre at the landing point, normal against the incoming velocity (roll free).
  *n = -landing.velocity / speed;
  const double yaw = pm::atan2(n->y(), n->x());
  // |n.z| <= 1 up to rounding of the normalisation; fmin/fmax only absorb that rounding.
  const double pitch = -pm::asin(std::fmax(-1.0, std::fmin(1.0, n->z())));
  return snap_euler(t.spec, landing.point, 0.0, pitch, yaw, axis_value(t.spec.axis[kAxisFree], free_index), base) ==
         Status::kOk;
}

}  // namespace

std::size_t goal_candidates(const Table& t, const LandingPrediction& landing, LatticeState* out, std::size_t capacity,
                            const DirectGoals* dg) noexcept {
  Vec3 n;
  LatticeState base;
  if (out == nullptr || !snapped_ideal(t, landing, t.goal.free_min, &n, &base)) return 0;

  Orientation o[kOrientationCandidates];
  const std::size_t no = orientations(t.spec, base, n, o);
  Rolls rolls;
  table_rolls(t, &rolls);
  std::size_t count = 0;
  for (std::size_t k = 0; k < no; ++k) {  // bounded: kOrientationCandidates (and capacity below)
    LatticeState pose_state = base;
    pose_state.i[kAxisYaw] = static_cast<std::int16_t>(o[k].yaw);
    pose_state.i[kAxisPitch] = static_cast<std::int16_t>(o[k].pitch);
    for (std::size_t ri = 0; ri < rolls.count; ++ri) {  // bounded: kRollMaskBits
      const std::int32_t roll = rolls.index[ri];
      for (std::int32_t fa = t.goal.free_min; fa <= t.goal.free_max; ++fa) {  // bounded: the free axis count
        LatticeState s = pose_state;
        s.i[kAxisRoll] = static_cast<std::int16_t>(roll);
        s.i[kAxisFree] = static_cast<std::int16_t>(fa);
        if (table_cell(t, s) < 0) continue;  // outside the table's window: never covered
        if (count >= capacity) return count;
        out[count++] = s;
      }
      if (dg == nullptr) continue;
      // The direct goal states' wider window, nearest the table's window first (below before above at equal
      // distance), so that a capacity cut would drop the farthest free angles.
      const std::int32_t reach = (t.goal.free_min - dg->free_min) > (dg->free_max - t.goal.free_max)
                                     ? t.goal.free_min - dg->free_min
                                     : dg->free_max - t.goal.free_max;
      for (std::int32_t d = 1; d <= reach; ++d) {  // bounded: the free axis count
        for (const std::int32_t fa : {t.goal.free_min - d, t.goal.free_max + d}) {
          if (fa < dg->free_min || fa > dg->free_max) continue;
          LatticeState s = pose_state;
          s.i[kAxisRoll] = static_cast<std::int16_t>(roll);
          s.i[kAxisFree] = static_cast<std::int16_t>(fa);
          if (count >= capacity) return count;
          out[count++] = s;
        }
      }
    }
    // Then this orientation's extra goal states (free angles outside the window), in key order; those inside the
    // direct goal states' window are candidates already.
    std::uint32_t first = 0;
    const std::uint32_t n_extra = table_extra_states(t, pose_state, &first);
    for (std::uint32_t e = 0; e < n_extra; ++e) {  // bounded: kMaxExtraPerPose
      const LatticeState extra = extra_key_state(t.extra_key[first + e]);
      if (dg != nullptr && extra.i[kAxisFree] >= dg->free_min && extra.i[kAxisFree] <= dg->free_max &&
          roll_mask_has(t.goal.roll_mask, extra.i[kAxisRoll])) {
        continue;
      }
      if (count >= capacity) return count;
      LatticeState s = pose_state;
      s.i[kAxisRoll] = extra.i[kAxisRoll];
      s.i[kAxisFree] = extra.i[kAxisFree];
      out[count++] = s;
    }
  }
  return count;
}

std::size_t offset_goal_poses(const Table& t, const DirectGoals& dg, const LandingPrediction& landing, double radius,
                              double max_bound, OffsetPose* out, std::size_t capacity) noexcept {
  if (!(radius > 0.0) || !std::isfinite(radius) || dg.offset_bound_count == 0) return 0;
  // The orientations of goal_candidates: the same snap of the ideal normal and its neighbours, in that order.
  Vec3 n;
  LatticeState base;
  if (!snapped_ideal(t, landing, dg.free_min, &n, &base)) return 0;
  const Vec3 along = -n;  // the unit direction of the path
  Rolls rolls;
  table_rolls(t, &rolls);
  if (rolls.count == 0) return 0;
  // Per orientation, once: its normal, normal . velocity (the crossing's denominator, < 0 facing the object) and
  // its group at the first roll (the rolls' groups follow it: the roll is the innermost index of a group).
  Orientation o[kOrientationCandidates];
  const std::size_t no = orientations(t.spec, base, n, o);
  double nv[kOrientationCandidates];
  Vec3 normal[kOrientationCandidates];
  std::int32_t group[kOrientationCandidates];
  for (std::size_t k = 0; k < no; ++k) {  // bounded: kOrientationCandidates
    normal[k] =
        rotation_zyx(0.0, axis_value(t.spec.axis[kAxisPitch], o[k].pitch), axis_value(t.spec.axis[kAxisYaw], o[k].yaw))
            .col(0);  // roll turns the disc about this normal: the same for every roll
    nv[k] = detail::dot3(normal[k], landing.velocity);
    LatticeState s = base;
    s.i[kAxisYaw] = static_cast<std::int16_t>(o[k].yaw);
    s.i[kAxisPitch] = static_cast<std::int16_t>(o[k].pitch);
    s.i[kAxisRoll] = rolls.index[0];
    group[k] = direct_goal_group(t, s);
  }
  const Vec3 res(t.spec.axis[kAxisX].res, t.spec.axis[kAxisY].res, t.spec.axis[kAxisZ].res);
  const Vec3 centre0(axis_value(t.spec.axis[kAxisX], base.i[kAxisX]), axis_value(t.spec.axis[kAxisY], base.i[kAxisY]),
                     axis_value(t.spec.axis[kAxisZ], base.i[kAxisZ]));
  const Vec3 sphere(t.goal.centre[0], t.goal.centre[1], t.goal.centre[2]);
  std::size_t count = 0, kept = 0;
  for (std::int32_t dx = -kOffsetReach; dx <= kOffsetReach; ++dx) {      // bounded: 2 kOffsetReach + 1
    for (std::int32_t dy = -kOffsetReach; dy <= kOffsetReach; ++dy) {    // bounded: 2 kOffsetReach + 1
      for (std::int32_t dz = -kOffsetReach; dz <= kOffsetReach; ++dz) {  // bounded: 2 kOffsetReach + 1
        if (dx == 0 && dy == 0 && dz == 0) continue;                     // the centred candidates' cell
        // The crossing lies on the line, so a centre farther than radius from the line has none near enough. A
        // first test on the centre stepped from the landing cell's (1 mm of slack for its rounding), then the
        // exact centre of a cell that passes.
        const Vec3 near = centre0 + Vec3(dx * res.x(), dy * res.y(), dz * res.z()) - landing.point;
        const Vec3 perp = near - along * detail::dot3(near, along);
        if (detail::dot3(perp, perp) > (radius + 1e-3) * (radius + 1e-3)) continue;
        // Listed positions are G_S positions, within the shell of the sphere: most cells near the line are not.
        const Vec3 from_sphere = near + landing.point - sphere;
        const double d = detail::norm3(from_sphere) - t.goal.radius;
        if (!(std::fabs(d) < t.goal.shell + 1e-3)) continue;
        LatticeState cell = base;
        cell.i[kAxisX] = static_cast<std::int16_t>(base.i[kAxisX] + dx);
        cell.i[kAxisY] = static_cast<std::int16_t>(base.i[kAxisY] + dy);
        cell.i[kAxisZ] = static_cast<std::int16_t>(base.i[kAxisZ] + dz);
        if (!state_in_spec(t.spec, cell)) continue;
        const Vec3 rel =
            Vec3(axis_value(t.spec.axis[kAxisX], cell.i[kAxisX]), axis_value(t.spec.axis[kAxisY], cell.i[kAxisY]),
                 axis_value(t.spec.axis[kAxisZ], cell.i[kAxisZ])) -
            landing.point;
        const std::int32_t at = direct_position_index(dg, position_code(t.spec, cell));
        if (at < 0) continue;
        for (std::size_t k = 0; k < no; ++k) {           // bounded: kOrientationCandidates
          if (!(nv[k] < 0.0) || group[k] < 0) continue;  // the disc must face the object
          const double tau = detail::dot3(normal[k], rel) / nv[k];
          const Vec3 miss = rel - landing.velocity * tau;  // crossing point - centre
          const double off2 = detail::dot3(miss, miss);
          if (!(off2 <= radius * radius)) continue;
          const double off = std::sqrt(off2);
          for (std::size_t r = 0; r < rolls.count; ++r) {  // bounded: kRollMaskBits
            double bound = 0.0;
            if (!direct_offset_bound(dg, group[k] + static_cast<std::int32_t>(r), at, &bound) || !(bound < max_bound)) {
              continue;
            }
            ++count;
            // Keep the `capacity` least bounds, ascending (ties: the earlier pose first).
            if (out == nullptr || capacity == 0 || (kept == capacity && !(bound < out[kept - 1].bound))) continue;
            LatticeState s = cell;
            s.i[kAxisYaw] = static_cast<std::int16_t>(o[k].yaw);
            s.i[kAxisPitch] = static_cast<std::int16_t>(o[k].pitch);
            s.i[kAxisRoll] = rolls.index[r];
            std::size_t slot = kept < capacity ? kept++ : capacity - 1;
            for (; slot > 0 && out[slot - 1].bound > bound; --slot) out[slot] = out[slot - 1];  // bounded: capacity
            out[slot] = OffsetPose{s, bound, landing.time + tau, off, group[k] + static_cast<std::int32_t>(r), at};
          }
        }
      }
    }
  }
  return count;
}

double offset_bound_scale(const DirectGoals& dg, const JointLimits& l) noexcept {
  if (dg.offset_bound_count == 0) return 0.0;
  double c = 1.0;
  for (int j = 0; j < kOffsetBoundJoints; ++j) {  // bounded: kOffsetBoundJoints
    c = std::fmax(c, l.max_velocity(j) / dg.offset_max_velocity[j]);
    c = std::fmax(c, std::sqrt(l.max_acceleration(j) / dg.offset_max_acceleration[j]));
  }
  return std::isfinite(c) ? 1.0 / c : 0.0;
}

std::size_t Planner::goal_candidates(const LandingPrediction& landing, LatticeState* out,
                                     std::size_t capacity) const noexcept {
  return ready() ? pavise::goal_candidates(*table_, landing, out, capacity, direct_goals_) : 0;
}

}  // namespace pavise
