// A field drawn as it is asked for (scenes/lazy_field.h) against the same field drawn whole:
// over every ground style and every effect (objects and their shadows, clouds, occluders,
// motion blur, lens distortion, both parities, the sensor's noise and its 45 gray levels),
// every pixel asked for is the whole field's, and nothing beyond the tiles asked for is drawn.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "scene_test_util.h"
#include "scenes/lazy_field.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

using test_util::DownwardCamera;
using test_util::Pose;

constexpr std::uint64_t kSeed = 7;
constexpr std::uint8_t kPoison = 0xA5;  // not one of the 45 levels' outputs, nor 0 or 255

struct LazyCase {
  std::string name;
  SceneParams scene;
  ExposureMotion motion;
  FieldParity parity{FieldParity::kEven};
  TimeUs exposure_start_us{1000};
};

void PrintTo(const LazyCase& c, std::ostream* os) { *os << c.name; }

ExposureMotion Still(const CameraPose& pose) { return {pose, pose}; }

// The camera moving fast over the exposure: several sub-exposures summed.
ExposureMotion Moving(const CameraPose& start, const Eigen::Vector3d& moved_ned, double yawed_rad) {
  CameraPose end = start;
  end.p_cam_ned += moved_ned;
  end.q_cam_to_ned = Eigen::AngleAxisd(yawed_rad, Eigen::Vector3d::UnitZ()) * start.q_cam_to_ned;
  return {start, end};
}

SceneParams WithEffects(SceneParams scene) {
  scene.lighting.clouds.cover = 0.4;
  scene.lighting.clouds.scale_m = 60.0;
  ImageOccluderParams shade;
  shade.side = "right";
  shade.fraction = 0.3;
  shade.start_s = 0.0;
  shade.end_s = 100.0;
  shade.edge_softness_px = 25.0;
  shade.radiance = 0.08;
  scene.image_occluders = {shade};
  return scene;
}

std::vector<LazyCase> Cases() {
  const CameraPose hover = Pose({3.0, 4.0, -20.0}, DownwardCamera(0.3));
  std::vector<LazyCase> cases = {
      {"grass", test_util::LoadSceneFile("grass"), Still(hover)},
      {"grass_odd_field", test_util::LoadSceneFile("grass"), Still(hover), FieldParity::kOdd},
      {"airfield", test_util::LoadSceneFile("airfield"), Still(Pose({-170.0, -5.0, -60.0}, DownwardCamera(0.2)))},
      {"sea", test_util::LoadSceneFile("sea"), Still(Pose({2.0, -1.0, -30.0}, DownwardCamera(0.0))), FieldParity::kEven,
       5'000'000},
      {"urban", test_util::LoadSceneFile("urban"), Still(Pose({10.0, 20.0, -60.0}, DownwardCamera(-0.4)))},
      {"image", test_util::LoadSceneFile("image"), Still(Pose({0.0, 0.0, -20.0}, DownwardCamera(0.0)))},
      {"objects_and_shadows", test_util::LoadSceneFile("moving_target"), Still(Pose({2.0, -1.0, -15.0}, DownwardCamera(0.1)))},
      {"lifeboat", test_util::LoadSceneFile("lifeboat"), Still(Pose({0.0, 0.0, -25.0}, DownwardCamera(0.0)))},
      {"clouds_and_occluder", WithEffects(test_util::LoadSceneFile("grass")), Still(hover)},
      {"motion_blur", test_util::LoadSceneFile("grass"), Moving(hover, {0.03, 0.02, 0.0}, 0.004)},
      {"motion_blur_objects_effects", WithEffects(test_util::LoadSceneFile("moving_target")),
       Moving(Pose({2.0, -1.0, -15.0}, DownwardCamera(0.1)), {0.02, -0.03, 0.01}, -0.003), FieldParity::kOdd},
  };
  return cases;
}

// Search windows, a recall window, a patch and the border: odd sizes and places, overlapping,
// some reaching past the field.
const std::vector<PixelRect> kFirstBatch = {{37, 21, 80, 52}, {101, 60, 80, 52}, {590, 200, 80, 52},
                                            {-10, -5, 40, 30}, {700, 250, 80, 52}, {331, 117, 150, 92}};
const std::vector<PixelRect> kSecondBatch = {{120, 70, 52, 52}, {400, 3, 49, 49}, {0, 280, 756, 8}};

