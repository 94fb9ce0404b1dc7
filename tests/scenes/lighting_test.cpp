// The scene's light: brightness schedule, sun geometry, cloud cover and drift, object shadows,
// against closed forms and the camera model.
#include "scenes/lighting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/rotation.h"
#include "renderer_fixture.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

TEST(LightingTest, BrightnessChangesAreLinearBetweenTheirTimesAndHeldOutside) {
  LightingParams l;
  EXPECT_EQ(l.BrightnessFactorAt(12.0), 1.0);
  l.brightness_changes = {{10.0, 1.0}, {20.0, 0.5}, {30.0, 0.8}};
  EXPECT_EQ(l.BrightnessFactorAt(0.0), 1.0);
  EXPECT_DOUBLE_EQ(l.BrightnessFactorAt(15.0), 0.75);
  EXPECT_DOUBLE_EQ(l.BrightnessFactorAt(25.0), 0.65);
  EXPECT_EQ(l.BrightnessFactorAt(99.0), 0.8);
  l.brightness_changes = {{10.0, 1.0}, {5.0, 0.5}};
  const auto problems = l.Validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("brightness_changes.1.at_s"), std::string::npos);
}

TEST(LightingTest, ShadowsFallAwayFromTheSunByHeightOverTanElevation) {
  LightingParams l;
  l.sun_azimuth_deg = 135.0;  // south-east
  l.sun_elevation_deg = 30.0;
  const Eigen::Vector2d offset = l.ShadowOffsetPerMetre();
  // north-west, 1 / tan(30 deg) = 1.732 m per metre of height
  EXPECT_NEAR(offset.norm(), 1.0 / std::tan(Rad(30.0)), 1e-12);
  EXPECT_NEAR(offset.x(), -offset.y(), 1e-12);
  EXPECT_GT(offset.x(), 0.0);
}

TEST(LightingTest, CloudTextureShadowsTheCoverShare) {
  CloudParams c;
  c.cover = 0.35;
  double tile_m = 0;
  const cv::Mat1b shadow = MakeCloudShadowTexture(c, 9, &tile_m);
  ASSERT_FALSE(shadow.empty());
  EXPECT_EQ(tile_m, 8.0 * c.scale_m);
  const double half_or_more = cv::countNonZero(shadow >= 128) / static_cast<double>(shadow.total());
  EXPECT_NEAR(half_or_more, c.cover, 2.0 / 256);  // the quantile threshold, to a texel row
  c.cover = 0.0;
  EXPECT_TRUE(MakeCloudShadowTexture(c, 9, &tile_m).empty());
}

class LightRenderTest : public test_util::RendererFixture {};

cv::Mat1f Ratio(const Image& lit, const Image& plain) {
  cv::Mat1f a = test_util::ToFloat(lit), b = test_util::ToFloat(plain), r;
  cv::divide(a, cv::max(b, 1.0f), r);
  return r;
}

TEST_F(LightRenderTest, BrightnessChangeScalesTheField) {
  // GIVEN the light dimming to 0.5 between 10 and 20 s
  SceneParams scene;
  scene.lighting.brightness_changes = {{10.0, 1.0}, {20.0, 0.5}};
  const auto dim = Renderer::Create(scene, CameraGeometry{}, test_util::kSeed, RenderBackend::kSoftware);
  // WHEN a field is exposed at 15 s
  const Image lit = dim->RenderField(test_util::kDown20m, FieldParity::kEven, 14'999'000, 15'001'000);
  const Image plain = renderer_->RenderField(test_util::kDown20m, FieldParity::kEven, 14'999'000, 15'001'000);
  // THEN every pixel is 0.75 times the steady light's, to the 8-bit rounding
  double worst = 0;
  for (size_t i = 0; i < lit.pixels.size(); ++i) worst = std::max(worst, std::abs(lit.pixels[i] - 0.75 * plain.pixels[i]));
  EXPECT_LE(worst, 1.0);
}

TEST_F(LightRenderTest, CloudShadowsDriftWithTheWindAndKeepTheAmbientLight) {
  // GIVEN clouds over half the ground drifting 5 m/s north, seen from 150 m through a pinhole
  // lens (a distorting one shrinks the pattern's shift by ~1.5 % toward the edges)
  SceneParams scene;
  scene.lighting.clouds.cover = 0.5;
  scene.lighting.clouds.scale_m = 60.0;
  scene.lighting.clouds.velocity_ne_mps = Eigen::Vector2d(5.0, 0.0);
  CameraGeometry pinhole;
  pinhole.distortion = LensDistortion{};
  const auto cloudy = Renderer::Create(scene, pinhole, test_util::kSeed, RenderBackend::kSoftware);
  const auto clear = Renderer::Create(SceneParams{}, pinhole, test_util::kSeed, RenderBackend::kSoftware);
  const CameraPose high = test_util::Pose({0.0, 0.0, -150.0}, test_util::DownwardCamera(0.0));
  const auto light_at = [&](TimeUs t_us) {
    return Ratio(cloudy->RenderField(high, FieldParity::kEven, t_us, t_us + 2000),
                 clear->RenderField(high, FieldParity::kEven, t_us, t_us + 2000));
  };
  // WHEN the light (cloudy over clear) is taken at 0 s and 2 s
  const cv::Mat1f l0 = light_at(0), l2 = light_at(2'000'000);
  // THEN it stays within ambient..1, part of the ground in shadow
  double lo = 0, hi = 0;
  cv::minMaxLoc(l0, &lo, &hi);
  EXPECT_GT(lo, scene.lighting.ambient_fraction - 0.03);
  EXPECT_LT(hi, 1.03);
  EXPECT_LT(lo, 0.5);
  // AND the pattern moved north by 10 m: up the image by 10 m x fy / 150 m field rows
  const FieldIntrinsics k = MakeFieldIntrinsics(pinhole, FieldParity::kEven);
  const test_util::ShiftFit fit = test_util::MeasureShift(l0, l2);
  constexpr double kDriftTolPx = 0.2;  // the 8-bit ratio's noise on a smooth pattern
  EXPECT_NEAR(fit.shift_px.y, -10.0 * k.fy_px / 150.0, kDriftTolPx);
  EXPECT_NEAR(fit.shift_px.x, 0.0, kDriftTolPx);
}

}  // namespace
}  // namespace heli::scenes
