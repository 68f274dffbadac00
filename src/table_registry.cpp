#include <pavise/tables.hpp>

namespace pavise {
namespace {
const Table* const kTables[] = {&tables::home_040, &tables::home_050, &tables::home_060, &tables::home_070};
constexpr std::size_t kTableCount = sizeof(kTables) / sizeof(kTables[0]);

bool same(const char* a, const char* b) noexcept {
  for (std::size_t i = 0; i < 64; ++i) {  // bounded: table names are short identifiers
    if (a[i] != b[i]) return false;
    if (a[i] == '\0') return true;
  }
  return false;
}
}  // namespace

std::size_t table_count() noexcept { return kTableCount; }

const Table* table_at(std::size_t i) noexcept { return i < kTableCount ? kTables[i] : nullptr; }

const Table* find_table(const char* name) noexcept {
  if (name == nullptr) return nullptr;
  for (std::size_t i = 0; i < kTableCount; ++i) {  // bounded: kTableCount
    if (same(kTables[i]->name, name)) return kTables[i];
  }
  return nullptr;
}

}  // namespace pavise
