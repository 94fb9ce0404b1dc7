#include "scenes/object_pass.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <array>

#include "scenes/gl_util.h"

namespace heli::scenes {
namespace {

// The quad: the outline's pixel bounding box grown by this margin, so the edge ramps fit.
constexpr double kMarginPx = 2.0;
// An object this close above a lower one that holds its centre lies on it (a target on a
// roof): its shadow falls inside the lower one's and is not drawn twice.
constexpr double kLyingOnM = 0.1;

bool LiesOnAnother(const std::vector<FlatObjectParams>& objects, size_t n, double t_s) {
  const FlatObjectParams& top = objects[n];
  const Eigen::Vector3d centre = PoseAt(top, t_s).p_ned;
  for (size_t m = 0; m < objects.size(); ++m) {
    const FlatObjectParams& below = objects[m];
    if (m == n || below.height_m > top.height_m || top.height_m - below.height_m > kLyingOnM) continue;
    const ObjectPose p = PoseAt(below, t_s);
    const Eigen::Vector2d d = Eigen::Rotation2Dd(-p.heading_rad) * (centre.head<2>() - p.p_ned.head<2>());
    if (std::abs(d.x()) <= 0.5 * below.length_m && std::abs(d.y()) <= 0.5 * below.width_m) return true;
  }
  return false;
}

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
uniform float u_shadow_keep;  // < 0: paint the object; else a shadow keeping this share of the light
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
  o_radiance = u_shadow_keep < 0.0 ? vec4(u_radiance, 0.0, 0.0, coverage)
                                   : vec4(vec3(1.0 - coverage * (1.0 - u_shadow_keep)), 1.0);
}
)";

}  // namespace

ObjectPass::ObjectPass(std::vector<FlatObjectParams> objects, double brightness, const LightingParams& lighting)
    : objects_(std::move(objects)), brightness_(brightness), lighting_(lighting) {
  std::stable_sort(objects_.begin(), objects_.end(),
                   [](const FlatObjectParams& a, const FlatObjectParams& b) { return a.height_m < b.height_m; });
  if (objects_.empty()) return;
  program_ = BuildProgram(kVertexShader, kFragmentShader);
  corners_loc_ = glGetUniformLocation(program_, "u_corners");
  orientation_loc_ = glGetUniformLocation(program_, "u_orientation");
  radiance_loc_ = glGetUniformLocation(program_, "u_radiance");
  shadow_keep_loc_ = glGetUniformLocation(program_, "u_shadow_keep");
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

void ObjectPass::DrawOutline(const std::vector<Eigen::Vector2d>& c, const FieldIntrinsics& k) {
  Eigen::Vector2d lo = c[0], hi = c[0];
  std::array<GLfloat, 8> corners{};
  double area = 0;  // signed: which side of each edge is inside
  for (int i = 0; i < 4; ++i) {
    lo = lo.cwiseMin(c[i]);
    hi = hi.cwiseMax(c[i]);
    corners[2 * i] = static_cast<GLfloat>(c[i].x());
    corners[2 * i + 1] = static_cast<GLfloat>(c[i].y());
    area += c[i].x() * c[(i + 1) % 4].y() - c[(i + 1) % 4].x() * c[i].y();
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
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

void ObjectPass::Draw(const CameraPose& pose, const FieldIntrinsics& k, double t_s) {
  if (objects_.empty()) return;
  glUseProgram(program_);
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glDisable(GL_DEPTH_TEST);  // flat objects over the ground, drawn lowest first
  glEnable(GL_BLEND);
  // Shadows first, multiplying the ground: each raised outline cast along the sun onto z = 0.
  const Eigen::Quaterniond q_ned_to_cam = pose.q_cam_to_ned.normalized().conjugate();
  const Eigen::Vector2d offset = lighting_.ShadowOffsetPerMetre();
  glBlendFunc(GL_ZERO, GL_SRC_COLOR);
  glUniform1f(shadow_keep_loc_, static_cast<GLfloat>(lighting_.ambient_fraction));
  for (size_t n = 0; n < objects_.size(); ++n) {
    const FlatObjectParams& o = objects_[n];
    if (o.height_m <= 0.0 || LiesOnAnother(objects_, n, t_s)) continue;
    std::vector<Eigen::Vector2d> shadow;
    for (const Eigen::Vector3d& c : CornersAt(o, t_s)) {
      const Eigen::Vector2d ne = c.head<2>() + (-c.z()) * offset;
      if (const auto uv = k.Project(q_ned_to_cam * (Eigen::Vector3d(ne.x(), ne.y(), 0.0) - pose.p_cam_ned))) {
        shadow.push_back(*uv);
      }
    }
    if (shadow.size() == 4) DrawOutline(shadow, k);
  }
  // Then the objects, blended over by their coverage.
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUniform1f(shadow_keep_loc_, -1.0f);
  const std::vector<VisibleObject> visible = VisibleObjects(objects_, k, pose, t_s);  // in objects_' order
  for (size_t n = 0; n < visible.size(); ++n) {
    const VisibleObject& v = visible[n];
    if (!v.partly_in_view || v.corners_px.size() != 4) continue;  // wholly outside, or behind the camera
    glUniform1f(radiance_loc_, static_cast<GLfloat>(std::clamp(brightness_ * objects_[n].albedo, 0.0, 1.0)));
    DrawOutline(v.corners_px, k);
  }
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  ThrowIfGlError("drawing the objects");
}

}  // namespace heli::scenes
