// gen/pr2_constants.hpp must be exactly what the emitter gives for the committed URDF and config (the URDF is the
// single source of truth), and the emitter must refuse models the closed-form IK cannot follow.
#include "emit_constants.hpp"
#include "hash.hpp"

#include <pavise/gen/pr2_constants.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace {

const std::string kRoot = PAVISE_SOURCE_DIR;
const std::string kUrdf = kRoot + "/host_tools/robot/pr2_shield.urdf";
const std::string kConfig = kRoot + "/host_tools/robot/pr2_default.json";
const std::string kHeader = kRoot + "/gen/pr2_constants.hpp";

TEST(ConstantsFresh, CommittedHeaderMatchesTheEmitter) {
  const std::string expected = pavise_host::emit_pr2_constants(kUrdf, kConfig);
  const std::string committed = pavise_host::read_file_text(kHeader);
  EXPECT_TRUE(committed == expected)
      << "gen/pr2_constants.hpp is stale: run `cmake --build <build dir> --target regen_constants`";
}

TEST(ConstantsFresh, CompiledConstantsCarryTheInputHashes) {
  // The header this test binary was compiled against belongs to the current inputs.
  EXPECT_EQ(pavise::pr2::kUrdfHash, pavise_host::fnv1a64(pavise_host::read_file_text(kUrdf)));
  EXPECT_EQ(pavise::pr2::kConfigHash, pavise_host::fnv1a64(pavise_host::read_file_text(kConfig)));
}

// Emits from an edited copy of the URDF/config; expects a refusal mentioning `why`.
void expect_refused(const std::string& from, const std::string& to, const std::string& why, bool in_config = false) {
  std::string urdf = pavise_host::read_file_text(kUrdf);
  std::string cfg = pavise_host::read_file_text(kConfig);
  std::string& text = in_config ? cfg : urdf;
  const auto pos = text.find(from);
  ASSERT_NE(pos, std::string::npos) << from;
  text.replace(pos, from.size(), to);
  try {
    pavise_host::emit_pr2_constants_from_text(urdf, cfg, "edited.urdf", "edited.json");
    ADD_FAILURE() << "accepted: " << to;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
  }
}

TEST(ConstantsFresh, EmitterRefusesModelsTheIkCannotFollow) {
  // An origin rotation on an arm joint.
  expect_refused("<origin xyz=\"0.4 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>",
                 "<origin xyz=\"0.4 0 0\" rpy=\"0 0 0.1\"/>\n    <axis xyz=\"0 1 0\"/>", "rpy 0");
  // The elbow offset off the x axis.
  expect_refused("<origin xyz=\"0.4 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.4 0.01 0\" rpy=\"0 0 0\"/>", "along x");
  // A flipped wrist-flex axis.
  expect_refused("<origin xyz=\"0.321 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 1 0\"/>",
                 "<origin xyz=\"0.321 0 0\" rpy=\"0 0 0\"/>\n    <axis xyz=\"0 -1 0\"/>", "axis");
  // The torso height outside the soft range.
  expect_refused("\"torso_lift\": 0.2", "\"torso_lift\": 0.4", "soft limits", true);
}

TEST(ConstantsFresh, MountEditsFlowIntoTheHeader) {
  std::string urdf = pavise_host::read_file_text(kUrdf);
  const std::string from = "<origin xyz=\"0.04 0 0\" rpy=\"0 0 0\"/>";
  const auto pos = urdf.find(from);
  ASSERT_NE(pos, std::string::npos);
  urdf.replace(pos, from.size(), "<origin xyz=\"0.05 0 0\" rpy=\"0 0 0\"/>");
  const std::string text =
      pavise_host::emit_pr2_constants_from_text(urdf, pavise_host::read_file_text(kConfig), "e.urdf", "e.json");
  EXPECT_NE(text.find("kShieldMountPosition = {0.05, 0.0, 0.0}"), std::string::npos);
}

}  // namespace
