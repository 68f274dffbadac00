#pragma once
//! @file table_serialise.hpp
//! The generator's side of the table-integrity check: a table's constant data as the byte string docs/tables.md
//! ("Integrity") defines, and its CRC-32 by zlib. The runtime's check_table_integrity streams the same bytes through
//! its own CRC; the two implementations share nothing but the documented order.

#include <pavise/direct_goals.hpp>
#include <pavise/table.hpp>

#include <cstdint>
#include <vector>

namespace pavise_host {

//! The serialisation of the table's constant data: header scalars, then every array, each value little-endian.
//! The table must be well formed (validate_table); the counts say how many entries each array has.
std::vector<std::uint8_t> serialise_table_data(const pavise::Table& table);

//! zlib's crc32 of serialise_table_data(table): the value the generator stores in Table::data_crc32.
std::uint32_t table_data_crc32(const pavise::Table& table);

//! The serialisation of direct goal states (docs/tables.md, "Direct goal states"): schema, table CRC, window,
//! counts, then the position codes and the bitset bytes, each value little-endian.
std::vector<std::uint8_t> serialise_direct_goals(const pavise::DirectGoals& dg);
//! zlib's crc32 of serialise_direct_goals(dg): the value the generator stores in DirectGoals::data_crc32.
std::uint32_t direct_goals_data_crc32(const pavise::DirectGoals& dg);

}  // namespace pavise_host
