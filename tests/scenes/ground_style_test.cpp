// The ground styles against the scene files' own numbers, checked independently of the
// renderer's code: world features are placed by the conventions the scene files document
// and projected with the camera model (FieldIntrinsics::Project), then looked for in the
// rendered field.
#include "scenes/ground_style.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/rotation.h"
#include "scene_test_util.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

using test_util::DownwardCamera;
using test_util::MeasureShift;
using test_util::Pose;
using test_util::ToFloat;

constexpr std::uint64_t kSeed = 7;
constexpr double kHeight20m = 20.0;

// A software renderer of `scene`, or a skip (with the reason) where EGL is missing.
class StyleTest : public ::testing::Test {
 protected:
  void Use(const SceneParams& scene) {
    scene_ = scene;
    try {
      renderer_ = Renderer::Create(scene, geometry_, kSeed, RenderBackend::kSoftware);
    } catch (const RenderError& e) {
      if (e.unavailable()) GTEST_SKIP() << "EGL unavailable: " << e.what();
      throw;
    }
  }
  Image Render(const CameraPose& pose, TimeUs start_us = 1000) {
    return renderer_->RenderField(pose, FieldParity::kEven, start_us, start_us + 2000);
  }
  std::optional<Eigen::Vector2d> ProjectGround(const CameraPose& pose, const Eigen::Vector2d& p_ne) const {
    const Eigen::Vector3d p_ned(p_ne.x(), p_ne.y(), 0.0);
    const FieldIntrinsics k = MakeFieldIntrinsics(geometry_, FieldParity::kEven);
    return k.Project(pose.q_cam_to_ned.conjugate() * (p_ned - pose.p_cam_ned));
  }
  // Pixels of the field inside the ground polygon `corners_ne` (projected), shrunk (inset_px
  // > 0) or grown (< 0) by |inset_px| pixels.
  cv::Mat1b Mask(const CameraPose& pose, const std::vector<Eigen::Vector2d>& corners_ne, int inset_px) const {
    // Each edge through many points: the lens bends straight ground lines in the image.
    constexpr int kPointsPerEdge = 32;
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < corners_ne.size(); ++i) {
      const Eigen::Vector2d& a = corners_ne[i];
      const Eigen::Vector2d& b = corners_ne[(i + 1) % corners_ne.size()];
      for (int j = 0; j < kPointsPerEdge; ++j) {
        const Eigen::Vector2d uv = *ProjectGround(pose, a + (b - a) * (static_cast<double>(j) / kPointsPerEdge));
        pts.emplace_back(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
      }
    }
    const FieldIntrinsics k = MakeFieldIntrinsics(geometry_, FieldParity::kEven);
    cv::Mat1b mask(k.height_px, k.width_px, uchar{0});
    cv::fillConvexPoly(mask, pts, cv::Scalar(255));
    const int side = 2 * std::abs(inset_px) + 1;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(side, side));
    if (inset_px > 0) cv::erode(mask, mask, kernel);
    if (inset_px < 0) cv::dilate(mask, mask, kernel);
    return mask;
  }

  SceneParams scene_;
  CameraGeometry geometry_{};
  std::unique_ptr<Renderer> renderer_;
};

// ---- airfield ---------------------------------------------------------------------------

// A rectangle in runway axes (s along from the threshold, c across to the right), as
// airfield.yaml defines them, in north/east.
std::vector<Eigen::Vector2d> RunwayRect(const AirfieldParams& a, double s0, double s1, double c0, double c1) {
  const Eigen::Vector2d along(std::cos(Rad(a.heading_deg)), std::sin(Rad(a.heading_deg)));
  const Eigen::Vector2d right(-std::sin(Rad(a.heading_deg)), std::cos(Rad(a.heading_deg)));
  const Eigen::Vector2d t = a.threshold_ned_m.head<2>();
  return {t + s0 * along + c0 * right, t + s1 * along + c0 * right, t + s1 * along + c1 * right,
          t + s0 * along + c1 * right};
}

