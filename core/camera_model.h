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

/// Lens, sensor and mounting of the downward camera (scenes/camera.yaml, `geometry`).
struct CameraGeometry {
  double focal_length_mm{8.0};    ///< the paper's 8 mm wide-angle lens
  double sensor_width_mm{8.8};    ///< 2/3-inch CCD active area
  double sensor_height_mm{6.6};
  int frame_width_px{756};        ///< PAL CCD: 756 x 576 frame, two fields of 288 lines
  int frame_height_px{576};
  double principal_offset_x_px{0};  ///< principal point from the frame centre [frame px]
  double principal_offset_y_px{0};
  Eigen::Vector3d p_cam_in_body{0.0, 0.0, 1.0};  ///< camera position, body axes from CG [m]
  double mount_roll_deg{0};   ///< mount angles from the default mounting, 3-2-1 in body axes
  double mount_pitch_deg{0};  ///< tilt of the optical axis forward of straight down
  double mount_yaw_deg{0};

  template <class V>
  void Visit(V& v) {
    v("focal_length_mm", focal_length_mm);
    v("sensor_width_mm", sensor_width_mm);
    v("sensor_height_mm", sensor_height_mm);
    v("frame_width_px", frame_width_px);
    v("frame_height_px", frame_height_px);
    v("principal_offset_x_px", principal_offset_x_px);
    v("principal_offset_y_px", principal_offset_y_px);
    v("p_cam_in_body", p_cam_in_body);
    v("mount_roll_deg", mount_roll_deg);
    v("mount_pitch_deg", mount_pitch_deg);
    v("mount_yaw_deg", mount_yaw_deg);
  }
  std::vector<std::string> Validate() const;
};

/// Pinhole intrinsics of one field (288 lines: pixels twice as tall as wide on the sensor).
struct FieldIntrinsics {
  int width_px{0};
  int height_px{0};
  double fx_px{0};
  double fy_px{0};
  double cx_px{0};  ///< principal point, origin at the top-left pixel's centre
  double cy_px{0};

  /// Pixel of a point in camera axes (x right, y down, z along the optical axis); none
  /// when the point is not in front of the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& p_in_cam) const;
  /// Jacobian of Project with respect to p_in_cam (2x3), for z > 0.
  Eigen::Matrix<double, 2, 3> ProjectJacobian(const Eigen::Vector3d& p_in_cam) const;
  /// Ray direction in camera axes through a pixel (z = 1).
  Eigen::Vector3d Ray(const Eigen::Vector2d& uv_px) const;
  bool Contains(const Eigen::Vector2d& uv_px, double margin_px) const;
};

/// Intrinsics of the field of the given parity: the odd field's lines lie one frame line
/// (half a field line) below the even field's.
FieldIntrinsics MakeFieldIntrinsics(const CameraGeometry& g, FieldParity parity);

/// Orientation of camera axes in body axes: by default the optical axis along body z
/// (down) with the image's top towards the nose, then the mount angles.
Eigen::Quaterniond CameraToBody(const CameraGeometry& g);

}  // namespace heli
