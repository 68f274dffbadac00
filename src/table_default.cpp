// Kept apart from table_registry.cpp so that a firmware image that asks only for the default table links only it.
#include <pavise/tables.hpp>

namespace pavise {

const Table& default_table() noexcept { return tables::home_060; }

}  // namespace pavise
