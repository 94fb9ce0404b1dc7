#include "scenes/ground_texture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "core/config.h"
#include "core/rng.h"
#include "scenes/ground_style.h"
#include "scenes/procedural.h"

namespace heli::scenes {
namespace {

constexpr std::array<const char*, kGroundLayerCount> kLayerStreams = {
    "scenes.ground.fine", "scenes.ground.mid", "scenes.ground.large"};
// Smooth noise is spread so that +-2.5 standard deviations fill 0..1.
constexpr double kSmoothSpread = 0.2;

// Smooth value noise blended with its posterized twin: texture in 0..1 with soft shading and
// sharp-edged patches of every orientation.
cv::Mat1b NoiseBase(const GroundLayerParams& layer, Rng& rng) {
  const int n = layer.texture_px;
  const int base_cells = std::max(1, static_cast<int>(std::lround(layer.tile_m / layer.noise_cell_m)));
  const cv::Mat1f smooth = TileableFbm(n, base_cells, layer.noise_persistence, rng);
  const cv::Mat1f patches = Posterize(TileableFbm(n, base_cells, layer.noise_persistence, rng),
                                      layer.patch_levels);
  cv::Mat1b out(n, n);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double soft = std::clamp(0.5 + kSmoothSpread * smooth(y, x), 0.0, 1.0);
      const double v = (1 - layer.patch_weight) * soft + layer.patch_weight * patches(y, x);
      out(y, x) = static_cast<uchar>(std::lround(255 * v));
    }
  }
  return out;
}

cv::Mat1b MakeLayer(const GroundLayerParams& layer, Rng rng) {
  cv::Mat1b texture = NoiseBase(layer, rng);
  const double texel_m = layer.tile_m / layer.texture_px;
  ShapeSpec spec;
  spec.count = static_cast<int>(std::lround(layer.shapes_per_m2 * layer.tile_m * layer.tile_m));
  spec.min_diameter_px = layer.shape_min_m / texel_m;
  spec.max_diameter_px = layer.shape_max_m / texel_m;
  DrawShapes(texture, spec, rng);
  return texture;
}

int Wrap(int i, int n) { return ((i % n) + n) % n; }

// Bilinear sample with repeat, texel centres at (i + 0.5) / n as in GL.
double SampleRepeat(const cv::Mat1b& tex, const Eigen::Vector2d& uv) {
  const double x = uv.x() * tex.cols - 0.5;
  const double y = uv.y() * tex.rows - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y);
  const double wx = x - x0, wy = y - y0;
  const int c0 = Wrap(static_cast<int>(x0), tex.cols), c1 = Wrap(c0 + 1, tex.cols);
  const int r0 = Wrap(static_cast<int>(y0), tex.rows), r1 = Wrap(r0 + 1, tex.rows);
  const double top = tex(r0, c0) * (1 - wx) + tex(r0, c1) * wx;
  const double bot = tex(r1, c0) * (1 - wx) + tex(r1, c1) * wx;
  return (top * (1 - wy) + bot * wy) / 255.0;
}

}  // namespace

std::array<GroundLayerParams, kGroundLayerCount> LayersOf(const GroundParams& ground) {
  return {ground.fine, ground.mid, ground.large};
}

GroundTextures MakeGroundTextures(const GroundParams& ground, std::uint64_t seed) {
  GroundTextures out;
  const GroundStyle style = StyleOf(ground);
  if (UsesLayers(style)) {
    const auto layers = LayersOf(ground);
    for (int i = 0; i < kGroundLayerCount; ++i) {
      out.layers[i] = MakeLayer(layers[i], Rng::ForStream(seed, kLayerStreams[i]));
    }
  }
  if (style == GroundStyle::kAirfield) {
    out.extra = MakeLayer(ground.airfield.asphalt.OnTileOf(ground.fine), Rng::ForStream(seed, "scenes.ground.asphalt"));
  }
  if (style == GroundStyle::kImage) out.extra = ReadGroundImage(ground.image);
  if (style == GroundStyle::kUrban) {
    out.style_seed = static_cast<std::uint32_t>(Rng::ForStream(seed, "scenes.ground.urban").Bits() >> 32);
  }
  return out;
}

cv::Mat1b ReadGroundImage(const GroundImageParams& image) {
  const std::string what = "ground.image.image_path: '" + image.image_path + "'";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(image.image_path, ec)) {
    throw config::ConfigError({what + ": no such file"});
  }
  cv::Mat gray;
  try {
    gray = cv::imread(image.image_path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    gray.release();
  }
  if (gray.empty() || gray.type() != CV_8UC1) {
    throw config::ConfigError({what + ": cannot be read as an image (PNG, JPEG, TIFF, ... as 8-bit gray)"});
  }
  constexpr int kMaxSidePx = 8192;  // a texture every GLES 3 implementation here takes
  if (gray.cols > kMaxSidePx || gray.rows > kMaxSidePx) {
    throw config::ConfigError({what + ": " + std::to_string(gray.cols) + " x " + std::to_string(gray.rows) +
                               " px; at most " + std::to_string(kMaxSidePx) + " px a side"});
  }
  return gray;
}

cv::Mat1b BakeCoarseLayers(const GroundParams& ground, const GroundTextures& textures) {
  const double c_mid = ground.mid.contrast, c_large = ground.large.contrast, span = c_mid + c_large;
  if (span == 0.0) return {};
  const cv::Mat1b& mid = textures.layers[1];
  const int repeats = static_cast<int>(std::lround(ground.large.tile_m / ground.mid.tile_m));
  const int n = mid.cols * repeats;
  cv::Mat1b baked(n, n);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const double large = SampleRepeat(textures.layers[2], Eigen::Vector2d((x + 0.5) / n, (y + 0.5) / n));
      const double deviation = c_mid * (mid(y % mid.rows, x % mid.cols) / 255.0 - 0.5) + c_large * (large - 0.5);
      baked(y, x) = static_cast<uchar>(std::lround(255.0 * std::clamp(0.5 + deviation / span, 0.0, 1.0)));
    }
  }
  return baked;
}

Eigen::Vector2d LayerUv(const Eigen::Vector2d& p_ne, double tile_m) {
  return Eigen::Vector2d(p_ne.y() / tile_m, p_ne.x() / tile_m);
}

double GroundAlbedo(const GroundParams& ground, const GroundTextures& textures,
                    const Eigen::Vector2d& p_ne) {
  const auto layers = LayersOf(ground);
  double albedo = ground.mean_albedo;
  for (int i = 0; i < kGroundLayerCount; ++i) {
    const double t = SampleRepeat(textures.layers[i], LayerUv(p_ne, layers[i].tile_m));
    albedo += layers[i].contrast * (t - 0.5);
  }
  return albedo;
}

double LitRadiance(const SceneParams& scene, double albedo) {
  const double mean = scene.ground.mean_albedo;
  return std::clamp(scene.brightness * (mean + scene.contrast * (albedo - mean)), 0.0, 1.0);
}

}  // namespace heli::scenes
