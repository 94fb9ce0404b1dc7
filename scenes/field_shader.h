#pragma once
// GLSL ES 3.00 of the field program: one full-screen pass that computes, per field pixel, what
// the frame grabber delivers. Stages, in this order:
//   ray       the pixel's ray through the lens (Brown-Conrady undone by a fixed number of
//             iterations in float), turned to NED and met with the ground;
//   ground    the style's albedo from its layers (packed textures, filtered by hand:
//             packed_layer.h) and analytic features, lit;
//   objects   composited from the object layer the object pass drew first (R: their radiance,
//             premultiplied; G: the share of the ground still seen, shadows included);
//   light     cloud shadows and the overall brightness factor;
//   occluders the shades in front of the lens;
//   sensor    vignetting, gain, shot and read noise (seeded hash per pixel and field),
//             rounding to 8 bits, the gray-level table.
// Ground points are north/east metres from a local origin under the camera (down = 0); a
// layer's texture coordinates are that origin's (in [0, 1), computed in double on the CPU)
// plus the local offset over the tile size, exactly LayerUv (ground_texture.h).
#include <array>
#include <cstdint>
#include <string>

#include "scenes/ground_style.h"
#include "scenes/occluder.h"

namespace heli::scenes {

/// Vertex stage: one quad over the field.
extern const char* const kFieldVertexShader;

/// What the program writes.
enum class FieldOutput : std::uint8_t {
  kExposed,        ///< the digitized field: every stage
  kRadiance,       ///< the radiance reaching the CCD (every stage but the sensor)
  kExposeTexture,  ///< the sensor stage only, of the radiance in u_radiance (motion blur's sum)
};

/// The texture slots of the field program.
enum LayerSlot : int {
  kSlotFine = 0,    ///< ground layer 0
  kSlotMid = 1,     ///< ground layer 1 (mid, or mid and large baked into one)
  kSlotLarge = 2,   ///< ground layer 2
  kSlotExtra = 3,   ///< the airfield's asphalt (on the fine layer's texels) or the image style's image
  kSlotClouds = 4,  ///< the cloud shadows
  kSlotCount = 5,
};

/// How the program samples a slot.
enum class SlotSampling : std::uint8_t {
  kUnused,     ///< not at all (a layer without contrast: its value is mid-gray)
  kFiltered,   ///< trilinear over its mip chain, with the slot's taps
  kMagnified,  ///< level 0 only (the same taps): what kFiltered gives where every pixel is magnified
};

struct FieldShaderSpec {
  GroundStyle style{GroundStyle::kGrass};
  std::array<SlotSampling, kSlotCount> sampling{};
  std::array<int, kSlotCount> taps{1, 1, 1, 1, 1};  ///< along the footprint's long axis
  std::array<bool, kSlotCount> clamp{};             ///< clamp to edge (the image) instead of repeat
  bool objects{false};        ///< composite the object layer
  int ray_iterations{4};      ///< of the lens's inversion after its series start
  bool tangential{false};     ///< the lens has decentering distortion (p1, p2)
  int occluders{0};           ///< the scene's image occluders (at most kMaxImageOccluders)
  FieldOutput output{FieldOutput::kExposed};
};

/// Fragment stage of `spec`.
std::string FieldFragmentShader(const FieldShaderSpec& spec);

}  // namespace heli::scenes
