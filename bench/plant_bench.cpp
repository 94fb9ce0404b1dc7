// One dynamics tick of the plant: loads, ODE rigid-body step, CVODE servo integration.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "sim/plant.h"
#include "sim/sensors.h"

namespace {

void BM_PlantStep(benchmark::State& state) {
  const heli::sim::PlantParams params;
  constexpr long kTicksPerStart = 2000;  // 2 s open loop, well before the hover diverges
  std::unique_ptr<heli::sim::Plant> plant;
  heli::Command command;
  long tick = 0;
  for (auto _ : state) {
    if (tick % kTicksPerStart == 0) {
      state.PauseTiming();
      plant = std::make_unique<heli::sim::Plant>(params, heli::sim::InitialCondition{}, 1000);
      command = plant->TrimCommand();
      state.ResumeTiming();
    }
    // A new command every 20 ticks, as the 50 Hz controller gives (CVODE re-initializes).
    if (tick % 20 == 0) command.collective += (tick / 20 % 2 == 0 ? 1e-4 : -1e-4);
    plant->Step(command);
    ++tick;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlantStep);

}  // namespace

namespace {

// The plant alone at the loop's rates: 1 kHz dynamics, IMU 200 Hz, AHRS 50 Hz, altimeter
// 25 Hz, trim held (no camera, no on-board half). Reports simulated seconds per wall second.
void BM_PlantRealTimeFactor(benchmark::State& state) {
  const heli::sim::PlantParams params;
  constexpr long kTicks = 2000;  // 2 s per iteration, well before the open-loop hover diverges
  for (auto _ : state) {
    state.PauseTiming();
    heli::sim::Plant plant(params, heli::sim::InitialCondition{}, 1000);
    heli::sim::ImuModel imu(params.imu, 1, 200);
    heli::sim::AhrsModel ahrs(params.ahrs, 1, 50);
    heli::sim::AltimeterModel altimeter(params.altimeter, 1);
    const heli::world::SeaSurface flat_ground;
    const heli::Command command = plant.TrimCommand();
    state.ResumeTiming();
    for (long k = 0; k < kTicks; ++k) {
      if (k % 5 == 0) benchmark::DoNotOptimize(imu.Sample(plant.truth()));
      if (k % 20 == 0) benchmark::DoNotOptimize(ahrs.Sample(plant.truth()));
      if (k % 40 == 0) benchmark::DoNotOptimize(altimeter.Sample(plant.truth(), flat_ground));
      plant.Step(command);
    }
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(2.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantRealTimeFactor)->Unit(benchmark::kMillisecond);

// The same under the closed loop's kind of input: a new command every 20 ticks (the 50 Hz
// controller), small and varying on every axis, so the body moves as in a held hover. In the
// loop the rotor system's work is this, not the trim's (BM_PlantRealTimeFactor: one CVODE step
// a tick). Reports simulated seconds per wall second and CVODE's work per tick.
void BM_PlantUnderControl(benchmark::State& state) {
  const heli::sim::PlantParams params;
  constexpr long kTicks = 2000;
  long steps = 0, evaluations = 0, ticks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    heli::sim::Plant plant(params, heli::sim::InitialCondition{}, 1000);
    const heli::Command trim = plant.TrimCommand();
    state.ResumeTiming();
    heli::Command command = trim;
    for (long k = 0; k < kTicks; ++k) {
      if (k % 20 == 0) {  // a few thousandths of travel, as the hold's corrections
        const double t = 1e-3 * static_cast<double>(k);
        command.collective = trim.collective + 0.004 * std::sin(2.1 * t);
        command.lon_cyclic = trim.lon_cyclic + 0.003 * std::sin(3.7 * t + 1.0);
        command.lat_cyclic = trim.lat_cyclic + 0.003 * std::sin(2.9 * t + 2.0);
        command.pedal = trim.pedal + 0.004 * std::sin(1.3 * t + 0.5);
      }
      plant.Step(command);
    }
    steps += plant.rotor_system().steps();
    evaluations += plant.rotor_system().evaluations();
    ticks += kTicks;
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(2.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cvode_steps_per_tick"] = static_cast<double>(steps) / static_cast<double>(ticks);
  state.counters["rhs_per_tick"] = static_cast<double>(evaluations) / static_cast<double>(ticks);
}
BENCHMARK(BM_PlantUnderControl)->Unit(benchmark::kMillisecond);

}  // namespace
