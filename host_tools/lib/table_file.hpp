#pragma once
//! @file table_file.hpp
//! Host-side tables: a generated table written to a file instead of compiled into the image (docs/tables.md,
//! "Table files"), and loaded back by host tools (`pavise simulate --table-file`). The file holds the table's name
//! and the integrity serialisation of table_serialise.hpp (docs/tables.md, "Integrity") followed by its CRC-32, so
//! the loader rebuilds the same Table the generator checked, and validate_table + check_table_integrity (the
//! runtime's own start-up checks) decide whether it may be used. Host only.

#include <pavise/status.hpp>
#include <pavise/table.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pavise_host {

//! The file's first 8 bytes ("PVTABLE1" was the format before limit_profile, table schema 3: refused by name).
inline constexpr char kTableFileMagic[9] = "PVTABLE2";
//! Longest table name a file may carry [bytes].
inline constexpr std::uint32_t kTableFileMaxName = 64;

//! A table loaded from a file: owns its arrays; `table` points into them (so the object is neither copied nor
//! moved: it lives behind a unique_ptr).
struct LoadedTable {
  std::string name;
  std::string limit_profile;
  std::vector<std::uint32_t> cell_begin;
  std::vector<std::uint16_t> position_code, state_region;
  std::vector<pavise::TableRegion> regions;
  std::vector<double> waypoints;
  std::vector<std::uint64_t> extra_key;
  std::vector<std::uint16_t> extra_region;
  pavise::Table table{};

  LoadedTable() = default;
  LoadedTable(const LoadedTable&) = delete;
  LoadedTable& operator=(const LoadedTable&) = delete;
};

//! The bytes of a table file: magic, u32 name length, the name, u32 limit-profile length, the limit profile
//! (Table::limit_profile), u64 length of the serialisation, the serialisation
//! (serialise_table_data), u32 data_crc32; every integer little-endian. data_crc32 is recomputed here (zlib), not
//! taken from the table.
std::vector<std::uint8_t> table_file_bytes(const pavise::Table& table, const std::string& name);

//! Result of loading a table file: status kOk, or
//! - kInvalidInput: the file cannot be read, is not a table file (magic), is truncated, has bytes after its end, or
//!   announces sizes beyond the table format's caps (message says which);
//! - kTableMismatch: validate_table refuses it (another schema, robot model or shape);
//! - kTableCorrupt: check_table_integrity finds a CRC that differs from the stored one.
struct TableFileResult {
  pavise::Status status = pavise::Status::kInvalidInput;
  std::string message;
  std::unique_ptr<LoadedTable> table;  //!< set only when status == kOk
};

//! Parses a table file's bytes (see table_file_bytes) and runs the runtime's start-up checks on the result.
TableFileResult parse_table_file(const std::vector<std::uint8_t>& bytes);
//! Reads and parses the file at path.
TableFileResult load_table_file(const std::string& path);

}  // namespace pavise_host
