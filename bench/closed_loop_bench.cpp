// The whole loop with the paper's settings (1 kHz dynamics, 50 fields/s at 756x288, 25 Hz
// vision, 50 Hz control, software EGL) on scenarios/hover.yaml: simulated seconds per wall
// second (real_time_factor) and each stage's share of the wall time, with the fields drawn as
// the vision sensor asks for them and whole. What `heli-hil run
// --timing` reports, as a benchmark. Render and vision run on their own thread: their shares
// are that thread's, beside the loop thread's (sensors, control, dynamics, telemetry and its
// wait for vision), so the shares add up to more than 1.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "hil/run_config.h"
#include "hil/simulation.h"

namespace {

namespace fs = std::filesystem;

void BM_ClosedLoopHover(benchmark::State& state) {
  const double duration_s = static_cast<double>(state.range(0));
  const bool full = state.range(1) != 0;
  const heli::hil::RunConfig config =
      heli::hil::LoadRunConfig(heli::hil::DataDir() + "/scenarios/hover.yaml",
                               {"duration_s=" + std::to_string(duration_s), full ? "render=full" : "render=windowed"});
  const fs::path dir = fs::temp_directory_path() / ("heli_bench_loop_" + std::to_string(::getpid()));
  heli::hil::StageTimes sum;
  std::string renderer;
  double drawn_share = 0;
  for (auto _ : state) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const heli::hil::RunOutcome outcome = heli::hil::RunClosedLoop(config, dir.string());
    const heli::hil::StageTimes& t = outcome.times;
    sum.sensors += t.sensors, sum.render += t.render, sum.vision += t.vision, sum.control += t.control;
    sum.dynamics += t.dynamics, sum.telemetry += t.telemetry, sum.vision_wait += t.vision_wait, sum.total += t.total;
    renderer = outcome.gl_renderer;
    drawn_share = t.drawn.Share();
  }
  fs::remove_all(dir);
  const double n = static_cast<double>(state.iterations());
  state.counters["real_time_factor"] = duration_s * n / sum.total;
  const std::pair<const char*, double> stages[] = {{"render_share", sum.render},   {"vision_share", sum.vision},
                                                   {"dynamics_share", sum.dynamics}, {"control_share", sum.control},
                                                   {"sensors_share", sum.sensors}, {"telemetry_share", sum.telemetry},
                                                   {"vision_wait_share", sum.vision_wait}};
  for (const auto& [name, seconds] : stages) state.counters[name] = seconds / sum.total;
  state.counters["pixels_drawn_share"] = drawn_share;
  state.SetLabel(renderer);
}
// full 0: fields drawn as the vision sensor asks (the default); 1: whole (--render full).
BENCHMARK(BM_ClosedLoopHover)
    ->ArgNames({"s", "full"})
    ->Args({20, 0})
    ->Args({20, 1})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
