// Kept apart from table_registry.cpp so that a firmware image that asks only for the default table links only it.
// home_070: of the four homes it blocks the most §IV throws in time (`pavise simulate`, docs/results.md).
#include <pavise/tables.hpp>

namespace pavise {

const Table& default_table() noexcept { return tables::home_070; }

}  // namespace pavise
