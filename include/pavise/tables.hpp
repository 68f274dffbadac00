#pragma once
//! @file tables.hpp
//! The tables committed in gen/ (one per home shield pose of the paper's Table II) and how to pick one.
//! Referencing default_table() links only the default table; find_table() links all of them.

#include <pavise/table.hpp>

#include <cstddef>

namespace pavise {
namespace tables {
extern const Table home_040;  //!< home shield pose (0.40, 0, 0.90): see gen/table_home_040.report.md
extern const Table home_050;  //!< (0.50, 0, 0.90)
extern const Table home_060;  //!< (0.60, 0, 0.90)
extern const Table home_070;  //!< (0.70, 0, 0.90)
}  // namespace tables

//! The table the demo and the firmware image use: home_070 (docs/tables.md says why).
const Table& default_table() noexcept;

//! Number of committed tables, and the i-th (in name order); nullptr past the end.
std::size_t table_count() noexcept;
const Table* table_at(std::size_t i) noexcept;
//! The table with this name (e.g. "home_050"), or nullptr.
const Table* find_table(const char* name) noexcept;

}  // namespace pavise
