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

TEST(RunConfigTest, ACgOffsetSetComponentByComponentIsInTheResolvedConfiguration) {
  // GIVEN a scenario whose CG is set 0.1 m forward and 0.05 m down, component by component
  const auto dir = TempDir("run_config_cg");
  WriteText(dir / "scenario.yaml", AirfieldScenario(""));
  const RunConfig c = LoadRunConfig((dir / "scenario.yaml").string(),
                                    {"plant.mass.cg_offset_m.0=0.1", "plant.mass.cg_offset_m.2=0.05"});
  // THEN the resolved configuration holds the offset (a campaign's drawn value), loadable again
  EXPECT_THAT(ResolvedYaml(c), HasSubstr("cg_offset_m: [0.1, 0, 0.05]"));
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

std::string LifeboatScenario() {
  return "seed: 1\nduration_s: 1\nscene: " + std::string(HELI_SOURCE_DIR) + "/scenes/lifeboat.yaml\n";
}

TEST(RunConfigTest, TheScenesSeaStateAndRidingBoatAreResolvedFromWorldsTables) {
  // GIVEN the lifeboat scene (waves: SS3; its hull and hatch ride as world/boats.yaml's lifeboat)
  const auto dir = TempDir("run_config_sea");
  WriteText(dir / "scenario.yaml", LifeboatScenario());
  // WHEN loaded
  const RunConfig c = LoadRunConfig((dir / "scenario.yaml").string(), {});
  // THEN the sea has SS3's figures and the table's shape, the boat its seakeeping
  const world::SeaSpectrumParams sea = c.scene_params.waves.Spectrum();
  EXPECT_EQ(sea.significant_height_m, 0.88);
  EXPECT_EQ(sea.peak_period_s, 7.5);
  EXPECT_EQ(sea.peak_enhancement, 3.3);
  EXPECT_EQ(sea.direction_deg, 30.0);  // the scene's own
  ASSERT_TRUE(c.scene_params.boxes[0].trajectory.seakeeping);
  EXPECT_EQ(c.scene_params.boxes[0].trajectory.seakeeping->roll.natural_period_s, 3.0);
  // AND a figure given wins over the named state's; the resolved configuration reloads as itself
  const RunConfig ss3_higher = LoadRunConfig((dir / "scenario.yaml").string(), {"scene_params.waves.significant_height_m=1.2"});
  EXPECT_EQ(ss3_higher.scene_params.waves.Spectrum().significant_height_m, 1.2);
  EXPECT_EQ(ss3_higher.scene_params.waves.Spectrum().peak_period_s, 7.5);
  WriteText(dir / "config.yaml", ResolvedYaml(c));
  EXPECT_EQ(ResolvedYaml(LoadRunConfig((dir / "config.yaml").string(), {})), ResolvedYaml(c));
  // AND another state named by the scenario is that state's
  const RunConfig ss5 = LoadRunConfig((dir / "scenario.yaml").string(), {"scene_params.waves.sea_state=SS5"});
  EXPECT_EQ(ss5.scene_params.waves.Spectrum().significant_height_m, 3.25);
}

}  // namespace
}  // namespace heli::hil