// The case's renderer (with the camera's effects) and its field; skipped only where EGL is missing.
class LazyFieldTest : public ::testing::TestWithParam<LazyCase> {
 protected:
  void SetUp() override {
    const LazyCase& c = GetParam();
    try {
      renderer_ = Renderer::Create(c.scene, CameraGeometry{}, kSeed, RenderBackend::kSoftware, CameraEffects{});
    } catch (const RenderError& e) {
      if (e.unavailable()) GTEST_SKIP() << "EGL unavailable: " << e.what();
      throw;
    }
    exposure_ = {c.motion, c.parity, c.exposure_start_us, c.exposure_start_us + 2000};
  }
  std::unique_ptr<Renderer> renderer_;
  FieldExposure exposure_;
};

TEST_P(LazyFieldTest, AskedPixelsAreTheWholeFieldsAndNothingElseIsDrawn) {
  const LazyCase& c = GetParam();
  Renderer* renderer = renderer_.get();
  const FieldExposure& exposure = exposure_;
  // GIVEN the field drawn whole
  const Image whole = renderer->RenderField(exposure);
  const int sub_exposures = renderer->last_sub_exposures();
  // WHEN it is drawn again as asked for, in two batches
  LazyField lazy(*renderer, exposure, kPoison);
  lazy.Ask(kFirstBatch);
  lazy.Ask(kSecondBatch);
  lazy.Ask(kFirstBatch);  // already drawn: nothing more
  EXPECT_EQ(renderer->last_sub_exposures(), sub_exposures);
  if (c.name.starts_with("motion_blur")) { EXPECT_GT(sub_exposures, 1) << "the case must blur"; }
  // THEN inside the tiles asked for every pixel is the whole field's, outside them every pixel
  // is still the poison, and what was drawn is those tiles
  const Image& drawn = lazy.image();
  const int w = whole.width, h = whole.height, t = LazyField::kTilePx;
  std::vector<bool> asked_tile(static_cast<size_t>((w + t - 1) / t) * ((h + t - 1) / t), false);
  for (const auto* batch : {&kFirstBatch, &kSecondBatch}) {
    for (const PixelRect& asked : *batch) {
      const PixelRect r = asked.ClippedTo(w, h);
      for (int v = r.y; v < r.y + r.height; ++v) {
        for (int u = r.x; u < r.x + r.width; ++u) asked_tile[static_cast<size_t>(v / t) * ((w + t - 1) / t) + u / t] = true;
      }
    }
  }
  long in_tiles = 0;
  int differ = 0, poisoned_inside = 0, drawn_outside = 0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const bool inside = asked_tile[static_cast<size_t>(v / t) * ((w + t - 1) / t) + u / t];
      const std::uint8_t got = drawn.at(v, u), want = whole.at(v, u);
      in_tiles += inside;
      if (inside) differ += got != want, poisoned_inside += got == kPoison && want != kPoison;
      if (!inside) drawn_outside += got != kPoison;
    }
  }
  EXPECT_EQ(differ, 0) << "pixels unlike the whole field's";
  EXPECT_EQ(poisoned_inside, 0);
  EXPECT_EQ(drawn_outside, 0) << "pixels drawn beyond the tiles asked for";
  EXPECT_EQ(lazy.pixels_drawn(), in_tiles);
  EXPECT_EQ(lazy.passes(), 2);
  EXPECT_LT(in_tiles, static_cast<long>(w) * h / 2);  // a windowed field, not a whole one
  EXPECT_EQ(drawn.parity, whole.parity);
  EXPECT_EQ(drawn.exposure_start_us, whole.exposure_start_us);
}

TEST_P(LazyFieldTest, AskingForEverythingIsTheWholeField) {
  const Image whole = renderer_->RenderField(exposure_);
  // WHEN a few windows are asked for first, then the whole field (a cycle that extracts)
  LazyField lazy(*renderer_, exposure_, kPoison);
  lazy.Ask(kSecondBatch);
  lazy.AskAll();
  // THEN it is the whole field, bit for bit, each pixel drawn once
  EXPECT_EQ(lazy.image().pixels, whole.pixels);
  EXPECT_EQ(lazy.pixels_drawn(), static_cast<long>(whole.width) * whole.height);
}

INSTANTIATE_TEST_SUITE_P(StylesAndEffects, LazyFieldTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<LazyCase>& info) { return info.param.name; });

}  // namespace
}  // namespace heli::scenes
