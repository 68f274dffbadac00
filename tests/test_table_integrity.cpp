// The start-up table-integrity check (check_table_integrity) and its CRC-32: the byte-table CRC against a bitwise
// restatement in this file (the standard check value and seeded random buffers); every shipped table passes; a RAM
// copy of the default table with one byte flipped, in each array and in header scalars, fails with table_corrupt.
#include <pavise/table.hpp>
#include <pavise/tables.hpp>

#include "alloc_trap.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace {

using pavise::Status;

// CRC-32/ISO-HDLC one bit at a time, straight from the definition (no table): the reference for the runtime's.
std::uint32_t bitwise_crc32(const std::uint8_t* data, std::size_t n) {
  std::uint32_t r = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    r ^= data[i];
    for (int bit = 0; bit < 8; ++bit) r = (r >> 1) ^ (0xEDB88320u & (0u - (r & 1u)));
  }
  return ~r;
}

std::uint64_t splitmix(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

Status runtime_crc(const std::uint8_t* data, std::size_t n, std::uint32_t* out) {
  pavise_test::NoHeapScope no_heap;
  return pavise::crc32(data, n, out);
}

Status integrity(const pavise::Table& t, std::uint32_t* computed = nullptr) {
  pavise_test::NoHeapScope no_heap;
  return pavise::check_table_integrity(t, computed);
}

TEST(TableIntegrity, CrcCheckValue) {
  const char* text = "123456789";
  std::uint32_t crc = 0;
  ASSERT_EQ(runtime_crc(reinterpret_cast<const std::uint8_t*>(text), 9, &crc), Status::kOk);
  EXPECT_EQ(crc, 0xCBF43926u);
  EXPECT_EQ(bitwise_crc32(reinterpret_cast<const std::uint8_t*>(text), 9), 0xCBF43926u);
  ASSERT_EQ(runtime_crc(nullptr, 0, &crc), Status::kOk);
  EXPECT_EQ(crc, 0u);  // the empty string
}

TEST(TableIntegrity, CrcEqualsBitwiseReferenceOnRandomBuffers) {
  std::uint64_t seed = 20240917;
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = static_cast<std::size_t>(splitmix(seed) % 3000);
    std::vector<std::uint8_t> buf(n);
    for (std::uint8_t& b : buf) b = static_cast<std::uint8_t>(splitmix(seed));
    std::uint32_t crc = 0;
    ASSERT_EQ(runtime_crc(buf.data(), n, &crc), Status::kOk);
    ASSERT_EQ(crc, bitwise_crc32(buf.data(), n)) << "trial " << trial << ", " << n << " bytes";
  }
}

TEST(TableIntegrity, CrcRefusesBadInput) {
  const std::uint8_t byte = 0;
  std::uint32_t crc = 0;
  EXPECT_EQ(runtime_crc(&byte, 1, nullptr), Status::kInvalidInput);
  EXPECT_EQ(runtime_crc(nullptr, 1, &crc), Status::kInvalidInput);
  EXPECT_EQ(runtime_crc(&byte, pavise::kMaxCrcBytes + 1, &crc), Status::kInvalidInput);  // refused before reading
  EXPECT_EQ(integrity(pavise::default_table(), nullptr), Status::kOk);                   // computed is optional
}

TEST(TableIntegrity, EveryShippedTablePasses) {
  ASSERT_GT(pavise::table_count(), 0u);
  for (std::size_t i = 0; i < pavise::table_count(); ++i) {
    const pavise::Table& t = *pavise::table_at(i);
    std::uint32_t computed = 0;
    EXPECT_EQ(integrity(t, &computed), Status::kOk) << t.name;
    EXPECT_EQ(computed, t.data_crc32) << t.name;
  }
}

