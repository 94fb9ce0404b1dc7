#include "core/camera_model.h"

#include "core/config.h"
#include "core/rotation.h"

namespace heli {

std::vector<std::string> CameraGeometry::Validate() const {
  config::Problems p;
  p.Require(focal_length_mm > 0, "focal_length_mm", "must be > 0");
  p.Require(sensor_width_mm > 0, "sensor_width_mm", "must be > 0");
  p.Require(sensor_height_mm > 0, "sensor_height_mm", "must be > 0");
  p.Require(frame_width_px >= 64 && frame_width_px <= 8192, "frame_width_px", "must be in 64..8192");
  p.Require(frame_height_px >= 64 && frame_height_px <= 8192 && frame_height_px % 2 == 0,
            "frame_height_px", "must be an even number in 64..8192 (two fields)");
  p.Require(std::abs(mount_pitch_deg) < 80, "mount_pitch_deg", "must be within +-80 deg");
  return p.Take();
}

FieldIntrinsics MakeFieldIntrinsics(const CameraGeometry& g, FieldParity parity) {
  const double pitch_x_mm = g.sensor_width_mm / g.frame_width_px;
  const double pitch_y_frame_mm = g.sensor_height_mm / g.frame_height_px;
  FieldIntrinsics k;
  k.width_px = g.frame_width_px;
  k.height_px = g.frame_height_px / 2;
  k.fx_px = g.focal_length_mm / pitch_x_mm;
  k.fy_px = g.focal_length_mm / (2.0 * pitch_y_frame_mm);
  k.cx_px = 0.5 * (g.frame_width_px - 1) + g.principal_offset_x_px;
  // Frame row r holds field row (r - parity) / 2.
  const double cy_frame = 0.5 * (g.frame_height_px - 1) + g.principal_offset_y_px;
  k.cy_px = 0.5 * (cy_frame - static_cast<double>(parity == FieldParity::kOdd ? 1 : 0));
  return k;
}

std::optional<Eigen::Vector2d> FieldIntrinsics::Project(const Eigen::Vector3d& p_in_cam) const {
  if (p_in_cam.z() <= 1e-6) return std::nullopt;
  return Eigen::Vector2d(fx_px * p_in_cam.x() / p_in_cam.z() + cx_px,
                         fy_px * p_in_cam.y() / p_in_cam.z() + cy_px);
}

Eigen::Matrix<double, 2, 3> FieldIntrinsics::ProjectJacobian(const Eigen::Vector3d& p) const {
  const double inv_z = 1.0 / p.z();
  Eigen::Matrix<double, 2, 3> j;
  j << fx_px * inv_z, 0.0, -fx_px * p.x() * inv_z * inv_z,  //
      0.0, fy_px * inv_z, -fy_px * p.y() * inv_z * inv_z;
  return j;
}

Eigen::Vector3d FieldIntrinsics::Ray(const Eigen::Vector2d& uv_px) const {
  return Eigen::Vector3d((uv_px.x() - cx_px) / fx_px, (uv_px.y() - cy_px) / fy_px, 1.0);
}

bool FieldIntrinsics::Contains(const Eigen::Vector2d& uv, double margin_px) const {
  return uv.x() >= margin_px && uv.y() >= margin_px && uv.x() <= width_px - 1 - margin_px &&
         uv.y() <= height_px - 1 - margin_px;
}

Eigen::Quaterniond CameraToBody(const CameraGeometry& g) {
  // Default: camera x = body y (right), camera y = -body x (image top to the nose),
  // camera z = body z (down).
  Eigen::Matrix3d r_default;
  r_default << 0, -1, 0,  //
      1, 0, 0,            //
      0, 0, 1;
  // Mount angles in the body's own axes: yaw about z, pitch (optical axis forward) about y,
  // roll about x.
  const Eigen::Quaterniond q_mount =
      QuatFromEuler321({Rad(g.mount_yaw_deg), Rad(g.mount_pitch_deg), Rad(g.mount_roll_deg)});
  return (q_mount * Eigen::Quaterniond(r_default)).normalized();
}

}  // namespace heli
