// The view simulation's cost per field: rendering one 756x288 field with every stage of the
// field program (the camera's effects included) and its readback. Software EGL (llvmpipe)
// unless HELI_BENCH_DEVICE=1. BM_RenderWindows: only the search windows of a field.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/config.h"
#include "hil/run_config.h"
#include "scenes/lazy_field.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

constexpr double kHeight20m = 20.0;
constexpr std::uint64_t kSeed = 1;

RenderBackend BenchBackend() {
  const char* device = std::getenv("HELI_BENCH_DEVICE");
  return device != nullptr && device[0] == '1' ? RenderBackend::kDevice : RenderBackend::kSoftware;
}

// A hover with drift and a slow turn: every field sees a new pose, as in a run.
CameraPose MovingPose(long field) {
  const double t_s = field * 0.02;
  Eigen::Matrix3d r_down;
  r_down << 0, -1, 0,  //
      1, 0, 0,         //
      0, 0, 1;
  CameraPose pose;
  pose.p_cam_ned = Eigen::Vector3d(0.5 * t_s, 0.2 * std::sin(t_s), -kHeight20m);
  pose.q_cam_to_ned = Eigen::AngleAxisd(0.05 * t_s, Eigen::Vector3d::UnitZ()) * Eigen::Quaterniond(r_down);
  return pose;
}

// Fields of `scene` in hover, through the CCD model when `with_effects` (what the vision
// sensor gets) or as bare radiance.
// Labelled with `label`, or with the GL renderer's name when empty.
void RenderFields(benchmark::State& state, const SceneParams& scene, bool with_effects, const std::string& label = "") {
  std::unique_ptr<Renderer> renderer;
  try {
    const std::optional<CameraEffects> effects = with_effects ? std::optional(CameraEffects{}) : std::nullopt;
    renderer = Renderer::Create(scene, CameraGeometry{}, kSeed, BenchBackend(), effects);
  } catch (const RenderError& e) {
    state.SkipWithError(e.what());
    return;
  }
  long field = 0;
  for (auto _ : state) {
    const FieldParity parity = field % 2 == 0 ? FieldParity::kEven : FieldParity::kOdd;
    Image image = renderer->RenderField(MovingPose(field), parity, field * 20000, field * 20000 + 2000);
    benchmark::DoNotOptimize(image.pixels.data());
    ++field;
  }
  state.SetItemsProcessed(state.iterations());  // fields
  state.SetLabel(label.empty() ? renderer->gl_renderer() : label);
}

// The default scene with every default effect: the camera as the vision sensor gets it.
void BM_RenderField(benchmark::State& state) { RenderFields(state, SceneParams{}, true); }
// Real time: llvmpipe rasterizes on its own threads, which the CPU timer does not see.
BENCHMARK(BM_RenderField)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// What the vision sensor asks of a tracking cycle's field: 8 search windows of 80 x 52 (the
// paper's), spread over the field and moving from field to field as features do, drawn as the
// loop draws them (scenes/lazy_field.h: their tiles, in one scissored pass), the default scene
// with every effect. Reports the share of the field's pixels drawn.
void BM_RenderWindows(benchmark::State& state) {
  std::unique_ptr<Renderer> renderer;
  try {
    renderer = Renderer::Create(SceneParams{}, CameraGeometry{}, kSeed, BenchBackend(), CameraEffects{});
  } catch (const RenderError& e) {
    state.SkipWithError(e.what());
    return;
  }
  long field = 0;
  double drawn = 0, pixels = 0;
  for (auto _ : state) {
    const FieldParity parity = field % 2 == 0 ? FieldParity::kEven : FieldParity::kOdd;
    const CameraPose pose = MovingPose(field);
    LazyField lazy(*renderer, {{pose, pose}, parity, field * 20000, field * 20000 + 2000});
    std::vector<PixelRect> windows;
    for (int i = 0; i < 8; ++i) {  // a 4 x 2 grid, each drifting by a few pixels a field
      const int drift = static_cast<int>((field * (3 + i)) % 17);
      windows.push_back({60 + 170 * (i % 4) + drift, 40 + 140 * (i / 4) + drift / 2, 80, 52});
    }
    lazy.Ask(windows);
    benchmark::DoNotOptimize(lazy.image().pixels.data());
    drawn += static_cast<double>(lazy.pixels_drawn());
    pixels += static_cast<double>(lazy.image().width) * lazy.image().height;
    ++field;
  }
  state.SetItemsProcessed(state.iterations());  // fields
  state.counters["pixels_drawn_share"] = drawn / pixels;
  state.SetLabel(renderer->gl_renderer());
}
BENCHMARK(BM_RenderWindows)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// The floor: one filtered texture on the ground plane (the fine layer, one tap), no CCD effects.
void BM_RenderBarePlane(benchmark::State& state) {
  SceneParams bare;
  bare.ground.fine.anisotropic_taps = 1;
  bare.ground.mid.contrast = 0.0;
  bare.ground.large.contrast = 0.0;
  RenderFields(state, bare, false);
}
BENCHMARK(BM_RenderBarePlane)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// Each scene file's style, as BM_RenderField (scenes/<style>.yaml; the image style's file
// named relative to it, as heli-hil does).
constexpr std::array<const char*, 5> kStyles = {"grass", "airfield", "sea", "urban", "image"};

void BM_RenderFieldStyle(benchmark::State& state) {
  const std::string style = kStyles.at(static_cast<size_t>(state.range(0)));
  const std::filesystem::path path = std::filesystem::path(heli::hil::DataDir()) / "scenes" / (style + ".yaml");
  SceneParams scene;
  config::Load(config::Document::Load(path.string()), scene);
  if (scene.ground.style == "image") {
    scene.ground.image.image_path = (path.parent_path() / scene.ground.image.image_path).string();
  }
  RenderFields(state, scene, false, style);
}
BENCHMARK(BM_RenderFieldStyle)
    ->DenseRange(0, static_cast<int>(kStyles.size()) - 1)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

}  // namespace
}  // namespace heli::scenes