// The default table with every array copied into RAM: the copy passes, and one flipped byte anywhere fails.
class RamTable {
 public:
  explicit RamTable(const pavise::Table& t)
      : table_(t),
        cell_begin_(t.cell_begin, t.cell_begin + t.cell_count + 1),
        position_code_(t.position_code, t.position_code + t.state_count),
        state_region_(t.state_region, t.state_region + t.state_count),
        regions_(t.regions, t.regions + t.region_count),
        waypoints_(t.waypoints, t.waypoints + std::size_t{t.waypoint_count} * pavise::kArmJoints),
        extra_key_(t.extra_key, t.extra_key + t.extra_count),
        extra_region_(t.extra_region, t.extra_region + t.extra_count) {
    table_.cell_begin = cell_begin_.data();
    table_.position_code = position_code_.data();
    table_.state_region = state_region_.data();
    table_.regions = regions_.data();
    table_.waypoints = waypoints_.data();
    table_.extra_key = extra_key_.data();
    table_.extra_region = extra_region_.data();
  }
  pavise::Table& table() { return table_; }
  // The arrays' bytes, by name, for flipping.
  struct Bytes {
    const char* name;
    unsigned char* data;
    std::size_t size;
  };
  std::vector<Bytes> arrays() {
    return {{"cell_begin", bytes(cell_begin_), cell_begin_.size() * 4},
            {"position_code", bytes(position_code_), position_code_.size() * 2},
            {"state_region", bytes(state_region_), state_region_.size() * 2},
            {"regions.attractor", bytes(regions_), 8},  // the first region's fields, each
            {"regions.path_first", bytes(regions_) + offsetof(pavise::TableRegion, path_first), 4},
            {"regions.path_count", bytes(regions_) + offsetof(pavise::TableRegion, path_count), 2},
            {"regions.chain_bound", bytes(regions_) + offsetof(pavise::TableRegion, chain_bound), 2},
            {"regions (last)", bytes(regions_) + (regions_.size() - 1) * sizeof(pavise::TableRegion),
             sizeof(pavise::TableRegion)},
            {"waypoints", bytes(waypoints_), waypoints_.size() * 8},
            {"extra_key", bytes(extra_key_), extra_key_.size() * 8},
            {"extra_region", bytes(extra_region_), extra_region_.size() * 2}};
  }

 private:
  template <typename T>
  static unsigned char* bytes(std::vector<T>& v) {
    return reinterpret_cast<unsigned char*>(v.data());
  }
  pavise::Table table_;
  std::vector<std::uint32_t> cell_begin_;
  std::vector<std::uint16_t> position_code_, state_region_;
  std::vector<pavise::TableRegion> regions_;
  std::vector<double> waypoints_;
  std::vector<std::uint64_t> extra_key_;
  std::vector<std::uint16_t> extra_region_;
};

TEST(TableIntegrity, RamCopyOfTheDefaultTablePasses) {
  RamTable ram(pavise::default_table());
  std::uint32_t computed = 0;
  EXPECT_EQ(integrity(ram.table(), &computed), Status::kOk);
  EXPECT_EQ(computed, pavise::default_table().data_crc32);
}

TEST(TableIntegrity, OneFlippedByteInAnyArrayFails) {
  const pavise::Table& original = pavise::default_table();
  ASSERT_GT(original.region_count, 0u);
  ASSERT_GT(original.waypoint_count, 0u);
  ASSERT_GT(original.extra_count, 0u);
  RamTable ram(original);
  std::uint64_t seed = 7;
  for (const RamTable::Bytes& a : ram.arrays()) {
    ASSERT_GT(a.size, 0u) << a.name;
    // First byte, last byte, and a seeded one in between; one bit or a whole byte inverted.
    const std::size_t positions[3] = {0, a.size - 1, static_cast<std::size_t>(splitmix(seed) % a.size)};
    for (std::size_t at : positions) {
      for (unsigned char mask : {static_cast<unsigned char>(0x01), static_cast<unsigned char>(0xFF)}) {
        a.data[at] ^= mask;
        std::uint32_t computed = 0;
        // cell_begin's first and last entries are checked by validate_table too: a flip there is a mismatch.
        const Status st = integrity(ram.table(), &computed);
        const bool end_entry = std::strcmp(a.name, "cell_begin") == 0 && (at < 4 || at >= a.size - 4);
        if (end_entry) {
          EXPECT_EQ(st, Status::kTableMismatch) << "cell_begin byte " << at;
        } else {
          EXPECT_EQ(st, Status::kTableCorrupt) << a.name << " byte " << at << " mask " << int(mask);
          EXPECT_NE(computed, original.data_crc32) << a.name << " byte " << at;
        }
        a.data[at] ^= mask;
      }
    }
  }
  EXPECT_EQ(integrity(ram.table()), Status::kOk);  // every flip undone
}

