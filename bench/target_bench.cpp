// Moving-target mode on a rendered field (the default grass at 20 m, a car's roof with the black
// square turned 30 deg): acquisition over the whole field (the darkest spots, 12 mask
// orientations) and tracking around the prediction (5 orientations), on one core.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "core/camera_model.h"
#include "scenes/renderer.h"
#include "vision/target_tracker.h"
#include "vision/vision_image.h"

namespace heli::vision {
namespace {

constexpr double kHeightM = 20.0;

struct TargetField {
  Image field;
  FieldIntrinsics k;
  StateVector x{StateVector::Zero()};
};

scenes::FlatObjectParams Flat(const std::string& name, double length_m, double width_m, double height_m,
                              double albedo) {
  scenes::FlatObjectParams o;
  o.name = name;
  o.length_m = length_m;
  o.width_m = width_m;
  o.height_m = height_m;
  o.albedo = albedo;
  o.trajectory.centre_ne_m = Eigen::Vector2d(1.5, -2.0);
  o.trajectory.heading_deg = 30.0;
  return o;
}

std::optional<TargetField> RenderTargetField(const CameraGeometry& camera, std::string& error) {
  scenes::SceneParams scene;
  scene.objects = {Flat("roof", 4.3, 1.8, 1.45, 0.55), Flat("target", 1.0, 1.0, 1.46, 0.04)};
  CameraPose pose;
  pose.p_cam_ned = Eigen::Vector3d(0, 0, -kHeightM + camera.p_cam_in_body.z());
  pose.q_cam_to_ned = CameraToBody(camera);
  TargetField f;
  try {
    const auto renderer =
        scenes::Renderer::Create(scene, camera, 1, scenes::RenderBackend::kSoftware, scenes::CameraEffects{});
    f.field = renderer->RenderField(pose, FieldParity::kEven, 0, 2000);
  } catch (const scenes::RenderError& e) {
    error = e.what();
    return std::nullopt;
  }
  f.k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  f.x[kHeight] = kHeightM;
  return f;
}

// One core, the rendered field, the mode's default parameters.
struct TargetBench {
  CameraGeometry camera;
  TargetParams params;
  std::optional<TargetField> f;
  cv::Mat1b image;

  explicit TargetBench(benchmark::State& state) {
    cv::setNumThreads(1);
    params.enabled = true;
    std::string error;
    f = RenderTargetField(camera, error);
    if (f) image = AsMat(f->field);
    else state.SkipWithError(error.c_str());
  }
};

void BM_TargetAcquire(benchmark::State& state) {
  TargetBench b(state);
  if (!b.f) return;
  for (auto _ : state) {
    TargetTracker tracker(b.params, IntegrityParams{}, b.camera);  // nothing known: the whole field is searched
    const TargetEstimate e = tracker.Process(b.image, b.f->k, b.f->x, StateMatrix::Zero(), {}, 40000);
    if (e.status != TargetStatus::kTracking) return state.SkipWithError("the square was not found");
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_TargetAcquire)->Unit(benchmark::kMillisecond);

void BM_TargetTrack(benchmark::State& state) {
  TargetBench b(state);
  if (!b.f) return;
  TargetTracker tracker(b.params, IntegrityParams{}, b.camera);
  TimeUs t_us = 40000;
  tracker.Process(b.image, b.f->k, b.f->x, StateMatrix::Zero(), {}, t_us);
  for (auto _ : state) {
    t_us += 40000;
    const TargetEstimate e = tracker.Process(b.image, b.f->k, b.f->x, StateMatrix::Zero(), {}, t_us);
    if (e.status != TargetStatus::kTracking) return state.SkipWithError("the square was lost");
    benchmark::DoNotOptimize(e);
  }
}
BENCHMARK(BM_TargetTrack)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heli::vision
