// Template warping from a feature's stored patch: the warp against its closed form for a
// camera looking straight down, and warped templates against fields ray-cast over a known
// ground texture from the turned and lowered view.
#include "vision/feature_patch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/rotation.h"

namespace heli::vision {
namespace {

StateVector State(double heading_deg, double height_m) {
  StateVector x = StateVector::Zero();
  x[kNorth] = 0.3;
  x[kEast] = -0.2;
  x[kHeight] = height_m;
  x[kHeading] = Rad(heading_deg);
  return x;
}

// The camera's height above the ground for state x: the default mount is 1 m below the CG.
double CameraHeight(const StateVector& x, const CameraGeometry& camera) {
  return -CameraPoseFromState(x, TiltAngles{}, camera).p_cam_ned.z();
}

Eigen::Matrix2d Rotation(double angle) { return Eigen::Rotation2Dd(angle).toRotationMatrix(); }

TEST(FeaturePatchTest, WarpUnderTheCameraIsTheHeadingChangeInFieldPixelsTimesTheHeightRatio) {
  // GIVEN a feature straight below the camera, captured at heading 10 deg and 20 m
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  const StateVector then = State(10, 20), now = State(47, 17);
  const Eigen::Vector3d below = CameraPoseFromState(then, TiltAngles{}, camera).p_cam_ned.cwiseProduct(Eigen::Vector3d(1, 1, 0));
  FeaturePatch patch{cv::Mat1b(48, 48, uchar{0}), then, TiltAngles{}};
  // WHEN seen turned 37 deg and 3 m lower (still straight below)
  const auto warp = PatchFromTemplate(patch, now, TiltAngles{}, camera, k, below);
  ASSERT_TRUE(warp.has_value());
  // THEN a template pixel step is the patch's rotated by the turn in square (metric) pixels,
  // F R(turn) F^-1 with F = diag(fx, fy), shrunk by the ratio of the camera's heights
  const Eigen::Matrix2d f = Eigen::Vector2d(k.fx_px, k.fy_px).asDiagonal();
  const Eigen::Matrix2d expected =
      CameraHeight(now, camera) / CameraHeight(then, camera) * f * Rotation(Rad(37)) * f.inverse();
  EXPECT_LT((*warp - expected).cwiseAbs().maxCoeff(), 1e-9) << *warp << "\nvs\n" << expected;
  // AND the same view gives the identity
  EXPECT_LT((*PatchFromTemplate(patch, then, TiltAngles{}, camera, k, below) - Eigen::Matrix2d::Identity())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

// A field ray-cast over a smooth random ground texture (1 cm texels, bilinear), as the camera
// of state x sees it.
class GroundViews : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cv::Mat1f noise(2000, 2000);
    cv::RNG rng(3);
    rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
    cv::GaussianBlur(noise, ground_, cv::Size(0, 0), 2.5);  // features of ~5 cm, a few pixels at 15 m
    cv::normalize(ground_, ground_, 0, 255, cv::NORM_MINMAX);
  }
  static cv::Mat1b View(const StateVector& x, const TiltAngles& tilt) {
    const CameraPoseEstimate pose = CameraPoseFromState(x, tilt, camera_);
    const FieldIntrinsics k = MakeFieldIntrinsics(camera_, FieldParity::kEven);
    cv::Mat1b out(k.height_px, k.width_px);
    for (int v = 0; v < k.height_px; ++v) {
      for (int u = 0; u < k.width_px; ++u) {
        const Eigen::Vector3d d = pose.r_cam_to_ned * k.Ray(Eigen::Vector2d(u, v));
        const Eigen::Vector3d p = pose.p_cam_ned + (-pose.p_cam_ned.z() / d.z()) * d;
        // texel (col, row) = (east, north) / 1 cm + 1000, centres on integers
        const float col = static_cast<float>(p.y() * 100 + 1000), row = static_cast<float>(p.x() * 100 + 1000);
        cv::Mat1f sample;
        cv::getRectSubPix(ground_, cv::Size(1, 1), cv::Point2f(col, row), sample);
        out(v, u) = cv::saturate_cast<uchar>(sample(0, 0));
      }
    }
    return out;
  }
  static inline CameraGeometry camera_{};
  static inline cv::Mat1f ground_;
};

double Ncc(const cv::Mat1b& a, const cv::Mat1b& b) {
  cv::Mat1f r;
  cv::matchTemplate(a, b, r, cv::TM_CCOEFF_NORMED);
  return r(0, 0);
}

TEST_F(GroundViews, WarpedTemplateShowsWhatTheTurnedAndLoweredCameraSees) {
  // GIVEN a patch captured at heading 0 and 15 m, off the image centre, slightly tilted
  const FieldIntrinsics k = MakeFieldIntrinsics(camera_, FieldParity::kEven);
  const TiltAngles tilt{Rad(1.5), Rad(-2.0)};
  const StateVector then = State(0, 15), now = State(18, 13.5);
  const Eigen::Vector2d at_then(300.5, 100.5);
  const auto feature = GroundPointOfPixel(then, tilt, camera_, k, at_then);
  ASSERT_TRUE(feature.has_value());
  const auto patch = CapturePatch(View(then, tilt), at_then, 48, then, tilt);
  ASSERT_TRUE(patch.has_value());
  // WHEN the camera has turned 18 deg and descended 1.5 m, and the template is warped for it
  // (in the field's 1:2 pixels a 48 x 48 patch holds the 30 x 28 template turned ~20 deg: the
  // sensor refreshes patches at 15 deg)
  const auto at_now = ProjectFeature(now, tilt, camera_, k, *feature);
  ASSERT_TRUE(at_now.has_value());
  const auto warp = PatchFromTemplate(*patch, now, tilt, camera_, k, *feature);
  ASSERT_TRUE(warp.has_value());
  ASSERT_TRUE(TemplateFitsPatch(*patch, *warp, 30, 28, 1.0));
  const cv::Mat1b templ = WarpTemplate(*patch, *warp, 30, 28);
  // THEN it matches the new view's 30 x 28 around the feature's new pixel closely (bilinear
  // resampling twice is what keeps it below 1), where the plain crop of the patch does not
  cv::Mat1b seen;
  cv::getRectSubPix(View(now, tilt), cv::Size(30, 28), cv::Point2f(static_cast<float>(at_now->uv_px.x()),
                                                                   static_cast<float>(at_now->uv_px.y())),
                    seen);
  const cv::Mat1b unwarped = patch->pixels(cv::Rect(9, 10, 30, 28)).clone();
  EXPECT_GT(Ncc(seen, templ), 0.97);
  EXPECT_LT(Ncc(seen, unwarped), 0.6);
}

TEST(FeaturePatchTest, CaptureIsACopyOnTheGridAndNoneOutside) {
  cv::Mat1b image(100, 120);
  cv::RNG(5).fill(image, cv::RNG::UNIFORM, 0, 256);
  const auto patch = CapturePatch(image, Eigen::Vector2d(40.5, 30.5), 48, StateVector::Zero(), TiltAngles{});
  ASSERT_TRUE(patch.has_value());
  EXPECT_EQ(cv::norm(patch->pixels, image(cv::Rect(17, 7, 48, 48)), cv::NORM_INF), 0.0);
  EXPECT_FALSE(CapturePatch(image, Eigen::Vector2d(20.0, 30.5), 48, StateVector::Zero(), TiltAngles{}).has_value());
}

TEST(FeaturePatchTest, TemplateFitsWhileItsCornersStayInsideThePatch) {
  const FeaturePatch patch{cv::Mat1b(48, 48, uchar{0}), StateVector::Zero(), TiltAngles{}};
  // in the patch's own pixels any turn fits a 30 x 28 template in 48 x 48 (its half-diagonal
  // is 20.5 px) ...
  EXPECT_TRUE(TemplateFitsPatch(patch, Rotation(Rad(45)), 30, 28, 1.0));
  // ... a climb that shrinks the features 20 % does not (the template needs 1.2 x the area)
  EXPECT_FALSE(TemplateFitsPatch(patch, 1.2 * Rotation(Rad(45)), 30, 28, 1.0));
  EXPECT_TRUE(TemplateFitsPatch(patch, 1.2 * Eigen::Matrix2d::Identity(), 30, 28, 1.0));
}

}  // namespace
}  // namespace heli::vision
