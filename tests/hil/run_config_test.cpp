// Loading a scenario: the scene file's ground style decides which of the inline scene_params'
// sections are keys.
#include "hil/run_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_support.h"
#include "core/config.h"

namespace heli::hil {
namespace {

using ::testing::HasSubstr;
using namespace heli::hil::testing;

std::string AirfieldScenario(const std::string& scene_params) {
  return "seed: 1\nduration_s: 1\nscene: " + std::string(HELI_SOURCE_DIR) + "/scenes/airfield.yaml\n" + scene_params;
}

TEST(RunConfigTest, InlineSceneParamsOverrideTheSceneFilesOwnStyleSection) {
  // GIVEN the airfield scene with its runway shortened inline
  const auto dir = TempDir("run_config_style");
  WriteText(dir / "scenario.yaml", AirfieldScenario("scene_params: {ground: {airfield: {length_m: 1500}}}\n"));
  // WHEN loaded
  const RunConfig c = LoadRunConfig((dir / "scenario.yaml").string(), {});
  // THEN the style is the scene file's and the override took
  EXPECT_EQ(c.scene_params.ground.style, "airfield");
  EXPECT_EQ(c.scene_params.ground.airfield.length_m, 1500.0);
}

TEST(RunConfigTest, AnotherStylesSectionIsStillAnUnknownKey) {
  const auto dir = TempDir("run_config_other_style");
  WriteText(dir / "scenario.yaml", AirfieldScenario("scene_params: {ground: {sea: {}}}\n"));
  try {
    LoadRunConfig((dir / "scenario.yaml").string(), {});
    FAIL() << "loaded";
  } catch (const config::ConfigError& e) {
    ASSERT_FALSE(e.problems().empty());
    EXPECT_THAT(e.problems()[0], HasSubstr("scene_params.ground.sea: unknown key"));
  }
}

}  // namespace
}  // namespace heli::hil
