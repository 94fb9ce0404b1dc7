#include "scenes/field_projection.h"

#include "core/check.h"

namespace heli::scenes {

Eigen::Matrix4d ClipFromCamera(const FieldIntrinsics& k, double near_m, double far_m) {
  HELI_CHECK(k.width_px > 0 && k.height_px > 0, "empty field " << k.width_px << "x" << k.height_px);
  HELI_CHECK(near_m > 0 && far_m > near_m, "near " << near_m << ", far " << far_m);
  const double w = k.width_px, h = k.height_px;
  // x_ndc = 2 (u + 0.5) / W - 1 with u = fx x / z + cx; clip w = z. Likewise y with v, not
  // negated: NDC y = -1 is window row 0, which glReadPixels returns first (the image's top).
  Eigen::Matrix4d clip = Eigen::Matrix4d::Zero();
  clip(0, 0) = 2.0 * k.fx_px / w;
  clip(0, 2) = 2.0 * (k.cx_px + 0.5) / w - 1.0;
  clip(1, 1) = 2.0 * k.fy_px / h;
  clip(1, 2) = 2.0 * (k.cy_px + 0.5) / h - 1.0;
  // Depth: z_ndc = -1 at near, +1 at far (GL ES's default depth range).
  clip(2, 2) = (far_m + near_m) / (far_m - near_m);
  clip(2, 3) = -2.0 * far_m * near_m / (far_m - near_m);
  clip(3, 2) = 1.0;
  return clip;
}

Eigen::Matrix4d CameraFromLocal(const CameraPose& pose, const Eigen::Vector3d& origin_ned) {
  const Eigen::Matrix3d r_ned_to_cam = pose.q_cam_to_ned.normalized().toRotationMatrix().transpose();
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.topLeftCorner<3, 3>() = r_ned_to_cam;
  t.topRightCorner<3, 1>() = r_ned_to_cam * (origin_ned - pose.p_cam_ned);
  return t;
}

}  // namespace heli::scenes
