#pragma once
// The camera's geometry, shared by the renderer (which draws through it) and the vision
// sensor (which inverts it): lens, sensor, interlaced field layout and mounting.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/signals.h"

namespace heli {

/// Brown-Conrady lens distortion in OpenCV's convention, on normalized image coordinates
/// (x, y) = (X / Z, Y / Z): x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2),
/// y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y. A property of the lens:
/// the same for both fields.
struct LensDistortion {
  double k1{0}, k2{0}, k3{0};  ///< radial
  double p1{0}, p2{0};         ///< tangential (decentering)

  /// Distorted normalized coordinates of undistorted ones.
  Eigen::Vector2d Distort(const Eigen::Vector2d& xy) const;
  /// d Distort / d xy.
  Eigen::Matrix2d Jacobian(const Eigen::Vector2d& xy) const;
  /// Inverse of Distort by Newton's method (to 1e-14; the lens must be invertible there).
  Eigen::Vector2d Undistort(const Eigen::Vector2d& xy_distorted) const;
  bool IsZero() const { return k1 == 0 && k2 == 0 && k3 == 0 && p1 == 0 && p2 == 0; }
};

/// Lens, sensor and mounting of the downward camera (scenes/camera.yaml, `geometry`).
struct CameraGeometry {
  double focal_length_mm{8.0};    ///< the paper's 8 mm wide-angle lens
  double sensor_width_mm{8.8};    ///< 2/3-inch CCD active area
  double sensor_height_mm{6.6};
  int frame_width_px{756};        ///< PAL CCD: 756 x 576 frame, two fields of 288 lines
  int frame_height_px{576};
  double principal_offset_x_px{0};  ///< principal point from the frame centre [frame px]
  double principal_offset_y_px{0};
  LensDistortion distortion{-0.05, 0.0, 0.0, 0.0, 0.0};  ///< mild barrel, see scenes/camera.yaml
  Eigen::Vector3d p_cam_in_body{0.0, 0.0, 1.0};  ///< camera position, body axes from the airframe's reference point (the nominal CG) [m]
  double mount_roll_deg{0};   ///< mount angles from the default mounting, 3-2-1 in body axes
  double mount_pitch_deg{0};  ///< tilt of the optical axis forward of straight down
  double mount_yaw_deg{0};
  /// The nearest range along the optical axis at which the image is sharp (the lens's depth of
  /// field, see scenes/camera.yaml). The renderer draws sharp at any range; the vision sensor
  /// does not look at a field taken nearer the ground than this.
  double near_limit_m{0.7};
  /// The highest the camera may hover over the ground for the vision-aided hold (see
  /// scenes/camera.yaml): a pixel's footprint grows with the height, and with it the estimate's
  /// protection level. A scenario asking for more is refused before it runs.
  double far_limit_m{120.0};

  template <class V>
  void Visit(V& v) {
    v("focal_length_mm", focal_length_mm);
    v("sensor_width_mm", sensor_width_mm);
    v("sensor_height_mm", sensor_height_mm);
    v("frame_width_px", frame_width_px);
    v("frame_height_px", frame_height_px);
    v("principal_offset_x_px", principal_offset_x_px);
    v("principal_offset_y_px", principal_offset_y_px);
    v("distortion_k1", distortion.k1);
    v("distortion_k2", distortion.k2);
    v("distortion_k3", distortion.k3);
    v("distortion_p1", distortion.p1);
    v("distortion_p2", distortion.p2);
    v("p_cam_in_body", p_cam_in_body);
    v("mount_roll_deg", mount_roll_deg);
    v("mount_pitch_deg", mount_pitch_deg);
    v("mount_yaw_deg", mount_yaw_deg);
    v("near_limit_m", near_limit_m);
    v("far_limit_m", far_limit_m);
  }
  std::vector<std::string> Validate() const;
};

/// Intrinsics of one field (288 lines: pixels twice as tall as wide on the sensor): pinhole
/// plus the lens's distortion.
struct FieldIntrinsics {
  int width_px{0};
  int height_px{0};
  double fx_px{0};
  double fy_px{0};
  double cx_px{0};  ///< principal point, origin at the top-left pixel's centre
  double cy_px{0};
  LensDistortion distortion;

  /// Pixel of a point in camera axes (x right, y down, z along the optical axis); none
  /// when the point is not in front of the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_in_cam) const;
  /// Jacobian of Project with respect to p_in_cam (2x3), for z > 0.
  Eigen::Matrix<double, 2, 3> ProjectJacobian(const Eigen::Vector3d& p_in_cam) const;
  /// Ray direction in camera axes through a pixel (z = 1), the distortion undone.
  Eigen::Vector3d Ray(const Eigen::Vector2d& uv_px) const;
  /// Pixel of undistorted normalized coordinates (X / Z, Y / Z).
  Eigen::Vector2d PixelOfNormalized(const Eigen::Vector2d& xy) const;
  bool Contains(const Eigen::Vector2d& uv_px, double margin_px) const;
};

/// Intrinsics of the field of the given parity: the odd field's lines lie one frame line
/// (half a field line) below the even field's.
FieldIntrinsics MakeFieldIntrinsics(const CameraGeometry& g, FieldParity parity);

/// Orientation of camera axes in body axes: by default the optical axis along body z
/// (down) with the image's top towards the nose, then the mount angles.
Eigen::Quaterniond CameraToBody(const CameraGeometry& g);

}  // namespace heli
