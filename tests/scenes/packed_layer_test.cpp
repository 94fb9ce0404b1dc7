// The hand-made texture filter of the field program: its mip chain and packing against direct
// computation, its level of detail against the footprint in closed form, the mid and large
// layers' baked texture against the two layers, and the level-0 shortcut against the full filter.
#include "scenes/packed_layer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/config.h"
#include "renderer_fixture.h"
#include "scenes/egl_context.h"
#include "scenes/field_pass.h"
#include "scenes/field_target.h"
#include "scenes/ground_texture.h"

namespace heli::scenes {
namespace {

cv::Mat1b Random(int rows, int cols, int seed) {
  cv::Mat1b m(rows, cols);
  cv::RNG rng(static_cast<std::uint64_t>(seed));
  rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

TEST(PackedLayerTest, MipChainHalvesToOneTexelAveragingEachSquare) {
  // GIVEN a 16 x 8 texture and a 7 x 7 one  WHEN their chains are made
  const cv::Mat1b pot = Random(8, 16, 1);
  const std::vector<cv::Mat1b> chain = MipChain(pot, true);
  // THEN the sizes halve (rounded down, at least 1) to 1 x 1, as GL's
  ASSERT_EQ(chain.size(), 5u);
  EXPECT_EQ(chain[1].size(), cv::Size(8, 4));
  EXPECT_EQ(chain[4].size(), cv::Size(1, 1));
  EXPECT_EQ(MipChain(Random(7, 7, 2), true)[1].size(), cv::Size(3, 3));
  // AND a texel of the next level is its 2 x 2 square's mean, rounded
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 8; ++x) {
      const int sum = pot(2 * y, 2 * x) + pot(2 * y, 2 * x + 1) + pot(2 * y + 1, 2 * x) + pot(2 * y + 1, 2 * x + 1);
      EXPECT_NEAR(chain[1](y, x), sum / 4.0, 0.5 + 1e-9) << x << "," << y;
    }
  }
  EXPECT_EQ(MipChain(pot, false).size(), 1u);
}

TEST(PackedLayerTest, EachTexelHoldsItsNeighbourhoodWrappedOrClamped) {
  const cv::Mat1b level = Random(4, 5, 3);
  const cv::Mat4b repeat = PackNeighbourhoods(level, LayerWrap::kRepeat);
  const cv::Mat4b clamp = PackNeighbourhoods(level, LayerWrap::kClamp);
  // inside: itself, right, below, below-right
  EXPECT_EQ(repeat(1, 2), cv::Vec4b(level(1, 2), level(1, 3), level(2, 2), level(2, 3)));
  // at the last row and column: the first ones (repeat), or the edge itself (clamp)
  EXPECT_EQ(repeat(3, 4), cv::Vec4b(level(3, 4), level(3, 0), level(0, 4), level(0, 0)));
  EXPECT_EQ(clamp(3, 4), cv::Vec4b(level(3, 4), level(3, 4), level(3, 4), level(3, 4)));
}

TEST(PackedLayerTest, LevelOfDetailIsTheTapsFootprintArea) {
  // a square footprint of 4 texels: level 2, whatever the taps
  EXPECT_NEAR(PackedLevelOfDetail(4, 0, 0, 4, 1), 2.0, 1e-12);
  EXPECT_NEAR(PackedLevelOfDetail(0, 4, 4, 0, 2), 2.0, 1e-12);
  // a field pixel's 1:2 footprint (2 x 4 texels): one tap takes its area's side, sqrt(8)
  EXPECT_NEAR(PackedLevelOfDetail(2, 0, 0, 4, 1), std::log2(std::sqrt(8.0)), 1e-12);
  // two taps along the long side each cover 2 x 2: level 1, as two frame rows filtered each
  EXPECT_NEAR(PackedLevelOfDetail(2, 0, 0, 4, 2), 1.0, 1e-12);
  // a rotated footprint: the same
  const double c = std::cos(0.7), s = std::sin(0.7);
  EXPECT_NEAR(PackedLevelOfDetail(2 * c, 2 * s, -4 * s, 4 * c, 2), 1.0, 1e-12);
}

TEST(BakedLayersTest, BakedTexelIsTheSumOfMidAndLargeAtItsCentre) {
  // GIVEN the default ground's textures and its mid and large layers baked into one
  const GroundParams ground;
  const GroundTextures textures = MakeGroundTextures(ground, 5);
  const cv::Mat1b baked = BakeCoarseLayers(ground, textures);
  ASSERT_EQ(baked.cols, 7 * ground.mid.texture_px);
  const double span = ground.mid.contrast + ground.large.contrast;
  // THEN at texel centres it decodes to GroundAlbedo's mid and large terms, to its 8 bits
  GroundParams without_fine = ground;
  without_fine.fine.contrast = 0.0;
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{513, 1200}, std::pair{3583, 3583}, std::pair{1791, 7}}) {
    const Eigen::Vector2d p_ne((y + 0.5) / baked.rows * ground.large.tile_m, (x + 0.5) / baked.cols * ground.large.tile_m);
    const double expected = GroundAlbedo(without_fine, textures, p_ne) - ground.mean_albedo;
    EXPECT_NEAR((baked(y, x) / 255.0 - 0.5) * span, expected, 0.5 / 255.0 * span + 1e-9) << x << "," << y;
  }
}

