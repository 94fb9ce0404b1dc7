// The scene and camera files document the code's defaults: they load, validate, and say
// exactly what the structs say when left alone.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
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

// Changes every value a Visit lists (strings aside: they choose sections), so that a file
// read over the changed struct gives the same result as one read over the defaults only if
// it sets every key.
struct Perturb {
  void operator()(const char*, double& x) { x = 1.37 * x + 0.123; }
  void operator()(const char*, int& x) { x += 3; }
  void operator()(const char*, bool& x) { x = !x; }
  void operator()(const char*, std::string&) {}
  void operator()(const char*, Eigen::Vector3d& x) { x += Eigen::Vector3d(0.5, -0.25, 0.125); }
  void operator()(const char*, Eigen::Vector2d& x) { x += Eigen::Vector2d(0.5, -0.25); }
  template <class T>
  void operator()(const char*, std::vector<T>&) {}  // lists: empty by default, set or not by each file
  template <class T>
  void operator()(const char*, std::optional<T>&) {}  // unset by default, set or not by each file
  template <class T>
  void operator()(const char*, T& sub) {
    sub.Visit(*this);
  }
};

// scenes/<name>.yaml read over `start` (no validation).
SceneParams ReadOver(const std::string& name, SceneParams start) {
  config::Reader reader(config::Document::Load(kSourceDir + "/scenes/" + name + ".yaml"));
  reader.ReadRoot(start);
  return start;
}

TEST(SceneFilesTest, EveryStyleFileIsValidAndSetsEveryKey) {
  for (const char* name : {"grass", "airfield", "sea", "urban", "image"}) {
    // GIVEN scenes/<style>.yaml  WHEN loaded strictly and validated  THEN it is valid, of its style
    SceneParams loaded;
    config::Load(config::Document::Load(kSourceDir + "/scenes/" + name + ".yaml"), loaded);
    EXPECT_EQ(loaded.ground.style, name);
    // AND read over every value changed it gives the same: the file sets every key there is
    SceneParams start;
    start.ground.style = name;
    Perturb perturb;
    start.Visit(perturb);
    EXPECT_EQ(config::Writer::ToYaml(ReadOver(name, start)), config::Writer::ToYaml(loaded)) << name;
  }
}

TEST(SceneFilesTest, EverySceneFileLoadsAndValidates) {
  // GIVEN every scene file in scenes/ (the camera's aside)  WHEN loaded strictly and validated
  // THEN none has a problem, and the moving-target scenes have their target
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSourceDir + "/scenes")) {
    if (entry.path().extension() != ".yaml" || entry.path().stem() == "camera") continue;
    SceneParams loaded;
    config::Reader reader(config::Document::Load(entry.path().string()));
    EXPECT_NO_THROW(reader.ReadRoot(loaded)) << entry.path();
    EXPECT_EQ(ResolveWorld(loaded, kSourceDir + "/world"), std::vector<std::string>{}) << entry.path();
    EXPECT_EQ(loaded.Validate(), std::vector<std::string>{}) << entry.path();
    ++scenes;
    if (entry.path().stem() == "moving_target" || entry.path().stem() == "lifeboat") {
      ASSERT_FALSE(loaded.objects.empty()) << entry.path();
      EXPECT_EQ(loaded.objects.back().name, "target");
      EXPECT_EQ(loaded.boxes.size(), 1u);
    }
  }
  EXPECT_GE(scenes, 7);
}

