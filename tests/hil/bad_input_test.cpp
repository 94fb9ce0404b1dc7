// Bad input gets a message naming the file and the key path, exit code 2, and no run folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_support.h"

namespace heli::hil {
namespace {

using ::testing::HasSubstr;
using namespace heli::hil::testing;

constexpr int kExitBadInput = 2;

struct BadInput {
  std::string name;
  std::string scenario_yaml;  ///< the scenario's text (or "" for a missing file)
  std::string set;            ///< a --set override, or ""
  std::string expected;       ///< what the message must contain (after the file name)
};

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.name; }

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, NamesFileAndKeyAndExitsTwoWithoutRunFolder) {
  // GIVEN a scenario with one defect
  const BadInput& c = GetParam();
  const auto dir = TempDir("bad_" + c.name);
  const auto scenario = dir / "scenario.yaml";
  if (!c.scenario_yaml.empty()) WriteText(scenario, c.scenario_yaml);
  // WHEN it is run
  const auto out = dir / "run";
  const CliResult r = RunCli("run " + scenario.string() + " --out " + out.string() +
                             (c.set.empty() ? "" : " --set " + c.set));
  // THEN the message names the file and the key, the exit code is 2, and nothing was written
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
  EXPECT_THAT(r.output, HasSubstr(c.expected));
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out.string() + ".partial"));
}

TEST(OutFolderTest, NeverReplacesAFolderThatIsNotARunFolder) {
  // GIVEN an existing folder with a user's file in it
  const auto dir = TempDir("out_folder");
  WriteText(dir / "precious.txt", "keep me");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(1));
  // WHEN a run is pointed at it
  const CliResult r = RunCli("run " + scenario.string() + " --out " + dir.string());
  // THEN it refuses with exit 2 and the file is still there
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
  EXPECT_THAT(r.output, HasSubstr("is not a heli-hil run folder"));
  EXPECT_EQ(ReadText(dir / "precious.txt"), "keep me");
}

TEST(BadSceneImageTest, MissingOrUnreadableImageNamesSceneFileAndKeyAndExitsTwo) {
  for (const bool exists : {false, true}) {
    // GIVEN a scene of the image style whose image is missing, or is no image
    const auto dir = TempDir(exists ? "bad_image_unreadable" : "bad_image_missing");
    if (exists) WriteText(dir / "ground.png", "not a PNG\n");
    const auto scene = dir / "scene.yaml";
    WriteText(scene, "ground:\n  style: image\n  image: {image_path: ground.png, metres_per_pixel: 0.1}\n");
    const auto scenario = dir / "scenario.yaml";
    WriteText(scenario, "seed: 1\nduration_s: 1\nscene: scene.yaml\n");
    // WHEN it is run, or rendered
    const auto out = dir / "run";
    const CliResult run = RunCli("run " + scenario.string() + " --out " + out.string());
    const CliResult render = RunCli("render --scene " + scene.string() + " --pose 0,0,20,0,0,0 --out " +
                                    (dir / "field.png").string());
    // THEN both name the scene file, the key and the image, exit 2, and write nothing
    const std::string expected = scene.string() + ": ground.image.image_path: '" + (dir / "ground.png").string() + "'";
    for (const CliResult* r : {&run, &render}) {
      EXPECT_EQ(r->exit_code, kExitBadInput) << r->output;
      EXPECT_THAT(r->output, HasSubstr(expected));
      EXPECT_THAT(r->output, HasSubstr(exists ? "cannot be read as an image" : "no such file"));
    }
    EXPECT_FALSE(std::filesystem::exists(out));
    EXPECT_FALSE(std::filesystem::exists(out.string() + ".partial"));
    EXPECT_FALSE(std::filesystem::exists(dir / "field.png"));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadInputTest,
    ::testing::Values(
        BadInput{"unknown_key", ShortScenario(1, "vision: {tracking: {min_peek: 0.7}}\n"), "",
                 "scenario.yaml: vision.tracking.min_peek: unknown key"},
        BadInput{"wrong_type", ShortScenario(1, "rates: {imu_hz: fast}\n"), "",
                 "scenario.yaml: rates.imu_hz: expected an integer, got 'fast'"},
        BadInput{"out_of_range_altitude", ShortScenario(1, "events: [{at_s: 0.5, altitude_m: 900}]\n"), "",
                 "scenario.yaml: events.0.altitude_m: must be in 2..500 m"},
        BadInput{"above_camera_far_limit", ShortScenario(1), "initial.altitude_m=300",
                 "scenario.yaml (with --set): initial.altitude_m: 300 m puts the camera 299 m over the ground, above "
                 "its far limit (scenes/camera.yaml geometry.far_limit_m: 120 m): a field pixel covers 0.44 x 0.86 m"},
        BadInput{"climb_above_camera_far_limit", ShortScenario(1, "events: [{at_s: 0.5, altitude_m: 150}]\n"), "",
                 "scenario.yaml: events.0.altitude_m: 150 m puts the camera 149 m over the ground"},
        BadInput{"beyond_altimeter_range", ShortScenario(1, "camera: {geometry: {far_limit_m: 1000}}\n"
                                                           "plant: {altimeter: {max_range_m: 100}}\n"),
                 "initial.altitude_m=110",
                 "initial.altitude_m: is beyond the radio altimeter's range (sim/bo105.yaml altimeter.max_range_m: 100 m)"},
        BadInput{"follow_not_a_flag", ShortScenario(1, "events: [{at_s: 0, follow_target: maybe}]\n"), "",
                 "scenario.yaml: events.0.follow_target: expected true or false, got 'maybe'"},
        BadInput{"offset_wrong_size", ShortScenario(1, "events: [{at_s: 0, offset_from_target_ne_m: [1, 2, 3]}]\n"), "",
                 "scenario.yaml: events.0.offset_from_target_ne_m: expected a list of 2 numbers"},
        BadInput{"takeoff_false", ShortScenario(1, "events: [{at_s: 0.5, takeoff: false}]\n"), "",
                 "scenario.yaml: events.0.takeoff: must be true"},
        BadInput{"takeoff_and_land", ShortScenario(1, "events: [{at_s: 0.5, takeoff: true, land: true}]\n"), "",
                 "scenario.yaml: events.0.land: cannot be in the same event as takeoff"},
        BadInput{"out_of_range", ShortScenario(1, "rates: {vision_hz: 30}\n"), "",
                 "scenario.yaml: rates.vision_hz: must divide dynamics_hz"},
        BadInput{"impossible_parameter", ShortScenario(1, "plant: {mass: {mass: -5}}\n"), "",
                 "scenario.yaml: plant.mass.mass: must be > 0"},
        BadInput{"missing_file", "", "", "scenario.yaml: file not found"},
        BadInput{"missing_scene", "seed: 1\nscene: no_such_scene.yaml\n", "", "scenario.yaml: scene: 'no_such_scene.yaml'"},
        BadInput{"unknown_metric", ShortScenario(1, "criteria: [{metric: horizontal_eror, max: 1}]\n"), "",
                 "criteria.0.metric: unknown metric 'horizontal_eror'"},
        BadInput{"bad_set", ShortScenario(1), "vision.ncc.template_width_px=wide",
                 "vision.ncc.template_width_px: expected an integer, got 'wide'"}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace heli::hil
