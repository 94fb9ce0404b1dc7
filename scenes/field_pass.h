#pragma once
// The field program's pass: owns the packed textures of the ground, its style, the clouds,
// and the programs (field_shader.h), and draws one field with every stage into the bound
// framebuffer. A context must be current for every call.
#include <GLES3/gl3.h>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/camera_model.h"
#include "core/field_pixels.h"
#include "core/signals.h"
#include "core/time.h"
#include "scenes/camera_sensor.h"
#include "scenes/field_shader.h"
#include "scenes/ground_style.h"
#include "scenes/ground_texture.h"
#include "scenes/packed_layer.h"
#include "scenes/scene_params.h"

namespace heli::scenes {

/// What one draw needs beyond the pose.
struct FieldDraw {
  CameraPose pose;
  FieldParity parity{FieldParity::kEven};
  TimeUs t_us{0};              ///< the scene's time (waves, clouds, light, occluders)
  FieldOutput output{FieldOutput::kExposed};
  TimeUs exposure_start_us{0}; ///< keys the field's noise
  double gain_factor{1.0};     ///< the video gain's multiple of CameraEffects::gain
  GLuint objects{0};           ///< the object layer (RGBA8) over these pixels; 0: no object reaches them
  GLuint radiance{0};          ///< kExposeTexture's input (R8)
};

class FieldPass {
 public:
  /// Uploads the textures (RenderError on failure); `effects` for the sensor stage (none:
  /// only kRadiance draws); `objects`: whether draws may composite an object layer (those
  /// given one, FieldDraw::objects).
  /// `magnified_variants`: a layer magnified at every pixel of a field is sampled at level 0
  /// only, which gives the same bits as the full filter there, cheaper (off: always the full
  /// filter, to check exactly that).
  FieldPass(const SceneParams& scene, const GroundTextures& textures, std::uint64_t seed,
            const std::array<FieldIntrinsics, 2>& intrinsics_by_parity, const std::optional<CameraEffects>& effects,
            bool objects, bool magnified_variants = true);
  ~FieldPass();
  FieldPass(const FieldPass&) = delete;
  FieldPass& operator=(const FieldPass&) = delete;

  /// Draws the field's pixels in `rects` (scissored: the same bits as in a whole draw).
  void Draw(const FieldDraw& draw, const std::vector<PixelRect>& rects);

  /// Iterations the lens's inversion takes in the program (the fewest that reach 1e-3 px).
  int ray_iterations() const { return spec_.ray_iterations; }
  /// Slots the last draw sampled at level 0 only (bit i: LayerSlot i).
  std::uint32_t last_magnified() const { return last_magnified_; }

 private:
  struct Slot {
    std::unique_ptr<PackedLayer> layer;
    double texel_m{0};  ///< level 0's texel on the ground [m]
  };
  /// A pixel's footprint on the ground: the ground point's step per pixel across and down [m].
  struct Footprint {
    Eigen::Vector2d du_m, dv_m;
  };
  GLuint Program(const FieldShaderSpec& spec);
  /// The footprints at 5 x 5 points over the field seen from `pose`; none when one sees no ground.
  std::optional<std::vector<Footprint>> Footprints(const CameraPose& pose, FieldParity parity) const;
  /// Whether every footprint magnifies `slot`'s level 0 (by a margin: the pixels in between).
  bool Magnified(int slot, const std::vector<Footprint>& footprints) const;
  void SetUniforms(GLuint program, const FieldDraw& draw) const;
  void SetOccluders(GLuint program, double t_s, const FieldIntrinsics& k) const;

  SceneParams scene_;
  std::array<FieldIntrinsics, 2> intrinsics_;
  std::optional<CameraEffects> effects_;
  bool magnified_variants_;
  std::uint32_t last_magnified_{0};
  std::uint64_t noise_base_;
  FieldShaderSpec spec_;  ///< every slot's kFiltered sampling; draws pick magnified ones
  std::array<Slot, kSlotCount> slots_;
  std::array<float, 3> contrast_{};  ///< the layers' weights as the program applies them
  double cloud_tile_m_{1};
  StyleUniforms style_uniforms_;
  std::map<std::uint32_t, GLuint> programs_;  ///< by output, objects and magnified slots
  GLuint vertex_array_{0};
  GLuint vertex_buffer_{0};
};

}  // namespace heli::scenes
