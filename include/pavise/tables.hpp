#pragma once
//! @file tables.hpp
//! The tables committed in gen/ (target pavise::tables: one per home configuration, see docs/tables.md) and how to
//! pick one. The registry is written by the build from the gen/table_*.cpp files present; each table is the object
//! `pavise::tables::<name>` of its file. Referencing default_table() links only the default table; find_table() and
//! table_at() link all of them.

#include <pavise/direct_goals.hpp>
#include <pavise/table.hpp>

#include <cstddef>

namespace pavise {

//! The table the demo and the firmware image use (CMake option PAVISE_DEFAULT_TABLE, default home_opt:
//! docs/tables.md says why).
const Table& default_table() noexcept;

//! Number of committed tables, and the i-th (in name order); nullptr past the end.
std::size_t table_count() noexcept;
const Table* table_at(std::size_t i) noexcept;
//! The table with this name (e.g. "home_050"), or nullptr (also for a null name).
const Table* find_table(const char* name) noexcept;

//! The direct goal states of the default table (gen/direct_<default>.cpp), or nullptr if it has none. Links only
//! that object. Pass it as PlanOptions::direct_goals.
const DirectGoals* default_direct_goals() noexcept;
//! The committed direct goal states that extend `table` (same name and Table::data_crc32), or nullptr.
const DirectGoals* find_direct_goals(const Table& table) noexcept;

}  // namespace pavise
