// The scene and camera files document the code's defaults: they load, validate, and say
// exactly what the structs say when left alone.
#include <gtest/gtest.h>

#include <string>

#include "core/camera_model.h"
#include "core/config.h"
#include "scenes/camera_sensor.h"
#include "scenes/scene_params.h"

namespace heli::scenes {
namespace {

const std::string kSourceDir = HELI_SOURCE_DIR;

TEST(SceneFilesTest, GrassSceneIsTheDefaultScene) {
  // GIVEN scenes/grass.yaml  WHEN loaded (strictly: unknown keys are errors) and validated
  SceneParams loaded;
  loaded.brightness = -1;  // so that a key the file fails to set shows up below
  config::Load(config::Document::Load(kSourceDir + "/scenes/grass.yaml"), loaded);
  // THEN it is exactly SceneParams' defaults, every key included
  EXPECT_EQ(config::Writer::ToYaml(loaded), config::Writer::ToYaml(SceneParams{}));
}

TEST(SceneFilesTest, CameraFileHoldsTheDefaultGeometryAndEffects) {
  // GIVEN scenes/camera.yaml  WHEN its two sections are loaded and validated
  const config::Document doc = config::Document::Load(kSourceDir + "/scenes/camera.yaml");
  CameraEffects effects;
  effects.gray_levels = 2;  // so that a key the file fails to set shows up below
  CameraGeometry geometry;
  config::Load(doc, effects, "effects");
  config::Load(doc, geometry, "geometry");
  // THEN they are the code's defaults
  EXPECT_EQ(config::Writer::ToYaml(effects), config::Writer::ToYaml(CameraEffects{}));
  EXPECT_EQ(config::Writer::ToYaml(geometry), config::Writer::ToYaml(CameraGeometry{}));
}

TEST(SceneParamsTest, ValidateReportsEveryBadValueByItsPath) {
  // GIVEN a scene with a bad value at each level
  SceneParams scene;
  scene.ground.style = "gravel";
  scene.ground.fine.texture_px = 1000;
  scene.ground.mid.shape_max_m = 0.1;  // below shape_min_m
  scene.ground.large.contrast = 2;
  scene.near_m = 0;
  // WHEN validated  THEN every problem is reported at once, each by its full key path
  const std::vector<std::string> problems = scene.Validate();
  const char* keys[] = {"ground.style", "ground.fine.texture_px", "ground.mid.shape_max_m",
                        "ground.large.contrast", "near_m"};
  ASSERT_EQ(problems.size(), 5u);
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(problems[i].rfind(keys[i], 0), 0u) << problems[i];
  EXPECT_NE(problems[0].find("grass"), std::string::npos) << "names what is expected";
  EXPECT_TRUE(SceneParams{}.Validate().empty());
}

TEST(SceneParamsTest, UnknownKeyInASceneFileIsAnError) {
  // GIVEN a scene with a misspelt key  WHEN loaded  THEN a ConfigError names its path
  const config::Document doc = config::Document::Parse("ground:\n  fine:\n    tile_mm: 3\n", "bad.yaml");
  SceneParams scene;
  try {
    config::Load(doc, scene);
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ground.fine.tile_mm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace heli::scenes