TEST(BakedLayersTest, LargeTileMustBeAWholeNumberOfMidTiles) {
  // GIVEN a grass ground whose large tile is 6.5 mid tiles  WHEN validated
  GroundParams ground;
  ground.large.tile_m = 6.5 * ground.mid.tile_m;
  const std::vector<std::string> problems = ground.Validate();
  // THEN the key is named, and why
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("large.tile_m", 0), 0u) << problems[0];
  EXPECT_NE(problems[0].find("whole number of mid.tile_m"), std::string::npos) << problems[0];
  // AND the sea, whose layers move apart, is free of it
  ground.style = "sea";
  EXPECT_TRUE(ground.Validate().empty());
}

TEST(FieldPassTest, LevelZeroShortcutGivesTheFullFiltersBits) {
  // GIVEN two field passes of the default scene, with and without the level-0 shortcut
  std::unique_ptr<EglContext> context;
  try {
    context = std::make_unique<EglContext>(RenderBackend::kSoftware);
  } catch (const RenderError& e) {
    if (e.unavailable()) GTEST_SKIP() << "EGL unavailable: " << e.what();
    throw;
  }
  context->MakeCurrent();
  const SceneParams scene;
  const CameraGeometry geometry;
  const GroundTextures textures = MakeGroundTextures(scene.ground, test_util::kSeed);
  const std::array<FieldIntrinsics, 2> k = {MakeFieldIntrinsics(geometry, FieldParity::kEven),
                                            MakeFieldIntrinsics(geometry, FieldParity::kOdd)};
  const std::optional<CameraEffects> effects = CameraEffects{};
  FieldTarget target(k[0].width_px, k[0].height_px, GL_R8);
  FieldPass quick(scene, textures, test_util::kSeed, k, effects, false, true);
  FieldPass full(scene, textures, test_util::kSeed, k, effects, false, false);
  for (const double height_m : {5.0, 20.0, 60.0}) {
    // WHEN each draws the same field
    FieldDraw draw;
    draw.pose = test_util::Pose({3.0, 4.0, -height_m}, test_util::DownwardCamera(0.3));
    draw.exposure_start_us = 1000;
    Image a, b;
    const std::vector<PixelRect> whole = {{0, 0, k[0].width_px, k[0].height_px}};
    target.Bind();
    quick.Draw(draw, whole);
    target.ReadInto(a);
    target.Bind();
    full.Draw(draw, whole);
    target.ReadInto(b);
    // THEN the bits are the same, and the shortcut was taken for the mid layer below ~70 m
    // and for the fine one only very low
    int differ = 0, worst = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
      const int d = std::abs(a.pixels[i] - b.pixels[i]);
      differ += d != 0 ? 1 : 0;
      worst = std::max(worst, d);
    }
    EXPECT_EQ(differ, 0) << height_m << " m: worst " << worst;
    EXPECT_EQ((quick.last_magnified() >> kSlotMid) & 1u, height_m < 70 ? 1u : 0u) << height_m << " m";
    EXPECT_EQ((quick.last_magnified() >> kSlotFine) & 1u, height_m < 10 ? 1u : 0u) << height_m << " m";
    EXPECT_EQ(full.last_magnified(), 0u);
  }
}

}  // namespace
}  // namespace heli::scenes
