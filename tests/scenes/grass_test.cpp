// The "grass" style as the vision sensor needs it: at 20 m, 30x28 templates find strong
// corners and track through a small move, turn and descent, after the camera's own effects.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/rotation.h"
#include "renderer_fixture.h"
#include "scene_test_util.h"
#include "scenes/camera_sensor.h"

namespace heli::scenes {
namespace {

using test_util::DownwardCamera;
using test_util::kHeight20m;
using test_util::kSeed;
using test_util::Pose;
using test_util::ToFloat;

class GrassTest : public test_util::RendererFixture {
 protected:
  // The field as the vision sensor gets it: the default scene through the default camera effects.
  static Image Exposed(const CameraPose& pose, TimeUs start_us) {
    if (!exposing_) exposing_ = Renderer::Create(scene_, geometry_, kSeed, RenderBackend::kSoftware, CameraEffects{});
    return exposing_->RenderField(pose, FieldParity::kEven, start_us, start_us + 2000);
  }
  static void TearDownTestSuite() {
    exposing_.reset();  // before EGL's own exit handlers
    RendererFixture::TearDownTestSuite();
  }
  static inline std::unique_ptr<Renderer> exposing_;
};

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

TEST_F(GrassTest, OffersTrackableTemplatesAt20m) {
  // GIVEN two fields 20 m above the grass as the vision sensor gets them (default sensor
  // effects, 45 gray levels), the second after a 0.13 m / 0.21 m move, 0.2 m lower, 0.5 deg
  // turned
  const CameraPose a = Pose({5.0, -3.0, -kHeight20m}, DownwardCamera(0.2));
  const CameraPose b = Pose(a.p_cam_ned + Eigen::Vector3d(0.13, 0.21, 0.2), DownwardCamera(0.2 + 0.5 * kPi / 180));
  const cv::Mat1f image_a = ToFloat(Exposed(a, 1000)), image_b = ToFloat(Exposed(b, 21000));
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

TEST_F(GrassTest, HasStrongCornersInNearlyEveryTemplateAt20m) {
  // GIVEN a field 20 m above the grass as the vision sensor gets it
  const cv::Mat1f image = ToFloat(Exposed(Pose({5.0, -3.0, -kHeight20m}, DownwardCamera(0.2)), 1000));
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

}  // namespace
}  // namespace heli::scenes