TEST_F(StyleTest, AirfieldCentrelineStripeLiesWhereTheSceneFilePutsIt) {
  // GIVEN airfield.yaml with the runway turned to 30 deg and moved, and a camera 20 m above
  // the far end of the first centreline stripe (beside it, yawed against the runway: its end
  // and the gap after it in view)
  SceneParams scene = test_util::LoadSceneFile("airfield");
  AirfieldParams& a = scene.ground.airfield;
  a.heading_deg = 30.0;
  a.threshold_ned_m = Eigen::Vector3d(310.0, -420.0, 0.0);
  Use(scene);
  const double s_end = a.centreline_start_m + a.centreline_stripe_m;
  const Eigen::Vector2d above = RunwayRect(a, s_end - 2.0, s_end - 2.0, 2.0, 2.0)[0];
  const CameraPose pose = Pose({above.x(), above.y(), -kHeight20m}, DownwardCamera(0.5));
  // WHEN the field is rendered
  const cv::Mat1f image = ToFloat(Render(pose));
  // THEN inside the stripe (two pixels in from its projected outline) all is paint, and in a
  // ring just outside it (3..6 px out: asphalt beside it, the gap after it) none is
  const double w = 0.5 * a.centreline_width_m;
  const auto stripe = RunwayRect(a, a.centreline_start_m, a.centreline_start_m + a.centreline_stripe_m, -w, w);
  constexpr int kEdgePx = 2;  // the antialiased edge and the rounding of the outline
  const cv::Mat1b inside = Mask(pose, stripe, kEdgePx);
  const cv::Mat1b ring = Mask(pose, stripe, -6) & ~Mask(pose, stripe, -3);
  // Paint 0.85 +- half the asphalt's texture (0.3 contrast): > 0.77; asphalt: < 0.43.
  constexpr double kPaintMinDn = 0.7 * 255, kAsphaltMaxDn = 0.5 * 255;
  ASSERT_GT(cv::countNonZero(inside), 200) << "the stripe is in view, ~0.9 m wide";
  ASSERT_GT(cv::countNonZero(ring), 200);
  double inside_min = 0, ring_max = 0;
  cv::minMaxLoc(image, &inside_min, nullptr, nullptr, nullptr, inside);
  cv::minMaxLoc(image, nullptr, &ring_max, nullptr, nullptr, ring);
  EXPECT_GT(inside_min, kPaintMinDn);
  EXPECT_LT(ring_max, kAsphaltMaxDn);
}

TEST_F(StyleTest, AirfieldTaxiwayCentrelineLiesToTheRightOfTheRunway) {
  // GIVEN airfield.yaml with the runway turned to 30 deg, and a camera 20 m above a point
  // 1.5 m left of the taxiway's centreline (taxiway_offset_m to the runway's right: the
  // runway's markings are symmetric, so this is what tells right from left)
  SceneParams scene = test_util::LoadSceneFile("airfield");
  AirfieldParams& a = scene.ground.airfield;
  a.heading_deg = 30.0;
  Use(scene);
  const double c = a.taxiway_offset_m, s = 600.0;
  const Eigen::Vector2d above = RunwayRect(a, s, s, c - 1.5, c - 1.5)[0];
  const CameraPose pose = Pose({above.x(), above.y(), -kHeight20m}, DownwardCamera(1.0));
  // WHEN rendered
  const cv::Mat1f image = ToFloat(Render(pose));
  // THEN the 0.15 m yellow line (~5 px) is paint along its whole length in view, and 3..6 px
  // to either side is asphalt
  const double w = 0.5 * a.taxiway_line_width_m;
  const auto line = RunwayRect(a, s - 30.0, s + 30.0, c - w, c + w);
  const cv::Mat1b inside = Mask(pose, line, 1);
  const cv::Mat1b ring = Mask(pose, line, -6) & ~Mask(pose, line, -3);
  ASSERT_GT(cv::countNonZero(inside), 300);
  double inside_min = 0, ring_max = 0;
  cv::minMaxLoc(image, &inside_min, nullptr, nullptr, nullptr, inside);
  cv::minMaxLoc(image, nullptr, &ring_max, nullptr, nullptr, ring);
  // Yellow 0.7 +- half the asphalt's texture: > 0.62 where fully covered; asphalt < 0.43.
  EXPECT_GT(inside_min, 0.55 * 255);
  EXPECT_LT(ring_max, 0.5 * 255);
}

