#pragma once
// The layout of direct goal states (docs/tables.md, "Direct goal states"), decoded here on its own for the tests:
// group g = (yaw offset, pitch, roll rank) in the table's cell order without the free angle, slot f = the free
// angles free_min .. free_max outside the table's window, byte (g * slots + f) * stride + i / 8, bit i % 8, for the
// state at position_code[i].
#include <pavise/ctmp/table_index.hpp>
#include <pavise/direct_goals.hpp>
#include <pavise/table.hpp>

#include <cstdint>
#include <vector>

namespace pavise_test {

struct DecodedDirectState {
  pavise::LatticeState state;
  bool set = false;  //!< its bit
};

//! Every (group, slot, position) entry of `d`, in byte order (allocates: call it outside a NoHeapScope).
inline std::vector<DecodedDirectState> decode_direct_goals(const pavise::Table& t, const pavise::DirectGoals& d) {
  const pavise::TableGoalRegion& g = t.goal;
  std::vector<int> rolls;
  for (int r = 0; r < 64; ++r)
    if ((g.roll_mask >> r) & 1u) rolls.push_back(r);
  const int n_pitch = g.pitch_max - g.pitch_min + 1, n_roll = static_cast<int>(rolls.size());
  const int yaw_count = t.spec.axis[pavise::kAxisYaw].count;
  std::vector<int> slots;
  for (int fa = d.free_min; fa <= d.free_max; ++fa)
    if (fa < g.free_min || fa > g.free_max) slots.push_back(fa);
  const std::uint32_t stride = (d.position_count + 7) / 8;
  std::vector<DecodedDirectState> out;
  const int groups = g.yaw_length * n_pitch * n_roll;
  for (int gi = 0; gi < groups; ++gi) {
    for (std::size_t f = 0; f < slots.size(); ++f) {
      for (std::uint32_t i = 0; i < d.position_count; ++i) {
        DecodedDirectState e;
        pavise::position_from_code(t.spec, d.position_code[i], &e.state);
        e.state.i[pavise::kAxisYaw] = static_cast<std::int16_t>((g.yaw_first + gi / (n_pitch * n_roll)) % yaw_count);
        e.state.i[pavise::kAxisPitch] = static_cast<std::int16_t>(g.pitch_min + (gi / n_roll) % n_pitch);
        e.state.i[pavise::kAxisRoll] = static_cast<std::int16_t>(rolls[static_cast<std::size_t>(gi % n_roll)]);
        e.state.i[pavise::kAxisFree] = static_cast<std::int16_t>(slots[f]);
        const std::size_t byte = (static_cast<std::size_t>(gi) * slots.size() + f) * stride + i / 8;
        e.set = ((d.bits[byte] >> (i % 8)) & 1u) != 0;
        out.push_back(e);
      }
    }
  }
  return out;
}

}  // namespace pavise_test
