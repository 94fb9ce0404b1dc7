// The CCD and frame grabber stage of the field program (field_shader.h) against its model in
// closed form: flat scenes of known radiance through the renderer, the statistics of what
// comes out compared with gain, shot and read noise, cos^4 vignetting and the gray-level table.
#include "scenes/camera_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "core/config.h"
#include "renderer_fixture.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

constexpr std::uint64_t kSeed = 11;
const CameraGeometry kGeometry{};

// A ground of one albedo filling the view: radiance `dn` / 255 at every pixel.
SceneParams Flat(double dn) {
  SceneParams scene;
  scene.ground.fine.contrast = 0.0;
  scene.ground.mid.contrast = 0.0;
  scene.ground.large.contrast = 0.0;
  scene.ground.mean_albedo = dn / 255.0;
  return scene;
}

// Effects with noise as small as the model allows (1e7 electrons: shot noise <= 0.08 DN).
CameraEffects Quiet() {
  CameraEffects e;
  e.full_well_electrons = 1e7;
  e.read_noise_dn = 0.0;
  e.vignetting = 0.0;
  return e;
}

class CameraSensorTest : public ::testing::Test {
 protected:
  // The field of `scene` through `effects`, exposed from `start_us` (skips without EGL).
  static Image Expose(const SceneParams& scene, const CameraEffects& effects, std::uint64_t seed = kSeed,
                      TimeUs start_us = 1000, FieldParity parity = FieldParity::kEven) {
    const auto renderer = Renderer::Create(scene, kGeometry, seed, RenderBackend::kSoftware, effects);
    return renderer->RenderField(test_util::kDown20m, parity, start_us, start_us + 2000);
  }
  void SetUp() override {
    try {
      Renderer::Create(Flat(0), kGeometry, kSeed, RenderBackend::kSoftware, Quiet());
    } catch (const RenderError& e) {
      if (e.unavailable()) GTEST_SKIP() << "EGL unavailable: " << e.what();
      throw;
    }
  }
};

void MeanAndStd(const Image& image, double* mean, double* stddev) {
  double sum = 0, sum_sq = 0;
  for (const std::uint8_t p : image.pixels) {
    sum += p;
    sum_sq += static_cast<double>(p) * p;
  }
  const double n = static_cast<double>(image.pixels.size());
  *mean = sum / n;
  *stddev = std::sqrt(sum_sq / n - *mean * *mean);
}

TEST(GrayLevelLutTest, Has45LevelsFromBlackToWhite) {
  // GIVEN the paper's 45 gray levels  WHEN the frame grabber's table is built
  const auto lut = GrayLevelLut(45);
  // THEN it is monotone with exactly 45 outputs, 0 and 255 among them
  const std::set<std::uint8_t> levels(lut.begin(), lut.end());
  EXPECT_EQ(levels.size(), 45u);
  EXPECT_EQ(*levels.begin(), 0);
  EXPECT_EQ(*levels.rbegin(), 255);
  for (size_t i = 1; i < lut.size(); ++i) EXPECT_GE(lut[i], lut[i - 1]) << i;
}

TEST_F(CameraSensorTest, EveryInputDnGoesThroughTheTable) {
  for (const int levels : {45, 16, 256}) {
    const auto lut = GrayLevelLut(levels);
    for (const int dn : {0, 1, 5, 6, 50, 127, 128, 200, 250, 254, 255}) {
      // GIVEN a flat field of `dn` and quiet effects with `levels` gray levels
      CameraEffects e = Quiet();
      e.gray_levels = levels;
      // WHEN exposed  THEN every pixel is the table's entry for dn
      const Image out = Expose(Flat(dn), e);
      const std::set<std::uint8_t> values(out.pixels.begin(), out.pixels.end());
      ASSERT_EQ(values.size(), 1u) << dn;
      EXPECT_EQ(*values.begin(), lut[static_cast<size_t>(dn)]) << "dn " << dn << ", " << levels << " levels";
    }
  }
}

TEST_F(CameraSensorTest, ExposedRampHas45DistinctLevels) {
  // GIVEN the image style showing a ramp over all 256 values wider than the view (fill black)
  const std::string path = (std::filesystem::temp_directory_path() / "heli_camera_sensor_ramp.png").string();
  cv::Mat1b ramp(4, 256);
  for (int c = 0; c < 256; ++c) ramp.col(c).setTo(c);
  ASSERT_TRUE(cv::imwrite(path, ramp));
  SceneParams scene;
  scene.ground.style = "image";
  scene.ground.image.image_path = path;
  scene.ground.image.metres_per_pixel = 0.06;  // 15 m of ramp in the 22 m wide view
  scene.ground.image.origin_ned_m = test_util::kDown20m.p_cam_ned.cwiseProduct(Eigen::Vector3d(1, 1, 0)) -
                                    Eigen::Vector3d(0, 7.5, 0);
  scene.ground.image.fill_albedo = 0.0;
  // WHEN exposed with the default 45 levels (quiet noise)
  const Image out = Expose(scene, Quiet());
  // THEN exactly 45 distinct values come out, 0 and 255 among them
  const std::set<std::uint8_t> values(out.pixels.begin(), out.pixels.end());
  EXPECT_EQ(values.size(), 45u);
  EXPECT_EQ(*values.begin(), 0);
  EXPECT_EQ(*values.rbegin(), 255);
  std::filesystem::remove(path);
}

