#pragma once
// The ground's styles, one mechanism: each style is a piece of the fragment shader (its
// albedo from the tiling layers plus what it draws analytically in world coordinates) and
// the uniforms that piece reads. FieldPass compiles the piece of the scene's style once
// (FieldFragmentShader) and calls StyleUniforms::SetDraw every field; nothing else knows
// which style it draws. Analytic features (markings, streets, the image's edge) are
// box-filtered over the pixel's footprint from the derivatives of world coordinates, and
// placed from an origin computed in double on the CPU, so they are exact far from the
// scenario's origin and never tile.
#include <GLES3/gl3.h>

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "scenes/ground_texture.h"
#include "scenes/scene_params.h"

namespace heli::scenes {

/// The ground styles of GroundParams::style.
enum class GroundStyle : std::uint8_t {
  kGrass,     ///< three tiling procedural layers (the default scene)
  kAirfield,  ///< grass with a runway, its markings and a parallel taxiway
  kSea,       ///< dark water: wave layers moving with their own velocities, whitecaps, glints
  kUrban,     ///< a jittered grid of streets (lanes, kerbs, sidewalks) and roofs
  kImage,     ///< an image file with a metric scale; a flat fill outside it
};

/// The style named `name`; none when there is no such style.
std::optional<GroundStyle> ParseGroundStyle(const std::string& name);
/// The style names, comma separated, for messages.
const char* GroundStyleNames();
/// The style of a valid `ground` (InvariantError for an unknown name).
GroundStyle StyleOf(const GroundParams& ground);

/// Whether the style draws the three procedural layers (all but kImage).
bool UsesLayers(GroundStyle style);

/// How far the texture of layer `layer` (0 fine, 1 mid, 2 large) has moved over the ground
/// at time `t_s` [m, north and east]: the sea's waves; zero for every other style.
Eigen::Vector2d LayerDriftNe(const GroundParams& ground, int layer, double t_s);

/// Whether the style has a second texture on the fine layer's tile and texels (the airfield's
/// asphalt): its body reads it as `float extra`.
bool FineLayerCarriesExtra(GroundStyle style);

/// Whether the style's mid and large layers are baked into one texture (BakeCoarseLayers):
/// every layered style whose layers do not move against each other (all but the sea).
bool BakesCoarseLayers(GroundStyle style);

/// GLSL of the style: declarations and the body of the ground's radiance that sets `float
/// albedo` and may add `float glow` (radiance), after the three layers' samples `layer0..2`
/// and their weighted sum `deviation` are computed (when the style uses layers). The image
/// style samples its image with `Sample3(uv)`.
std::string StyleFragmentDeclarations(GroundStyle style);
std::string StyleFragmentBody(GroundStyle style);

/// Sets the style's uniforms on a linked field program: SetConstant once (with `program`
/// current), SetDraw before every draw for the local origin under the camera. (Time enters
/// only the sea, through the layers' uv origins: FieldPass offsets them by
/// LayerDriftNe at each draw's time (a sub-exposure's), in double, so long runs lose no precision.)
class StyleUniforms {
 public:
  /// `textures`: the style's seed and extra texture (its size places the image style's image).
  StyleUniforms(const GroundParams& ground, const GroundTextures& textures);
  /// Style uniforms that never change, on `program` (current).
  void SetConstant(GLuint program) const;
  /// Style uniforms of the local origin `origin_ned` (on the ground, under the camera).
  void SetDraw(GLuint program, const Eigen::Vector3d& origin_ned) const;

 private:
  GroundParams ground_;
  GroundStyle style_;
  std::uint32_t seed_;
  int extra_width_px_;
  int extra_height_px_;
};

}  // namespace heli::scenes
