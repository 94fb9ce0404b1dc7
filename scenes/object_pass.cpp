#include "scenes/object_pass.h"

#include <algorithm>
#include <array>

#include "scenes/gl_util.h"

namespace heli::scenes {
namespace {

// The quad: the outline's pixel bounding box grown by this margin, so the edge ramps fit.
constexpr double kMarginPx = 2.0;

constexpr const char* kVertexShader = R"(#version 300 es
layout(location = 0) in vec2 a_ndc;
void main() { gl_Position = vec4(a_ndc, 0.0, 1.0); }
)";

// Window (u + 0.5, v + 0.5) is field pixel (u, v) (scenes/field_projection.h). Coverage of the
// pixel's unit square by the convex outline: the product over its edges of the share of the
// square inside each (exact for one axis-aligned edge, close for any edge and at corners).
constexpr const char* kFragmentShader = R"(#version 300 es
precision highp float;
uniform vec2 u_corners[4];
uniform float u_orientation;
uniform float u_radiance;
layout(location = 0) out vec4 o_radiance;
void main() {
  vec2 p = gl_FragCoord.xy - 0.5;
  float coverage = 1.0;
  for (int i = 0; i < 4; ++i) {
    vec2 a = u_corners[i];
    vec2 e = u_corners[(i + 1) % 4] - a;
    vec2 n = u_orientation * vec2(-e.y, e.x) / length(e);
    float d = dot(p - a, n);
    float half_extent = 0.5 * (abs(n.x) + abs(n.y));
    coverage *= clamp((d + half_extent) / (2.0 * half_extent), 0.0, 1.0);
  }
  if (coverage <= 0.0) discard;
  o_radiance = vec4(u_radiance, 0.0, 0.0, coverage);
}
)";

}  // namespace

ObjectPass::ObjectPass(std::vector<FlatObjectParams> objects, double brightness)
    : objects_(std::move(objects)), brightness_(brightness) {
  std::stable_sort(objects_.begin(), objects_.end(),
                   [](const FlatObjectParams& a, const FlatObjectParams& b) { return a.height_m < b.height_m; });
  if (objects_.empty()) return;
  program_ = BuildProgram(kVertexShader, kFragmentShader);
  corners_loc_ = glGetUniformLocation(program_, "u_corners");
  orientation_loc_ = glGetUniformLocation(program_, "u_orientation");
  radiance_loc_ = glGetUniformLocation(program_, "u_radiance");
  glGenVertexArrays(1, &vertex_array_);
  glBindVertexArray(vertex_array_);
  glGenBuffers(1, &vertex_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glBufferData(GL_ARRAY_BUFFER, 8 * sizeof(GLfloat), nullptr, GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
  ThrowIfGlError("setting up the object pass");
}

ObjectPass::~ObjectPass() {
  if (vertex_buffer_) glDeleteBuffers(1, &vertex_buffer_);
  if (vertex_array_) glDeleteVertexArrays(1, &vertex_array_);
  if (program_) glDeleteProgram(program_);
}

void ObjectPass::Draw(const CameraPose& pose, const FieldIntrinsics& k, double t_s) {
  if (objects_.empty()) return;
  glUseProgram(program_);
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glDisable(GL_DEPTH_TEST);  // flat objects over the ground, drawn lowest first
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  const std::vector<VisibleObject> visible = VisibleObjects(objects_, k, pose, t_s);  // in objects_' order
  for (size_t n = 0; n < visible.size(); ++n) {
    const VisibleObject& v = visible[n];
    if (!v.partly_in_view || v.corners_px.size() != 4) continue;  // wholly outside, or behind the camera
    const FlatObjectParams& o = objects_[n];
    Eigen::Vector2d lo = v.corners_px[0], hi = v.corners_px[0];
    std::array<GLfloat, 8> corners{};
    for (int i = 0; i < 4; ++i) {
      lo = lo.cwiseMin(v.corners_px[i]);
      hi = hi.cwiseMax(v.corners_px[i]);
      corners[2 * i] = static_cast<GLfloat>(v.corners_px[i].x());
      corners[2 * i + 1] = static_cast<GLfloat>(v.corners_px[i].y());
    }
    // Signed area: which side of each edge is inside.
    double area = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d& a = v.corners_px[i];
      const Eigen::Vector2d& b = v.corners_px[(i + 1) % 4];
      area += a.x() * b.y() - b.x() * a.y();
    }
    const auto ndc = [](double pixel, int size) { return static_cast<GLfloat>(2.0 * (pixel + 0.5) / size - 1.0); };
    lo -= Eigen::Vector2d::Constant(kMarginPx);
    hi += Eigen::Vector2d::Constant(kMarginPx);
    const std::array<GLfloat, 8> quad = {ndc(lo.x(), k.width_px), ndc(lo.y(), k.height_px),
                                         ndc(hi.x(), k.width_px), ndc(lo.y(), k.height_px),
                                         ndc(lo.x(), k.width_px), ndc(hi.y(), k.height_px),
                                         ndc(hi.x(), k.width_px), ndc(hi.y(), k.height_px)};
    glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof(quad), quad.data());
    glUniform2fv(corners_loc_, 4, corners.data());
    glUniform1f(orientation_loc_, area > 0 ? 1.0f : -1.0f);
    glUniform1f(radiance_loc_, static_cast<GLfloat>(std::clamp(brightness_ * o.albedo, 0.0, 1.0)));
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  ThrowIfGlError("drawing the objects");
}

}  // namespace heli::scenes
