#pragma once
// Draws the flat objects (scenes/objects.h) over the ground: per object a screen-space quad
// around its image, whose fragments take the share of their field pixel that the object's
// outline covers (distances to its four edges, through the lens at the corners), blended
// over what is there: sub-pixel edges, as the CCD's pixel area sums them.
#include <GLES3/gl3.h>

#include <array>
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
  ObjectPass(std::vector<FlatObjectParams> objects, std::vector<BoxObjectParams> boxes, double brightness,
             const LightingParams& lighting);
  ~ObjectPass();
  ObjectPass(const ObjectPass&) = delete;
  ObjectPass& operator=(const ObjectPass&) = delete;

  /// Draws every raised object's shadow on the ground (the outline cast along the sun's
  /// direction, keeping the ambient light), then every object, lowest first, at t_s seen from
  /// `pose` through `k` into the bound framebuffer.
  void Draw(const CameraPose& pose, const FieldIntrinsics& k, double t_s);
  bool empty() const { return objects_.empty() && boxes_.empty(); }
  static constexpr int kMaxOutlineCorners = 8;

 private:
  /// Draws a convex outline (at most kMaxOutlineCorners), `soft` per edge (from corner i to i + 1):
  /// 1 ramps the coverage over the pixel, 0 is a hard step.
  void DrawOutline(const std::vector<Eigen::Vector2d>& corners_px, const FieldIntrinsics& k,
                   const std::array<GLfloat, 8>& soft = AllSoft());
  static std::array<GLfloat, 8> AllSoft() {
    std::array<GLfloat, 8> s{};
    s.fill(1.0f);
    return s;
  }
  void DrawShadows(const CameraPose& pose, const FieldIntrinsics& k, double t_s);
  void DrawBoxes(const CameraPose& pose, const FieldIntrinsics& k, double t_s);

  std::vector<FlatObjectParams> objects_;  ///< sorted by height, lowest first
  std::vector<BoxObjectParams> boxes_;
  double brightness_;
  LightingParams lighting_;
  GLuint program_{0};
  GLuint vertex_array_{0};
  GLuint vertex_buffer_{0};
  GLint corners_loc_{-1};
  GLint orientation_loc_{-1};
  GLint radiance_loc_{-1};
  GLint shadow_keep_loc_{-1};
  GLint count_loc_{-1};
  GLint soft_loc_{-1};
};

}  // namespace heli::scenes
