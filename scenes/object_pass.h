#pragma once
// Draws the flat objects (scenes/objects.h) over the ground: per object a screen-space quad
// around its image, whose fragments take the share of their field pixel that the object's
// outline covers (distances to its four edges, through the lens at the corners), blended
// over what is there: sub-pixel edges, as the CCD's pixel area sums them.
#include <GLES3/gl3.h>

#include <array>
#include <vector>

#include "core/camera_model.h"
#include "core/field_pixels.h"
#include "core/signals.h"
#include "scenes/lighting.h"
#include "scenes/objects.h"

namespace heli::scenes {

/// The most corners an outline has (a box's eight, hulled).
inline constexpr int kMaxOutlineCorners = 8;

/// One convex outline the pass draws.
struct ObjectOutline {
  std::vector<Eigen::Vector2d> corners_px;
  std::array<GLfloat, kMaxOutlineCorners> soft{};  ///< per edge (corner i to i + 1): 1 ramps the coverage over the pixel, 0 a hard step
  bool shadow{false};             ///< multiplies the ground by the ambient share; else paints `radiance` over it
  GLfloat radiance{0};
  PixelRect pixels;               ///< every pixel its fragments can reach (the outline's box, the ramps' margin)
};

class ObjectPass {
 public:
  /// Compiles the program (RenderError on failure). `sea`: what riding boats ride; `brightness`:
  /// radiance of albedo 1; `lighting`: the sun's direction and the ambient share for the shadows.
  ObjectPass(std::vector<FlatObjectParams> objects, std::vector<BoxObjectParams> boxes, world::SeaSurface sea,
             double brightness, const LightingParams& lighting);
  ~ObjectPass();
  ObjectPass(const ObjectPass&) = delete;
  ObjectPass& operator=(const ObjectPass&) = delete;

  /// What Draw draws at t_s seen from `pose` through `k`, in painter's order: every raised
  /// object's shadow on the ground (the outline cast along the sun's direction, keeping the
  /// ambient light), the ground-level flats, the boxes far to near, the raised flats.
  std::vector<ObjectOutline> Outlines(const CameraPose& pose, const FieldIntrinsics& k, double t_s) const;
  /// Draws `outlines` into the bound framebuffer, only their pixels within `within` (a
  /// scissor): drawn rectangle by rectangle, every pixel gets the same fragments in the same
  /// order as in one draw of the whole field.
  void Draw(const std::vector<ObjectOutline>& outlines, const FieldIntrinsics& k, const PixelRect& within);
  bool empty() const { return objects_.empty() && boxes_.empty(); }

 private:
  void AddShadows(const CameraPose& pose, const FieldIntrinsics& k, double t_s, std::vector<ObjectOutline>& out) const;
  void AddBoxes(const CameraPose& pose, const FieldIntrinsics& k, double t_s, std::vector<ObjectOutline>& out) const;
  void DrawOutline(const ObjectOutline& outline, const FieldIntrinsics& k);

  std::vector<FlatObjectParams> objects_;  ///< sorted by height, lowest first
  std::vector<BoxObjectParams> boxes_;
  world::SeaSurface sea_;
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

/// The smallest rectangle holding every outline's pixels, clipped to the field (empty: none).
PixelRect PixelsOf(const std::vector<ObjectOutline>& outlines, const FieldIntrinsics& k);

}  // namespace heli::scenes
