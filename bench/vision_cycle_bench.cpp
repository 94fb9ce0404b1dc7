// One whole vision cycle (match every feature at its predicted pixel with its warped template,
// gate, the observer's batch update, patch refresh, extraction of new candidates) on a rendered
// field of the default scene at 20 m, with 5 and with 200 features held, on one core.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>

#include "core/camera_model.h"
#include "scenes/renderer.h"
#include "vision/vision_sensor.h"

namespace heli::vision {
namespace {

constexpr double kHeightM = 20.0;
constexpr TimeUs kCycleUs = 40000;

void BM_VisionCycle(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto features = static_cast<int>(state.range(0));
  const CameraGeometry camera;
  // The field: straight down from 20 m (the CG 1 m higher), exposed with the default effects.
  CameraPose pose;
  pose.p_cam_ned = Eigen::Vector3d(0, 0, -kHeightM + camera.p_cam_in_body.z());
  pose.q_cam_to_ned = CameraToBody(camera);
  Image field;
  try {
    const auto renderer = scenes::Renderer::Create(scenes::SceneParams{}, camera, 1, scenes::RenderBackend::kSoftware,
                                                   scenes::CameraEffects{});
    field = renderer->RenderField(pose, FieldParity::kEven, 0, 2000);
  } catch (const scenes::RenderError& e) {
    state.SkipWithError(e.what());
    return;
  }
  VisionParams params;
  if (features > params.tracking.target_features) {
    // Room for 200 in one field: 96 extraction windows, features 12 px apart, weaker corners.
    params.tracking.new_feature_spacing_px = 12;
    params.extraction.min_separation_px = 12;
    params.extraction.windows_across = 16;
    params.extraction.windows_down = 6;
    params.extraction.min_score = 0.02;
  }
  params.tracking.target_features = features;
  VisionSensor sensor(params, camera, Eigen::Vector2d::Zero());
  TimeUs t_us = 0;
  const auto cycle = [&] {
    t_us += kCycleUs;
    sensor.OnAhrs({t_us, 0, 0, 0, true});
    sensor.OnAltimeter({t_us, kHeightM, true});
    field.exposure_start_us = t_us - 2000;
    field.exposure_end_us = t_us;
    return sensor.ProcessField(field);
  };
  NavEstimate nav;
  for (int warm_up = 0; warm_up < 60 && nav.features_tracked < features; ++warm_up) nav = cycle();
  if (nav.features_tracked < features) {
    state.SkipWithError("the field did not hold that many features");
    return;
  }
  for (auto _ : state) {
    nav = cycle();
    benchmark::DoNotOptimize(nav);
  }
  state.counters["features"] = nav.features_tracked;
  state.counters["used"] = nav.features_used;
}
BENCHMARK(BM_VisionCycle)->Arg(5)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heli::vision
