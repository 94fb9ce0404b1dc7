#include "scenes/object_pass.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "scenes/gl_util.h"

namespace heli::scenes {
namespace {

// The quad: the outline's pixel bounding box grown by this margin, so the edge ramps fit.
constexpr double kMarginPx = 2.0;
// An object this close above a lower one that holds its centre lies on it (a target on a
// roof): its shadow falls inside the lower one's and is not drawn twice.
constexpr double kLyingOnM = 0.1;

// Flat objects below this height are markings on the ground: drawn before the boxes, no shadow.
constexpr double kGroundLevelM = 0.05;

bool LiesOnAnother(const std::vector<FlatObjectParams>& objects, const std::vector<BoxObjectParams>& boxes,
                   const world::SeaSurface& sea, size_t n, double t_s) {
  const FlatObjectParams& top = objects[n];
  const Eigen::Vector3d centre = PoseAt(top, sea, t_s).p_ned;
  for (const BoxObjectParams& b : boxes) {
    if (std::abs(top.height_m - b.height_m) > kLyingOnM) continue;
    const std::vector<Eigen::Vector3d> c = BoxCornersAt(b, sea, t_s);
    const Eigen::Vector2d mid = 0.5 * (c[0] + c[2]).head<2>();
    const Eigen::Vector2d along = (c[0] - c[3]).head<2>().normalized(), across = (c[1] - c[0]).head<2>().normalized();
    const Eigen::Vector2d d = centre.head<2>() - mid;
    if (std::abs(d.dot(along)) <= 0.5 * b.length_m && std::abs(d.dot(across)) <= 0.5 * b.width_m) return true;
  }
  for (size_t m = 0; m < objects.size(); ++m) {
    const FlatObjectParams& below = objects[m];
    if (m == n || below.height_m > top.height_m || top.height_m - below.height_m > kLyingOnM) continue;
    const ObjectPose p = PoseAt(below, sea, t_s);
    const Eigen::Vector2d d = Eigen::Rotation2Dd(-p.heading_rad) * (centre.head<2>() - p.p_ned.head<2>());
    if (std::abs(d.x()) <= 0.5 * below.length_m && std::abs(d.y()) <= 0.5 * below.width_m) return true;
  }
  return false;
}

constexpr const char* kVertexShader = R"(#version 300 es
layout(location = 0) in vec2 a_ndc;
void main() { gl_Position = vec4(a_ndc, 0.0, 1.0); }
)";

// Window (u + 0.5, v + 0.5) is field pixel (u, v) (field_shader.h). Coverage of the
// pixel's unit square by the convex outline: the product over its edges of the share of the
// square inside each (exact for one axis-aligned edge, close for any edge and at corners).
constexpr const char* kFragmentShader = R"(#version 300 es
precision highp float;
uniform vec2 u_corners[8];
uniform float u_soft[8];  // 1: an outline edge, ramped over the pixel; 0: shared with a drawn face, a hard step
uniform int u_count;
uniform float u_orientation;
uniform float u_radiance;
uniform float u_shadow_keep;  // < 0: paint the object; else a shadow keeping this share of the light
layout(location = 0) out vec4 o_radiance;
void main() {
  vec2 p = gl_FragCoord.xy - 0.5;
  float coverage = 1.0;
  for (int i = 0; i < 8; ++i) {
    if (i >= u_count) break;
    vec2 a = u_corners[i];
    vec2 e = u_corners[i + 1 < u_count ? i + 1 : 0] - a;  // not %: llvmpipe divides lane by lane
    vec2 n = u_orientation * vec2(-e.y, e.x) / length(e);
    float d = dot(p - a, n);
    float half_extent = 0.5 * (abs(n.x) + abs(n.y));
    float ramp = clamp((d + half_extent) / (2.0 * half_extent), 0.0, 1.0);
    coverage *= u_soft[i] > 0.5 ? ramp : step(0.0, d);
  }
  if (coverage <= 0.0) discard;
  o_radiance = u_shadow_keep < 0.0 ? vec4(u_radiance, 0.0, 0.0, coverage)
                                   : vec4(vec3(1.0 - coverage * (1.0 - u_shadow_keep)), 1.0);
}
)";

}  // namespace

