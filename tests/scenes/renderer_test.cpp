#include "scenes/renderer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/check.h"
#include "core/config.h"
#include "scene_test_util.h"
#include "core/rotation.h"
#include "scenes/camera_sensor.h"
#include "scenes/ground_texture.h"

namespace heli::scenes {
namespace {

using test_util::DownwardCamera;
using test_util::MeasureShift;
using test_util::Pose;
using test_util::ReferenceField;
using test_util::ToFloat;

constexpr std::uint64_t kSeed = 7;
// The brief's bound on geometric error: well under what the tracker resolves, and well under
// the half pixel an off-by-half-pixel or parity mistake would cause.
constexpr double kGeometryTolerancePx = 0.3;
// Aligned, the render and its CPU reference correlate at ~0.999 (they differ by mipmap blur
// and 8-bit rounding); unrelated patterns at < 0.1.
constexpr double kMinMatchNcc = 0.9;
// Half a field line is what interlace puts between the fields; the shift fit is good to ~0.05.
constexpr double kInterlaceTolerancePx = 0.1;
constexpr double kHeight20m = 20.0;

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    try {
      renderer_ = Renderer::Create(scene_, geometry_, kSeed, RenderBackend::kSoftware);
      textures_ = MakeGroundTextures(scene_.ground, kSeed);
    } catch (const RenderError& e) {
      (e.unavailable() ? skip_reason_ : setup_error_) = e.what();
    }
  }
  static void TearDownTestSuite() { renderer_.reset(); }  // before EGL's own exit handlers

  void SetUp() override {
    if (!skip_reason_.empty()) GTEST_SKIP() << "EGL unavailable: " << skip_reason_;
    ASSERT_TRUE(setup_error_.empty()) << setup_error_;
  }

  static Image Render(const CameraPose& pose, FieldParity parity = FieldParity::kEven) {
    return renderer_->RenderField(pose, parity, 1000, 3000);
  }
  static cv::Mat1f Reference(const CameraPose& pose, FieldParity parity) {
    return ReferenceField(scene_, textures_, MakeFieldIntrinsics(geometry_, parity), pose);
  }
  static bool MatchesReference(const cv::Mat1f& reference, const Image& rendered) {
    const test_util::ShiftFit fit = MeasureShift(reference, ToFloat(rendered));
    return std::abs(fit.shift_px.x) < kGeometryTolerancePx && std::abs(fit.shift_px.y) < kGeometryTolerancePx &&
           fit.ncc > kMinMatchNcc;
  }

  static inline SceneParams scene_{};
  static inline CameraGeometry geometry_{};
  static inline std::unique_ptr<Renderer> renderer_;
  static inline GroundTextures textures_;
  static inline std::string skip_reason_;
  static inline std::string setup_error_;
};

const CameraPose kDown20m = Pose({3.0, 4.0, -kHeight20m}, DownwardCamera(0.0));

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
  cv::Scalar mean, stddev;
  cv::meanStdDev(f.rowRange(0, horizon_row - 2), mean, stddev);
  EXPECT_NEAR(mean[0], 255.0 * scene_.sky_radiance, kUnormRoundingDn);
  EXPECT_EQ(stddev[0], 0.0);
  cv::meanStdDev(f.rowRange(horizon_row + 40, k.height_px), mean, stddev);
  EXPECT_GT(stddev[0], 5.0) << "ground texture below the horizon";
}

// One template of the paper's tracker: where its NCC peak lies in the next field's search
// window, and how far above every other peak outside the best one's neighbourhood.
struct TemplateMatch {
  cv::Point offset_px;
  double peak{0};
  double margin{0};
};

TemplateMatch MatchTemplate(const cv::Mat1f& image_a, const cv::Mat1f& image_b, cv::Rect tmpl, cv::Size search) {
  const cv::Rect window(tmpl.x - (search.width - tmpl.width) / 2, tmpl.y - (search.height - tmpl.height) / 2,
                        search.width, search.height);
  cv::Mat1f ncc;
  cv::matchTemplate(image_b(window), image_a(tmpl), ncc, cv::TM_CCOEFF_NORMED);
  double best = 0;
  cv::Point at;
  cv::minMaxLoc(ncc, nullptr, &best, nullptr, &at);
  constexpr int kPeakRadiusPx = 3;  // the main lobe of a sharp-edged feature's NCC peak
  cv::rectangle(ncc, cv::Rect(at.x - kPeakRadiusPx, at.y - kPeakRadiusPx, 2 * kPeakRadiusPx + 1, 2 * kPeakRadiusPx + 1),
                cv::Scalar(-1), cv::FILLED);
  double second = 0;
  cv::minMaxLoc(ncc, nullptr, &second);
  return {at + window.tl() - tmpl.tl(), best, best - second};
}

