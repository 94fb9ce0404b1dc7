#include "scenes/field_target.h"

#include <algorithm>
#include <vector>

#include "core/check.h"
#include "scenes/gl_util.h"
#include "scenes/renderer.h"

namespace heli::scenes {

FieldTarget::FieldTarget(int width_px, int height_px, GLenum internal_format)
    : width_px_(width_px), height_px_(height_px) {
  glGenTextures(1, &color_);
  glBindTexture(GL_TEXTURE_2D, color_);
  glTexStorage2D(GL_TEXTURE_2D, 1, internal_format, width_px, height_px);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glGenFramebuffers(1, &framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, color_, 0);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw RenderError("GL: the field framebuffer is incomplete (status " +
                          std::to_string(status) + ")", false);
  }
  GLint format = 0, type = 0;
  glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_FORMAT, &format);
  glGetIntegerv(GL_IMPLEMENTATION_COLOR_READ_TYPE, &type);
  read_red_ = format == GL_RED && type == GL_UNSIGNED_BYTE;
  ThrowIfGlError("creating the field framebuffer");
}

FieldTarget::~FieldTarget() {
  glDeleteFramebuffers(1, &framebuffer_);
  glDeleteTextures(1, &color_);
}

void FieldTarget::Bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  glViewport(0, 0, width_px_, height_px_);
}

void FieldTarget::ReadInto(Image& image) {
  image.width = width_px_;
  image.height = height_px_;
  image.stride = width_px_;
  image.pixels.resize(static_cast<size_t>(width_px_) * height_px_);
  ReadRects({{0, 0, width_px_, height_px_}}, image);
}

void FieldTarget::ReadRects(const std::vector<PixelRect>& rects, Image& image) {
  HELI_CHECK(image.width == width_px_ && image.height == height_px_ &&
                 image.pixels.size() >= static_cast<size_t>(image.stride) * height_px_,
             "reading " << width_px_ << "x" << height_px_ << " into an image of " << image.width << "x" << image.height);
  if (rects.empty()) return;
  // One read of the rectangles' bounding box, then each rectangle copied out of it: every
  // glReadPixels waits for the rasterizer (llvmpipe: a flush and a sync of its threads each).
  const PixelRect bounds = BoundsOf(rects);
  const int x0 = bounds.x, y0 = bounds.y, w = bounds.width, h = bounds.height;
  const int channels = read_red_ ? 1 : 4;  // else RGBA/UNSIGNED_BYTE: what every GLES 3 must accept
  read_.resize(static_cast<size_t>(w) * h * channels);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(x0, y0, w, h, read_red_ ? GL_RED : GL_RGBA, GL_UNSIGNED_BYTE, read_.data());
  ThrowIfGlError("reading the field back");
  for (const PixelRect& r : rects) {
    for (int row = r.y; row < r.y + r.height; ++row) {
      const std::uint8_t* from = read_.data() + (static_cast<size_t>(row - y0) * w + (r.x - x0)) * channels;
      std::uint8_t* to = image.pixels.data() + static_cast<size_t>(row) * image.stride + r.x;
      if (channels == 1) {
        std::copy(from, from + r.width, to);
      } else {
        for (int col = 0; col < r.width; ++col) to[col] = from[4 * col];
      }
    }
  }
}

}  // namespace heli::scenes
