#pragma once
// An off-screen framebuffer of one field's size with a color texture: R8 for the field the
// field pass draws (read back), RGBA8 for the object layer (sampled by the field pass).
#include <GLES3/gl3.h>

#include <vector>

#include "core/field_pixels.h"
#include "core/signals.h"

namespace heli::scenes {

/// A width x height framebuffer with one color texture of `internal_format` (GL_R8 or
/// GL_RGBA8); a context must be current.
class FieldTarget {
 public:
  /// Creates the attachment; RenderError when the framebuffer is incomplete.
  FieldTarget(int width_px, int height_px, GLenum internal_format);
  ~FieldTarget();
  FieldTarget(const FieldTarget&) = delete;
  FieldTarget& operator=(const FieldTarget&) = delete;

  /// Binds the framebuffer and its viewport for drawing.
  void Bind();
  /// Reads the red channel into `image` (width, height, stride and pixels), row 0 first.
  void ReadInto(Image& image);
  /// Reads the red channel of `rects` into the same pixels of `image` (of this size).
  void ReadRects(const std::vector<PixelRect>& rects, Image& image);
  GLuint color_texture() const { return color_; }

 private:
  int width_px_;
  int height_px_;
  GLuint framebuffer_{0};
  GLuint color_{0};
  bool read_red_{false};  // GL_RED readable directly; else RGBA, then the red channel
  std::vector<std::uint8_t> read_;  // the last read's bounding box
};

}  // namespace heli::scenes
