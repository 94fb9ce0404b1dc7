#pragma once
// Draws the ground: one quad over the field whose fragments each meet the ground along their
// pixel's ray through the lens (exact distortion), textured with the procedural layers of the
// scene's style. A context must be current for every call.
#include <GLES3/gl3.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/camera_model.h"
#include "core/signals.h"
#include "core/time.h"
#include "scenes/ground_style.h"
#include "scenes/ground_texture.h"
#include "scenes/scene_params.h"

namespace heli::scenes {

/// The ground's GL program, mesh and mipmapped layer textures.
class GroundPass {
 public:
  /// Uploads `textures` and compiles the program (RenderError on failure); each field pixel's
  /// ray for the fields' intrinsics (by parity).
  GroundPass(const SceneParams& scene, const GroundTextures& textures,
             const std::array<FieldIntrinsics, 2>& intrinsics_by_parity);
  ~GroundPass();
  GroundPass(const GroundPass&) = delete;
  GroundPass& operator=(const GroundPass&) = delete;

  /// Draws the ground seen from `pose` in the field of `parity` into the bound framebuffer, as
  /// it is at `t_us` (the sea moves; the other styles do not).
  void Draw(const CameraPose& pose, FieldParity parity, TimeUs t_us);

 private:
  void SetConstantUniforms();
  void BuildMesh();
  /// One or two 8-bit channels (R8 or RG8), mipmapped.
  GLuint UploadLayer(const cv::Mat& texels, double max_anisotropy, GLint wrap = GL_REPEAT) const;

  SceneParams scene_;
  std::array<GLuint, 2> rays_{};  ///< per parity: each pixel's undistorted normalized coordinates (RG32F)
  std::array<GroundLayerParams, kGroundLayerCount> layers_;
  float max_supported_anisotropy_{1.0f};  // 1 without GL_EXT_texture_filter_anisotropic
  GLuint program_{0};
  GLuint vertex_array_{0};
  GLuint vertex_buffer_{0};
  std::array<GLuint, kGroundLayerCount> textures_{};
  GLuint extra_texture_{0};  // the image style's image (StyleUniforms::kExtraUnit)
  StyleUniforms style_uniforms_;
  GLint uv_origin_loc_{-1};
  GLint r_cam_to_ned_loc_{-1};
  GLint height_loc_{-1};
};

}  // namespace heli::scenes
