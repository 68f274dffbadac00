// Host-side table files (host_tools/lib/table_file.hpp): a compiled table written to a file and loaded back is the
// same table (the same serialisation byte for byte, the same plans), and every damaged file is refused with a clear
// status and message, never loaded: not a table file, truncated anywhere, trailing bytes, sizes beyond the caps
// (kInvalidInput), another schema (kTableMismatch, from validate_table), any flipped data byte (kTableCorrupt, from
// check_table_integrity).
#include <gtest/gtest.h>
#include <pavise/planner.hpp>
#include <pavise/table.hpp>
#include <pavise/tables.hpp>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "table_file.hpp"
#include "table_serialise.hpp"
#include "throws.hpp"

namespace {

using pavise::Status;
using pavise_host::parse_table_file;
using pavise_host::table_file_bytes;

// Offset of the serialisation inside a file: magic 8, name length 4, the name, profile length 4, the profile, data
// length 8.
std::size_t data_offset(const std::string& name) {
  return 8 + 4 + name.size() + 4 + std::string(pavise::default_table().limit_profile).size() + 8;
}
// The serialisation's header (test_table_crc): schema 4, three hashes 24, home_shield 48, home_joints 56, other_arm
// 1 and its joints 56, seven axes of 33, metric 1, weights 28, tie_tolerance and r_max 16, goal region 116, nine
// counts 36.
constexpr std::size_t kHeaderBytes = 4 + 24 + 48 + 56 + 1 + 56 + 7 * 33 + 1 + 28 + 16 + 116 + 36;

TEST(TableFile, RoundTripGivesTheSameTableAndTheSamePlans) {
  const pavise::Table& t = pavise::default_table();
  const std::vector<std::uint8_t> bytes = table_file_bytes(t, t.name);
  const pavise_host::TableFileResult r = parse_table_file(bytes);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  const pavise::Table& l = r.table->table;
  EXPECT_STREQ(l.name, t.name);
  EXPECT_STREQ(l.limit_profile, t.limit_profile);
  EXPECT_EQ(l.data_crc32, t.data_crc32);
  // The reader mirrors the writer: re-serialising the loaded table gives the file back.
  EXPECT_EQ(table_file_bytes(l, l.name), bytes);
  EXPECT_EQ(pavise_host::serialise_table_data(l), pavise_host::serialise_table_data(t));
  // And it plans exactly as the compiled one.
  pavise_host::ThrowSampler sampler(7);
  static pavise::Plan a, b;
  int planned = 0;
  for (int k = 0; k < 60; ++k) {
    const pavise_host::Throw th = sampler.next();
    pavise::plan_block(t, th.start, pavise::PlanOptions{}, &a);
    pavise::plan_block(l, th.start, pavise::PlanOptions{}, &b);
    ASSERT_EQ(a.status, b.status) << k;
    ASSERT_EQ(a.has_plan, b.has_plan) << k;
    if (!a.has_plan) continue;
    ++planned;
    EXPECT_EQ(a.execution_time, b.execution_time) << k;
    EXPECT_EQ(a.goal_state.key(), b.goal_state.key()) << k;
    EXPECT_EQ(a.trajectory.waypoints.size(), b.trajectory.waypoints.size()) << k;
  }
  EXPECT_GT(planned, 20);
}

TEST(TableFile, LoadsFromDiskAndReportsAMissingFile) {
  const pavise::Table& t = pavise::default_table();
  const std::vector<std::uint8_t> bytes = table_file_bytes(t, "from_disk");
  const std::string path = testing::TempDir() + "/pavise_test_table.pvtable";
  {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  const pavise_host::TableFileResult r = pavise_host::load_table_file(path);
  ASSERT_EQ(r.status, Status::kOk) << r.message;
  EXPECT_STREQ(r.table->table.name, "from_disk");
  std::remove(path.c_str());
  const pavise_host::TableFileResult missing = pavise_host::load_table_file(path);
  EXPECT_EQ(missing.status, Status::kInvalidInput);
  EXPECT_NE(missing.message.find("cannot open"), std::string::npos) << missing.message;
  EXPECT_EQ(missing.table, nullptr);
}

TEST(TableFile, RefusesWhatIsNotATableFile) {
  const std::vector<std::uint8_t> empty;
  EXPECT_EQ(parse_table_file(empty).status, Status::kInvalidInput);
  std::vector<std::uint8_t> b = table_file_bytes(pavise::default_table(), "x");
  b[0] = 'Q';
  const pavise_host::TableFileResult r = parse_table_file(b);
  EXPECT_EQ(r.status, Status::kInvalidInput);
  EXPECT_NE(r.message.find("not a pavise table file"), std::string::npos) << r.message;
  // The older format (schema 3, no limit_profile) is named as such.
  std::vector<std::uint8_t> old = table_file_bytes(pavise::default_table(), "x");
  old[7] = '1';
  const pavise_host::TableFileResult o = parse_table_file(old);
  EXPECT_EQ(o.status, Status::kTableMismatch);
  EXPECT_NE(o.message.find("older format"), std::string::npos) << o.message;
}

TEST(TableFile, RefusesTruncatedFilesAndTrailingBytesAtEveryLength) {
  const std::vector<std::uint8_t> good = table_file_bytes(pavise::default_table(), "x");
  // Every cut inside the magic, the name and the header, then a spread of cuts through the arrays.
  std::vector<std::size_t> cuts;
  for (std::size_t n = 0; n < data_offset("x") + kHeaderBytes + 40; ++n) cuts.push_back(n);
  for (std::size_t n = kHeaderBytes + 40; n < good.size(); n += good.size() / 97) cuts.push_back(n);
  cuts.push_back(good.size() - 1);
  for (std::size_t n : cuts) {
    const std::vector<std::uint8_t> cut(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n));
    const pavise_host::TableFileResult r = parse_table_file(cut);
    EXPECT_EQ(r.status, Status::kInvalidInput) << n;
    EXPECT_FALSE(r.message.empty()) << n;
    EXPECT_EQ(r.table, nullptr) << n;
  }
  std::vector<std::uint8_t> longer = good;
  longer.push_back(0);
  EXPECT_EQ(parse_table_file(longer).status, Status::kInvalidInput);
}

TEST(TableFile, RefusesAnotherSchemaAndCountsBeyondTheCaps) {
  const pavise::Table& t = pavise::default_table();
  const std::size_t at = data_offset("x");
  {
    std::vector<std::uint8_t> b = table_file_bytes(t, "x");
    b[at] = static_cast<std::uint8_t>(b[at] + 1);  // schema_version, the first header scalar
    const pavise_host::TableFileResult r = parse_table_file(b);
    EXPECT_EQ(r.status, Status::kTableMismatch) << r.message;
    EXPECT_NE(r.message.find("validate_table"), std::string::npos) << r.message;
  }
  {
    // state_count (the second of the nine counts at the header's end) set to 2^31: refused before any allocation.
    std::vector<std::uint8_t> b = table_file_bytes(t, "x");
    const std::size_t state_count = at + kHeaderBytes - 36 + 4;
    for (int k = 0; k < 4; ++k) b[state_count + static_cast<std::size_t>(k)] = k == 3 ? 0x80 : 0x00;
    const pavise_host::TableFileResult r = parse_table_file(b);
    EXPECT_EQ(r.status, Status::kInvalidInput) << r.message;
    EXPECT_NE(r.message.find("caps"), std::string::npos) << r.message;
  }
}

TEST(TableFile, EveryFlippedDataByteIsCaughtByTheIntegrityCheck) {
  const pavise::Table& t = pavise::default_table();
  const std::vector<std::uint8_t> good = table_file_bytes(t, "x");
  const std::size_t first = data_offset("x") + kHeaderBytes;  // past the header: array bytes only
  int refused = 0, tried = 0;
  for (std::size_t at = first; at + 4 < good.size(); at += (good.size() - first) / 53) {
    std::vector<std::uint8_t> b = good;
    b[at] ^= 0x10;
    const pavise_host::TableFileResult r = parse_table_file(b);
    ++tried;
    refused += r.status == Status::kTableCorrupt || r.status == Status::kTableMismatch;
    EXPECT_NE(r.status, Status::kOk) << at;
  }
  EXPECT_EQ(refused, tried);
  // A flipped stored CRC itself.
  std::vector<std::uint8_t> b = good;
  b[b.size() - 1] ^= 0x01;
  EXPECT_EQ(parse_table_file(b).status, Status::kTableCorrupt);
}

}  // namespace
