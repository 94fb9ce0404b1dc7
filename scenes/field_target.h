#pragma once
// The off-screen framebuffer one field is drawn into: an R8 color texture (a texture, so that
// later passes such as lens distortion can sample it) and a 24-bit depth buffer.
#include <GLES3/gl3.h>

#include "core/signals.h"

namespace heli::scenes {

/// A width x height framebuffer with 8-bit gray color and depth; a context must be current.
class FieldTarget {
 public:
  /// Creates the attachments; RenderError when the framebuffer is incomplete.
  FieldTarget(int width_px, int height_px);
  ~FieldTarget();
  FieldTarget(const FieldTarget&) = delete;
  FieldTarget& operator=(const FieldTarget&) = delete;

  /// Binds the framebuffer and its viewport for drawing.
  void Bind();
  /// Reads the color attachment into `image` (width, height, stride and pixels), row 0 first.
  void ReadInto(Image& image);

 private:
  int width_px_;
  int height_px_;
  GLuint framebuffer_{0};
  GLuint color_{0};
  GLuint depth_{0};
  bool read_red_{false};  // GL_RED readable directly; else RGBA, then the red channel
};

}  // namespace heli::scenes
