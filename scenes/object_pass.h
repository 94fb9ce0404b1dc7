#pragma once
// Draws the flat objects (scenes/objects.h) over the ground: per object a screen-space quad
// around its image, whose fragments take the share of their field pixel that the object's
// outline covers (distances to its four edges, through the lens at the corners), blended
// over what is there: sub-pixel edges, as the CCD's pixel area sums them.
#include <GLES3/gl3.h>

#include <vector>

#include "core/camera_model.h"
#include "core/signals.h"
#include "scenes/lighting.h"
#include "scenes/objects.h"

namespace heli::scenes {

class ObjectPass {
 public:
  /// Compiles the program (RenderError on failure). `brightness`: radiance of albedo 1;
  /// `lighting`: the sun's direction and the ambient share for the objects' shadows.
  ObjectPass(std::vector<FlatObjectParams> objects, double brightness, const LightingParams& lighting);
  ~ObjectPass();
  ObjectPass(const ObjectPass&) = delete;
  ObjectPass& operator=(const ObjectPass&) = delete;

  /// Draws every raised object's shadow on the ground (the outline cast along the sun's
  /// direction, keeping the ambient light), then every object, lowest first, at t_s seen from
  /// `pose` through `k` into the bound framebuffer.
  void Draw(const CameraPose& pose, const FieldIntrinsics& k, double t_s);
  bool empty() const { return objects_.empty(); }

 private:
  void DrawOutline(const std::vector<Eigen::Vector2d>& corners_px, const FieldIntrinsics& k);

  std::vector<FlatObjectParams> objects_;  ///< sorted by height, lowest first
  double brightness_;
  LightingParams lighting_;
  GLuint program_{0};
  GLuint vertex_array_{0};
  GLuint vertex_buffer_{0};
  GLint corners_loc_{-1};
  GLint orientation_loc_{-1};
  GLint radiance_loc_{-1};
  GLint shadow_keep_loc_{-1};
};

}  // namespace heli::scenes