TEST_F(CameraSensorTest, FlatFieldNoiseMatchesTheShotAndReadNoiseModel) {
  struct Case {
    double radiance_dn, gain, full_well_electrons, read_noise_dn;
  };
  const Case cases[] = {{100, 2.0, 20000, 1.5}, {50, 1.0, 20000, 0.0}, {200, 1.0, 20000, 0.0}, {120, 1.0, 1e6, 3.0}};
  for (const Case& c : cases) {
    // GIVEN a flat field, no vignetting, an identity lookup table
    CameraEffects e;
    e.gain = c.gain;
    e.full_well_electrons = c.full_well_electrons;
    e.read_noise_dn = c.read_noise_dn;
    e.vignetting = 0.0;
    e.gray_levels = 256;
    // WHEN exposed
    double mean = 0, stddev = 0;
    MeanAndStd(Expose(Flat(c.radiance_dn), e), &mean, &stddev);
    // THEN mean = gain * signal and variance = gain^2 * signal / (e-/DN) + read^2 + 1/12
    // (the last term: rounding to integer DN)
    const double electrons_per_dn = c.full_well_electrons / 255.0;
    const double expected_std = std::sqrt(c.gain * c.gain * c.radiance_dn / electrons_per_dn +
                                          c.read_noise_dn * c.read_noise_dn + 1.0 / 12.0);
    constexpr double kRelStdTolerance = 0.03;  // 218k samples: sampling error ~0.2 %; rounding model ~1 %
    constexpr double kMeanToleranceDn = 0.05;  // sampling error of the mean ~0.006 DN
    EXPECT_NEAR(stddev, expected_std, kRelStdTolerance * expected_std) << "radiance " << c.radiance_dn;
    EXPECT_NEAR(mean, c.gain * c.radiance_dn, kMeanToleranceDn) << "radiance " << c.radiance_dn;
  }
}

TEST_F(CameraSensorTest, NoiseIsGaussianAndIndependentFromPixelToPixelAndFieldToField) {
  // GIVEN strong read noise only (8 DN rms) on a mid-gray flat field, identity table
  CameraEffects e = Quiet();
  e.read_noise_dn = 8.0;
  e.gray_levels = 256;
  const Image a = Expose(Flat(128), e, kSeed, 1000), b = Expose(Flat(128), e, kSeed, 21000);
  // THEN neighbours (right, below) and the next field's same pixel are uncorrelated, and
  // the tails hold the model's share: 8 g rounded reaches |x| >= 17 (g beyond ~2.06) with
  // 3.60 % for the sum of four bytes (a Gaussian: 3.92 %)
  double right = 0, below = 0, next = 0, var = 0;
  int tails = 0, n = 0;
  for (int v = 0; v + 1 < a.height; ++v) {
    for (int u = 0; u + 1 < a.width; ++u) {
      const double x = a.at(v, u) - 128.0;
      right += x * (a.at(v, u + 1) - 128.0);
      below += x * (a.at(v + 1, u) - 128.0);
      next += x * (b.at(v, u) - 128.0);
      var += x * x;
      tails += std::abs(x) > 16.0 ? 1 : 0;
      ++n;
    }
  }
  constexpr double kMaxCorrelation = 0.01;  // 216k pairs: sampling error 0.002
  EXPECT_LT(std::abs(right / var), kMaxCorrelation);
  EXPECT_LT(std::abs(below / var), kMaxCorrelation);
  EXPECT_LT(std::abs(next / var), kMaxCorrelation);
  EXPECT_NEAR(static_cast<double>(tails) / n, 0.0360, 0.0025);  // sampling error 0.0004
}

TEST_F(CameraSensorTest, VignettingFollowsCos4OfTheOffAxisAngle) {
  // GIVEN full cos^4 vignetting and a flat field of 200 DN
  CameraEffects e = Quiet();
  e.vignetting = 1.0;
  e.gray_levels = 256;
  const Image out = Expose(Flat(200), e, kSeed, 1000, FieldParity::kOdd);
  // THEN each pixel is 200 cos^4(theta), theta its ray's angle off the optical axis
  const FieldIntrinsics k = MakeFieldIntrinsics(kGeometry, FieldParity::kOdd);
  constexpr double kRoundingDn = 0.6;  // rounding to integer DN plus the quiet noise
  for (const auto& [u, v] : {std::pair{0, 0}, std::pair{755, 287}, std::pair{378, 144}, std::pair{700, 20}}) {
    const double cos2 = 1.0 / k.Ray(Eigen::Vector2d(u, v)).squaredNorm();
    EXPECT_NEAR(out.at(v, u), 200.0 * cos2 * cos2, kRoundingDn) << u << "," << v;
  }
  EXPECT_LT(out.at(0, 0), 110) << "an 8 mm lens on a 2/3-inch CCD loses half at the corners";
}

