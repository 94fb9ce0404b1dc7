#include "scenes/packed_layer.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "scenes/gl_util.h"
#include "scenes/renderer.h"

namespace heli::scenes {

std::vector<cv::Mat1b> MipChain(const cv::Mat1b& texels, bool mipmapped) {
  HELI_CHECK(!texels.empty(), "an empty texture has no mip chain");
  std::vector<cv::Mat1b> chain{texels};
  while (mipmapped && (chain.back().cols > 1 || chain.back().rows > 1)) {
    const cv::Mat1b& last = chain.back();
    cv::Mat1b next;
    cv::resize(last, next, cv::Size(std::max(1, last.cols / 2), std::max(1, last.rows / 2)), 0, 0, cv::INTER_AREA);
    chain.push_back(next);
  }
  return chain;
}

cv::Mat4b PackNeighbourhoods(const cv::Mat1b& level, LayerWrap wrap) {
  const int w = level.cols, h = level.rows;
  const auto next = [wrap](int i, int n) { return i + 1 < n ? i + 1 : (wrap == LayerWrap::kRepeat ? 0 : n - 1); };
  cv::Mat4b packed(h, w);
  for (int y = 0; y < h; ++y) {
    const uchar* row = level.ptr<uchar>(y);
    const uchar* below = level.ptr<uchar>(next(y, h));
    cv::Vec4b* out = packed.ptr<cv::Vec4b>(y);
    for (int x = 0; x < w; ++x) {
      const int right = next(x, w);
      out[x] = cv::Vec4b(row[x], row[right], below[x], below[right]);
    }
  }
  return packed;
}

PackedLayer::PackedLayer(const cv::Mat1b& texels, LayerWrap wrap, bool mipmapped)
    : width_px_(texels.cols), height_px_(texels.rows), wrap_(wrap) {
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (std::max(width_px_, height_px_) > max_size) {
    throw RenderError("GL: a ground texture of " + std::to_string(width_px_) + " x " + std::to_string(height_px_) +
                          " texels exceeds this renderer's limit of " + std::to_string(max_size) +
                          " (GL_MAX_TEXTURE_SIZE): use fewer or coarser texels",
                      false);
  }
  const std::vector<cv::Mat1b> chain = MipChain(texels, mipmapped);
  levels_ = static_cast<int>(chain.size());
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexStorage2D(GL_TEXTURE_2D, levels_, GL_RGBA8, width_px_, height_px_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  for (int level = 0; level < levels_; ++level) {
    const cv::Mat4b packed = PackNeighbourhoods(chain[static_cast<size_t>(level)], wrap);
    glTexSubImage2D(GL_TEXTURE_2D, level, 0, 0, packed.cols, packed.rows, GL_RGBA, GL_UNSIGNED_BYTE, packed.data);
  }
  // Only texelFetch reads it; the filter state just has to make the texture complete.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST_MIPMAP_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  ThrowIfGlError("uploading a ground texture");
}

PackedLayer::~PackedLayer() { glDeleteTextures(1, &texture_); }

double PackedLevelOfDetail(double du_x, double du_y, double dv_x, double dv_y, int taps) {
  // The program's log2 is at most 0.086 below this one: its level at most 0.022 sharper.
  const double a = du_x * du_x + du_y * du_y, b = dv_x * dv_x + dv_y * dv_y;
  const double long2 = std::max(a, b), short2 = std::min(a, b);
  const double tap2 = std::max(long2 / (taps * taps), short2);
  return 0.25 * std::log2(tap2 * short2);
}

// Texel centres at (i + 0.5) / size, as GL's; the neighbourhood of texel b covers the square
// from b's centre to (b + 1)'s, so the weights are p - floor(p). Repeat: the texel left of 0 is
// the last one (whose packed neighbours wrap). Clamp: GL's CLAMP_TO_EDGE.
const char* const kLayerSamplingGlsl = R"(
float Exp2Int(float level) { return intBitsToFloat((127 - int(level)) << 23); }  // 2^-level, level whole
float PackedBilinear(highp sampler2D t, vec2 uv, vec2 size0, float level, bool repeat) {
  vec2 size = max(floor(size0 * Exp2Int(level)), vec2(1.0));
  vec2 p = (repeat ? fract(uv) : clamp(uv, 0.0, 1.0)) * size - 0.5;
  vec2 b = floor(p);
  vec2 f = p - b;
  if (repeat) {
    b = mix(b, b + size, lessThan(b, vec2(0.0)));
  } else {
    b = max(b, vec2(0.0));
    f = clamp(p - b, 0.0, 1.0);
  }
  vec4 q = texelFetch(t, ivec2(b), int(level));
  return mix(mix(q.r, q.g, f.x), mix(q.b, q.a, f.x), f.y);
}
// log2 from the float's bits, the mantissa taken linearly: continuous, monotonic, at most
// 0.086 below the exact value (the level then at most 0.022 sharper than PackedLevelOfDetail's).
float FastLog2(float x) {
  int bits = floatBitsToInt(x);
  return float((bits >> 23) - 127) + (intBitsToFloat((bits & 0x7fffff) | 0x3f800000) - 1.0);
}
float PackedLevelOfDetail(vec2 du, vec2 dv, int taps) {
  float a = dot(du, du), b = dot(dv, dv);
  float long2 = max(a, b), short2 = min(a, b);
  float tap2 = max(long2 * (1.0 / float(taps * taps)), short2);
  return 0.25 * FastLog2(max(tap2 * short2, 1e-30));
}
float PackedTrilinear(highp sampler2D t, vec2 uv, vec2 size0, float max_level, bool repeat, vec2 du, vec2 dv,
                      int taps) {
  vec2 du_t = du * size0, dv_t = dv * size0;
  float lod = clamp(PackedLevelOfDetail(du_t, dv_t, taps), 0.0, max_level);
  float l0 = floor(lod);
  float l1 = min(l0 + 1.0, max_level);
  float w = lod - l0;
  if (taps == 1) return mix(PackedBilinear(t, uv, size0, l0, repeat), PackedBilinear(t, uv, size0, l1, repeat), w);
  vec2 step_uv = (dot(du_t, du_t) > dot(dv_t, dv_t) ? du : dv) * (1.0 / float(taps));
  float sum = 0.0;
  for (int i = 0; i < taps; ++i) {
    vec2 p = uv + (float(i) + 0.5 - 0.5 * float(taps)) * step_uv;
    sum += mix(PackedBilinear(t, p, size0, l0, repeat), PackedBilinear(t, p, size0, l1, repeat), w);
  }
  return sum * (1.0 / float(taps));
}
// PackedTrilinear where its level is 0 at every pixel: the same taps, one fetch each.
float PackedMagnified(highp sampler2D t, vec2 uv, vec2 size0, bool repeat, vec2 du, vec2 dv, int taps) {
  if (taps == 1) return PackedBilinear(t, uv, size0, 0.0, repeat);
  vec2 du_t = du * size0, dv_t = dv * size0;
  vec2 step_uv = (dot(du_t, du_t) > dot(dv_t, dv_t) ? du : dv) * (1.0 / float(taps));
  float sum = 0.0;
  for (int i = 0; i < taps; ++i) {
    sum += PackedBilinear(t, uv + (float(i) + 0.5 - 0.5 * float(taps)) * step_uv, size0, 0.0, repeat);
  }
  return sum * (1.0 / float(taps));
}
)";

}  // namespace heli::scenes
