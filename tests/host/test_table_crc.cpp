// The generator's CRC-32 of every shipped table (zlib's crc32 over serialise_table_data, the byte string of
// docs/tables.md "Integrity") equals both the value stored in the table and the one the runtime's own byte-table
// CRC computes over the same data (check_table_integrity): two implementations that share only the documented order.
#include <gtest/gtest.h>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>

#include <cstdint>
#include <vector>

#include "table_serialise.hpp"

namespace {

using pavise::Status;

// The header's length in the documented order: schema 4, three hashes 24, home_shield 48, home_joints 56,
// other_arm 1, other_arm_joints 56, seven
// axes of 33 (kind 1, origin/res/last 24, min_index/count 8), metric 1, weights 28, tie_tolerance and r_max 16,
// the goal region 116, nine counts and bounds 36.
constexpr std::size_t kHeaderBytes = 4 + 24 + 48 + 56 + 1 + 56 + 7 * 33 + 1 + 28 + 16 + 116 + 36;

TEST(TableCrc, ZlibOverTheGeneratorsSerialisationEqualsTheRuntimesCrc) {
  ASSERT_GT(pavise::table_count(), 0u);
  for (std::size_t i = 0; i < pavise::table_count(); ++i) {
    const pavise::Table& t = *pavise::table_at(i);
    const std::vector<std::uint8_t> bytes = pavise_host::serialise_table_data(t);
    EXPECT_EQ(bytes.size(), kHeaderBytes + 4 * (std::size_t{t.cell_count} + 1) + 4 * std::size_t{t.state_count} +
                                16 * std::size_t{t.region_count} + 56 * std::size_t{t.waypoint_count} +
                                10 * std::size_t{t.extra_count})
        << t.name;
    const std::uint32_t zlib_crc = pavise_host::table_data_crc32(t);
    std::uint32_t runtime_crc = 0;
    EXPECT_EQ(pavise::check_table_integrity(t, &runtime_crc), Status::kOk) << t.name;
    EXPECT_EQ(runtime_crc, zlib_crc) << t.name;
    EXPECT_EQ(t.data_crc32, zlib_crc) << t.name;
    // And on the bytes themselves, through the runtime's buffer CRC.
    std::uint32_t buffer_crc = 0;
    ASSERT_EQ(pavise::crc32(bytes.data(), bytes.size(), &buffer_crc), Status::kOk);
    EXPECT_EQ(buffer_crc, zlib_crc) << t.name;
  }
}

// The serialisation is little-endian value by value: the first bytes are schema_version, then inputs_hash.
TEST(TableCrc, SerialisationStartsWithTheHeaderLittleEndian) {
  const pavise::Table& t = pavise::default_table();
  const std::vector<std::uint8_t> b = pavise_host::serialise_table_data(t);
  ASSERT_GE(b.size(), 12u);
  EXPECT_EQ(b[0], pavise::kTableSchemaVersion & 0xFFu);
  EXPECT_EQ(b[1] | b[2] | b[3], 0u);
  std::uint64_t h = 0;
  for (int k = 0; k < 8; ++k) h |= std::uint64_t{b[4 + static_cast<std::size_t>(k)]} << (8 * k);
  EXPECT_EQ(h, t.inputs_hash);
}

}  // namespace
