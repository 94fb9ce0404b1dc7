#include "core/camera_model.h"

#include <Eigen/LU>
#include <cmath>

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
  p.Require(near_limit_m >= 0, "near_limit_m", "must be >= 0");
  p.Require(far_limit_m > near_limit_m, "far_limit_m", "must be above near_limit_m");
  // The lens must map the image's radius one to one (radial factor increasing out to the
  // corners' distorted radius, with margin), or rays through pixels are not unique.
  const bool optics_valid = focal_length_mm > 0 && sensor_width_mm > 0 && sensor_height_mm > 0;
  const double corner_x = 0.5 * sensor_width_mm / focal_length_mm, corner_y = 0.5 * sensor_height_mm / focal_length_mm;
  const double r_max = optics_valid ? 1.5 * std::hypot(corner_x, corner_y) : 0.0;
  bool monotonic = true;
  constexpr int kSamples = 200;
  for (int i = 1; i <= kSamples && monotonic; ++i) {
    const double r = r_max * i / kSamples;
    const double r2 = r * r;
    // d/dr [r (1 + k1 r^2 + k2 r^4 + k3 r^6)]
    const double slope = 1 + 3 * distortion.k1 * r2 + 5 * distortion.k2 * r2 * r2 + 7 * distortion.k3 * r2 * r2 * r2;
    monotonic = slope > 0.2;
  }
  p.Require(monotonic, "distortion_k1", "the radial distortion (k1, k2, k3) folds the image over within 1.5x its corners");
  p.Require(std::abs(distortion.p1) < 0.05 && std::abs(distortion.p2) < 0.05, "distortion_p1",
            "tangential distortion p1, p2 must be within +-0.05");
  return p.Take();
}

Eigen::Vector2d LensDistortion::Distort(const Eigen::Vector2d& xy) const {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x), y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

Eigen::Matrix2d LensDistortion::Jacobian(const Eigen::Vector2d& xy) const {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const double d_radial_d_r2 = k1 + r2 * (2 * k2 + 3 * r2 * k3);
  Eigen::Matrix2d j;
  j(0, 0) = radial + 2 * x * x * d_radial_d_r2 + 2 * p1 * y + 6 * p2 * x;
  j(0, 1) = 2 * x * y * d_radial_d_r2 + 2 * p1 * x + 2 * p2 * y;
  j(1, 0) = 2 * x * y * d_radial_d_r2 + 2 * p1 * x + 2 * p2 * y;
  j(1, 1) = radial + 2 * y * y * d_radial_d_r2 + 6 * p1 * y + 2 * p2 * x;
  return j;
}

Eigen::Vector2d LensDistortion::Undistort(const Eigen::Vector2d& xy_distorted) const {
  if (IsZero()) return xy_distorted;
  constexpr int kMaxIterations = 20;
  constexpr double kTolerance = 1e-14;
  Eigen::Vector2d xy = xy_distorted;
  for (int i = 0; i < kMaxIterations; ++i) {
    const Eigen::Vector2d step = Jacobian(xy).partialPivLu().solve(Distort(xy) - xy_distorted);
    xy -= step;
    if (step.cwiseAbs().maxCoeff() < kTolerance) break;
  }
  return xy;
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
  k.distortion = g.distortion;
  return k;
}

Eigen::Vector2d FieldIntrinsics::PixelOfNormalized(const Eigen::Vector2d& xy) const {
  const Eigen::Vector2d d = distortion.Distort(xy);
  return {fx_px * d.x() + cx_px, fy_px * d.y() + cy_px};
}

std::optional<Eigen::Vector2d> FieldIntrinsics::Project(const Eigen::Vector3d& p_in_cam) const {
  if (p_in_cam.z() <= 1e-6) return std::nullopt;
  return PixelOfNormalized(p_in_cam.head<2>() / p_in_cam.z());
}

Eigen::Matrix<double, 2, 3> FieldIntrinsics::ProjectJacobian(const Eigen::Vector3d& p) const {
  const double inv_z = 1.0 / p.z();
  // d(x/z, y/z)/dp, then the lens, then the pixel scales.
  Eigen::Matrix<double, 2, 3> d_normalized;
  d_normalized << inv_z, 0.0, -p.x() * inv_z * inv_z,  //
      0.0, inv_z, -p.y() * inv_z * inv_z;
  const Eigen::Matrix2d scale = Eigen::Vector2d(fx_px, fy_px).asDiagonal();
  return scale * distortion.Jacobian(p.head<2>() * inv_z) * d_normalized;
}

Eigen::Vector3d FieldIntrinsics::Ray(const Eigen::Vector2d& uv_px) const {
  const Eigen::Vector2d xy = distortion.Undistort({(uv_px.x() - cx_px) / fx_px, (uv_px.y() - cy_px) / fy_px});
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0);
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
