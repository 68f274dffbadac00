// Goal candidates of a landing (docs/planner.md): the shield centred on the landing point, its normal against the
// incoming velocity snapped to the lattice and its +-1 neighbours in yaw and pitch (closest normal first), each with
// the table's rolls x free angles (with direct goal states: their wider free-angle window, the table's own angles
// first), then that orientation's extra goal states.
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

}  // namespace

std::size_t goal_candidates(const Table& t, const LandingPrediction& landing, LatticeState* out, std::size_t capacity,
                            const DirectGoals* dg) noexcept {
  if (out == nullptr || !landing.has_landing) return 0;
  const double speed = detail::norm3(landing.velocity);
  if (!(speed > 0.0) || !std::isfinite(speed)) return 0;
  // The best shield pose: centre at the landing point, normal against the incoming velocity (roll free).
  const Vec3 n = -landing.velocity / speed;
  const double yaw = pm::atan2(n.y(), n.x());
  // |n.z| <= 1 up to rounding of the normalisation; fmin/fmax only absorb that rounding.
  const double pitch = -pm::asin(std::fmax(-1.0, std::fmin(1.0, n.z())));
  LatticeState base;
  const double free_min = axis_value(t.spec.axis[kAxisFree], t.goal.free_min);
  if (snap_euler(t.spec, landing.point, 0.0, pitch, yaw, free_min, &base) != Status::kOk) return 0;

  Orientation o[kOrientationCandidates];
  const std::size_t no = orientations(t.spec, base, n, o);
  std::size_t count = 0;
  for (std::size_t k = 0; k < no; ++k) {  // bounded: kOrientationCandidates (and capacity below)
    LatticeState pose_state = base;
    pose_state.i[kAxisYaw] = static_cast<std::int16_t>(o[k].yaw);
    pose_state.i[kAxisPitch] = static_cast<std::int16_t>(o[k].pitch);
    for (std::int32_t roll = 0; roll < kRollMaskBits; ++roll) {  // bounded: kRollMaskBits
      if (!roll_mask_has(t.goal.roll_mask, roll)) continue;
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

std::size_t Planner::goal_candidates(const LandingPrediction& landing, LatticeState* out,
                                     std::size_t capacity) const noexcept {
  return ready() ? pavise::goal_candidates(*table_, landing, out, capacity, direct_goals_) : 0;
}

}  // namespace pavise
