#include "scenes/light_pass.h"

#include <cmath>
#include <cstddef>

#include "scenes/gl_util.h"
#include "scenes/ground_texture.h"

namespace heli::scenes {
namespace {

// Clouds are smooth over tens of metres: a coarse grid's interpolation (~0.5 px of the lens's
// distortion) does not show, and few cells keep llvmpipe's per-triangle cost low.
constexpr int kGridStepXPx = 96, kGridStepYPx = 48;

constexpr const char* kVertexShader = R"(#version 300 es
layout(location = 0) in vec4 a_clip;
layout(location = 1) in vec2 a_local_ne;
layout(location = 2) in float a_ground;
out vec2 v_local_ne;
out float v_ground;
void main() {
  v_local_ne = a_local_ne;
  v_ground = a_ground;
  gl_Position = a_clip;
}
)";

// Light = ambient + (1 - ambient) (1 - shadow) on the ground, 1 in the sky; times the factor.
constexpr const char* kFragmentShader = R"(#version 300 es
precision highp float;
in vec2 v_local_ne;
in float v_ground;
uniform sampler2D u_clouds;
uniform vec2 u_cloud_origin;
uniform float u_inv_tile_m;
uniform float u_ambient;
uniform float u_has_clouds;
uniform float u_factor;
layout(location = 0) out vec4 o_light;
void main() {
  float light = 1.0;
  if (v_ground > 0.5 && u_has_clouds > 0.5) {
    float shadow = texture(u_clouds, u_cloud_origin + v_local_ne.yx * u_inv_tile_m).r;
    light = u_ambient + (1.0 - u_ambient) * (1.0 - shadow);
  }
  o_light = vec4(vec3(u_factor * light), 1.0);
}
)";

double Fraction(double x) { return x - std::floor(x); }

}  // namespace

LightPass::LightPass(const LightingParams& lighting, std::uint64_t seed, const std::array<FieldIntrinsics, 2>& k,
                     double near_m, double far_m)
    : lighting_(lighting), grid_(k, kGridStepXPx, kGridStepYPx, near_m, far_m) {
  const cv::Mat1b clouds = MakeCloudShadowTexture(lighting.clouds, seed, &cloud_tile_m_);
  has_clouds_ = !clouds.empty();
  if (!has_clouds_ && lighting.brightness_changes.empty()) return;
  program_ = BuildProgram(kVertexShader, kFragmentShader);
  glUseProgram(program_);
  cloud_origin_loc_ = glGetUniformLocation(program_, "u_cloud_origin");
  factor_loc_ = glGetUniformLocation(program_, "u_factor");
  glUniform1i(glGetUniformLocation(program_, "u_clouds"), 0);
  glUniform1f(glGetUniformLocation(program_, "u_inv_tile_m"), static_cast<GLfloat>(1.0 / cloud_tile_m_));
  glUniform1f(glGetUniformLocation(program_, "u_ambient"), static_cast<GLfloat>(lighting.ambient_fraction));
  glUniform1f(glGetUniformLocation(program_, "u_has_clouds"), has_clouds_ ? 1.0f : 0.0f);
  if (has_clouds_) {
    glGenTextures(1, &clouds_);
    glBindTexture(GL_TEXTURE_2D, clouds_);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, clouds.cols, clouds.rows);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, clouds.cols, clouds.rows, GL_RED, GL_UNSIGNED_BYTE, clouds.data);
    // Magnified at every working height (a texel is tens of metres): plain bilinear.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
  }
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
  const std::vector<unsigned short>& indices = grid_.indices();
  index_count_ = static_cast<GLsizei>(indices.size());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(unsigned short)), indices.data(),
               GL_STATIC_DRAW);
  glBindVertexArray(0);
  ThrowIfGlError("setting up the light pass");
}

LightPass::~LightPass() {
  if (clouds_) glDeleteTextures(1, &clouds_);
  if (index_buffer_) glDeleteBuffers(1, &index_buffer_);
  if (vertex_buffer_) glDeleteBuffers(1, &vertex_buffer_);
  if (vertex_array_) glDeleteVertexArrays(1, &vertex_array_);
  if (program_) glDeleteProgram(program_);
}

void LightPass::Draw(const CameraPose& pose, FieldParity parity, double t_s) {
  if (program_ == 0) return;
  const Eigen::Vector3d origin_ned(pose.p_cam_ned.x(), pose.p_cam_ned.y(), 0.0);
  grid_.Compute(pose, parity, origin_ned, vertices_);
  // The pattern drifts: the shadow at p at t is the tile's at p - v t.
  const Eigen::Vector2d uv = LayerUv(origin_ned.head<2>() - lighting_.clouds.velocity_ne_mps * t_s, cloud_tile_m_);
  glUseProgram(program_);
  glUniform2f(cloud_origin_loc_, static_cast<GLfloat>(Fraction(uv.x())), static_cast<GLfloat>(Fraction(uv.y())));
  glUniform1f(factor_loc_, static_cast<GLfloat>(lighting_.BrightnessFactorAt(t_s)));
  if (has_clouds_) {
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, clouds_);
  }
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_ZERO, GL_SRC_COLOR);  // framebuffer times the light
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(vertices_.size() * sizeof(ViewGridVertex)), vertices_.data());
  glDrawElements(GL_TRIANGLES, index_count_, GL_UNSIGNED_SHORT, nullptr);
  glBindVertexArray(0);
  glDisable(GL_BLEND);
  ThrowIfGlError("drawing the light");
}

}  // namespace heli::scenes
