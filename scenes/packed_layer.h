#pragma once
// Gray textures as the field program samples them. llvmpipe's texture() costs ~1.4 ms per
// trilinear sample of a 756x288 field; a texelFetch costs ~0.5 ms whatever the texel's size.
// So every mip level's texel holds its own 2x2 neighbourhood (RGBA8: itself, right, below,
// below-right): one fetch is one bilinear sample, and the program filters by hand
// (kLayerSamplingGlsl): trilinear between two levels, its level of detail from the pixel's
// footprint, with taps along the footprint's long axis for anisotropy. The same numbers as
// GL's filtering, minus its per-sample overhead. The mip chain is made here (area
// averaging, deterministic), not by the driver.
#include <GLES3/gl3.h>

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace heli::scenes {

/// What lies beyond a texture's edge: its other side (tiling layers) or its edge texel (an image).
enum class LayerWrap : std::uint8_t { kRepeat, kClamp };

/// The mip chain of `texels`: level 0 itself, each next level half the size (rounded down,
/// at least 1) by area averaging; one level only when `mipmapped` is false.
std::vector<cv::Mat1b> MipChain(const cv::Mat1b& texels, bool mipmapped);

/// Every texel's 2x2 neighbourhood (itself, right, below, below-right), wrapped as `wrap` says.
cv::Mat4b PackNeighbourhoods(const cv::Mat1b& level, LayerWrap wrap);

/// One packed, mipmapped gray texture in GL. A context must be current for its whole life.
class PackedLayer {
 public:
  PackedLayer(const cv::Mat1b& texels, LayerWrap wrap, bool mipmapped);
  ~PackedLayer();
  PackedLayer(const PackedLayer&) = delete;
  PackedLayer& operator=(const PackedLayer&) = delete;

  GLuint texture() const { return texture_; }
  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  int levels() const { return levels_; }
  LayerWrap wrap() const { return wrap_; }

 private:
  GLuint texture_{0};
  int width_px_;
  int height_px_;
  int levels_;
  LayerWrap wrap_;
};

/// GLSL of the hand-made filter (needs `precision highp float`):
///   float PackedBilinear(highp sampler2D t, vec2 uv, vec2 size0, float level, bool repeat)
///   float PackedTrilinear(highp sampler2D t, vec2 uv, vec2 size0, float max_level, bool repeat,
///                         vec2 du, vec2 dv, int taps)
///   float PackedMagnified(highp sampler2D t, vec2 uv, vec2 size0, bool repeat, vec2 du, vec2 dv,
///                         int taps): the same where the level is 0 at every pixel, cheaper
/// uv: 0..1 over the texture (a tile, or an image); size0: level 0's size in texels;
/// du, dv: the pixel's footprint (dFdx, dFdy of uv); taps: along its long axis.
extern const char* const kLayerSamplingGlsl;

/// The level of detail the filter takes for a footprint (du, dv in level-0 texels) with
/// `taps` taps along its long axis: each tap covers (long / taps) x short, and the level is
/// that area's (the CCD pixel integrates an area). The CPU twin of the GLSL's.
double PackedLevelOfDetail(double du_x, double du_y, double dv_x, double dv_y, int taps);

}  // namespace heli::scenes
