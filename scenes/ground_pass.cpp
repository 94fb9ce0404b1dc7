#include "scenes/ground_pass.h"

#include <algorithm>
#include <cstddef>
#include <cmath>
#include <string>
#include <vector>

#include "scenes/gl_util.h"
#include "scenes/ground_shaders.h"

namespace heli::scenes {
namespace {

// GL_EXT_texture_filter_anisotropic's tokens (not in GLES3/gl3.h).
constexpr GLenum kTextureMaxAnisotropy = 0x84FE;
constexpr GLenum kMaxTextureMaxAnisotropy = 0x84FF;
// View-grid spacing across and down [field px]: the lens's distortion is exact at the vertices
// and interpolated between them to ~0.03 px for the default lens (tests/scenes/view_grid_test.cpp).
// Cells this large keep llvmpipe's per-triangle cost and the overshading along edges small.
constexpr int kGridStepXPx = 24;
constexpr int kGridStepYPx = 12;

int MipLevels(int size_px) {
  int levels = 1;
  while ((size_px >> levels) > 0) ++levels;
  return levels;
}

float MaxSupportedAnisotropy() {
  if (!HasGlExtension("GL_EXT_texture_filter_anisotropic")) return 1.0f;
  GLfloat max_supported = 1.0f;
  glGetFloatv(kMaxTextureMaxAnisotropy, &max_supported);
  return max_supported;
}

double Fraction(double x) { return x - std::floor(x); }

}  // namespace

GroundPass::GroundPass(const SceneParams& scene, const GroundTextures& textures,
                       const std::array<FieldIntrinsics, 2>& intrinsics_by_parity)
    : scene_(scene), grid_(intrinsics_by_parity, kGridStepXPx, kGridStepYPx, scene.near_m, scene.far_m),
      layers_(LayersOf(scene.ground)), style_uniforms_(scene.ground, textures) {
  max_supported_anisotropy_ = MaxSupportedAnisotropy();
  std::array<bool, kGroundLayerCount> field_integrated{};
  for (int i = 0; i < kGroundLayerCount; ++i) field_integrated[i] = layers_[i].field_integration;
  const GroundStyle style = StyleOf(scene.ground);
  program_ = BuildProgram(kGroundVertexShader, GroundFragmentShader(style, field_integrated).c_str());
  uv_origin_loc_ = glGetUniformLocation(program_, "u_uv_origin");
  SetConstantUniforms();
  style_uniforms_.SetConstant(program_);
  for (int i = 0; i < kGroundLayerCount; ++i) {
    if (textures.layers[i].empty()) continue;
    if (i == 0 && style == GroundStyle::kAirfield) {
      // Grass in red, asphalt in green: one sample of the fine layer gives both.
      cv::Mat2b fine_and_asphalt;
      cv::merge(std::vector<cv::Mat>{textures.layers[0], textures.extra}, fine_and_asphalt);
      textures_[0] = UploadLayer(fine_and_asphalt, layers_[0].max_anisotropy);
      continue;
    }
    textures_[i] = UploadLayer(textures.layers[i], layers_[i].max_anisotropy);
  }
  // The image ends where it ends (the shader fills outside it).
  if (style == GroundStyle::kImage) extra_texture_ = UploadLayer(textures.extra, 1.0, GL_CLAMP_TO_EDGE);
  BuildMesh();
  ThrowIfGlError("setting up the ground");
}

GroundPass::~GroundPass() {
  glDeleteTextures(kGroundLayerCount, textures_.data());
  glDeleteTextures(1, &extra_texture_);
  glDeleteBuffers(1, &index_buffer_);
  glDeleteBuffers(1, &vertex_buffer_);
  glDeleteVertexArrays(1, &vertex_array_);
  glDeleteProgram(program_);
}

void GroundPass::SetConstantUniforms() {
  glUseProgram(program_);
  std::array<GLfloat, kGroundLayerCount> inv_tile{}, contrast{};
  for (int i = 0; i < kGroundLayerCount; ++i) {
    inv_tile[i] = static_cast<GLfloat>(1.0 / layers_[i].tile_m);
    contrast[i] = static_cast<GLfloat>(layers_[i].contrast);
    glUniform1i(glGetUniformLocation(program_, ("u_layer" + std::to_string(i)).c_str()), i);
  }
  glUniform1fv(glGetUniformLocation(program_, "u_inv_tile_m"), kGroundLayerCount, inv_tile.data());
  glUniform1fv(glGetUniformLocation(program_, "u_contrast"), kGroundLayerCount, contrast.data());
  glUniform1f(glGetUniformLocation(program_, "u_mean_albedo"), static_cast<GLfloat>(scene_.ground.mean_albedo));
  glUniform1f(glGetUniformLocation(program_, "u_brightness"), static_cast<GLfloat>(scene_.brightness));
  glUniform1f(glGetUniformLocation(program_, "u_scene_contrast"), static_cast<GLfloat>(scene_.contrast));
}

GLuint GroundPass::UploadLayer(const cv::Mat& texels, double max_anisotropy, GLint wrap) const {
  const bool two_channels = texels.channels() == 2;
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, MipLevels(std::max(texels.cols, texels.rows)), two_channels ? GL_RG8 : GL_R8,
                 texels.cols, texels.rows);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, static_cast<GLint>(texels.step[0] / texels.elemSize()));
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, texels.cols, texels.rows, two_channels ? GL_RG : GL_RED, GL_UNSIGNED_BYTE,
                  texels.data);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  const float anisotropy = std::min(static_cast<float>(max_anisotropy), max_supported_anisotropy_);
  if (anisotropy > 1.0f) glTexParameterf(GL_TEXTURE_2D, kTextureMaxAnisotropy, anisotropy);
  return texture;
}

