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

/// One 8-bit square texture per layer (texture row r = north, column c = east; row 0 first).
struct GroundTextures {
  std::array<cv::Mat1b, kGroundLayerCount> layers;
};

/// Generates the ground's layers for `seed` (streams "scenes.ground.fine", ".mid", ".large").
GroundTextures MakeGroundTextures(const GroundParams& ground, std::uint64_t seed);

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
