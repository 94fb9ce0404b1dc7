#pragma once
// The ground's textures, made on the CPU at start-up from the seed, and the CPU reference of
// how the renderer's fragment shader maps a ground point to albedo (used by tests, and by
// anything that wants the scene's truth at a point without rendering).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>

#include "scenes/scene_params.h"

namespace heli::scenes {

/// The ground layers in texture-unit order: fine, mid, large.
constexpr int kGroundLayerCount = 3;

/// The layers' parameters of a ground, in texture-unit order.
std::array<GroundLayerParams, kGroundLayerCount> LayersOf(const GroundParams& ground);

/// One 8-bit square texture per layer (texture row r = north, column c = east; row 0 first),
/// and what the style adds (ground_style.h).
struct GroundTextures {
  std::array<cv::Mat1b, kGroundLayerCount> layers;  ///< empty for the image style
  cv::Mat1b extra;            ///< airfield: the asphalt (fine layer's size); image: the image
  std::uint32_t style_seed{0};  ///< urban: the street grid's seed (stream "scenes.ground.urban")
};

/// Generates the ground's textures for `seed` (streams "scenes.ground.fine", ".mid", ".large",
/// ".asphalt"); reads the image style's file (ReadGroundImage).
GroundTextures MakeGroundTextures(const GroundParams& ground, std::uint64_t seed);

/// The image style's image as 8-bit gray; config::ConfigError naming `image_path` when the file
/// is missing or not a readable image (`image.image_path` is taken as it is: relative to the
/// working directory unless the scene's loader made it absolute).
cv::Mat1b ReadGroundImage(const GroundImageParams& image);

/// The mid and large layers baked into one texture on the large layer's tile at the mid
/// layer's texels (BakesCoarseLayers styles; GroundParams::Validate makes the large tile a
/// whole number of mid tiles): texel value 0.5 + (c_mid (mid - 0.5) + c_large (large - 0.5)) /
/// (c_mid + c_large), so deviation = (c_mid + c_large) (value - 0.5), as the two layers'
/// sum. One texture fetch instead of two; the mid texels exact, the large ones bilinearly
/// resampled (as the shader would), the sum rounded to 8 bits (< 0.25 DN at full contrast).
/// Empty when neither layer has contrast.
cv::Mat1b BakeCoarseLayers(const GroundParams& ground, const GroundTextures& textures);

/// Texture coordinates (s along east, t along north, 1 = one tile) of a ground point, for a
/// layer tiling every tile_m metres. The shader computes the same from a local origin.
Eigen::Vector2d LayerUv(const Eigen::Vector2d& p_ne, double tile_m);

/// Albedo at a ground point from bilinear samples of the layers' finest level (the shader
/// filters with mipmaps instead, so rendered values are blurrier, never displaced).
double GroundAlbedo(const GroundParams& ground, const GroundTextures& textures,
                    const Eigen::Vector2d& p_ne);

/// Radiance of a ground point of albedo `albedo` under the scene's lighting (fraction of full
/// scale, clamped to 0..1): the shader's last step.
double LitRadiance(const SceneParams& scene, double albedo);

}  // namespace heli::scenes
