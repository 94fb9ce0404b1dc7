#include "scenes/renderer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/check.h"
#include "core/config.h"
#include "renderer_fixture.h"
#include "scene_test_util.h"
#include "scenes/ground_texture.h"

namespace heli::scenes {
namespace {

using test_util::DownwardCamera;
using test_util::MeasureShift;
using test_util::Pose;
using test_util::ReferenceField;
using test_util::ToFloat;
using test_util::kDown20m;
using test_util::kGeometryTolerancePx;
using test_util::kHeight20m;
using test_util::kInterlaceTolerancePx;
using test_util::kMinMatchNcc;
using test_util::kSeed;

class RendererTest : public test_util::RendererFixture {};

TEST_F(RendererTest, FieldHasTheFieldSizeParityAndExposure) {
  // GIVEN the default camera  WHEN a field is rendered
  const Image image = renderer_->RenderField(kDown20m, FieldParity::kOdd, 1000, 3000);
  // THEN it is 756 x 288, tightly packed, stamped with parity and exposure, and not blank
  EXPECT_EQ(image.width, 756);
  EXPECT_EQ(image.height, 288);
  EXPECT_EQ(image.stride, 756);
  EXPECT_EQ(image.pixels.size(), 756u * 288u);
  EXPECT_EQ(image.parity, FieldParity::kOdd);
  EXPECT_EQ(image.exposure_start_us, 1000);
  EXPECT_EQ(image.exposure_end_us, 3000);
  cv::Scalar mean, stddev;
  cv::meanStdDev(ToFloat(image), mean, stddev);
  EXPECT_GT(stddev[0], 10.0) << "a textured ground has contrast";
}

TEST_F(RendererTest, MatchesCpuRayCastThroughThePixelCentres) {
  // GIVEN poses straight down, yawed and tilted, low, and far from the reference point
  struct Case {
    const char* name;
    CameraPose pose;
    FieldParity parity;
  };
  const Eigen::Quaterniond tilted = DownwardCamera(0.65) * Eigen::AngleAxisd(0.12, Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(-0.08, Eigen::Vector3d::UnitY());
  const Case cases[] = {
      {"down, even field", kDown20m, FieldParity::kEven},
      {"down, odd field", kDown20m, FieldParity::kOdd},
      {"yawed and tilted", Pose({-7.5, 2.25, -kHeight20m}, tilted), FieldParity::kOdd},
      {"5 m high", Pose({1.0, -2.0, -5.0}, DownwardCamera(-0.3)), FieldParity::kEven},
      {"12 km from the origin", Pose({12345.6, -6543.21, -kHeight20m}, DownwardCamera(2.0)), FieldParity::kEven},
  };
  for (const Case& c : cases) {
    // WHEN the renderer draws it, and an independent CPU ray-caster does too
    const Image rendered = Render(c.pose, c.parity);
    const cv::Mat1f reference = Reference(c.pose, c.parity);
    // THEN the two patterns coincide to a fraction of a pixel
    const test_util::ShiftFit fit = MeasureShift(reference, ToFloat(rendered));
    EXPECT_NEAR(fit.shift_px.x, 0.0, kGeometryTolerancePx) << c.name;
    EXPECT_NEAR(fit.shift_px.y, 0.0, kGeometryTolerancePx) << c.name;
    EXPECT_GT(fit.ncc, kMinMatchNcc) << c.name;
  }
}

TEST_F(RendererTest, DrawsTheLensDistortionOutToTheCorners) {
  // GIVEN the default lens (barrel, k1 = -0.05: ~10 px at the field's corners) and a view
  // straight down
  ASSERT_LT(CameraGeometry{}.distortion.k1, 0.0);
  const Image rendered = Render(kDown20m, FieldParity::kEven);
  const cv::Mat1f reference = Reference(kDown20m, FieldParity::kEven);
  const cv::Mat1f image = ToFloat(rendered);
  // WHEN each corner and edge region is compared with the CPU ray-caster's (which undoes the
  // distortion per pixel with Newton's method)
  constexpr int kPatchW = 128, kPatchH = 64;
  const int w = image.cols, h = image.rows;
  const cv::Rect patches[] = {{0, 0, kPatchW, kPatchH},          {w - kPatchW, 0, kPatchW, kPatchH},
                              {0, h - kPatchH, kPatchW, kPatchH}, {w - kPatchW, h - kPatchH, kPatchW, kPatchH},
                              {0, h / 2 - kPatchH / 2, kPatchW, kPatchH}, {w / 2 - kPatchW / 2, 0, kPatchW, kPatchH}};
  for (const cv::Rect& r : patches) {
    const test_util::ShiftFit fit = MeasureShift(reference(r).clone(), image(r).clone());
    // THEN they coincide there too: every pixel's ray goes through the lens, not just the pinhole
    EXPECT_NEAR(fit.shift_px.x, 0.0, kGeometryTolerancePx) << r;
    EXPECT_NEAR(fit.shift_px.y, 0.0, kGeometryTolerancePx) << r;
    EXPECT_GT(fit.ncc, kMinMatchNcc) << r;
  }
}

// A horizontal box blur of `length_px` (fractional ends), the continuous motion blur of a
// camera panning along the image's x axis at constant speed.
cv::Mat1f BoxBlurX(const cv::Mat1f& image, double length_px) {
  const int half = static_cast<int>(std::ceil(0.5 * length_px + 0.5));
  cv::Mat1f kernel(1, 2 * half + 1, 0.0f);
  for (int j = -half; j <= half; ++j) {
    const double overlap = std::min(j + 0.5, 0.5 * length_px) - std::max(j - 0.5, -0.5 * length_px);
    kernel(0, j + half) = static_cast<float>(std::max(0.0, overlap) / length_px);
  }
  cv::Mat1f out;
  cv::filter2D(image, out, CV_32F, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  return out;
}

double CentreNcc(const cv::Mat1f& a, const cv::Mat1f& b) {
  const cv::Rect centre(a.cols / 4, a.rows / 4, a.cols / 2, a.rows / 2);
  cv::Mat1f result;
  cv::matchTemplate(a(centre), b(centre), result, cv::TM_CCOEFF_NORMED);
  return result(0, 0);
}

TEST_F(RendererTest, StillCameraIsOnePassAndAMovingOneIsBlurredBySpeedTimesExposure) {
  // GIVEN a still exposure, and one during which the camera moves 0.15 m east at 20 m (the
  // image's x axis): fx * 0.15 / 20 ~ 5 px of blur at the image centre
  const Image still = renderer_->RenderField(ExposureMotion{kDown20m, kDown20m}, FieldParity::kEven, 0, 2000);
  EXPECT_EQ(renderer_->last_sub_exposures(), 1);
  EXPECT_TRUE(still.pixels == Render(kDown20m).pixels);
  constexpr double kMoveM = 0.15;
  CameraPose start = kDown20m, end = kDown20m;
  start.p_cam_ned.y() -= 0.5 * kMoveM;
  end.p_cam_ned.y() += 0.5 * kMoveM;
  const Image blurred = renderer_->RenderField(ExposureMotion{start, end}, FieldParity::kEven, 0, 2000);
  const FieldIntrinsics k = MakeFieldIntrinsics(geometry_, FieldParity::kEven);
  const double length_px = k.fx_px * kMoveM / kHeight20m;
  // THEN it took one sub-exposure per half pixel of motion
  EXPECT_EQ(renderer_->last_sub_exposures(), static_cast<int>(std::ceil(length_px / 0.5)));
  // AND it is the still image filtered by a box of that length along x (speed x exposure),
  // better than by half or twice that length
  const cv::Mat1f sharp = ToFloat(still), image = ToFloat(blurred);
  const double at_length = CentreNcc(BoxBlurX(sharp, length_px), image);
  constexpr double kBlurMatchNcc = 0.995;  // 8-bit rounding of 11 sub-exposures and of the reference
  EXPECT_GT(at_length, kBlurMatchNcc);
  EXPECT_GT(at_length, CentreNcc(BoxBlurX(sharp, 0.5 * length_px), image));
  EXPECT_GT(at_length, CentreNcc(BoxBlurX(sharp, 2.0 * length_px), image));
}

TEST_F(RendererTest, FiltersTheGroundAsTheCcdPixelAveragesIt) {
  // GIVEN a field 20 m up (fine texels 2 cm, field pixels ~3 cm x 6 cm on the ground)
  const CameraPose pose = Pose({3.0, 4.0, -kHeight20m}, DownwardCamera(0.4));
  // WHEN rendered, and ray-cast with every pixel's area supersampled
  const cv::Mat1f rendered = ToFloat(Render(pose));
  const cv::Mat1f reference = Reference(pose, FieldParity::kEven);
  // THEN they differ by little more than 8-bit rounding: neither blurred (plain trilinear
  // filtering of the 1:2 pixel, GL's level: ~4.4 DN rms) nor aliased
  constexpr double kMaxRmsDn = 2.0;  // the default two taps: ~1.1 DN; one tap of the footprint's area: ~2.5
  const cv::Mat1f diff = rendered - reference;
  EXPECT_LT(cv::norm(diff) / std::sqrt(static_cast<double>(diff.total())), kMaxRmsDn);
}

TEST_F(RendererTest, ReferenceCheckWouldCatchFlipSwapAndHalfPixelErrors) {
  // GIVEN a rendered field that matches its reference
  const Image rendered = Render(kDown20m);
  const FieldIntrinsics k = MakeFieldIntrinsics(geometry_, FieldParity::kEven);
  ASSERT_TRUE(MatchesReference(ReferenceField(scene_, textures_, k, kDown20m), rendered));
  // WHEN the reference is drawn with v flipped, fx and fy swapped, or half a pixel off
  FieldIntrinsics swapped = k;
  std::swap(swapped.fx_px, swapped.fy_px);
  FieldIntrinsics half_px = k;
  half_px.cx_px += 0.5;
  cv::Mat1f flipped;
  cv::flip(ReferenceField(scene_, textures_, k, kDown20m), flipped, 0);
  // THEN none of them passes the check the renderer passes
  EXPECT_FALSE(MatchesReference(flipped, rendered));
  EXPECT_FALSE(MatchesReference(ReferenceField(scene_, textures_, swapped, kDown20m), rendered));
  EXPECT_FALSE(MatchesReference(ReferenceField(scene_, textures_, half_px, kDown20m), rendered));
}

TEST_F(RendererTest, ImageShiftMatchesTheProjectedShiftOfTheGround) {
  for (const double yaw : {0.0, 0.5}) {
    // GIVEN two poses 20 m up, the second moved 0.31 m north and 0.17 m east
    const CameraPose a = Pose({2.0, -1.0, -kHeight20m}, DownwardCamera(yaw));
    const CameraPose b = Pose(a.p_cam_ned + Eigen::Vector3d(0.31, 0.17, 0.0), a.q_cam_to_ned);
    // WHEN both are rendered
    const test_util::ShiftFit measured = MeasureShift(ToFloat(Render(a)), ToFloat(Render(b)));
    // THEN the image moved as FieldIntrinsics::Project moves the ground point in view
    const FieldIntrinsics k = MakeFieldIntrinsics(geometry_, FieldParity::kEven);
    const Eigen::Vector3d p_ground_ned(a.p_cam_ned.x(), a.p_cam_ned.y(), 0.0);
    const auto in_cam = [&](const CameraPose& p) {
      return Eigen::Vector3d(p.q_cam_to_ned.conjugate() * (p_ground_ned - p.p_cam_ned));
    };
    const Eigen::Vector2d expected = *k.Project(in_cam(b)) - *k.Project(in_cam(a));
    EXPECT_NEAR(measured.shift_px.x, expected.x(), kGeometryTolerancePx) << "yaw " << yaw;
    EXPECT_NEAR(measured.shift_px.y, expected.y(), kGeometryTolerancePx) << "yaw " << yaw;
    EXPECT_GT(measured.ncc, kMinMatchNcc) << "yaw " << yaw;
  }
}

TEST_F(RendererTest, OddFieldLiesHalfAFieldLineBelowTheEven) {
  // GIVEN one pose  WHEN both fields are rendered
  const test_util::ShiftFit fit = MeasureShift(ToFloat(Render(kDown20m, FieldParity::kEven)),
                                               ToFloat(Render(kDown20m, FieldParity::kOdd)));
  // THEN the odd field's lines sample half a field line lower: its content sits 0.5 px higher
  EXPECT_NEAR(fit.shift_px.x, 0.0, kInterlaceTolerancePx);
  EXPECT_NEAR(fit.shift_px.y, -0.5, kInterlaceTolerancePx);
}

TEST_F(RendererTest, SkyIsAboveTheHorizonAndGroundBelow) {
  // GIVEN a camera 20 m up looking north, level: x_cam east, y_cam down, z_cam north
  Eigen::Matrix3d r_cam_to_ned;
  r_cam_to_ned << 0, 0, 1,  //
      1, 0, 0,              //
      0, 1, 0;
  const Image image = Render(Pose({0.0, 0.0, -kHeight20m}, Eigen::Quaterniond(r_cam_to_ned)));
  const cv::Mat1f f = ToFloat(image);
  const FieldIntrinsics k = MakeFieldIntrinsics(geometry_, FieldParity::kEven);
  // THEN the top rows are the flat sky radiance and the bottom rows textured ground (the
  // ground quad ends 300 m out, ~23 px below the horizon row)
  constexpr double kUnormRoundingDn = 1.0;  // the GPU's float-to-8-bit rounding
  const int horizon_row = static_cast<int>(k.cy_px);
  double sky_min = 0, sky_max = 0;
  cv::minMaxLoc(f.rowRange(0, horizon_row - 2), &sky_min, &sky_max);
  EXPECT_EQ(sky_min, sky_max) << "flat sky";
  EXPECT_NEAR(sky_max, 255.0 * scene_.sky_radiance, kUnormRoundingDn);
  cv::Scalar mean, stddev;
  cv::meanStdDev(f.rowRange(horizon_row + 40, k.height_px), mean, stddev);
  EXPECT_GT(stddev[0], 5.0) << "ground texture below the horizon";
}

TEST_F(RendererTest, SamePoseTwiceIsBitIdentical) {
  // GIVEN a pose rendered, then another, then the first again
  const Image first = Render(kDown20m);
  Render(Pose({40.0, 9.0, -31.0}, DownwardCamera(1.0)));
  const Image again = Render(kDown20m);
  // THEN the two renders of the pose are bit-identical
  EXPECT_TRUE(first.pixels == again.pixels);
}

TEST_F(RendererTest, TwoInstancesRenderIdentically) {
  // GIVEN a second renderer of the same scene and seed, used interleaved with the first
  auto second = Renderer::Create(scene_, geometry_, kSeed, RenderBackend::kSoftware);
  const CameraPose other = Pose({-3.0, 8.0, -18.0}, DownwardCamera(-0.7));
  const Image a1 = Render(kDown20m);
  const Image b1 = second->RenderField(kDown20m, FieldParity::kEven, 1000, 3000);
  const Image a2 = Render(other, FieldParity::kOdd);
  const Image b2 = second->RenderField(other, FieldParity::kOdd, 1000, 3000);
  // THEN each pose gives the same bits from both, each in its own context
  EXPECT_TRUE(a1.pixels == b1.pixels);
  EXPECT_TRUE(a2.pixels == b2.pixels);
}

TEST_F(RendererTest, AFieldIsTheSameWhetherTheOnesBeforeItWereDrawnOrNot) {
  // GIVEN two renderers with the CCD's noise, one drawing a field before the one both draw
  const CameraEffects effects;
  auto every = Renderer::Create(scene_, geometry_, kSeed, RenderBackend::kSoftware, effects);
  auto skipping = Renderer::Create(scene_, geometry_, kSeed, RenderBackend::kSoftware, effects);
  const Image before = every->RenderField(kDown20m, FieldParity::kEven, 18000, 20000);
  const Image a = every->RenderField(kDown20m, FieldParity::kOdd, 38000, 40000);
  const Image b = skipping->RenderField(kDown20m, FieldParity::kOdd, 38000, 40000);
  // THEN it is the same bits (the loop leaves out fields no vision cycle takes), while the
  // noise of another exposure time is other noise
  EXPECT_TRUE(a.pixels == b.pixels);
  const Image later = skipping->RenderField(kDown20m, FieldParity::kOdd, 78000, 80000);
  EXPECT_FALSE(later.pixels == a.pixels);
  EXPECT_FALSE(before.pixels.empty());
}

std::string SelfExecutable() {
  char path[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", path, sizeof(path) - 1);
  return n > 0 ? std::string(path, static_cast<size_t>(n)) : std::string();
}

TEST_F(RendererTest, SameImageInAnotherProcess) {
  const Image here = Render(kDown20m, FieldParity::kOdd);
  if (const char* child_out = std::getenv("HELI_RENDERER_TEST_CHILD_OUT")) {
    std::ofstream(child_out, std::ios::binary)
        .write(reinterpret_cast<const char*>(here.pixels.data()), static_cast<std::streamsize>(here.pixels.size()));
    return;  // the child's half of the test: the parent compares
  }
  // GIVEN this test binary run again as a child process that renders the same pose
  const std::string out = ::testing::TempDir() + "heli_renderer_child_" + std::to_string(getpid()) + ".raw";
  std::remove(out.c_str());
  const std::string command = "HELI_RENDERER_TEST_CHILD_OUT='" + out + "' '" + SelfExecutable() +
                              "' --gtest_filter=RendererTest.SameImageInAnotherProcess > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(out, std::ios::binary);
  const std::vector<std::uint8_t> child((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(out.c_str());
  // THEN its field is bit-identical to this process's
  ASSERT_EQ(child.size(), here.pixels.size());
  EXPECT_TRUE(child == here.pixels);
}

TEST_F(RendererTest, OtherSeedGivesOtherGround) {
  // GIVEN the same scene with another seed
  auto other = Renderer::Create(scene_, geometry_, kSeed + 1, RenderBackend::kSoftware);
  // WHEN both render the same pose
  const Image a = Render(kDown20m);
  const Image b = other->RenderField(kDown20m, FieldParity::kEven, 1000, 3000);
  // THEN the images differ throughout, not in a few pixels (independent textures of ~20 DN
  // contrast differ by ~15-25 DN on average)
  constexpr double kMinMeanDifferenceDn = 8.0;
  EXPECT_GT(test_util::MeanAbsDiff(a, b), kMinMeanDifferenceDn);
}

TEST_F(RendererTest, RejectsANonFinitePose) {
  // GIVEN a pose with a NaN position  WHEN rendered  THEN a broken-invariant error
  const CameraPose bad = Pose({std::nan(""), 0.0, -kHeight20m}, DownwardCamera(0.0));
  EXPECT_THROW(Render(bad), InvariantError);
}

TEST(RendererCreateTest, RejectsInvalidParametersNamingEveryKey) {
  // GIVEN a scene and a geometry with bad values
  SceneParams scene;
  scene.ground.extent_m = -1;
  scene.far_m = 0.01;
  CameraGeometry geometry;
  geometry.focal_length_mm = 0;
  // WHEN a renderer is created  THEN a ConfigError names each key, before EGL is touched
  try {
    Renderer::Create(scene, geometry, kSeed, RenderBackend::kSoftware);
    FAIL() << "expected a ConfigError";
  } catch (const config::ConfigError& e) {
    const std::string all = std::string(e.what());
    ASSERT_EQ(e.problems().size(), 3u) << all;
    EXPECT_NE(e.problems()[0].find("scene.ground.extent_m"), std::string::npos) << all;
    EXPECT_NE(e.problems()[1].find("scene.far_m"), std::string::npos) << all;
    EXPECT_NE(e.problems()[2].find("camera.geometry.focal_length_mm"), std::string::npos) << all;
  }
}

TEST(RendererCreateTest, DeviceBackendRendersOrSaysWhyNot) {
  // GIVEN a request for an EGL device (a GPU)
  try {
    auto renderer = Renderer::Create(SceneParams{}, CameraGeometry{}, kSeed, RenderBackend::kDevice);
    // THEN either it renders a textured field ...
    const Image image = renderer->RenderField(kDown20m, FieldParity::kEven, 0, 1000);
    cv::Scalar mean, stddev;
    cv::meanStdDev(ToFloat(image), mean, stddev);
    EXPECT_GT(stddev[0], 10.0) << renderer->gl_renderer();
  } catch (const RenderError& e) {
    // ... or it says that none is there
    EXPECT_TRUE(e.unavailable()) << e.what();
    EXPECT_NE(std::string(e.what()).find("EGL device requested"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace heli::scenes
