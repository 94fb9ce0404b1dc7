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
// Texture unit of the per-pixel rays (after the layers and the style's extra texture).
constexpr GLenum kRaysUnit = StyleUniforms::kExtraUnit + 1;

// The undistorted normalized coordinates (X / Z, Y / Z) of every pixel centre of a field,
// Newton-inverted in double once: the lens's distortion for the fragment stage.
GLuint UploadRays(const FieldIntrinsics& k) {
  std::vector<GLfloat> xy;
  xy.reserve(static_cast<size_t>(2 * k.width_px * k.height_px));
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      const Eigen::Vector3d ray = k.Ray(Eigen::Vector2d(u, v));
      xy.push_back(static_cast<GLfloat>(ray.x()));
      xy.push_back(static_cast<GLfloat>(ray.y()));
    }
  }
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, GL_RG32F, k.width_px, k.height_px);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, k.width_px, k.height_px, GL_RG, GL_FLOAT, xy.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return texture;
}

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
    : scene_(scene), layers_(LayersOf(scene.ground)), style_uniforms_(scene.ground, textures) {
  max_supported_anisotropy_ = MaxSupportedAnisotropy();
  const GroundStyle style = StyleOf(scene.ground);
  // A grass layer without contrast adds nothing: not sampled (the other styles' bodies use
  // every layer's value).
  std::array<LayerSampling, kGroundLayerCount> sampling{};
  for (int i = 0; i < kGroundLayerCount; ++i) {
    const bool skipped = style == GroundStyle::kGrass && layers_[i].contrast == 0.0;
    sampling[i] = skipped ? LayerSampling::kSkipped
                          : (layers_[i].field_integration ? LayerSampling::kFieldIntegrated : LayerSampling::kPlain);
  }
  program_ = BuildProgram(kGroundVertexShader, GroundFragmentShader(style, sampling).c_str());
  uv_origin_loc_ = glGetUniformLocation(program_, "u_uv_origin");
  r_cam_to_ned_loc_ = glGetUniformLocation(program_, "u_r_cam_to_ned");
  height_loc_ = glGetUniformLocation(program_, "u_height_m");
  SetConstantUniforms();
  glUniform1i(glGetUniformLocation(program_, "u_rays"), static_cast<GLint>(kRaysUnit));
  glUniform1f(glGetUniformLocation(program_, "u_far_m"), static_cast<GLfloat>(scene.far_m));
  for (size_t parity = 0; parity < 2; ++parity) rays_[parity] = UploadRays(intrinsics_by_parity[parity]);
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
  glDeleteTextures(2, rays_.data());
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
  // Two triangles over the whole viewport.
  constexpr std::array<GLfloat, 8> kQuad = {-1, -1, 1, -1, -1, 1, 1, 1};
  glGenVertexArrays(1, &vertex_array_);
  glBindVertexArray(vertex_array_);
  glGenBuffers(1, &vertex_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glBufferData(GL_ARRAY_BUFFER, sizeof(kQuad), kQuad.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
}

void GroundPass::Draw(const CameraPose& pose, FieldParity parity, TimeUs t_us) {
  // Ground points relative to the camera's nadir keep float precision independent of how far
  // the camera is from the scenario's reference point; the texture stays put in the world
  // because the layers' coordinates are offset by the origin's.
  const Eigen::Vector3d origin_ned(pose.p_cam_ned.x(), pose.p_cam_ned.y(), 0.0);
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
  glActiveTexture(GL_TEXTURE0 + kRaysUnit);
  glBindTexture(GL_TEXTURE_2D, rays_[static_cast<size_t>(parity)]);
  const Eigen::Matrix3f r_cam_to_ned = pose.q_cam_to_ned.normalized().toRotationMatrix().cast<float>();
  glUniformMatrix3fv(r_cam_to_ned_loc_, 1, GL_FALSE, r_cam_to_ned.data());
  glUniform1f(height_loc_, static_cast<GLfloat>(-pose.p_cam_ned.z()));
  glBindVertexArray(vertex_array_);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glBindVertexArray(0);
}

}  // namespace heli::scenes
