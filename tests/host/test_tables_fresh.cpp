// Every committed table was made from the inputs now in the repository, proven cheaply: the inputs hash of each
// host_tools/tables/*.json (table_inputs_hash, the generator's own function: the config, the URDF, the
// allowed-collision list, the robot parameters and the generator's version) equals the committed table's, both in
// its banner and, for the tables linked into the library, in Table::inputs_hash (host-side table files: in the
// loaded file's Table::inputs_hash). The full regeneration, which also
// catches a changed generator, is test_table_regen (the regression patches) and the `regen` target (all tables).
#include <gtest/gtest.h>
#include <pavise/tables.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "emit_constants.hpp"
#include "generator.hpp"
#include "table_file.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kSource = PAVISE_SOURCE_DIR;

std::vector<std::string> table_configs() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(kSource + "/host_tools/tables")) {
    if (e.path().extension() == ".json") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

pavise_host::GeneratorConfig config_of(const std::string& path) {
  return pavise_host::GeneratorConfig::from_json(nlohmann::json::parse(pavise_host::read_file_text(path)));
}

// The committed source of a table: gen/ (the shipped tables) or gen/regression/ (the regression patches).
std::string committed_source(const std::string& name) {
  for (const char* dir : {"/gen/", "/gen/regression/"}) {
    const std::string path = kSource + dir + "table_" + name + ".cpp";
    if (fs::exists(path)) return pavise_host::read_file_text(path);
  }
  return "";
}

// The hash in the banner line "// Inputs hash 0x...ull (...)"; 0 when there is none.
std::uint64_t banner_hash(const std::string& source) {
  const std::string tag = "// Inputs hash 0x";
  const std::size_t at = source.find(tag);
  if (at == std::string::npos) return 0;
  unsigned long long h = 0;
  if (std::sscanf(source.c_str() + at + tag.size(), "%16llx", &h) != 1) return 0;
  return h;
}

TEST(TablesFresh, EveryConfigMatchesItsCommittedTable) {
  const std::vector<std::string> configs = table_configs();
  ASSERT_GE(configs.size(), 6u);
  for (const std::string& path : configs) {
    const pavise_host::GeneratorConfig cfg = config_of(path);
    const std::uint64_t h = pavise_host::table_inputs_hash(cfg);
    if (cfg.output == "table_file") {
      // A host-side table: the committed file, loaded and checked like every table file, carries the hash.
      const std::string file = kSource + "/gen/table_" + cfg.name + ".pvtable";
      const pavise_host::TableFileResult r = pavise_host::load_table_file(file);
      ASSERT_EQ(r.status, pavise::Status::kOk) << r.message;
      EXPECT_EQ(r.table->table.inputs_hash, h) << file << " is stale (its inputs changed): run `regen_host_tables`";
      continue;
    }
    const std::string source = committed_source(cfg.name);
    ASSERT_FALSE(source.empty()) << path << ": no committed gen/table_" << cfg.name << ".cpp";
    EXPECT_EQ(banner_hash(source), h) << "gen/table_" << cfg.name << ".cpp is stale (its inputs changed): run the "
                                      << "`regen` target";
    if (const pavise::Table* linked = pavise::find_table(cfg.name.c_str())) {
      EXPECT_EQ(linked->inputs_hash, h) << "the linked table " << cfg.name << " is stale: run the `regen` target";
    }
  }
}

TEST(TablesFresh, EveryLinkedTableHasAConfig) {
  std::set<std::string> names;
  for (const std::string& path : table_configs()) names.insert(config_of(path).name);
  ASSERT_GT(pavise::table_count(), 0u);
  for (std::size_t i = 0; i < pavise::table_count(); ++i) {
    EXPECT_EQ(names.count(pavise::table_at(i)->name), 1u) << pavise::table_at(i)->name << " has no config";
  }
}

// The comparison above can fail: any input the hash covers changes it.
TEST(TablesFresh, TheHashSeesEveryConfigField) {
  const pavise_host::GeneratorConfig base = config_of(kSource + "/host_tools/tables/home_070.json");
  const std::uint64_t h = pavise_host::table_inputs_hash(base);
  pavise_host::GeneratorConfig c = base;
  c.seed += 1;
  EXPECT_NE(pavise_host::table_inputs_hash(c), h);
  c = base;
  c.r_max += 0.5;
  EXPECT_NE(pavise_host::table_inputs_hash(c), h);
  c = base;
  c.home_point = "wrist";
  EXPECT_NE(pavise_host::table_inputs_hash(c), h);
  c = base;
  c.other_arm = "mirrored_home";
  EXPECT_NE(pavise_host::table_inputs_hash(c), h);
  c = base;
  c.home_joints = {0.0, 0.0, 0.0, -1.0, 0.0, -1.0, 0.0};
  EXPECT_NE(pavise_host::table_inputs_hash(c), h);
  c = base;
  c.limit_profile = "urdf";
  EXPECT_NE(pavise_host::table_inputs_hash(c), h);
  c = base;
  c.threads += 1;  // not an input: the output is the same for any thread count
  EXPECT_EQ(pavise_host::table_inputs_hash(c), h);
  EXPECT_EQ(banner_hash("// Inputs hash 0x00000000000000ffull (FNV-1a 64 ...)\n"), 0xffu);
}

// The home's reading and the output kind are checked when the config is read, and only non-defaults enter the
// hash (so every table made before these keys keeps its inputs hash).
TEST(TablesFresh, HomePointAndOutputKeysAreChecked) {
  nlohmann::json j = nlohmann::json::parse(pavise_host::read_file_text(kSource + "/host_tools/tables/wrist_040.json"));
  const pavise_host::GeneratorConfig c = pavise_host::GeneratorConfig::from_json(j);
  EXPECT_EQ(c.home_point, "wrist");
  EXPECT_EQ(c.output, "table_file");
  EXPECT_EQ(c.to_json().at("home_point"), "wrist");
  pavise_host::GeneratorConfig d = c;
  d.home_point = "disc";
  d.output = "source";
  EXPECT_FALSE(d.to_json().contains("home_point"));
  EXPECT_FALSE(d.to_json().contains("output"));
  j["home_point"] = "palm";
  EXPECT_THROW(pavise_host::GeneratorConfig::from_json(j), std::runtime_error);
  j["home_point"] = "wrist";
  j["output"] = "binary";
  EXPECT_THROW(pavise_host::GeneratorConfig::from_json(j), std::runtime_error);
}

// The keys that place the arms are checked when the config is read: a bad value is an error, never a default.
TEST(TablesFresh, ArmPlacementKeysAreChecked) {
  nlohmann::json j = nlohmann::json::parse(pavise_host::read_file_text(kSource + "/host_tools/tables/home_070.json"));
  EXPECT_EQ(pavise_host::GeneratorConfig::from_json(j).other_arm, "tucked");
  j["other_arm"] = "mirrored_home";
  EXPECT_EQ(pavise_host::GeneratorConfig::from_json(j).other_arm, "mirrored_home");
  j["other_arm"] = "mirror";
  EXPECT_THROW(pavise_host::GeneratorConfig::from_json(j), std::runtime_error);
  j.erase("other_arm");
  j["home_joints"] = {0.0, 0.0, 0.0};
  EXPECT_THROW(pavise_host::GeneratorConfig::from_json(j), std::runtime_error);
  j.erase("home_joints");
  j["limit_profile"] = "";
  EXPECT_THROW(pavise_host::GeneratorConfig::from_json(j), std::runtime_error);
  j["limit_profile"] = std::string(32, 'x');
  EXPECT_THROW(pavise_host::GeneratorConfig::from_json(j), std::runtime_error);
}

}  // namespace