ObjectPass::ObjectPass(std::vector<FlatObjectParams> objects, std::vector<BoxObjectParams> boxes, world::SeaSurface sea,
                       double brightness, const LightingParams& lighting)
    : objects_(std::move(objects)),
      boxes_(std::move(boxes)),
      sea_(std::move(sea)),
      brightness_(brightness),
      lighting_(lighting) {
  std::stable_sort(objects_.begin(), objects_.end(),
                   [](const FlatObjectParams& a, const FlatObjectParams& b) { return a.height_m < b.height_m; });
  if (empty()) return;
  program_ = BuildProgram(kVertexShader, kFragmentShader);
  corners_loc_ = glGetUniformLocation(program_, "u_corners");
  orientation_loc_ = glGetUniformLocation(program_, "u_orientation");
  radiance_loc_ = glGetUniformLocation(program_, "u_radiance");
  count_loc_ = glGetUniformLocation(program_, "u_count");
  soft_loc_ = glGetUniformLocation(program_, "u_soft");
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

namespace {

// The pixels a quad around the outline can shade: its box grown by the ramps' margin, and a
// pixel more each way for the rounding of the quad's corners to the pixel centres.
PixelRect QuadPixels(const std::vector<Eigen::Vector2d>& c) {
  Eigen::Vector2d lo = c[0], hi = c[0];
  for (const Eigen::Vector2d& p : c) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const int x0 = static_cast<int>(std::floor(lo.x() - kMarginPx)) - 1;
  const int y0 = static_cast<int>(std::floor(lo.y() - kMarginPx)) - 1;
  const int x1 = static_cast<int>(std::ceil(hi.x() + kMarginPx)) + 2;
  const int y1 = static_cast<int>(std::ceil(hi.y() + kMarginPx)) + 2;
  return {x0, y0, x1 - x0, y1 - y0};
}

// An outline worth drawing (3 to 8 corners), or none.
void Add(std::vector<Eigen::Vector2d> corners, const std::array<GLfloat, kMaxOutlineCorners>& soft, bool shadow,
         GLfloat radiance, std::vector<ObjectOutline>& out) {
  if (corners.size() < 3 || corners.size() > static_cast<size_t>(kMaxOutlineCorners)) return;
  ObjectOutline o;
  o.pixels = QuadPixels(corners);
  o.corners_px = std::move(corners);
  o.soft = soft;
  o.shadow = shadow;
  o.radiance = radiance;
  out.push_back(std::move(o));
}

constexpr std::array<GLfloat, kMaxOutlineCorners> kAllSoft = {1, 1, 1, 1, 1, 1, 1, 1};

}  // namespace

PixelRect PixelsOf(const std::vector<ObjectOutline>& outlines, const FieldIntrinsics& k) {
  std::vector<PixelRect> inside;
  for (const ObjectOutline& o : outlines) {
    const PixelRect r = o.pixels.ClippedTo(k.width_px, k.height_px);
    if (!r.empty()) inside.push_back(r);
  }
  return inside.empty() ? PixelRect{} : BoundsOf(inside);
}

std::vector<ObjectOutline> ObjectPass::Outlines(const CameraPose& pose, const FieldIntrinsics& k, double t_s) const {
  std::vector<ObjectOutline> out;
  if (empty()) return out;
  AddShadows(pose, k, t_s, out);
  const std::vector<VisibleObject> visible = VisibleObjects(objects_, sea_, k, pose, t_s);  // in objects_' order
  const auto add_flats = [&](bool raised) {
    for (size_t n = 0; n < visible.size(); ++n) {
      const VisibleObject& v = visible[n];
      if ((objects_[n].height_m > kGroundLevelM) != raised) continue;
      if (!v.partly_in_view || v.corners_px.size() != 4) continue;  // wholly outside, or behind the camera
      Add(v.corners_px, kAllSoft, false, static_cast<GLfloat>(std::clamp(brightness_ * objects_[n].albedo, 0.0, 1.0)),
          out);
    }
  };
  add_flats(false);
  AddBoxes(pose, k, t_s, out);
  add_flats(true);
  return out;
}

void ObjectPass::Draw(const std::vector<ObjectOutline>& outlines, const FieldIntrinsics& k, const PixelRect& within) {
  glUseProgram(program_);
  glBindVertexArray(vertex_array_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glDisable(GL_DEPTH_TEST);  // painter's order
  glEnable(GL_BLEND);
  glEnable(GL_SCISSOR_TEST);
  std::optional<bool> blending_shadow;
  for (const ObjectOutline& o : outlines) {
    const PixelRect scissor = o.pixels.ClippedTo(k.width_px, k.height_px);
    const PixelRect cut = scissor.IntersectedWith(within);
    if (cut.empty()) continue;
    if (blending_shadow != o.shadow) {
      // A shadow multiplies the ground by the light it keeps; an object blends over it.
      if (o.shadow) glBlendFunc(GL_ZERO, GL_SRC_COLOR);
      else glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
      glUniform1f(shadow_keep_loc_, o.shadow ? static_cast<GLfloat>(lighting_.ambient_fraction) : -1.0f);
      blending_shadow = o.shadow;
    }
    glScissor(cut.x, cut.y, cut.width, cut.height);
    DrawOutline(o, k);
  }
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  ThrowIfGlError("drawing the objects");
}

void ObjectPass::DrawOutline(const ObjectOutline& o, const FieldIntrinsics& k) {
  const std::vector<Eigen::Vector2d>& c = o.corners_px;
  const int n = static_cast<int>(c.size());
  Eigen::Vector2d lo = c[0], hi = c[0];
  std::array<GLfloat, 2 * kMaxOutlineCorners> corners{};
  double area = 0;  // signed: which side of each edge is inside
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(c[i]);
    hi = hi.cwiseMax(c[i]);
    corners[2 * i] = static_cast<GLfloat>(c[i].x());
    corners[2 * i + 1] = static_cast<GLfloat>(c[i].y());
    area += c[i].x() * c[(i + 1) % n].y() - c[(i + 1) % n].x() * c[i].y();
  }
  const auto ndc = [](double pixel, int size) { return static_cast<GLfloat>(2.0 * (pixel + 0.5) / size - 1.0); };
  lo -= Eigen::Vector2d::Constant(kMarginPx);
  hi += Eigen::Vector2d::Constant(kMarginPx);
  const std::array<GLfloat, 8> quad = {ndc(lo.x(), k.width_px), ndc(lo.y(), k.height_px),
                                       ndc(hi.x(), k.width_px), ndc(lo.y(), k.height_px),
                                       ndc(lo.x(), k.width_px), ndc(hi.y(), k.height_px),
                                       ndc(hi.x(), k.width_px), ndc(hi.y(), k.height_px)};
  glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof(quad), quad.data());
  glUniform2fv(corners_loc_, kMaxOutlineCorners, corners.data());
  glUniform1fv(soft_loc_, kMaxOutlineCorners, o.soft.data());
  glUniform1i(count_loc_, n);
  glUniform1f(orientation_loc_, area > 0 ? 1.0f : -1.0f);
  if (!o.shadow) glUniform1f(radiance_loc_, o.radiance);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

void ObjectPass::AddShadows(const CameraPose& pose, const FieldIntrinsics& k, double t_s,
                            std::vector<ObjectOutline>& out) const {
  // Each raised outline (and each box's eight corners, hulled) cast along the sun onto z = 0.
  const Eigen::Quaterniond q_ned_to_cam = pose.q_cam_to_ned.normalized().conjugate();
  const Eigen::Vector2d offset = lighting_.ShadowOffsetPerMetre();
  const auto cast = [&](const std::vector<Eigen::Vector3d>& corners) {
    std::vector<cv::Point2f> pixels;
    for (const Eigen::Vector3d& c : corners) {
      const Eigen::Vector2d ne = c.head<2>() + (-c.z()) * offset;
      const auto uv = k.Project(q_ned_to_cam * (Eigen::Vector3d(ne.x(), ne.y(), 0.0) - pose.p_cam_ned));
      if (!uv) return std::vector<Eigen::Vector2d>{};
      pixels.emplace_back(static_cast<float>(uv->x()), static_cast<float>(uv->y()));
    }
    std::vector<cv::Point2f> hull;
    cv::convexHull(pixels, hull);
    std::vector<Eigen::Vector2d> hulled;
    for (const cv::Point2f& p : hull) hulled.emplace_back(p.x, p.y);
    return hulled;
  };
  for (size_t n = 0; n < objects_.size(); ++n) {
    if (objects_[n].height_m <= kGroundLevelM || LiesOnAnother(objects_, boxes_, sea_, n, t_s)) continue;
    Add(cast(CornersAt(objects_[n], sea_, t_s)), kAllSoft, true, 0.0f, out);
  }
  for (const BoxObjectParams& b : boxes_) Add(cast(BoxCornersAt(b, sea_, t_s)), kAllSoft, true, 0.0f, out);
}

void ObjectPass::AddBoxes(const CameraPose& pose, const FieldIntrinsics& k, double t_s,
                          std::vector<ObjectOutline>& out) const {
  // Far boxes first; within a convex box the faces that face the camera do not overlap.
  std::vector<std::pair<double, const BoxObjectParams*>> order;
  for (const BoxObjectParams& b : boxes_) {
    const std::vector<Eigen::Vector3d> c = BoxCornersAt(b, sea_, t_s);
    order.emplace_back(-(0.5 * (c[0] + c[6]) - pose.p_cam_ned).norm(), &b);
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const Eigen::Quaterniond q_ned_to_cam = pose.q_cam_to_ned.normalized().conjugate();
  const Eigen::Vector3d to_sun = lighting_.ToSunNed();
  // Faces by corner index (base 0..3, top 4..7), each wound the same way seen from outside.
  static constexpr std::array<std::array<int, 4>, 5> kFaces = {
      {{4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
  for (const auto& [distance, box] : order) {
    const std::vector<Eigen::Vector3d> c = BoxCornersAt(*box, sea_, t_s);
    const Eigen::Vector3d centre = 0.5 * (c[0] + c[6]);
    std::array<bool, kFaces.size()> shown{};
    std::array<Eigen::Vector3d, kFaces.size()> normals;
    for (size_t f = 0; f < kFaces.size(); ++f) {
      const auto& face = kFaces[f];
      const Eigen::Vector3d face_centre = 0.25 * (c[face[0]] + c[face[1]] + c[face[2]] + c[face[3]]);
      normals[f] = (face_centre - centre).normalized();  // outward for a box's faces
      shown[f] = normals[f].dot(pose.p_cam_ned - face_centre) > 0.0;
    }
    for (size_t f = 0; f < kFaces.size(); ++f) {
      if (!shown[f]) continue;  // facing away
      const auto& face = kFaces[f];
      const Eigen::Vector3d& normal = normals[f];
      // An edge shared with another face that is drawn is inside the silhouette: a hard step,
      // so the two faces split its pixels instead of both blending part of them.
      std::array<GLfloat, kMaxOutlineCorners> soft{};
      for (int e = 0; e < 4; ++e) {
        const int a = face[static_cast<size_t>(e)], b = face[static_cast<size_t>((e + 1) % 4)];
        bool shared_with_shown = false;
        for (size_t g = 0; g < kFaces.size(); ++g) {
          if (g == f || !shown[g]) continue;
          const auto& other = kFaces[g];
          const bool has_a = std::find(other.begin(), other.end(), a) != other.end();
          const bool has_b = std::find(other.begin(), other.end(), b) != other.end();
          shared_with_shown = shared_with_shown || (has_a && has_b);
        }
        soft[static_cast<size_t>(e)] = shared_with_shown ? 0.0f : 1.0f;
      }
      std::vector<Eigen::Vector2d> outline;
      for (const int i : face) {
        const auto uv = k.Project(q_ned_to_cam * (c[static_cast<size_t>(i)] - pose.p_cam_ned));
        if (!uv) break;
        outline.push_back(*uv);
      }
      if (outline.size() != 4) continue;
      // Lambert: the sky's share plus the sun's on this face, relative to a level surface's.
      const double direct = std::max(0.0, normal.dot(to_sun)) / std::max(to_sun.dot(-Eigen::Vector3d::UnitZ()), 1e-3);
      const double light = lighting_.ambient_fraction + (1.0 - lighting_.ambient_fraction) * direct;
      const auto radiance = static_cast<GLfloat>(std::clamp(brightness_ * box->albedo * light, 0.0, 1.0));
      Add(std::move(outline), soft, false, radiance, out);
    }
  }
}

}  // namespace heli::scenes