TEST_F(StyleTest, AirfieldThresholdStripesAndRunwayEdgeLieWhereTheSceneFilePutsThem) {
  // GIVEN airfield.yaml as it is, a camera 40 m above the right half of the threshold stripes
  const SceneParams scene = test_util::LoadSceneFile("airfield");
  const AirfieldParams& a = scene.ground.airfield;
  Use(scene);
  const double s0 = a.threshold_setback_m, s1 = s0 + a.threshold_stripe_length_m;
  const Eigen::Vector2d above = RunwayRect(a, 0.5 * (s0 + s1), 0, 14.0, 0)[0];
  const CameraPose pose = Pose({above.x(), above.y(), -40.0}, DownwardCamera(-0.2));
  const cv::Mat1f image = ToFloat(Render(pose));
  // THEN every stripe of the right half (1.8 m wide, 1.8 m apart, from 1.8 m right of the
  // centreline) is paint, every space between them asphalt, and beyond the edge grass
  const double sw = a.threshold_stripe_width_m;
  for (int i = 0; i < a.threshold_stripes / 2; ++i) {
    const double c0 = sw + 2 * i * sw;
    const cv::Mat1b stripe = Mask(pose, RunwayRect(a, s0, s1, c0, c0 + sw), 2);
    const cv::Mat1b space = Mask(pose, RunwayRect(a, s0, s1, c0 + sw, c0 + 2 * sw), 2);
    double stripe_min = 0, space_max = 0;
    cv::minMaxLoc(image, &stripe_min, nullptr, nullptr, nullptr, stripe);
    if (i + 1 < a.threshold_stripes / 2) cv::minMaxLoc(image, nullptr, &space_max, nullptr, nullptr, space);
    EXPECT_GT(cv::countNonZero(stripe), 100) << "stripe " << i;
    EXPECT_GT(stripe_min, 0.7 * 255) << "stripe " << i;
    EXPECT_LT(space_max, 0.5 * 255) << "space after stripe " << i;
  }
  // The side stripe (0.9 m at the edge, 22.5 m right) and the grass beyond it differ in kind:
  // paint, then the grass's mean and spread.
  const double edge = 0.5 * a.width_m;
  const cv::Mat1b side = Mask(pose, RunwayRect(a, s0, s1, edge - a.side_stripe_width_m, edge), 1);
  const cv::Mat1b grass = Mask(pose, RunwayRect(a, s0, s1, edge + 0.5, edge + 6.0), 2);
  double side_min = 0;
  cv::minMaxLoc(image, &side_min, nullptr, nullptr, nullptr, side);
  EXPECT_GT(side_min, 0.7 * 255);
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev, grass);
  EXPECT_NEAR(mean[0], 255 * scene.ground.mean_albedo, 40.0) << "grass (its mid and large layers shade it +-0.15)";
  EXPECT_GT(stddev[0], 15.0) << "grass is textured";
}

// ---- sea --------------------------------------------------------------------------------

TEST_F(StyleTest, SeaLayerMovesAsItsWaveVelocityPredicts) {
  for (const int layer : {0, 1}) {
    // GIVEN sea.yaml with one wave layer alone (the others flat, no foam, no glint)
    SceneParams scene = test_util::LoadSceneFile("sea");
    GroundLayerParams* layers[] = {&scene.ground.fine, &scene.ground.mid, &scene.ground.large};
    for (int i = 0; i < 3; ++i) layers[i]->contrast = i == layer ? 0.6 : 0.0;
    scene.ground.sea.whitecap_threshold = 1.0;
    scene.ground.sea.glint_radiance = 0.0;
    Use(scene);
    const WaveMotion& m = layer == 0 ? scene.ground.sea.fine : scene.ground.sea.mid;
    // WHEN one pose is rendered at two exposure times 0.12 s apart (mid-points)
    const CameraPose pose = Pose({4.0, -2.0, -kHeight20m}, DownwardCamera(0.3));
    constexpr TimeUs kT1Us = 2'000'000, kDtUs = 120'000;
    const Image a = Render(pose, kT1Us), b = Render(pose, kT1Us + kDtUs);
    // THEN the pattern moved in the image as the water moved on the ground
    const double d_m = m.speed_mps * SecondsFromUs(kDtUs);
    const Eigen::Vector2d d_ne = d_m * Eigen::Vector2d(std::cos(Rad(m.direction_deg)), std::sin(Rad(m.direction_deg)));
    const Eigen::Vector2d p_ne = pose.p_cam_ned.head<2>();
    const Eigen::Vector2d expected = *ProjectGround(pose, p_ne + d_ne) - *ProjectGround(pose, p_ne);
    const test_util::ShiftFit fit = MeasureShift(ToFloat(a), ToFloat(b));
    constexpr double kShiftTolerancePx = 0.3;  // as the renderer's geometry checks
    EXPECT_NEAR(fit.shift_px.x, expected.x(), kShiftTolerancePx) << "layer " << layer;
    EXPECT_NEAR(fit.shift_px.y, expected.y(), kShiftTolerancePx) << "layer " << layer;
    EXPECT_GT(fit.ncc, 0.9) << "layer " << layer << ": the same pattern, moved";
    EXPECT_GT(expected.norm(), 3.0) << "the move is large enough to tell apart";
  }
}