// Where the ground seen at pixel `uv_px` from `from` appears from `to` [px].
Eigen::Vector2d Reprojected(const FieldIntrinsics& k, const CameraPose& from, const CameraPose& to,
                            const Eigen::Vector2d& uv_px) {
  const Eigen::Vector3d ray_ned = from.q_cam_to_ned * k.Ray(uv_px);
  const Eigen::Vector3d p_ground_ned = from.p_cam_ned + (-from.p_cam_ned.z() / ray_ned.z()) * ray_ned;
  return *k.Project(to.q_cam_to_ned.conjugate() * (p_ground_ned - to.p_cam_ned));
}

TEST_F(RendererTest, GrassOffersTrackableTemplatesAt20m) {
  // GIVEN two fields 20 m above the grass as the vision sensor gets them (default sensor
  // effects, 45 gray levels), the second after a 0.13 m / 0.21 m move, 0.2 m lower, 0.5 deg
  // turned
  CameraSensor sensor(CameraEffects{}, geometry_, kSeed);
  const CameraPose a = Pose({5.0, -3.0, -kHeight20m}, DownwardCamera(0.2));
  const CameraPose b = Pose(a.p_cam_ned + Eigen::Vector3d(0.13, 0.21, 0.2), DownwardCamera(0.2 + 0.5 * kPi / 180));
  const cv::Mat1f image_a = ToFloat(sensor.Expose(Render(a))), image_b = ToFloat(sensor.Expose(Render(b)));
  const FieldIntrinsics k = MakeFieldIntrinsics(geometry_, FieldParity::kEven);
  // WHEN 30x28 templates on a grid over the first are searched for in 80x52 windows of the second
  const cv::Size tmpl_size(30, 28), search(80, 52);
  int tracked = 0, total = 0;
  for (int y = 14; y + tmpl_size.height + 14 <= k.height_px; y += 40) {
    for (int x = 27; x + tmpl_size.width + 27 <= k.width_px; x += 60) {
      const cv::Rect tmpl(cv::Point(x, y), tmpl_size);
      const Eigen::Vector2d centre(x + 0.5 * (tmpl_size.width - 1), y + 0.5 * (tmpl_size.height - 1));
      const Eigen::Vector2d shift = Reprojected(k, a, b, centre) - centre;
      const TemplateMatch m = MatchTemplate(image_a, image_b, tmpl, search);
      // THEN nearly all lock on where the ground went, with a sharp, unambiguous peak
      constexpr double kIntegerPeakTolerancePx = 1.0;  // an integer peak vs a fractional shift
      constexpr double kMinPeakNcc = 0.8;              // noise, gray levels and the turn cost a little
      constexpr double kMinPeakMarginNcc = 0.1;        // no look-alike elsewhere in the window
      const bool ok = std::abs(m.offset_px.x - shift.x()) <= kIntegerPeakTolerancePx &&
                      std::abs(m.offset_px.y - shift.y()) <= kIntegerPeakTolerancePx && m.peak >= kMinPeakNcc &&
                      m.margin >= kMinPeakMarginNcc;
      tracked += ok ? 1 : 0;
      ++total;
    }
  }
  constexpr double kMinTrackedShare = 0.9;  // the paper's tracker keeps most of its features
  EXPECT_GE(tracked, kMinTrackedShare * total) << tracked << " of " << total << " templates tracked";
}

TEST_F(RendererTest, GrassHasStrongCornersInNearlyEveryTemplateAt20m) {
  // GIVEN a field 20 m above the grass as the vision sensor gets it
  CameraSensor sensor(CameraEffects{}, geometry_, kSeed);
  const cv::Mat1f image = ToFloat(sensor.Expose(Render(Pose({5.0, -3.0, -kHeight20m}, DownwardCamera(0.2)))));
  // WHEN each 30x28 template's strongest corner is measured (smallest eigenvalue of the 5x5
  // structure tensor of 3x3 Sobel gradients, as OpenCV scales it for float images)
  cv::Mat1f strength;
  cv::cornerMinEigenVal(image, strength, 5, 3);
  std::vector<double> best;
  for (int y = 0; y + 28 <= image.rows; y += 28) {
    for (int x = 0; x + 30 <= image.cols; x += 30) {
      double max = 0;
      cv::minMaxLoc(strength(cv::Rect(x, y, 30, 28)), nullptr, &max);
      best.push_back(max);
    }
  }
  std::nth_element(best.begin(), best.begin() + best.size() / 10, best.end());
  // THEN nine templates in ten hold a sharp corner: edges of two orientations meeting. Smooth
  // value noise of the same contrast reaches ~190 at this percentile, the grass ~450.
  constexpr double kMinCornerStrength = 320.0;
  EXPECT_GT(best[best.size() / 10], kMinCornerStrength);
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
