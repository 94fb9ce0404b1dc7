#pragma once
// Draws the ground: a tessellated square re-centred under the camera every field, textured
// with the three procedural layers. A context must be current for every call.
#include <GLES3/gl3.h>

#include <Eigen/Core>
#include <array>

#include "core/signals.h"
#include "core/time.h"
#include "scenes/ground_style.h"
#include "scenes/ground_texture.h"
#include "scenes/scene_params.h"

namespace heli::scenes {

/// The ground's GL program, mesh and mipmapped layer textures.
class GroundPass {
 public:
  /// Uploads `textures` and compiles the program (RenderError on failure).
  GroundPass(const SceneParams& scene, const GroundTextures& textures);
  ~GroundPass();
  GroundPass(const GroundPass&) = delete;
  GroundPass& operator=(const GroundPass&) = delete;

  /// Draws the ground seen from `pose` into the bound framebuffer, as it is at
  /// `mid_exposure_us` (the sea moves; the other styles do not).
  void Draw(const CameraPose& pose, const Eigen::Matrix4d& clip_from_camera, TimeUs mid_exposure_us);

 private:
  void SetConstantUniforms();
  void BuildMesh();
  /// One or two 8-bit channels (R8 or RG8), mipmapped.
  GLuint UploadLayer(const cv::Mat& texels, double max_anisotropy, GLint wrap = GL_REPEAT) const;

  SceneParams scene_;
  std::array<GroundLayerParams, kGroundLayerCount> layers_;
  float max_supported_anisotropy_{1.0f};  // 1 without GL_EXT_texture_filter_anisotropic
  GLuint program_{0};
  GLuint vertex_array_{0};
  GLuint vertex_buffer_{0};
  GLuint index_buffer_{0};
  GLsizei index_count_{0};
  std::array<GLuint, kGroundLayerCount> textures_{};
  GLuint extra_texture_{0};  // the image style's image (StyleUniforms::kExtraUnit)
  StyleUniforms style_uniforms_;
  GLint clip_from_local_loc_{-1};
  GLint uv_origin_loc_{-1};
};

}  // namespace heli::scenes