TEST(TableIntegrity, OneFlippedByteInAHeaderScalarFails) {
  RamTable ram(pavise::default_table());
  pavise::Table& t = ram.table();
  // Scalars validate_table does not look at: only the CRC can tell that they changed.
  struct Field {
    const char* name;
    void* at;
    std::size_t size;
  };
  const Field fields[] = {
      {"inputs_hash", &t.inputs_hash, sizeof t.inputs_hash},
      {"home_shield[2]", &t.home_shield[2], 8},
      {"home_joints[3]", &t.home_joints[3], 8},
      {"other_arm_joints[2]", &t.other_arm_joints[2], 8},
      {"spec.axis[0].origin", &t.spec.axis[0].origin, 8},
      {"weights[5]", &t.weights[5], 4},
      {"tie_tolerance", &t.tie_tolerance, 8},
      {"r_max", &t.r_max, 8},
      {"goal.radius", &t.goal.radius, 8},
      {"goal.shell", &t.goal.shell, 8},
      {"max_cell_states", &t.max_cell_states, 4},
      {"data_crc32 (the stored value itself)", &t.data_crc32, 4},
  };
  for (const Field& f : fields) {
    for (std::size_t at = 0; at < f.size; at += f.size - 1) {  // its first and last byte
      unsigned char* p = static_cast<unsigned char*>(f.at) + at;
      *p ^= 0x10;
      EXPECT_EQ(pavise::validate_table(t), Status::kOk) << f.name << " byte " << at;
      EXPECT_EQ(integrity(t), Status::kTableCorrupt) << f.name << " byte " << at;
      *p ^= 0x10;
    }
  }
  EXPECT_EQ(integrity(t), Status::kOk);
  // A header scalar validate_table does check: the shape check answers first, with a mismatch.
  t.goal.free_max += 1;
  EXPECT_EQ(integrity(t), Status::kTableMismatch);
}

TEST(TableIntegrity, OtherArmAndLimitProfileAreChecked) {
  RamTable ram(pavise::default_table());
  pavise::Table& t = ram.table();
  ASSERT_EQ(pavise::validate_table(t), Status::kOk);
  const pavise::OtherArm arm = t.other_arm;
  t.other_arm = static_cast<pavise::OtherArm>(2);  // no such placement
  EXPECT_EQ(pavise::validate_table(t), Status::kTableMismatch);
  // The other valid placement is a different table: the CRC sees it.
  t.other_arm = arm == pavise::OtherArm::kTucked ? pavise::OtherArm::kMirroredHome : pavise::OtherArm::kTucked;
  EXPECT_EQ(pavise::validate_table(t), Status::kOk);
  EXPECT_EQ(integrity(t), Status::kTableCorrupt);
  t.other_arm = arm;
  const double saved = t.other_arm_joints[4];
  t.other_arm_joints[4] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pavise::validate_table(t), Status::kTableMismatch);
  t.other_arm_joints[4] = saved;
  const char* profile = t.limit_profile;
  t.limit_profile = nullptr;
  EXPECT_EQ(pavise::validate_table(t), Status::kTableMismatch);
  t.limit_profile = "";
  EXPECT_EQ(pavise::validate_table(t), Status::kTableMismatch);
  t.limit_profile = "a_profile_name_of_exactly_32_chr";  // one more than kMaxLimitProfileName
  EXPECT_EQ(pavise::validate_table(t), Status::kTableMismatch);
  t.limit_profile = "a_profile_name_of_exactly_31_ch";
  EXPECT_EQ(pavise::validate_table(t), Status::kOk);
  t.limit_profile = profile;
  EXPECT_EQ(integrity(t), Status::kOk);
}

TEST(TableIntegrity, MalformedTableIsAMismatchNotARead) {
  RamTable ram(pavise::default_table());
  pavise::Table& t = ram.table();
  t.state_count = pavise::kMaxTableStates + 1;  // a size beyond the cap: refused before any loop reads with it
  std::uint32_t computed = 1;
  EXPECT_EQ(integrity(t, &computed), Status::kTableMismatch);
  EXPECT_EQ(computed, 0u);
}

}  // namespace
