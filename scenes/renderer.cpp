#include "scenes/renderer.h"

#include <GLES3/gl3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/check.h"
#include "core/config.h"
#include "scenes/egl_context.h"
#include "scenes/field_pass.h"
#include "scenes/field_target.h"
#include "scenes/gl_util.h"
#include "scenes/ground_texture.h"
#include "scenes/object_pass.h"
#include "scenes/objects.h"

namespace heli::scenes {

struct Renderer::Impl {
  SceneParams scene;
  world::SeaSurface sea;                       // what the boats ride
  std::array<FieldIntrinsics, 2> intrinsics;  // by parity
  bool exposes{false};                         // camera effects on
  // Declaration order is construction order: the context before anything GL.
  std::unique_ptr<EglContext> context;
  std::unique_ptr<FieldTarget> target;         // the field (R8)
  std::unique_ptr<FieldTarget> object_layer;   // the objects (RGBA8), when the scene has any
  std::unique_ptr<ObjectPass> objects;
  std::unique_ptr<FieldPass> field;
  GLuint blurred{0};                           // motion blur's mean radiance (R8), for the sensor
  int last_sub_exposures{0};
  std::vector<std::uint16_t> accumulator;  // sums of the sub-exposures, reused

  /// The object layer over `rects` (cleared: nothing drawn is no object radiance, all the
  /// ground seen), in one clear and one draw per outline over their bounds: what lies between
  /// them is never read.
  void DrawObjectLayer(const std::vector<ObjectOutline>& outlines, const FieldIntrinsics& k,
                       const std::vector<PixelRect>& rects) {
    const PixelRect bounds = BoundsOf(rects);
    object_layer->Bind();
    glEnable(GL_SCISSOR_TEST);
    glScissor(bounds.x, bounds.y, bounds.width, bounds.height);
    glClearColor(0.0f, 1.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    objects->Draw(outlines, k, bounds);
  }

  ~Impl() {
    // GL objects die with their context current; a failure here must not escape.
    try {
      if (context) context->MakeCurrent();
    } catch (const RenderError&) {
    }
    if (blurred != 0) glDeleteTextures(1, &blurred);
    field.reset();
    objects.reset();
    object_layer.reset();
    target.reset();
  }
};

namespace {

void ThrowIfInvalid(const SceneParams& scene, const CameraGeometry& geometry,
                    const std::optional<CameraEffects>& effects) {
  config::Problems problems;
  problems.Nest("scene", scene.Validate());
  problems.Nest("camera.geometry", geometry.Validate());
  if (effects) problems.Nest("camera.effects", effects->Validate());
  std::vector<std::string> list = problems.Take();
  if (!list.empty()) throw config::ConfigError(list);
}

bool IsFinite(const CameraPose& pose) {
  return pose.p_cam_ned.allFinite() && pose.q_cam_to_ned.coeffs().allFinite() &&
         pose.q_cam_to_ned.norm() > 0.5;
}

// Sub-exposures at most this far apart in the image: half a pixel, finer than the pixel's own
// footprint, so their sum is the continuous blur.
constexpr double kMaxSubExposureStepPx = 0.5;

// How far the image moves over the exposure [px]: the largest displacement of the ground
// points seen at 3 x 3 pixels spread over the field (points at infinity where a pixel sees
// the sky: rotation only).
double BlurLengthPx(const FieldIntrinsics& k, const ExposureMotion& m) {
  const Eigen::Matrix3d r_start = m.start.q_cam_to_ned.normalized().toRotationMatrix();
  const Eigen::Matrix3d r_end = m.end.q_cam_to_ned.normalized().toRotationMatrix();
  double longest = 0;
  for (const double fu : {0.02, 0.5, 0.98}) {
    for (const double fv : {0.02, 0.5, 0.98}) {
      const Eigen::Vector2d uv(fu * (k.width_px - 1), fv * (k.height_px - 1));
      const Eigen::Vector3d d_ned = r_start * k.Ray(uv);
      const double height = -m.start.p_cam_ned.z();
      std::optional<Eigen::Vector2d> moved;
      if (d_ned.z() > 0 && height > 0) {
        const Eigen::Vector3d p_ned = m.start.p_cam_ned + (height / d_ned.z()) * d_ned;
        moved = k.Project(r_end.transpose() * (p_ned - m.end.p_cam_ned));
      } else {
        moved = k.Project(r_end.transpose() * d_ned);
      }
      if (moved) longest = std::max(longest, (*moved - uv).norm());
    }
  }
  return longest;
}

// How far the objects' images move over the exposure (their own motion and the camera's) [px].
double ObjectBlurLengthPx(const SceneParams& scene, const world::SeaSurface& sea, const FieldIntrinsics& k,
                          const ExposureMotion& m, double start_s, double end_s) {
  double longest = 0;
  std::vector<VisibleObject> first = VisibleObjects(scene.objects, sea, k, m.start, start_s);
  std::vector<VisibleObject> last = VisibleObjects(scene.objects, sea, k, m.end, end_s);
  for (VisibleObject& v : VisibleBoxes(scene.boxes, sea, k, m.start, start_s)) first.push_back(std::move(v));
  for (VisibleObject& v : VisibleBoxes(scene.boxes, sea, k, m.end, end_s)) last.push_back(std::move(v));
  for (size_t n = 0; n < first.size(); ++n) {
    if (!first[n].partly_in_view && !last[n].partly_in_view) continue;
    if (first[n].corners_px.size() != last[n].corners_px.size()) continue;
    for (size_t c = 0; c < first[n].corners_px.size(); ++c) {
      longest = std::max(longest, (last[n].corners_px[c] - first[n].corners_px[c]).norm());
    }
  }
  return longest;
}

// The rectangles' parts inside `reach` and the rest (all of them when `reach` is empty).
struct SplitRects {
  std::vector<PixelRect> with_objects, plain;
};
SplitRects SplitByReach(const std::vector<PixelRect>& rects, const PixelRect& reach) {
  if (reach.empty()) return {{}, rects};
  SplitRects split;
  for (const PixelRect& r : rects) {
    const PixelRect inside = r.IntersectedWith(reach);
    if (!inside.empty()) split.with_objects.push_back(inside);
    for (const PixelRect& rest : Outside(r, reach)) split.plain.push_back(rest);
  }
  return split;
}

CameraPose Interpolate(const ExposureMotion& m, double fraction) {
  CameraPose p;
  p.t_us = m.start.t_us + static_cast<TimeUs>(std::llround(fraction * static_cast<double>(m.end.t_us - m.start.t_us)));
  p.p_cam_ned = (1.0 - fraction) * m.start.p_cam_ned + fraction * m.end.p_cam_ned;
  p.q_cam_to_ned = m.start.q_cam_to_ned.normalized().slerp(fraction, m.end.q_cam_to_ned.normalized());
  return p;
}


}  // namespace

std::unique_ptr<Renderer> Renderer::Create(const SceneParams& scene, const CameraGeometry& geometry,
                                           std::uint64_t seed, RenderBackend backend,
                                           const std::optional<CameraEffects>& effects) {
  ThrowIfInvalid(scene, geometry, effects);
  auto impl = std::make_unique<Impl>();
  impl->scene = scene;
  impl->sea = world::MakeSea(scene.waves, seed);
  impl->exposes = effects.has_value();
  for (const FieldParity parity : {FieldParity::kEven, FieldParity::kOdd}) {
    const auto i = static_cast<size_t>(parity);
    impl->intrinsics[i] = MakeFieldIntrinsics(geometry, parity);
  }
  const GroundTextures textures = MakeGroundTextures(scene.ground, seed);
  impl->context = std::make_unique<EglContext>(backend);
  const FieldIntrinsics& k = impl->intrinsics[0];
  impl->target = std::make_unique<FieldTarget>(k.width_px, k.height_px, GL_R8);
  impl->objects = std::make_unique<ObjectPass>(scene.objects, scene.boxes, impl->sea, scene.brightness, scene.lighting);
  if (!impl->objects->empty()) impl->object_layer = std::make_unique<FieldTarget>(k.width_px, k.height_px, GL_RGBA8);
  impl->field =
      std::make_unique<FieldPass>(scene, textures, seed, impl->intrinsics, effects, !impl->objects->empty());
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Renderer::~Renderer() = default;

Image Renderer::RenderField(const CameraPose& pose, FieldParity parity, TimeUs exposure_start_us,
                            TimeUs exposure_end_us) {
  return RenderField(ExposureMotion{pose, pose}, parity, exposure_start_us, exposure_end_us);
}

Image Renderer::RenderField(const ExposureMotion& motion, FieldParity parity, TimeUs exposure_start_us,
                            TimeUs exposure_end_us) {
  return RenderField(FieldExposure{motion, parity, exposure_start_us, exposure_end_us});
}

Image Renderer::RenderField(const FieldExposure& field) {
  Image image = BlankField(field);
  DrawRects(field, {{0, 0, image.width, image.height}}, image);
  return image;
}

Image Renderer::BlankField(const FieldExposure& field, std::uint8_t fill) const {
  const FieldIntrinsics& k = impl_->intrinsics[static_cast<size_t>(field.parity)];
  Image image;
  image.width = k.width_px;
  image.height = k.height_px;
  image.stride = k.width_px;
  image.parity = field.parity;
  image.exposure_start_us = field.exposure_start_us;
  image.exposure_end_us = field.exposure_end_us;
  image.pixels.assign(static_cast<size_t>(image.stride) * image.height, fill);
  return image;
}

void Renderer::DrawRects(const FieldExposure& field, const std::vector<PixelRect>& rects, Image& image) {
  const ExposureMotion& motion = field.motion;
  const TimeUs exposure_start_us = field.exposure_start_us, exposure_end_us = field.exposure_end_us;
  HELI_CHECK(IsFinite(motion.start) && IsFinite(motion.end),
             "camera pose is not finite: p_cam_ned " << motion.start.p_cam_ned.transpose() << " .. "
                                                     << motion.end.p_cam_ned.transpose());
  HELI_CHECK(exposure_end_us >= exposure_start_us,
             "exposure ends (" << exposure_end_us << " us) before it starts (" << exposure_start_us << " us)");
  const FieldIntrinsics& k = impl_->intrinsics[static_cast<size_t>(field.parity)];
  HELI_CHECK(image.width == k.width_px && image.height == k.height_px && image.parity == field.parity,
             "drawing into an image that is not a blank of this field");
  for (const PixelRect& r : rects) {
    HELI_CHECK(!r.empty() && r.ClippedTo(k.width_px, k.height_px) == r,
               "rectangle " << r.x << "," << r.y << " " << r.width << "x" << r.height << " is not inside the field");
  }
  // The sub-exposures depend on the whole field's motion, never on what is drawn of it.
  const double start_s = SecondsFromUs(exposure_start_us), end_s = SecondsFromUs(exposure_end_us);
  const double blur_px = std::max(BlurLengthPx(k, motion), ObjectBlurLengthPx(impl_->scene, impl_->sea, k, motion, start_s, end_s));
  const int count = std::clamp(static_cast<int>(std::ceil(blur_px / kMaxSubExposureStepPx)), 1, kMaxSubExposures);
  impl_->last_sub_exposures = count;
  if (rects.empty()) return;
  if (count == 1) {
    DrawField(Interpolate(motion, 0.5), field.parity, exposure_start_us + (exposure_end_us - exposure_start_us) / 2,
              impl_->exposes, exposure_start_us, field.gain_factor, rects, image);
    return;
  }
  // Sub-exposure i at the middle of its 1/count of the exposure; the sum rounded once, then
  // the sensor sees the mean.
  std::vector<std::uint16_t>& sum = impl_->accumulator;
  sum.assign(image.pixels.size(), 0);
  const auto each_pixel = [&](const auto& f) {
    for (const PixelRect& r : rects) {
      for (int row = r.y; row < r.y + r.height; ++row) {
        const size_t first = static_cast<size_t>(row) * image.stride + r.x;
        for (size_t p = first; p < first + r.width; ++p) f(p);
      }
    }
  };
  for (int i = 0; i < count; ++i) {
    const double fraction = (i + 0.5) / count;
    const TimeUs t_us = exposure_start_us + static_cast<TimeUs>(std::llround(
                                                fraction * static_cast<double>(exposure_end_us - exposure_start_us)));
    DrawField(Interpolate(motion, fraction), field.parity, t_us, false, exposure_start_us, field.gain_factor, rects,
              image);
    each_pixel([&](size_t p) { sum[p] = static_cast<std::uint16_t>(sum[p] + image.pixels[p]); });
  }
  each_pixel([&](size_t p) { image.pixels[p] = static_cast<std::uint8_t>((sum[p] + count / 2) / count); });
  if (impl_->exposes) ExposeRadiance(field.parity, exposure_start_us, field.gain_factor, rects, image);
}

void Renderer::DrawField(const CameraPose& pose, FieldParity parity, TimeUs t_us, bool expose,
                         TimeUs exposure_start_us, double gain_factor, const std::vector<PixelRect>& rects,
                         Image& image) {
  const double t_s = SecondsFromUs(t_us);
  impl_->context->MakeCurrent();
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);  // the y-down projection flips winding
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);     // dithering may perturb the quantization to 8 bits
  // The objects reach only the pixels of their outlines: the rectangles' parts there take the
  // object layer, the rest is drawn without it, which gives the same bits (an empty layer
  // leaves the ground as it is) for less.
  const FieldIntrinsics& k = impl_->intrinsics[static_cast<size_t>(parity)];
  const std::vector<ObjectOutline> outlines =
      impl_->object_layer ? impl_->objects->Outlines(pose, k, t_s) : std::vector<ObjectOutline>{};
  const SplitRects split = SplitByReach(rects, PixelsOf(outlines, k));
  if (!split.with_objects.empty()) impl_->DrawObjectLayer(outlines, k, split.with_objects);
  FieldDraw draw;
  draw.pose = pose;
  draw.parity = parity;
  draw.t_us = t_us;
  draw.output = expose ? FieldOutput::kExposed : FieldOutput::kRadiance;
  draw.exposure_start_us = exposure_start_us;
  draw.gain_factor = gain_factor;
  impl_->target->Bind();
  if (!split.with_objects.empty()) {
    draw.objects = impl_->object_layer->color_texture();
    impl_->field->Draw(draw, split.with_objects);
  }
  draw.objects = 0;
  if (!split.plain.empty()) impl_->field->Draw(draw, split.plain);
  ThrowIfGlError("drawing the field");
  impl_->target->ReadRects(rects, image);
}

void Renderer::ExposeRadiance(FieldParity parity, TimeUs exposure_start_us, double gain_factor,
                              const std::vector<PixelRect>& rects, Image& image) {
  impl_->context->MakeCurrent();
  if (impl_->blurred == 0) {
    glGenTextures(1, &impl_->blurred);
    glBindTexture(GL_TEXTURE_2D, impl_->blurred);
    glTexStorage2D(GL_TEXTURE_2D, 1, GL_R8, image.width, image.height);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  glBindTexture(GL_TEXTURE_2D, impl_->blurred);
  // The rectangles' mean radiance where the field pass will read it (its own pixel only), in
  // one upload of their bounding box (what lies between them is never read).
  const PixelRect bounds = BoundsOf(rects);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, image.stride);
  const std::uint8_t* first = image.pixels.data() + static_cast<size_t>(bounds.y) * image.stride + bounds.x;
  glTexSubImage2D(GL_TEXTURE_2D, 0, bounds.x, bounds.y, bounds.width, bounds.height, GL_RED, GL_UNSIGNED_BYTE, first);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  impl_->target->Bind();
  FieldDraw draw;
  draw.parity = parity;
  draw.output = FieldOutput::kExposeTexture;
  draw.exposure_start_us = exposure_start_us;
  draw.gain_factor = gain_factor;
  draw.radiance = impl_->blurred;
  impl_->field->Draw(draw, rects);
  ThrowIfGlError("exposing the blurred field");
  impl_->target->ReadRects(rects, image);
}

int Renderer::last_sub_exposures() const { return impl_->last_sub_exposures; }

const std::string& Renderer::gl_renderer() const { return impl_->context->gl_renderer(); }

}  // namespace heli::scenes
