#pragma once
// A feature's stored appearance and the template each cycle matches with: a square patch
// around the feature as the camera saw it, warped into the template by the local map between
// that view and the predicted one (the ground plane's image Jacobians at the feature), so a
// template follows a yaw turn (rotated by the heading change, in the field's 1:2 pixels) and
// a height change (scaled) instead of decorrelating within ~15 deg. The patch is refreshed
// now and then, centred where the feature's first patch is found (VisionSensor): tied to its
// ground point, so neither the matches' noise nor the estimate's error walks the template off it.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <optional>

#include "core/camera_model.h"
#include "core/field_pixels.h"
#include "vision/observer.h"

namespace heli::vision {

/// The patch and the view it was captured from.
struct FeaturePatch {
  cv::Mat1b pixels;  ///< square, centred on the feature ((size - 1) / 2)
  StateVector x;     ///< the state estimate at capture
  TiltAngles tilt;   ///< the attitude reference's roll and pitch at capture
};

/// The size x size patch of `image` centred on the sub-pixel `centre_px` (bilinear), seen
/// from state `x` and `tilt`; none when it does not fit inside the image.
std::optional<FeaturePatch> CapturePatch(const cv::Mat& image, const Eigen::Vector2d& centre_px, int size_px,
                                         const StateVector& x, const TiltAngles& tilt);

/// The pixels CapturePatch reads for a patch at `centre_px`: its bilinear samples' neighbours,
/// and a pixel to spare each way (warpAffine rounds its source coordinates to 1/32 px).
PixelRect PatchFootprint(const Eigen::Vector2d& centre_px, int size_px);

/// d(patch pixel) / d(template pixel) at the feature: the ground-plane image Jacobian at
/// capture times the inverse of the predicted view's; none when either view misses it.
std::optional<Eigen::Matrix2d> PatchFromTemplate(const FeaturePatch& patch, const StateVector& x,
                                                 const TiltAngles& tilt, const CameraGeometry& camera,
                                                 const FieldIntrinsics& intrinsics, const Eigen::Vector3d& p_ned);
/// The same with the predicted view's projection of the feature already made (the tracker's).
std::optional<Eigen::Matrix2d> PatchFromTemplate(const FeaturePatch& patch, const FeatureProjection& predicted,
                                                 const CameraGeometry& camera, const FieldIntrinsics& intrinsics,
                                                 const Eigen::Vector3d& p_ned);

/// The width x height template the patch shows through `patch_from_template` (bilinear,
/// centres on centres).
cv::Mat1b WarpTemplate(const FeaturePatch& patch, const Eigen::Matrix2d& patch_from_template, int width_px,
                       int height_px);

/// Whether a template of width x height through `patch_from_template` stays inside the patch
/// with `margin_px` to spare (else the patch must be refreshed first).
bool TemplateFitsPatch(const FeaturePatch& patch, const Eigen::Matrix2d& patch_from_template, int width_px,
                       int height_px, double margin_px);

}  // namespace heli::vision
