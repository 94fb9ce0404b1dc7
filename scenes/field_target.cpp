#include "scenes/field_target.h"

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
  glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<std::uint8_t> rgba;
  for (const PixelRect& r : rects) {
    std::uint8_t* first = image.pixels.data() + static_cast<size_t>(r.y) * image.stride + r.x;
    if (read_red_) {
      glPixelStorei(GL_PACK_ROW_LENGTH, image.stride);  // straight into the image's rows
      glReadPixels(r.x, r.y, r.width, r.height, GL_RED, GL_UNSIGNED_BYTE, first);
      continue;
    }
    // RGBA/UNSIGNED_BYTE is the one read every GLES 3 implementation must accept.
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    rgba.resize(static_cast<size_t>(r.width) * r.height * 4);
    glReadPixels(r.x, r.y, r.width, r.height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    for (int row = 0; row < r.height; ++row) {
      for (int col = 0; col < r.width; ++col) {
        first[static_cast<size_t>(row) * image.stride + col] = rgba[4 * (static_cast<size_t>(row) * r.width + col)];
      }
    }
  }
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  ThrowIfGlError("reading the field back");
}

}  // namespace heli::scenes
