// The start-up integrity check: a CRC-32 of a table's constant data against the one the generator computed.
// The data is fed through the CRC value by value in the serialisation docs/tables.md ("Integrity") defines, each
// value little-endian, so the result depends neither on the target's byte order nor on struct padding.
#include <pavise/direct_goals.hpp>
#include <pavise/table.hpp>

#include <array>
#include <cstring>

namespace pavise {
namespace {

constexpr std::uint32_t kCrcPolynomial = 0xEDB88320u;  // CRC-32/ISO-HDLC, reflected
constexpr int kBitsPerByte = 8;
constexpr std::size_t kCrcTableSize = 256;

// The byte table, computed by the compiler: entry b is the CRC register after shifting b through eight bits.
constexpr std::array<std::uint32_t, kCrcTableSize> make_crc_table() {
  std::array<std::uint32_t, kCrcTableSize> table{};
  for (std::size_t b = 0; b < kCrcTableSize; ++b) {  // bounded: kCrcTableSize
    std::uint32_t r = static_cast<std::uint32_t>(b);
    for (int bit = 0; bit < kBitsPerByte; ++bit) r = (r & 1u) != 0 ? (r >> 1) ^ kCrcPolynomial : r >> 1;  // bounded
    table[b] = r;
  }
  return table;
}
constexpr std::array<std::uint32_t, kCrcTableSize> kCrcTable = make_crc_table();
static_assert(kCrcTable[1] == 0x77073096u && kCrcTable[255] == 0x2D02EF8Du, "CRC-32/ISO-HDLC byte table");

// One byte through the CRC register.
[[gnu::always_inline]] constexpr std::uint32_t crc_step(std::uint32_t r, std::uint32_t byte) noexcept {
  return (r >> 8) ^ kCrcTable[(r ^ byte) & 0xFFu];
}

// The running CRC register (initial value 0xFFFFFFFF, final xor 0xFFFFFFFF) and the serialisation's value types,
// each little-endian: least significant byte first. Written out per width and forced inline so the register stays
// in a register at -Os too (a byte loop with 64-bit shifts and a call per byte cost 31 instructions per byte on
// the Cortex-M7; this is about 5).
class Crc {
 public:
  [[gnu::always_inline]] void u8(std::uint8_t v) noexcept { r_ = crc_step(r_, v); }
  [[gnu::always_inline]] void u16(std::uint16_t v) noexcept {
    std::uint32_t r = crc_step(r_, v);
    r_ = crc_step(r, static_cast<std::uint32_t>(v) >> 8);
  }
  [[gnu::always_inline]] void u32(std::uint32_t v) noexcept {
    std::uint32_t r = crc_step(r_, v);
    r = crc_step(r, v >> 8);
    r = crc_step(r, v >> 16);
    r_ = crc_step(r, v >> 24);
  }
  [[gnu::always_inline]] void i32(std::int32_t v) noexcept { u32(static_cast<std::uint32_t>(v)); }
  [[gnu::always_inline]] void u64(std::uint64_t v) noexcept {
    u32(static_cast<std::uint32_t>(v));
    u32(static_cast<std::uint32_t>(v >> 32));
  }
  // IEEE-754 binary64 bit pattern.
  [[gnu::always_inline]] void f64(double v) noexcept {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  std::uint32_t value() const noexcept { return r_ ^ 0xFFFFFFFFu; }

 private:
  std::uint32_t r_ = 0xFFFFFFFFu;
};

static_assert(sizeof(double) == 8, "the serialisation stores binary64");

// The header scalars, in the order of docs/tables.md: everything in Table except name, the array pointers and
// data_crc32 itself.
void add_header(const Table& t, Crc& c) noexcept {
  c.u32(t.schema_version);
  c.u64(t.inputs_hash);
  c.u64(t.urdf_hash);
  c.u64(t.robot_config_hash);
  for (double v : t.home_shield) c.f64(v);  // bounded: 6
  for (double v : t.home_joints) c.f64(v);  // bounded: kArmJoints
  c.u8(static_cast<std::uint8_t>(t.other_arm));
  for (double v : t.other_arm_joints) c.f64(v);  // bounded: kArmJoints
  for (const LatticeAxis& a : t.spec.axis) {     // bounded: kLatticeDims
    c.u8(static_cast<std::uint8_t>(a.kind));
    c.f64(a.origin);
    c.f64(a.res);
    c.f64(a.last);
    c.i32(a.min_index);
    c.i32(a.count);
  }
  c.u8(static_cast<std::uint8_t>(t.metric));
  for (std::uint32_t w : t.weights) c.u32(w);  // bounded: kLatticeDims
  c.f64(t.tie_tolerance);
  c.f64(t.r_max);
  const TableGoalRegion& g = t.goal;
  for (double v : g.centre) c.f64(v);  // bounded: 3
  c.f64(g.radius);
  for (double v : g.axis) c.f64(v);  // bounded: 3
  c.f64(g.half_angle);
  c.f64(g.shell);
  c.f64(g.angle_margin);
  c.u32(g.right_half);
  c.i32(g.yaw_first);
  c.i32(g.yaw_length);
  c.i32(g.pitch_min);
  c.i32(g.pitch_max);
  c.u64(g.roll_mask);
  c.i32(g.free_min);
  c.i32(g.free_max);
  c.u32(t.cell_count);
  c.u32(t.state_count);
  c.u32(t.region_count);
  c.u32(t.waypoint_count);
  c.u32(t.extra_count);
  c.u32(t.max_chain);
  c.u32(t.max_path_count);
  c.u32(t.max_cell_states);
  c.u32(t.max_extra_per_pose);
}

// The arrays, after the header, each in index order. validate_table has capped every count (and checked the
// pointers of non-empty arrays) before this runs.
void add_arrays(const Table& t, Crc& c) noexcept {
  for (std::uint32_t i = 0; i <= t.cell_count; ++i) c.u32(t.cell_begin[i]);     // bounded: kMaxTableCells + 1
  for (std::uint32_t i = 0; i < t.state_count; ++i) c.u16(t.position_code[i]);  // bounded: kMaxTableStates
  for (std::uint32_t i = 0; i < t.state_count; ++i) c.u16(t.state_region[i]);   // bounded: kMaxTableStates
  for (std::uint32_t i = 0; i < t.region_count; ++i) {                          // bounded: kMaxTableRegions
    const TableRegion& r = t.regions[i];
    c.u64(r.attractor);
    c.u32(r.path_first);
    c.u16(r.path_count);
    c.u16(r.chain_bound);
  }
  const std::uint32_t doubles = t.waypoint_count * static_cast<std::uint32_t>(kArmJoints);  // < 2^23: no wrap
  for (std::uint32_t i = 0; i < doubles; ++i) c.f64(t.waypoints[i]);  // bounded: kMaxTableWaypoints * kArmJoints
  if (t.extra_count == 0) return;  // validate_table allows null extra arrays only when empty
  for (std::uint32_t i = 0; i < t.extra_count; ++i) c.u64(t.extra_key[i]);     // bounded: kMaxExtraStates
  for (std::uint32_t i = 0; i < t.extra_count; ++i) c.u16(t.extra_region[i]);  // bounded: kMaxExtraStates
}

}  // namespace

Status crc32(const std::uint8_t* data, std::size_t size, std::uint32_t* out) noexcept {
  if (out == nullptr || (data == nullptr && size > 0) || size > kMaxCrcBytes) return Status::kInvalidInput;
  Crc c;
  for (std::size_t i = 0; i < size; ++i) c.u8(data[i]);  // bounded: kMaxCrcBytes
  *out = c.value();
  return Status::kOk;
}

Status check_table_integrity(const Table& table, std::uint32_t* computed) noexcept {
  if (computed != nullptr) *computed = 0;
  if (validate_table(table) != Status::kOk) return Status::kTableMismatch;
  Crc c;
  add_header(table, c);
  add_arrays(table, c);
  if (computed != nullptr) *computed = c.value();
  return c.value() == table.data_crc32 ? Status::kOk : Status::kTableCorrupt;
}

Status check_direct_goals_integrity(const Table& table, const DirectGoals& dg, std::uint32_t* computed) noexcept {
  if (computed != nullptr) *computed = 0;
  if (validate_direct_goals(table, dg) != Status::kOk || !direct_positions_ascending(table, dg)) {
    return Status::kTableMismatch;
  }
  // docs/tables.md, "Direct goal states": the scalars (everything but table_name, the pointers and data_crc32),
  // then the position codes and the bitset bytes in index order.
  Crc c;
  c.u32(dg.schema_version);
  c.u32(dg.table_crc32);
  c.i32(dg.free_min);
  c.i32(dg.free_max);
  c.u32(dg.position_count);
  c.u32(dg.bit_bytes);
  c.u32(dg.state_count);
  c.u32(dg.offset_bound_count);
  c.f64(dg.offset_bound_quantum);
  for (int j = 0; j < kOffsetBoundJoints; ++j) c.f64(dg.offset_max_velocity[j]);      // bounded: kOffsetBoundJoints
  for (int j = 0; j < kOffsetBoundJoints; ++j) c.f64(dg.offset_max_acceleration[j]);  // bounded: kOffsetBoundJoints
  for (std::uint32_t i = 0; i < dg.position_count; ++i) c.u16(dg.position_code[i]);   // bounded: kMaxDirectPositions
  for (std::uint32_t i = 0; i < dg.bit_bytes; ++i) c.u8(dg.bits[i]);                  // bounded: kMaxDirectBitBytes
  // bounded: offset_bound_count = groups x positions, both bounded above
  for (std::uint32_t i = 0; i < dg.offset_bound_count; ++i) c.u8(dg.offset_bound[i]);
  if (computed != nullptr) *computed = c.value();
  return c.value() == dg.data_crc32 ? Status::kOk : Status::kTableCorrupt;
}

}  // namespace pavise