TEST_F(StyleTest, SeaChangesBetweenFieldsAndIsTheSameAtTheSameTime) {
  // GIVEN sea.yaml as it is, one pose
  Use(test_util::LoadSceneFile("sea"));
  const CameraPose pose = Pose({0.0, 0.0, -kHeight20m}, DownwardCamera(0.0));
  // WHEN rendered at t, at t again (after another time), and one field period later
  const Image a = Render(pose, 3'000'000);
  Render(pose, 7'000'000);
  const Image again = Render(pose, 3'000'000);
  const Image later = Render(pose, 3'020'000);
  // THEN the same time gives the same bits, 20 ms later the water has moved
  EXPECT_TRUE(a.pixels == again.pixels);
  constexpr double kMinMeanChangeDn = 1.0;  // ripples move 2.5 cm (~0.9 px) in 20 ms
  EXPECT_GT(test_util::MeanAbsDiff(a, later), kMinMeanChangeDn);
}

// ---- urban ------------------------------------------------------------------------------

TEST_F(StyleTest, UrbanBlocksDifferFromOneAnother) {
  // GIVEN urban.yaml, and a grid-aligned camera 150 m up over each of two blocks one
  // nominal block spacing apart along the grid
  const SceneParams scene = test_util::LoadSceneFile("urban");
  Use(scene);
  const UrbanParams& u = scene.ground.urban;
  const Eigen::Vector2d along(std::cos(Rad(u.grid_heading_deg)), std::sin(Rad(u.grid_heading_deg)));
  const double yaw = Rad(u.grid_heading_deg);
  const CameraPose a = Pose({100.0, 50.0, -150.0}, DownwardCamera(yaw));
  const Eigen::Vector2d b_ne = a.p_cam_ned.head<2>() + 2 * u.block_length_m * along;
  const CameraPose b = Pose({b_ne.x(), b_ne.y(), -150.0}, DownwardCamera(yaw));
  // WHEN both are rendered
  const cv::Mat1f image_a = ToFloat(Render(a)), image_b = ToFloat(Render(b));
  // THEN the streets did not land in the same places (jitter) nor roofs in the same grays:
  // a regular grid would give the same picture up to the fine texture
  const test_util::ShiftFit fit = MeasureShift(image_a, image_b);
  const bool same_picture = std::abs(fit.shift_px.x) < 2 && std::abs(fit.shift_px.y) < 2 && fit.ncc > 0.8;
  EXPECT_FALSE(same_picture) << "shift " << fit.shift_px << ", ncc " << fit.ncc;
  cv::Scalar mean, stddev;
  cv::meanStdDev(image_a, mean, stddev);
  EXPECT_GT(stddev[0], 20.0) << "streets, kerbs and roofs of several grays";
}

// ---- image ------------------------------------------------------------------------------

