// One dynamics tick of the plant: loads, ODE rigid-body step, CVODE servo integration.
#include <benchmark/benchmark.h>

#include <memory>

#include "sim/plant.h"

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
