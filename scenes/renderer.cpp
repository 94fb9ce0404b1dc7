#include "scenes/renderer.h"

#include <GLES3/gl3.h>

#include <array>
#include <cmath>

#include "core/check.h"
#include "core/config.h"
#include "scenes/egl_context.h"
#include "scenes/field_projection.h"
#include "scenes/field_target.h"
#include "scenes/gl_util.h"
#include "scenes/ground_pass.h"
#include "scenes/ground_texture.h"

namespace heli::scenes {

struct Renderer::Impl {
  SceneParams scene;
  std::array<FieldIntrinsics, 2> intrinsics;  // by parity
  std::array<Eigen::Matrix4d, 2> clip_from_camera;
  // Declaration order is construction order: the context before anything GL.
  std::unique_ptr<EglContext> context;
  std::unique_ptr<FieldTarget> target;
  std::unique_ptr<GroundPass> ground;

  ~Impl() {
    // GL objects die with their context current; a failure here must not escape.
    try {
      if (context) context->MakeCurrent();
    } catch (const RenderError&) {
    }
    ground.reset();
    target.reset();
  }
};

namespace {

void ThrowIfInvalid(const SceneParams& scene, const CameraGeometry& geometry) {
  config::Problems problems;
  problems.Nest("scene", scene.Validate());
  problems.Nest("camera.geometry", geometry.Validate());
  std::vector<std::string> list = problems.Take();
  if (!list.empty()) throw config::ConfigError(list);
}

bool IsFinite(const CameraPose& pose) {
  return pose.p_cam_ned.allFinite() && pose.q_cam_to_ned.coeffs().allFinite() &&
         pose.q_cam_to_ned.norm() > 0.5;
}

}  // namespace

std::unique_ptr<Renderer> Renderer::Create(const SceneParams& scene, const CameraGeometry& geometry,
                                           std::uint64_t seed, RenderBackend backend) {
  ThrowIfInvalid(scene, geometry);
  auto impl = std::make_unique<Impl>();
  impl->scene = scene;
  for (const FieldParity parity : {FieldParity::kEven, FieldParity::kOdd}) {
    const auto i = static_cast<size_t>(parity);
    impl->intrinsics[i] = MakeFieldIntrinsics(geometry, parity);
    impl->clip_from_camera[i] = ClipFromCamera(impl->intrinsics[i], scene.near_m, scene.far_m);
  }
  const GroundTextures textures = MakeGroundTextures(scene.ground, seed);
  impl->context = std::make_unique<EglContext>(backend);
  const FieldIntrinsics& k = impl->intrinsics[0];
  impl->target = std::make_unique<FieldTarget>(k.width_px, k.height_px);
  impl->ground = std::make_unique<GroundPass>(scene, textures);
  return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Renderer::~Renderer() = default;

Image Renderer::RenderField(const CameraPose& pose, FieldParity parity, TimeUs exposure_start_us,
                            TimeUs exposure_end_us) {
  HELI_CHECK(IsFinite(pose), "camera pose is not finite: p_cam_ned " << pose.p_cam_ned.transpose());
  HELI_CHECK(exposure_end_us >= exposure_start_us,
             "exposure ends (" << exposure_end_us << " us) before it starts (" << exposure_start_us << " us)");
  impl_->context->MakeCurrent();
  impl_->target->Bind();
  const float sky = static_cast<float>(impl_->scene.sky_radiance);
  glClearColor(sky, sky, sky, 1.0f);
  glClearDepthf(1.0f);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);  // the y-down projection flips winding; the ground is two-sided
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);     // dithering may perturb the quantization to 8 bits
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  impl_->ground->Draw(pose, impl_->clip_from_camera[static_cast<size_t>(parity)],
                      exposure_start_us + (exposure_end_us - exposure_start_us) / 2);
  ThrowIfGlError("drawing the field");
  Image image;
  image.parity = parity;
  image.exposure_start_us = exposure_start_us;
  image.exposure_end_us = exposure_end_us;
  impl_->target->ReadInto(image);
  return image;
}

const std::string& Renderer::gl_renderer() const { return impl_->context->gl_renderer(); }

}  // namespace heli::scenes
