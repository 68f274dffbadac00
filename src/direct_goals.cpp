// Direct goal states (docs/tables.md, "Direct goal states"): the binding and shape checks, the free-angle slot of a
// state and its one-bit lookup. The CRC of the data is check_direct_goals_integrity in table_integrity.cpp, next to
// the table's own.
#include <pavise/ctmp/table_index.hpp>
#include <pavise/direct_goals.hpp>
#include <pavise/planner.hpp>

#include <cmath>

namespace pavise {
namespace {

constexpr std::uint32_t kBitsPerByte = 8;

// Orientation groups of the table's goal window: its cells without the free angle.
std::int64_t group_count(const Table& t) noexcept {
  const TableGoalRegion& g = t.goal;
  return static_cast<std::int64_t>(g.yaw_length) * (static_cast<std::int64_t>(g.pitch_max) - g.pitch_min + 1) *
         roll_mask_count(g.roll_mask);
}

std::int64_t slot_count(const Table& t, const DirectGoals& dg) noexcept {
  return (static_cast<std::int64_t>(dg.free_max) - dg.free_min + 1) -
         (static_cast<std::int64_t>(t.goal.free_max) - t.goal.free_min + 1);
}

std::uint32_t stride(const DirectGoals& dg) noexcept { return (dg.position_count + kBitsPerByte - 1) / kBitsPerByte; }

bool same_name(const char* a, const char* b) noexcept {
  if (a == nullptr || b == nullptr) return false;
  for (std::uint32_t i = 0; i <= kMaxDirectTableName; ++i) {  // bounded: kMaxDirectTableName
    if (a[i] != b[i]) return false;
    if (a[i] == '\0') return true;
  }
  return false;  // longer than any name the check compares
}

// The group of s: its table cell at the window's first free angle (table_cell's order, free angle innermost), divided
// by the window's free-angle count; -1 outside the window's orientations.
std::int32_t group_of(const Table& t, const LatticeState& s) noexcept {
  LatticeState first = s;
  first.i[kAxisFree] = static_cast<std::int16_t>(t.goal.free_min);
  const std::int32_t cell = table_cell(t, first);
  return cell < 0 ? -1 : cell / (t.goal.free_max - t.goal.free_min + 1);
}

}  // namespace

bool direct_positions_ascending(const Table& t, const DirectGoals& dg) noexcept {
  const std::uint64_t codes = position_code_count(t.spec);
  for (std::uint32_t i = 0; i < dg.position_count && i < kMaxDirectPositions; ++i) {  // bounded: kMaxDirectPositions
    if (dg.position_code[i] >= codes || (i > 0 && dg.position_code[i] <= dg.position_code[i - 1])) return false;
  }
  return true;
}

Status validate_direct_goals(const Table& t, const DirectGoals& dg) noexcept {
  if (dg.schema_version != kDirectGoalsSchemaVersion) return Status::kTableMismatch;
  if (validate_table(t) != Status::kOk) return Status::kTableMismatch;
  if (!same_name(dg.table_name, t.name) || dg.table_crc32 != t.data_crc32) return Status::kTableMismatch;
  const TableGoalRegion& g = t.goal;
  if (dg.free_min < 0 || dg.free_max >= t.spec.axis[kAxisFree].count || dg.free_min > g.free_min ||
      dg.free_max < g.free_max) {
    return Status::kTableMismatch;
  }
  if (dg.position_count > kMaxDirectPositions || dg.bit_bytes > kMaxDirectBitBytes) return Status::kTableMismatch;
  if ((dg.position_count > 0 && dg.position_code == nullptr) || (dg.bit_bytes > 0 && dg.bits == nullptr)) {
    return Status::kTableMismatch;
  }
  if (static_cast<std::int64_t>(dg.bit_bytes) != group_count(t) * slot_count(t, dg) * stride(dg)) {
    return Status::kTableMismatch;
  }
  if (dg.offset_bound_count != 0) {
    if (dg.offset_bound == nullptr ||
        static_cast<std::int64_t>(dg.offset_bound_count) != group_count(t) * dg.position_count ||
        !(dg.offset_bound_quantum > 0.0) || !std::isfinite(dg.offset_bound_quantum)) {
      return Status::kTableMismatch;
    }
    for (int j = 0; j < kOffsetBoundJoints; ++j) {  // bounded: kOffsetBoundJoints
      if (!(dg.offset_max_velocity[j] > 0.0) || !std::isfinite(dg.offset_max_velocity[j]) ||
          !(dg.offset_max_acceleration[j] > 0.0) || !std::isfinite(dg.offset_max_acceleration[j])) {
        return Status::kTableMismatch;
      }
    }
  }
  // The planner's fixed capacities must hold the widened window's candidates.
  const std::int64_t free = static_cast<std::int64_t>(dg.free_max) - dg.free_min + 1;
  if (static_cast<std::int64_t>(kOrientationCandidates) * (roll_mask_count(g.roll_mask) * free + t.max_extra_per_pose) >
      static_cast<std::int64_t>(kMaxCandidates)) {
    return Status::kTableMismatch;
  }
  return Status::kOk;
}

std::int32_t direct_goal_slot(const Table& t, const DirectGoals& dg, std::int32_t fa) noexcept {
  if (fa < dg.free_min || fa > dg.free_max) return -1;
  if (fa < t.goal.free_min) return fa - dg.free_min;
  if (fa <= t.goal.free_max) return -1;  // the table's own window
  return (t.goal.free_min - dg.free_min) + (fa - t.goal.free_max - 1);
}

std::int32_t direct_position_index(const DirectGoals& dg, std::uint32_t code) noexcept {
  std::uint32_t lo = 0, hi = dg.position_count;                          // search [lo, hi)
  for (int step = 0; step < kDirectMaxSearchSteps && lo < hi; ++step) {  // bounded: kDirectMaxSearchSteps
    const std::uint32_t mid = lo + (hi - lo) / 2;
    const std::uint32_t c = dg.position_code[mid];
    if (c == code) return static_cast<std::int32_t>(mid);
    if (c < code)
      lo = mid + 1;
    else
      hi = mid;
  }
  return -1;
}

bool direct_offset_bound(const DirectGoals& dg, std::int32_t group, std::int32_t at, double* bound) noexcept {
  if (group < 0 || at < 0 || static_cast<std::uint32_t>(at) >= dg.position_count) return false;
  const std::uint64_t entry = static_cast<std::uint64_t>(group) * dg.position_count + static_cast<std::uint64_t>(at);
  if (entry >= dg.offset_bound_count || dg.offset_bound[entry] == kNoOffsetBound) return false;
  *bound = static_cast<double>(dg.offset_bound[entry]) * dg.offset_bound_quantum;
  return true;
}

std::int32_t direct_goal_group(const Table& t, const LatticeState& s) noexcept {
  return state_in_spec(t.spec, s) ? group_of(t, s) : -1;
}

bool direct_goal_covered(const Table& t, const DirectGoals& dg, const LatticeState& s) noexcept {
  if (!state_in_spec(t.spec, s)) return false;
  if (direct_goal_slot(t, dg, s.i[kAxisFree]) < 0) return false;
  const std::int32_t group = group_of(t, s);
  if (group < 0) return false;
  return direct_goal_bit(t, dg, group, s.i[kAxisFree], direct_position_index(dg, position_code(t.spec, s)));
}

bool direct_goal_bit(const Table& t, const DirectGoals& dg, std::int32_t group, std::int32_t fa,
                     std::int32_t at) noexcept {
  const std::int32_t slot = direct_goal_slot(t, dg, fa);
  if (slot < 0 || group < 0 || at < 0 || static_cast<std::uint32_t>(at) >= dg.position_count) return false;
  const std::uint32_t mid = static_cast<std::uint32_t>(at);
  const std::uint64_t byte = (static_cast<std::uint64_t>(group) * static_cast<std::uint64_t>(slot_count(t, dg)) +
                              static_cast<std::uint64_t>(slot)) *
                                 stride(dg) +
                             mid / kBitsPerByte;
  return byte < dg.bit_bytes && ((dg.bits[byte] >> (mid % kBitsPerByte)) & 1u) != 0;
}

}  // namespace pavise
