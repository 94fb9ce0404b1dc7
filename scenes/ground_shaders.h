#pragma once
// GLSL ES 3.00 of the ground pass. Ground points come in as north/east metres from a local
// origin under the camera (down = 0); the layers' texture coordinates are that origin's (in
// [0, 1), computed in double on the CPU) plus the local offset over the tile size, exactly
// LayerUv in ground_texture.h: s along east, t along north.
#include <array>
#include <cstdint>
#include <string>

#include "scenes/ground_texture.h"

namespace heli::scenes {

/// Vertex stage: one quad over the field.
extern const char* const kGroundVertexShader;

/// How the fragment stage samples a layer: not at all (grass with the layer's contrast 0),
/// once, or at the centres of both frame rows that the CCD sums into one field line, each
/// filtered for its half-height footprint.
enum class LayerSampling : std::uint8_t { kSkipped, kPlain, kFieldIntegrated };

/// Fragment stage: albedo from the three layers (GroundAlbedo), lit as LitRadiance.
std::string GroundFragmentShader(const std::array<LayerSampling, kGroundLayerCount>& sampling);

enum class GroundStyle : std::uint8_t;

/// The fragment stage of a ground style (ground_style.h): grass is exactly the program above;
/// the others add their declarations and albedo.
std::string GroundFragmentShader(GroundStyle style, const std::array<LayerSampling, kGroundLayerCount>& sampling);

}  // namespace heli::scenes