TEST_F(CameraSensorTest, GainScalesTheSignal) {
  // GIVEN gain 1.5 and no vignetting, identity table
  CameraEffects e = Quiet();
  e.gain = 1.5;
  e.gray_levels = 256;
  // WHEN a flat 100 DN field is exposed  THEN it reads 150 DN
  EXPECT_EQ(Expose(Flat(100), e).at(144, 378), 150);
}

TEST_F(CameraSensorTest, SameSeedSameFieldsOtherSeedOrFieldOtherNoise) {
  CameraEffects fine_levels;
  fine_levels.gray_levels = 256;  // so that noise is not all swallowed by the 45 levels
  // GIVEN two renderers of one seed, one of another  WHEN each exposes the same field
  const Image a = Expose(Flat(128), fine_levels, kSeed), b = Expose(Flat(128), fine_levels, kSeed);
  const Image other_seed = Expose(Flat(128), fine_levels, kSeed + 1);
  const Image next_field = Expose(Flat(128), fine_levels, kSeed, 21000);
  // THEN the same seed gives the same field, bit for bit; another seed or exposure fresh noise
  EXPECT_TRUE(a.pixels == b.pixels);
  EXPECT_FALSE(a.pixels == other_seed.pixels);
  EXPECT_FALSE(a.pixels == next_field.pixels);
}

TEST_F(CameraSensorTest, BlurredFieldIsExposedAsTheMeanOfItsSubExposures) {
  // GIVEN the grass seen by a camera moving 0.15 m east during the exposure (~5 px of blur),
  // through a renderer with quiet effects and an identity table, and one without effects
  CameraEffects e = Quiet();
  e.gray_levels = 256;
  const SceneParams scene;
  const auto exposing = Renderer::Create(scene, kGeometry, kSeed, RenderBackend::kSoftware, e);
  const auto radiance = Renderer::Create(scene, kGeometry, kSeed, RenderBackend::kSoftware);
  CameraPose start = test_util::kDown20m, end = test_util::kDown20m;
  start.p_cam_ned.y() -= 0.075;
  end.p_cam_ned.y() += 0.075;
  // WHEN both render the field
  const Image exposed = exposing->RenderField(ExposureMotion{start, end}, FieldParity::kOdd, 0, 2000);
  const Image mean = radiance->RenderField(ExposureMotion{start, end}, FieldParity::kOdd, 0, 2000);
  // THEN the sensor saw the blurred radiance: the same to the quiet noise's rounding
  ASSERT_GT(exposing->last_sub_exposures(), 1);
  int off_by_more = 0;
  for (size_t i = 0; i < exposed.pixels.size(); ++i) off_by_more += std::abs(exposed.pixels[i] - mean.pixels[i]) > 1;
  EXPECT_EQ(off_by_more, 0);
  EXPECT_EQ(exposed.parity, FieldParity::kOdd);
  // AND with the default effects its noise is there too (not the radiance passed through)
  const auto noisy = Renderer::Create(scene, kGeometry, kSeed, RenderBackend::kSoftware, CameraEffects{});
  const Image digitized = noisy->RenderField(ExposureMotion{start, end}, FieldParity::kOdd, 0, 2000);
  EXPECT_LE(std::set<std::uint8_t>(digitized.pixels.begin(), digitized.pixels.end()).size(), 45u);
}

TEST(CameraEffectsTest, ValidateReportsEveryBadFieldAndTheRendererRefusesThem) {
  // GIVEN effects with every field out of range
  CameraEffects e;
  e.gain = 0;
  e.full_well_electrons = 10;
  e.read_noise_dn = -1;
  e.vignetting = 1.5;
  e.gray_levels = 1;
  // WHEN validated  THEN each is named
  const std::vector<std::string> problems = e.Validate();
  ASSERT_EQ(problems.size(), 5u);
  const char* keys[] = {"gain", "full_well_electrons", "read_noise_dn", "vignetting", "gray_levels"};
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(problems[i].rfind(keys[i], 0), 0u) << problems[i];
  EXPECT_TRUE(CameraEffects{}.Validate().empty());
  // AND the renderer refuses them, naming the section, before it touches EGL
  try {
    Renderer::Create(SceneParams{}, kGeometry, kSeed, RenderBackend::kSoftware, e);
    FAIL() << "no ConfigError";
  } catch (const config::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("camera.effects.gain"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace heli::scenes