TEST_F(StyleTest, ImagePixelLandsOnTheWorldPointTheSceneFileGivesIt) {
  // GIVEN image.yaml with the image turned to 30 deg and moved, and a camera 20 m up near
  // the marker of test_pattern.png (a white square, centre at pixel (259.5, 51.5), in a
  // black frame; nothing else in the image is brighter than 215)
  SceneParams scene = test_util::LoadSceneFile("image");
  GroundImageParams& im = scene.ground.image;
  im.heading_deg = 30.0;
  im.origin_ned_m = Eigen::Vector3d(120.0, -35.0, 0.0);
  Use(scene);
  const Eigen::Vector2d up(std::cos(Rad(im.heading_deg)), std::sin(Rad(im.heading_deg)));
  const Eigen::Vector2d right(-up.y(), up.x());
  const Eigen::Vector2d marker_ne = im.origin_ned_m.head<2>() + im.metres_per_pixel * (259.5 * right - 51.5 * up);
  const CameraPose pose = Pose({marker_ne.x() + 1.3, marker_ne.y() - 0.8, -kHeight20m}, DownwardCamera(-0.25));
  // WHEN rendered
  const cv::Mat1f image = ToFloat(Render(pose));
  // THEN the bright square's centroid is where the camera model puts the marker's centre
  const Eigen::Vector2d expected = *ProjectGround(pose, marker_ne);
  const cv::Rect window(static_cast<int>(expected.x()) - 40, static_cast<int>(expected.y()) - 25, 80, 50);
  cv::Mat1f weight;
  cv::threshold(image(window), weight, 235.0, 0, cv::THRESH_TOZERO);
  const cv::Moments mo = cv::moments(weight);
  ASSERT_GT(mo.m00, 0) << "no marker near " << expected.transpose();
  const Eigen::Vector2d centroid(window.x + mo.m10 / mo.m00, window.y + mo.m01 / mo.m00);
  constexpr double kCentroidTolerancePx = 0.3;  // a symmetric blob: its centroid is unbiased
  EXPECT_NEAR(centroid.x(), expected.x(), kCentroidTolerancePx);
  EXPECT_NEAR(centroid.y(), expected.y(), kCentroidTolerancePx);
  // AND far outside the image the ground is the flat fill
  const CameraPose away = Pose({marker_ne.x() + 60.0, marker_ne.y(), -kHeight20m}, DownwardCamera(0.0));
  double lo = 0, hi = 0;
  cv::minMaxLoc(ToFloat(Render(away)), &lo, &hi);
  constexpr double kUnormRoundingDn = 1.0;
  EXPECT_NEAR(lo, 255 * im.fill_albedo, kUnormRoundingDn);
  EXPECT_NEAR(hi, 255 * im.fill_albedo, kUnormRoundingDn);
}

TEST(GroundImageTest, MissingOrUnreadableFileIsAConfigErrorNamingTheKeyAndFile) {
  // GIVEN the image style naming a file that does not exist, and one that is not an image
  const std::string not_an_image = ::testing::TempDir() + "heli_not_an_image.png";
  test_util::WriteTextFile(not_an_image, "this is not a PNG\n");
  for (const std::string& path : {std::string("/no/such/dir/ground.png"), not_an_image}) {
    SceneParams scene = test_util::LoadSceneFile("image");
    scene.ground.image.image_path = path;
    // WHEN a renderer is made  THEN a ConfigError names the key and the file, before any EGL
    try {
      Renderer::Create(scene, CameraGeometry{}, kSeed, RenderBackend::kSoftware);
      ADD_FAILURE() << "expected a ConfigError for " << path;
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("ground.image.image_path"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

TEST(GroundStyleTest, EveryStyleNameParsesAndOnlyTheSeaMoves) {
  // GIVEN each style  THEN its name parses back, and only the sea's layers drift with time
  for (const char* name : {"grass", "airfield", "sea", "urban", "image"}) {
    ASSERT_TRUE(ParseGroundStyle(name).has_value()) << name;
    GroundParams ground;
    ground.style = name;
    const bool sea = std::string(name) == "sea";
    EXPECT_EQ(LayerDriftNe(ground, 1, 10.0).norm() > 0, sea) << name;
  }
  EXPECT_FALSE(ParseGroundStyle("gravel").has_value());
  // AND the sea's drift is speed x time along the direction (north = 0 deg, east = 90 deg)
  GroundParams sea;
  sea.style = "sea";
  sea.sea.mid = {.speed_mps = 2.0, .direction_deg = 90.0};
  const Eigen::Vector2d d = LayerDriftNe(sea, 1, 3.0);
  EXPECT_NEAR(d.x(), 0.0, 1e-12);
  EXPECT_NEAR(d.y(), 6.0, 1e-12);
}

}  // namespace
}  // namespace heli::scenes