TEST(SceneFilesTest, StyleSectionsHoldTheCodesDefaults) {
  // GIVEN the style files  WHEN loaded  THEN each style's own section is the code's default:
  // the files document the defaults, as grass.yaml does for SceneParams
  const auto load = [](const char* name) { return ReadOver(name, SceneParams{}).ground; };
  EXPECT_EQ(config::Writer::ToYaml(load("airfield").airfield), config::Writer::ToYaml(AirfieldParams{}));
  EXPECT_EQ(config::Writer::ToYaml(load("sea").sea), config::Writer::ToYaml(SeaParams{}));
  EXPECT_EQ(config::Writer::ToYaml(load("urban").urban), config::Writer::ToYaml(UrbanParams{}));
  // AND the airfield keeps the default scene's grass around its runway
  const GroundParams airfield = load("airfield");
  EXPECT_EQ(config::Writer::ToYaml(airfield.fine), config::Writer::ToYaml(GroundParams{}.fine));
  EXPECT_EQ(config::Writer::ToYaml(airfield.large), config::Writer::ToYaml(GroundParams{}.large));
}

TEST(SceneParamsTest, SectionOfAnotherStyleIsAnUnknownKey) {
  // GIVEN a grass scene with an airfield section  WHEN loaded  THEN the section is unknown
  const config::Document doc =
      config::Document::Parse("ground:\n  style: grass\n  airfield: {width_m: 30}\n", "mixed.yaml");
  SceneParams scene;
  try {
    config::Load(doc, scene);
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("ground.airfield"), std::string::npos) << e.what();
  }
  // AND the same section is read where the style is airfield
  const char* airfield = "ground:\n  style: airfield\n  airfield: {width_m: 30, threshold_stripes: 8}\n";
  config::Load(config::Document::Parse(airfield, "ok.yaml"), scene);
  EXPECT_EQ(scene.ground.airfield.width_m, 30.0);
}

TEST(SceneParamsTest, StyleSectionsReportBadValuesByTheirPaths) {
  // GIVEN one bad value in each style's section
  struct Case {
    const char* style;
    void (*spoil)(GroundParams&);
    const char* key;
  };
  const Case cases[] = {
      {"airfield", [](GroundParams& g) { g.airfield.threshold_stripes = 7; }, "ground.airfield.threshold_stripes"},
      {"airfield", [](GroundParams& g) { g.airfield.threshold_ned_m.z() = -3; }, "ground.airfield.threshold_ned_m"},
      {"airfield", [](GroundParams& g) { g.airfield.asphalt.noise_cell_m = 1e-3; }, "ground.airfield.asphalt.noise_cell_m"},
      {"airfield", [](GroundParams& g) { g.airfield.taxiway_offset_m = 20; }, "ground.airfield.taxiway_offset_m"},
      {"sea", [](GroundParams& g) { g.sea.mid.speed_mps = -1; }, "ground.sea.mid.speed_mps"},
      {"sea", [](GroundParams& g) { g.sea.glint_band = 0; }, "ground.sea.glint_band"},
      {"urban", [](GroundParams& g) { g.urban.street_jitter_m = 40; }, "ground.urban.street_jitter_m"},
      {"urban", [](GroundParams& g) { g.urban.roof_albedo_max = 0.1; }, "ground.urban.roof_albedo_max"},
      {"image", [](GroundParams& g) { g.image.image_path.clear(); }, "ground.image.image_path"},
      {"image", [](GroundParams& g) { g.image.metres_per_pixel = 0; }, "ground.image.metres_per_pixel"},
  };
  for (const Case& c : cases) {
    SceneParams scene;
    scene.ground.style = c.style;
    scene.ground.image.image_path = "ground.png";
    ASSERT_TRUE(scene.Validate().empty()) << c.style << ": the defaults are valid";
    c.spoil(scene.ground);
    // WHEN validated  THEN exactly that key is reported
    const std::vector<std::string> problems = scene.Validate();
    ASSERT_EQ(problems.size(), 1u) << c.key;
    EXPECT_EQ(problems[0].rfind(c.key, 0), 0u) << problems[0];
  }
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
  scene.far_m = 0;
  // WHEN validated  THEN every problem is reported at once, each by its full key path
  const std::vector<std::string> problems = scene.Validate();
  const char* keys[] = {"ground.style", "ground.fine.texture_px", "ground.mid.shape_max_m",
                        "ground.large.contrast", "far_m"};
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
