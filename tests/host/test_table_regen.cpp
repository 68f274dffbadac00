// The committed regression tables are exactly what the generator produces now, for one thread and for two: a patch
// with the shipped lattice metric (and extra goal states), a patch with the paper's joint-space metric, the direct
// left-arm patch, and a patch with direct goal states.
#include <gtest/gtest.h>

#include <string>

#include "emit_constants.hpp"
#include "generator.hpp"

namespace {

const std::string kConfig = "host_tools/tables/patch.json";
const std::string kJointConfig = "host_tools/tables/patch_joint.json";

std::string regenerate(int threads, const std::string& config = kConfig) {
  pavise_host::GeneratorConfig cfg = pavise_host::GeneratorConfig::from_json(
      nlohmann::json::parse(pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/" + config)));
  cfg.threads = threads;
  const pavise_host::GeneratedTable t = pavise_host::generate_table(cfg, false);
  return pavise_host::emit_table_source(t, config);
}

TEST(TableRegen, PatchIsByteIdenticalToTheCommittedCopy) {
  const std::string committed =
      pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/gen/regression/table_patch.cpp");
  const std::string one = regenerate(1);
  EXPECT_TRUE(one == committed) << "gen/regression/table_patch.cpp is stale: run the `regen` target";
  const std::string two = regenerate(2);
  EXPECT_TRUE(two == one) << "the output depends on the thread count";
}

// The paper's heuristic (generation re-verifies every covered state through the runtime's lookup and its greedy walk
// with the table's own kJoint heuristic, so this also proves the runtime walks joint-metric tables).
TEST(TableRegen, JointMetricPatchIsByteIdenticalToTheCommittedCopy) {
  const std::string committed =
      pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/gen/regression/table_patch_joint.cpp");
  const std::string one = regenerate(1, kJointConfig);
  EXPECT_NE(one.find("Metric::kJoint"), std::string::npos);
  EXPECT_TRUE(one == committed) << "gen/regression/table_patch_joint.cpp is stale: run the `regen` target";
  EXPECT_TRUE(regenerate(2, kJointConfig) == one) << "the output depends on the thread count";
}

// The direct left-arm patch (the proof of the mirror, tests/host/test_left_patch.cpp), one thread.
TEST(TableRegen, LeftArmPatchIsByteIdenticalToTheCommittedCopy) {
  const std::string committed =
      pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/gen/regression/table_patch_left.cpp");
  EXPECT_TRUE(regenerate(1, "host_tools/tables/patch_left.json") == committed)
      << "gen/regression/table_patch_left.cpp is stale: run the `regen` target";
}

// The patch with direct goal states: the table and gen/regression/direct_patch_direct.cpp, one thread (the committed
// copies were written with two).
TEST(TableRegen, DirectGoalStatesAreByteIdenticalToTheCommittedCopies) {
  const std::string config = "host_tools/tables/patch_direct.json";
  pavise_host::GeneratorConfig cfg = pavise_host::GeneratorConfig::from_json(
      nlohmann::json::parse(pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/" + config)));
  cfg.threads = 1;
  const pavise_host::GeneratedTable t = pavise_host::generate_table(cfg, false);
  EXPECT_TRUE(pavise_host::emit_table_source(t, config) ==
              pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/gen/regression/table_patch_direct.cpp"))
      << "gen/regression/table_patch_direct.cpp is stale: run the `regen` target";
  EXPECT_TRUE(pavise_host::emit_direct_source(t, config) ==
              pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/gen/regression/direct_patch_direct.cpp"))
      << "gen/regression/direct_patch_direct.cpp is stale: run the `regen` target";
}

TEST(TableRegen, AChangedInputChangesTheTable) {
  // The comparison above can fail: a different seed order gives different bytes (at least the hash). Compared with
  // the committed copy, which the first test shows regenerate(1) equals (a second generation would add nothing).
  pavise_host::GeneratorConfig cfg = pavise_host::GeneratorConfig::from_json(
      nlohmann::json::parse(pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/" + kConfig)));
  cfg.seed += 1;
  const std::string changed = pavise_host::emit_table_source(pavise_host::generate_table(cfg, false), kConfig);
  EXPECT_NE(changed, pavise_host::read_file_text(std::string(PAVISE_SOURCE_DIR) + "/gen/regression/table_patch.cpp"));
}

}  // namespace
