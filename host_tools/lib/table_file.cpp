// Table files (table_file.hpp): the integrity serialisation of docs/tables.md read back field by field. The
// reader mirrors serialise_table_data; tests/host/test_table_file checks that re-serialising a loaded table gives
// the file's bytes again, so the two cannot drift apart unnoticed.
#include "table_file.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <type_traits>

#include "table_serialise.hpp"

namespace pavise_host {
namespace {

void put_le(std::vector<std::uint8_t>& out, std::uint64_t v, std::size_t bytes) {
  for (std::size_t k = 0; k < bytes; ++k) out.push_back(static_cast<std::uint8_t>((v >> (8 * k)) & 0xFFu));
}

// A bounds-checked little-endian reader: every get fails (and stays failed) past the end.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool ok() const { return ok_; }
  std::size_t remaining() const { return ok_ ? size_ - at_ : 0; }
  std::uint64_t raw(std::size_t bytes) {
    if (!ok_ || size_ - at_ < bytes) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t k = 0; k < bytes; ++k) v |= static_cast<std::uint64_t>(data_[at_ + k]) << (8 * k);
    at_ += bytes;
    return v;
  }
  template <typename T>
  void get(T* out) {
    if constexpr (std::is_enum_v<T>) {
      using U = std::underlying_type_t<T>;
      *out = static_cast<T>(static_cast<U>(raw(sizeof(U))));
    } else {
      static_assert(std::is_integral_v<T>, "integers and enums only; doubles go through get_f64");
      using U = std::make_unsigned_t<T>;
      *out = static_cast<T>(static_cast<U>(raw(sizeof(U))));
    }
  }
  void get_f64(double* out) {
    const std::uint64_t bits = raw(8);
    std::memcpy(out, &bits, sizeof bits);
  }
  const std::uint8_t* bytes(std::size_t n) {
    if (!ok_ || size_ - at_ < n) {
      ok_ = false;
      return nullptr;
    }
    const std::uint8_t* p = data_ + at_;
    at_ += n;
    return p;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

TableFileResult fail(pavise::Status s, std::string message) {
  TableFileResult r;
  r.status = s;
  r.message = std::move(message);
  return r;
}

// The header scalars, in the order of serialise_table_data.
void read_header(Reader& in, pavise::Table& t) {
  in.get(&t.schema_version);
  in.get(&t.inputs_hash);
  in.get(&t.urdf_hash);
  in.get(&t.robot_config_hash);
  for (double& v : t.home_shield) in.get_f64(&v);
  for (double& v : t.home_joints) in.get_f64(&v);
  in.get(&t.other_arm);
  for (double& v : t.other_arm_joints) in.get_f64(&v);
  for (pavise::LatticeAxis& a : t.spec.axis) {
    in.get(&a.kind);
    in.get_f64(&a.origin);
    in.get_f64(&a.res);
    in.get_f64(&a.last);
    in.get(&a.min_index);
    in.get(&a.count);
  }
  in.get(&t.metric);
  for (std::uint32_t& v : t.weights) in.get(&v);
  in.get_f64(&t.tie_tolerance);
  in.get_f64(&t.r_max);
  for (double& v : t.goal.centre) in.get_f64(&v);
  in.get_f64(&t.goal.radius);
  for (double& v : t.goal.axis) in.get_f64(&v);
  in.get_f64(&t.goal.half_angle);
  in.get_f64(&t.goal.shell);
  in.get_f64(&t.goal.angle_margin);
  in.get(&t.goal.right_half);
  in.get(&t.goal.yaw_first);
  in.get(&t.goal.yaw_length);
  in.get(&t.goal.pitch_min);
  in.get(&t.goal.pitch_max);
  in.get(&t.goal.roll_mask);
  in.get(&t.goal.free_min);
  in.get(&t.goal.free_max);
  for (std::uint32_t* v : {&t.cell_count, &t.state_count, &t.region_count, &t.waypoint_count, &t.extra_count,
                           &t.max_chain, &t.max_path_count, &t.max_cell_states, &t.max_extra_per_pose}) {
    in.get(v);
  }
}

}  // namespace

std::vector<std::uint8_t> table_file_bytes(const pavise::Table& table, const std::string& name) {
  const std::vector<std::uint8_t> data = serialise_table_data(table);
  std::vector<std::uint8_t> out(kTableFileMagic, kTableFileMagic + 8);
  put_le(out, name.size(), 4);
  out.insert(out.end(), name.begin(), name.end());
  // limit_profile, like the name, is a label outside the CRC's serialisation.
  const std::string profile = table.limit_profile != nullptr ? table.limit_profile : "";
  put_le(out, profile.size(), 4);
  out.insert(out.end(), profile.begin(), profile.end());
  put_le(out, data.size(), 8);
  out.insert(out.end(), data.begin(), data.end());
  put_le(out, table_data_crc32(table), 4);
  return out;
}

TableFileResult parse_table_file(const std::vector<std::uint8_t>& bytes) {
  using pavise::Status;
  Reader in(bytes.data(), bytes.size());
  const std::uint8_t* magic = in.bytes(8);
  if (magic != nullptr && std::memcmp(magic, "PVTABLE1", 8) == 0) {
    return fail(Status::kTableMismatch,
                "a table file of the older format (table schema 3): regenerate it (the regen_host_tables target)");
  }
  if (magic == nullptr || std::memcmp(magic, kTableFileMagic, 8) != 0)
    return fail(Status::kInvalidInput, "not a pavise table file (the first 8 bytes are not \"PVTABLE2\")");
  std::uint32_t name_length = 0;
  in.get(&name_length);
  if (!in.ok() || name_length == 0 || name_length > kTableFileMaxName)
    return fail(Status::kInvalidInput, "table name length missing or outside 1.." + std::to_string(kTableFileMaxName));
  const std::uint8_t* name = in.bytes(name_length);
  std::uint32_t profile_length = 0;
  in.get(&profile_length);
  if (!in.ok() || profile_length == 0 || profile_length > pavise::kMaxLimitProfileName) {
    return fail(Status::kInvalidInput,
                "limit profile length missing or outside 1.." + std::to_string(pavise::kMaxLimitProfileName));
  }
  const std::uint8_t* profile = in.bytes(profile_length);
  std::uint64_t data_length = 0;
  in.get(&data_length);
  if (!in.ok()) return fail(Status::kInvalidInput, "truncated before the table data");
  if (data_length + 4 != in.remaining()) {
    return fail(Status::kInvalidInput, "the file holds " + std::to_string(in.remaining()) +
                                           " bytes after the name, the header announces " +
                                           std::to_string(data_length) + " + 4 (truncated or trailing bytes)");
  }
  auto owned = std::make_unique<LoadedTable>();
  owned->name.assign(reinterpret_cast<const char*>(name), name_length);
  owned->limit_profile.assign(reinterpret_cast<const char*>(profile), profile_length);
  pavise::Table& t = owned->table;
  read_header(in, t);
  if (!in.ok()) return fail(Status::kInvalidInput, "truncated inside the table header");
  // The caps before any allocation: a damaged count must not ask for gigabytes.
  if (t.cell_count > pavise::kMaxTableCells || t.state_count > pavise::kMaxTableStates ||
      t.region_count > pavise::kMaxTableRegions || t.waypoint_count > pavise::kMaxTableWaypoints ||
      t.extra_count > pavise::kMaxExtraStates) {
    return fail(Status::kInvalidInput, "array sizes beyond the table format's caps (table.hpp kMaxTable*)");
  }
  const std::uint64_t arrays = 4ull * (t.cell_count + 1ull) + 4ull * t.state_count + 16ull * t.region_count +
                               56ull * t.waypoint_count + 10ull * t.extra_count;
  if (arrays + 4 != in.remaining()) {
    return fail(Status::kInvalidInput, "the header's counts need " + std::to_string(arrays) +
                                           " bytes of arrays, the file holds " +
                                           std::to_string(in.remaining() >= 4 ? in.remaining() - 4 : 0));
  }
  LoadedTable& o = *owned;
  o.cell_begin.resize(std::size_t{t.cell_count} + 1);
  for (std::uint32_t& v : o.cell_begin) in.get(&v);
  o.position_code.resize(t.state_count);
  for (std::uint16_t& v : o.position_code) in.get(&v);
  o.state_region.resize(t.state_count);
  for (std::uint16_t& v : o.state_region) in.get(&v);
  o.regions.resize(t.region_count);
  for (pavise::TableRegion& r : o.regions) {
    in.get(&r.attractor);
    in.get(&r.path_first);
    in.get(&r.path_count);
    in.get(&r.chain_bound);
  }
  o.waypoints.resize(std::size_t{t.waypoint_count} * pavise::kArmJoints);
  for (double& v : o.waypoints) in.get_f64(&v);
  o.extra_key.resize(t.extra_count);
  for (std::uint64_t& v : o.extra_key) in.get(&v);
  o.extra_region.resize(t.extra_count);
  for (std::uint16_t& v : o.extra_region) in.get(&v);
  in.get(&t.data_crc32);
  if (!in.ok() || in.remaining() != 0) return fail(Status::kInvalidInput, "truncated inside the table arrays");
  t.name = o.name.c_str();
  t.limit_profile = o.limit_profile.c_str();
  t.cell_begin = o.cell_begin.data();
  t.position_code = o.position_code.data();
  t.state_region = o.state_region.data();
  t.regions = o.regions.data();
  t.waypoints = o.waypoints.data();
  t.extra_key = o.extra_key.data();
  t.extra_region = o.extra_region.data();
  // The runtime's own start-up checks decide whether the table may be used.
  if (pavise::validate_table(t) != Status::kOk) {
    return fail(Status::kTableMismatch, "validate_table refuses the table (schema " + std::to_string(t.schema_version) +
                                            ", this build " + std::to_string(pavise::kTableSchemaVersion) +
                                            "; or another robot model or shape)");
  }
  std::uint32_t computed = 0;
  if (pavise::check_table_integrity(t, &computed) != Status::kOk) {
    return fail(Status::kTableCorrupt, "CRC-32 of the data " + std::to_string(computed) + " differs from the stored " +
                                           std::to_string(t.data_crc32));
  }
  TableFileResult r;
  r.status = Status::kOk;
  r.table = std::move(owned);
  return r;
}

TableFileResult load_table_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return fail(pavise::Status::kInvalidInput, "cannot open " + path);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) return fail(pavise::Status::kInvalidInput, "cannot read " + path);
  TableFileResult r = parse_table_file(bytes);
  if (r.status != pavise::Status::kOk) r.message = path + ": " + r.message;
  return r;
}

}  // namespace pavise_host