void GroundPass::BuildMesh() {
  const std::vector<unsigned short>& indices = grid_.indices();
  index_count_ = static_cast<GLsizei>(indices.size());
  glGenVertexArrays(1, &vertex_array_);
  glBindVertexArray(vertex_array_);
  glGenBuffers(1, &vertex_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(grid_.vertex_count() * sizeof(ViewGridVertex)), nullptr,
               GL_STREAM_DRAW);
  constexpr GLsizei kStride = sizeof(ViewGridVertex);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<const void*>(offsetof(ViewGridVertex, clip)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, kStride,
                        reinterpret_cast<const void*>(offsetof(ViewGridVertex, local_ne)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, kStride, reinterpret_cast<const void*>(offsetof(ViewGridVertex, ground)));
  glGenBuffers(1, &index_buffer_);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer_);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned short)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
}

void GroundPass::Draw(const CameraPose& pose, FieldParity parity, TimeUs t_us) {
  // Ground points relative to the camera's nadir keep float precision independent of how far
  // the camera is from the scenario's reference point; the texture stays put in the world
  // because the layers' coordinates are offset by the origin's.
  const Eigen::Vector3d origin_ned(pose.p_cam_ned.x(), pose.p_cam_ned.y(), 0.0);
  grid_.Compute(pose, parity, origin_ned, vertices_);
  std::array<GLfloat, 2 * kGroundLayerCount> uv_origin{};
  for (int i = 0; i < kGroundLayerCount; ++i) {
    const Eigen::Vector2d drift_ne = LayerDriftNe(scene_.ground, i, SecondsFromUs(t_us));
    const Eigen::Vector2d uv = LayerUv(origin_ned.head<2>() - drift_ne, layers_[i].tile_m);
    uv_origin[2 * i] = static_cast<GLfloat>(Fraction(uv.x()));
    uv_origin[2 * i + 1] = static_cast<GLfloat>(Fraction(uv.y()));
  }
  glUseProgram(program_);
  glUniform2fv(uv_origin_loc_, kGroundLayerCount, uv_origin.data());
  style_uniforms_.SetDraw(origin_ned);
  for (int i = 0; i < kGroundLayerCount; ++i) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(GL_TEXTURE_2D, textures_[i]);
  }
  glActiveTexture(GL_TEXTURE0 + StyleUniforms::kExtraUnit);
  glBindTexture(GL_TEXTURE_2D, extra_texture_);
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(vertices_.size() * sizeof(ViewGridVertex)), vertices_.data());
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_SHORT, nullptr);
  glBindVertexArray(0);
}

}  // namespace heli::scenes
