#include "vision/feature_patch.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace heli::vision {
namespace {

// d(uv) / d(north, east) of a ground feature: minus the state's north and east columns
// (moving the camera north moves the feature south in the view).
std::optional<Eigen::Matrix2d> GroundJacobian(const FeatureProjection& projection) {
  const Eigen::Matrix2d j = -projection.h.block<2, 2>(0, kNorth);
  if (!(std::abs(j.determinant()) > 1e-12)) return std::nullopt;
  return j;
}

// The affine map (2 x 3, OpenCV's) from destination pixels to source pixels: centre on centre.
cv::Mat DestinationToSource(const Eigen::Matrix2d& a, const Eigen::Vector2d& dst_centre,
                            const Eigen::Vector2d& src_centre) {
  const Eigen::Vector2d t = src_centre - a * dst_centre;
  return (cv::Mat_<double>(2, 3) << a(0, 0), a(0, 1), t.x(), a(1, 0), a(1, 1), t.y());
}

Eigen::Vector2d Centre(int width_px, int height_px) { return {0.5 * (width_px - 1), 0.5 * (height_px - 1)}; }

}  // namespace

PixelRect PatchFootprint(const Eigen::Vector2d& centre_px, int size_px) {
  const double half = 0.5 * (size_px - 1);
  const int x0 = static_cast<int>(std::floor(centre_px.x() - half)) - 1;
  const int y0 = static_cast<int>(std::floor(centre_px.y() - half)) - 1;
  const int x1 = static_cast<int>(std::floor(centre_px.x() + half)) + 2;  // the last sample's right neighbour, + 1
  const int y1 = static_cast<int>(std::floor(centre_px.y() + half)) + 2;
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

std::optional<FeaturePatch> CapturePatch(const cv::Mat& image, const Eigen::Vector2d& centre_px, int size_px,
                                         const StateVector& x, const TiltAngles& tilt) {
  const double half = 0.5 * (size_px - 1);
  if (centre_px.x() - half < 0 || centre_px.y() - half < 0 || centre_px.x() + half > image.cols - 1 ||
      centre_px.y() + half > image.rows - 1) {
    return std::nullopt;
  }
  FeaturePatch patch{cv::Mat1b(size_px, size_px), x, tilt};
  const cv::Mat map = DestinationToSource(Eigen::Matrix2d::Identity(), Centre(size_px, size_px), centre_px);
  cv::warpAffine(image, patch.pixels, map, patch.pixels.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  return patch;
}

std::optional<Eigen::Matrix2d> PatchFromTemplate(const FeaturePatch& patch, const FeatureProjection& predicted,
                                                 const CameraGeometry& camera, const FieldIntrinsics& k,
                                                 const Eigen::Vector3d& p_ned) {
  const std::optional<FeatureProjection> captured = ProjectFeature(patch.x, patch.tilt, camera, k, p_ned);
  if (!captured) return std::nullopt;
  const auto then = GroundJacobian(*captured), now = GroundJacobian(predicted);
  if (!then || !now) return std::nullopt;
  return Eigen::Matrix2d(*then * now->inverse());
}

std::optional<Eigen::Matrix2d> PatchFromTemplate(const FeaturePatch& patch, const StateVector& x,
                                                 const TiltAngles& tilt, const CameraGeometry& camera,
                                                 const FieldIntrinsics& k, const Eigen::Vector3d& p_ned) {
  const std::optional<FeatureProjection> predicted = ProjectFeature(x, tilt, camera, k, p_ned);
  if (!predicted) return std::nullopt;
  return PatchFromTemplate(patch, *predicted, camera, k, p_ned);
}

cv::Mat1b WarpTemplate(const FeaturePatch& patch, const Eigen::Matrix2d& patch_from_template, int width_px,
                       int height_px) {
  cv::Mat1b templ(height_px, width_px);
  const cv::Mat map =
      DestinationToSource(patch_from_template, Centre(width_px, height_px), Centre(patch.pixels.cols, patch.pixels.rows));
  cv::warpAffine(patch.pixels, templ, map, templ.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_REPLICATE);
  return templ;
}

bool TemplateFitsPatch(const FeaturePatch& patch, const Eigen::Matrix2d& patch_from_template, int width_px,
                       int height_px, double margin_px) {
  const Eigen::Vector2d half(0.5 * width_px, 0.5 * height_px);  // to the outer edges of the corner pixels
  const double limit = 0.5 * patch.pixels.cols - margin_px;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const Eigen::Vector2d corner = patch_from_template * Eigen::Vector2d(sx * half.x(), sy * half.y());
      if (std::abs(corner.x()) > limit || std::abs(corner.y()) > limit) return false;
    }
  }
  return true;
}

}  // namespace heli::vision
