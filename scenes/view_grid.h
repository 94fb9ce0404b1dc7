#pragma once
// The ground as the camera sees it, tessellated in image space: a grid of vertices at fixed
// pixels of the field, each carrying the ground point its (distorted) pixel looks at. The
// rasterizer then interpolates ground coordinates perspective-correctly inside each cell, so
// the lens's distortion is drawn exactly at the vertices and to second order between them.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/camera_model.h"
#include "core/signals.h"

namespace heli::scenes {

/// One grid vertex as the vertex stage gets it.
struct ViewGridVertex {
  float clip[4];      ///< GL clip position: the vertex's pixel, depth from its camera-space z
  float local_ne[2];  ///< ground point, north/east from the local origin [m]
  float ground;       ///< 1 where the pixel sees the ground, 0 where it sees the sky
};

/// Image-space grid of one field size, with the rays of both parities precomputed.
class ViewGrid {
 public:
  /// Vertex spacing in field pixels across and down (the distortion's second-order error
  /// inside a cell scales with its square; a field line is two frame lines tall, so rows need
  /// half the spacing). Depth as ClipFromCamera's for near_m..far_m.
  ViewGrid(const std::array<FieldIntrinsics, 2>& intrinsics_by_parity, int step_x_px, int step_y_px, double near_m,
           double far_m);

  /// The vertices for `pose`, ground points relative to `origin_ned` (on the ground, down 0).
  void Compute(const CameraPose& pose, FieldParity parity, const Eigen::Vector3d& origin_ned,
               std::vector<ViewGridVertex>& out) const;

  /// Triangle indices of the grid (two per cell), the same for every pose.
  const std::vector<unsigned short>& indices() const { return indices_; }
  int vertex_count() const { return columns_ * rows_; }
  /// Pixel of vertex i (field pixel coordinates, centre of the top-left pixel at 0, 0).
  Eigen::Vector2d Pixel(int i) const;

 private:
  int columns_{0}, rows_{0};
  int width_px_{0}, height_px_{0};
  std::vector<Eigen::Vector2d> pixels_;
  std::array<std::vector<Eigen::Vector3d>, 2> rays_cam_;  ///< by parity, z = 1
  std::vector<unsigned short> indices_;
  double far_m_;
  double depth_scale_{1}, depth_offset_{0};  ///< ClipFromCamera's depth row
};

}  // namespace heli::scenes
