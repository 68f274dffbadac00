// The serialisation of docs/tables.md ("Integrity"), written into a byte vector, and zlib's CRC-32 of it.
#include "table_serialise.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace pavise_host {
namespace {

// The integer type an enum is stored as; an integer itself otherwise.
template <typename T, bool = std::is_enum_v<T>>
struct Stored {
  using type = T;
};
template <typename T>
struct Stored<T, true> {
  using type = std::underlying_type_t<T>;
};

class Writer {
 public:
  // Any integer or enum, little-endian, in exactly sizeof(T) bytes.
  template <typename T>
  void put(T value) {
    static_assert(std::is_integral_v<T> || std::is_enum_v<T>, "integers and enums only; doubles go through put_f64");
    using U = std::make_unsigned_t<typename Stored<T>::type>;
    U u = static_cast<U>(value);
    for (std::size_t k = 0; k < sizeof(U); ++k) {
      bytes_.push_back(static_cast<std::uint8_t>(u & 0xFFu));
      u = static_cast<U>(u >> 4 >> 4);  // two shifts: a one-byte U would make `>> 8` its full width
    }
  }
  void put_f64(double v) {
    static_assert(std::numeric_limits<double>::is_iec559 && sizeof(double) == 8, "binary64");
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    put(bits);
  }
  template <typename T, typename F>
  void put_array(const T* data, std::size_t n, F each) {
    if (n > 0 && data == nullptr) throw std::runtime_error("serialise_table_data: a non-empty array is null");
    for (std::size_t i = 0; i < n; ++i) each(data[i]);
  }
  std::vector<std::uint8_t> take() { return std::move(bytes_); }

 private:
  std::vector<std::uint8_t> bytes_;
};

}  // namespace

std::vector<std::uint8_t> serialise_table_data(const pavise::Table& t) {
  Writer w;
  // Header: every scalar of Table in declaration order except name, the array pointers and data_crc32.
  w.put(t.schema_version);
  w.put(t.inputs_hash);
  w.put(t.urdf_hash);
  w.put(t.robot_config_hash);
  for (double v : t.home_shield) w.put_f64(v);
  for (double v : t.home_joints) w.put_f64(v);
  w.put(t.other_arm);
  for (double v : t.other_arm_joints) w.put_f64(v);
  for (const pavise::LatticeAxis& a : t.spec.axis) {
    w.put(a.kind);
    w.put_f64(a.origin);
    w.put_f64(a.res);
    w.put_f64(a.last);
    w.put(a.min_index);
    w.put(a.count);
  }
  w.put(t.metric);
  for (std::uint32_t v : t.weights) w.put(v);
  w.put_f64(t.tie_tolerance);
  w.put_f64(t.r_max);
  for (double v : t.goal.centre) w.put_f64(v);
  w.put_f64(t.goal.radius);
  for (double v : t.goal.axis) w.put_f64(v);
  w.put_f64(t.goal.half_angle);
  w.put_f64(t.goal.shell);
  w.put_f64(t.goal.angle_margin);
  w.put(t.goal.right_half);
  w.put(t.goal.yaw_first);
  w.put(t.goal.yaw_length);
  w.put(t.goal.pitch_min);
  w.put(t.goal.pitch_max);
  w.put(t.goal.roll_mask);
  w.put(t.goal.free_min);
  w.put(t.goal.free_max);
  for (std::uint32_t v : {t.cell_count, t.state_count, t.region_count, t.waypoint_count, t.extra_count, t.max_chain,
                          t.max_path_count, t.max_cell_states, t.max_extra_per_pose}) {
    w.put(v);
  }
  // Arrays, in declaration order; a region field by field (never its bytes: the layout could hold padding).
  w.put_array(t.cell_begin, std::size_t{t.cell_count} + 1, [&](std::uint32_t v) { w.put(v); });
  w.put_array(t.position_code, t.state_count, [&](std::uint16_t v) { w.put(v); });
  w.put_array(t.state_region, t.state_count, [&](std::uint16_t v) { w.put(v); });
  w.put_array(t.regions, t.region_count, [&](const pavise::TableRegion& r) {
    w.put(r.attractor);
    w.put(r.path_first);
    w.put(r.path_count);
    w.put(r.chain_bound);
  });
  w.put_array(t.waypoints, std::size_t{t.waypoint_count} * pavise::kArmJoints, [&](double v) { w.put_f64(v); });
  w.put_array(t.extra_key, t.extra_count, [&](std::uint64_t v) { w.put(v); });
  w.put_array(t.extra_region, t.extra_count, [&](std::uint16_t v) { w.put(v); });
  return w.take();
}

std::uint32_t table_data_crc32(const pavise::Table& table) {
  const std::vector<std::uint8_t> bytes = serialise_table_data(table);
  uLong crc = ::crc32(0L, Z_NULL, 0);
  // zlib takes the length as uInt: feed it in pieces that fit.
  const std::size_t kPiece = 1u << 30;
  for (std::size_t at = 0; at < bytes.size(); at += kPiece) {
    const std::size_t n = std::min(kPiece, bytes.size() - at);
    crc = ::crc32(crc, bytes.data() + at, static_cast<uInt>(n));
  }
  return static_cast<std::uint32_t>(crc);
}

std::vector<std::uint8_t> serialise_direct_goals(const pavise::DirectGoals& dg) {
  std::vector<std::uint8_t> b;
  auto le = [&b](std::uint64_t v, int bytes) {
    for (int k = 0; k < bytes; ++k) b.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  };
  le(dg.schema_version, 4);
  le(dg.table_crc32, 4);
  le(static_cast<std::uint32_t>(dg.free_min), 4);
  le(static_cast<std::uint32_t>(dg.free_max), 4);
  le(dg.position_count, 4);
  le(dg.bit_bytes, 4);
  le(dg.state_count, 4);
  le(dg.offset_bound_count, 4);
  auto f64 = [&le](double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    le(bits, 8);
  };
  f64(dg.offset_bound_quantum);
  for (int j = 0; j < pavise::kOffsetBoundJoints; ++j) f64(dg.offset_max_velocity[j]);
  for (int j = 0; j < pavise::kOffsetBoundJoints; ++j) f64(dg.offset_max_acceleration[j]);
  for (std::uint32_t i = 0; i < dg.position_count; ++i) le(dg.position_code[i], 2);
  for (std::uint32_t i = 0; i < dg.bit_bytes; ++i) le(dg.bits[i], 1);
  for (std::uint32_t i = 0; i < dg.offset_bound_count; ++i) le(dg.offset_bound[i], 1);
  return b;
}

std::uint32_t direct_goals_data_crc32(const pavise::DirectGoals& dg) {
  const std::vector<std::uint8_t> bytes = serialise_direct_goals(dg);
  uLong crc = ::crc32(0L, Z_NULL, 0);
  crc = ::crc32(crc, bytes.data(), static_cast<uInt>(bytes.size()));  // < 2^24 + 2^17 bytes: fits uInt
  return static_cast<std::uint32_t>(crc);
}

}  // namespace pavise_host
