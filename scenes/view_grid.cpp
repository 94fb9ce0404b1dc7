#include "scenes/view_grid.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "scenes/field_projection.h"

namespace heli::scenes {
namespace {

// Vertices span the window from the image's left/top pixel edge (-0.5) to its right/bottom
// edge: `count` positions over `extent_px` pixels, the last one on the far edge.
std::vector<double> Positions(int extent_px, int step_px) {
  const int cells = (extent_px + step_px - 1) / step_px;
  std::vector<double> p;
  for (int i = 0; i <= cells; ++i) p.push_back(-0.5 + extent_px * static_cast<double>(i) / cells);
  return p;
}

}  // namespace

ViewGrid::ViewGrid(const std::array<FieldIntrinsics, 2>& k, int step_x_px, int step_y_px, double near_m, double far_m)
    : width_px_(k[0].width_px), height_px_(k[0].height_px), far_m_(far_m) {
  const Eigen::Matrix4d clip = ClipFromCamera(k[0], near_m, far_m);
  depth_scale_ = clip(2, 2);
  depth_offset_ = clip(2, 3);
  HELI_CHECK(step_x_px >= 1 && step_y_px >= 1, "view grid step " << step_x_px << " x " << step_y_px << " px");
  const std::vector<double> us = Positions(width_px_, step_x_px), vs = Positions(height_px_, step_y_px);
  columns_ = static_cast<int>(us.size());
  rows_ = static_cast<int>(vs.size());
  HELI_CHECK(columns_ * rows_ <= 65535, "view grid of " << columns_ << "x" << rows_ << " exceeds 16-bit indices");
  for (const double v : vs) {
    for (const double u : us) pixels_.emplace_back(u, v);
  }
  for (int parity = 0; parity < 2; ++parity) {
    for (const Eigen::Vector2d& uv : pixels_) rays_cam_[parity].push_back(k[parity].Ray(uv));
  }
  const auto at = [this](int row, int col) { return static_cast<unsigned short>(row * columns_ + col); };
  for (int r = 0; r + 1 < rows_; ++r) {
    for (int c = 0; c + 1 < columns_; ++c) {
      for (const unsigned short i : {at(r, c), at(r + 1, c), at(r, c + 1), at(r + 1, c), at(r + 1, c + 1), at(r, c + 1)}) {
        indices_.push_back(i);
      }
    }
  }
}

Eigen::Vector2d ViewGrid::Pixel(int i) const { return pixels_[static_cast<size_t>(i)]; }

void ViewGrid::Compute(const CameraPose& pose, FieldParity parity, const Eigen::Vector3d& origin_ned,
                       std::vector<ViewGridVertex>& out) const {
  const Eigen::Matrix3d r_cam_to_ned = pose.q_cam_to_ned.normalized().toRotationMatrix();
  const auto& rays = rays_cam_[static_cast<size_t>(parity)];
  // Depth as ClipFromCamera's: z_clip = a z + b, w = z.
  const double a = depth_scale_, b = depth_offset_;
  const double height_m = -pose.p_cam_ned.z();
  out.resize(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Vector3d d_ned = r_cam_to_ned * rays[i];
    // Distance along the ray (camera-space z, rays have z = 1) to the ground; beyond the far
    // plane or looking up it is sky, placed at the far plane along the ray.
    const bool hits = d_ned.z() > 0.0 && height_m > 0.0 && height_m / d_ned.z() < far_m_;
    const double z = hits ? height_m / d_ned.z() : far_m_;
    const Eigen::Vector3d p_ned = pose.p_cam_ned + z * d_ned;
    const Eigen::Vector2d& uv = pixels_[i];
    const double x_ndc = 2.0 * (uv.x() + 0.5) / width_px_ - 1.0;
    const double y_ndc = 2.0 * (uv.y() + 0.5) / height_px_ - 1.0;
    // Sky vertices sit just inside the far plane so that they are not clipped.
    const double z_clip = hits ? a * z + b : 0.999 * z;
    ViewGridVertex& v = out[i];
    v.clip[0] = static_cast<float>(x_ndc * z);
    v.clip[1] = static_cast<float>(y_ndc * z);
    v.clip[2] = static_cast<float>(z_clip);
    v.clip[3] = static_cast<float>(z);
    v.local_ne[0] = static_cast<float>(p_ned.x() - origin_ned.x());
    v.local_ne[1] = static_cast<float>(p_ned.y() - origin_ned.y());
    v.ground = hits ? 1.0f : 0.0f;
  }
}

}  // namespace heli::scenes
