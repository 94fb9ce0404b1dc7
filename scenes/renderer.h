#pragma once
// The view simulation's renderer: OpenGL ES 3 through EGL, off-screen, one interlaced field
// at a time, exactly through MakeFieldIntrinsics(geometry, parity) from the pose it is given:
// the field as the frame grabber delivers it (with camera effects) or the radiance reaching
// the CCD (without). One full-screen pass computes every pixel's ray, ground, objects, light,
// occluders and sensor (field_shader.h); objects are drawn into a layer before it.
//
// Determinism: with the software backend (Mesa llvmpipe) the same pose gives bit-identical
// images, across Renderer instances and processes, on the same build and platform. A GPU
// (kDevice) gives the same geometry but not the same bits.
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/field_pixels.h"
#include "core/signals.h"
#include "core/time.h"
#include "scenes/camera_sensor.h"
#include "scenes/scene_params.h"

namespace heli::scenes {

/// Where the renderer runs.
enum class RenderBackend : std::uint8_t {
  kSoftware,  ///< Mesa's surfaceless EGL platform (llvmpipe without a GPU): any Linux, CI
  kDevice,    ///< an EGL device (a GPU) through EGL_EXT_platform_device
};

/// The renderer could not be set up or could not draw; the message says what and why.
class RenderError : public std::runtime_error {
 public:
  /// `unavailable`: this machine lacks what the backend needs (no EGL display, device or
  /// OpenGL ES 3 context), as opposed to a failure of the renderer itself.
  RenderError(const std::string& message, bool unavailable)
      : std::runtime_error(message), unavailable_(unavailable) {}
  /// Whether the backend is missing on this machine (tests skip on this, and only this).
  bool unavailable() const { return unavailable_; }

 private:
  bool unavailable_;
};

/// The camera's motion over one exposure: its poses at the start and at the end (in between:
/// position linear, attitude spherical, fine over a few milliseconds).
struct ExposureMotion {
  CameraPose start;
  CameraPose end;
};

/// One field to draw: the camera's motion over the exposure, the field's parity (which lines
/// of the frame) and its exposure interval.
struct FieldExposure {
  ExposureMotion motion;
  FieldParity parity{FieldParity::kEven};
  TimeUs exposure_start_us{0};
  TimeUs exposure_end_us{0};
  double gain_factor{1.0};  ///< the video gain's multiple of the camera's own (a brightness step)
};

/// Renders fields of the downward camera. Each instance owns its own EGL context and makes it
/// current on the calling thread before every call, so several may live in one process; one
/// instance must not be used from two threads at once.
class Renderer {
 public:
  /// Validates the parameters (config::ConfigError naming every problem), generates the
  /// scene's textures from `seed`, and sets up EGL and GL (RenderError on failure). With
  /// `effects`, fields come out digitized (noise seeded by `seed` and the exposure's start);
  /// without, as radiance (8-bit, 255 = full scale at unit gain).
  static std::unique_ptr<Renderer> Create(const SceneParams& scene, const CameraGeometry& geometry,
                                          std::uint64_t seed, RenderBackend backend,
                                          const std::optional<CameraEffects>& effects = std::nullopt);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The field of `parity` exposed while the camera moves as `motion` says: 8-bit gray, top
  /// row first, stamped with the exposure interval. Motion blur by accumulating sub-exposures
  /// at evenly spaced times, as many as the image moves in half pixels during the exposure
  /// (at most kMaxSubExposures): a still camera costs one pass. Moving things (objects, the
  /// sea's waves, clouds, occluders) are drawn as they are at each sub-exposure's time; the
  /// sensor sees their mean.
  Image RenderField(const ExposureMotion& motion, FieldParity parity, TimeUs exposure_start_us,
                    TimeUs exposure_end_us);

  /// The same for a camera that does not move during the exposure.
  Image RenderField(const CameraPose& pose, FieldParity parity, TimeUs exposure_start_us,
                    TimeUs exposure_end_us);

  /// The field drawn whole: RenderField(field.motion, ...).
  Image RenderField(const FieldExposure& field);

  /// An image of the field's size and stamps with nothing drawn: every pixel `fill`.
  Image BlankField(const FieldExposure& field, std::uint8_t fill = 0) const;
  /// Draws the pixels of `rects` (inside the field, none overlapping another) into `image` (a
  /// BlankField of the same field): each pixel the same bits as in the field drawn whole,
  /// whatever else is drawn, since every stage is per pixel (keyed by the pixel, the field's
  /// pose and its exposure, never by what is drawn around it). The rest of `image` is left as
  /// it is. RenderField is this with one rectangle: the whole field.
  void DrawRects(const FieldExposure& field, const std::vector<PixelRect>& rects, Image& image);

  /// Sub-exposures drawn for the last field.
  int last_sub_exposures() const;

  static constexpr int kMaxSubExposures = 32;

  /// GL_RENDERER of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"), for run records.
  const std::string& gl_renderer() const;

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  void DrawField(const CameraPose& pose, FieldParity parity, TimeUs t_us, bool expose, TimeUs exposure_start_us,
                 double gain_factor, const std::vector<PixelRect>& rects, Image& image);
  void ExposeRadiance(FieldParity parity, TimeUs exposure_start_us, double gain_factor,
                      const std::vector<PixelRect>& rects, Image& image);
  std::unique_ptr<Impl> impl_;
};

}  // namespace heli::scenes
