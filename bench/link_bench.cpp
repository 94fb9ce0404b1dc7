// The link's costs: a field and a sensor frame encoded and decoded, a frame's round trip and a
// field's passage over loopback between the two live endpoints (one thread plays both).
#include <benchmark/benchmark.h>

#include <thread>

#include "link/endpoints.h"

namespace heli::link {
namespace {

FieldMsg PalField() {
  FieldMsg f;
  f.field_seq = 1;
  f.image.width = f.image.stride = 756, f.image.height = 288;
  f.image.exposure_end_us = 2000;
  f.image.pixels.assign(756 * 288, 90);
  return f;
}

SensorFrame TypicalFrame() {  // one controller cycle's: 4 IMU, 1 AHRS, 1 altimeter, repeated once
  SensorFrame f;
  f.control = true;
  f.imu.resize(8);
  f.ahrs.resize(2);
  f.altimeter.resize(2);
  return f;
}

void BM_LinkEncodeField(benchmark::State& state) {
  const FieldMsg f = PalField();
  for (auto _ : state) benchmark::DoNotOptimize(Encode(1, f));
  state.SetBytesProcessed(state.iterations() * 756 * 288);
}
BENCHMARK(BM_LinkEncodeField)->Unit(benchmark::kMicrosecond);

void BM_LinkDecodeField(benchmark::State& state) {
  const std::vector<std::uint8_t> bytes = Encode(1, PalField());
  for (auto _ : state) benchmark::DoNotOptimize(Decode(bytes, kMaxStreamPayloadBytes));
  state.SetBytesProcessed(state.iterations() * 756 * 288);
}
BENCHMARK(BM_LinkDecodeField)->Unit(benchmark::kMicrosecond);

void BM_LinkFrameEncodeDecode(benchmark::State& state) {
  const SensorFrame f = TypicalFrame();
  for (auto _ : state) benchmark::DoNotOptimize(Decode(Encode(1, f), kMaxDatagramBytes));
  state.counters["bytes"] = static_cast<double>(Encode(1, f).size());
}
BENCHMARK(BM_LinkFrameEncodeDecode);

struct Pair {
  SimLink sim{LinkParams{}, LinkMode::kRealtime, 1, MakeEndpoint("127.0.0.1", 0)};
  std::unique_ptr<OnboardLink> onboard;
  Pair() {
    std::thread connect([this] {
      onboard = std::make_unique<OnboardLink>(sim.listening(), 5000);
      onboard->SendHelloAck("bench");
    });
    sim.Connect(Hello{LinkMode::kRealtime, 0, "", {}});
    connect.join();
  }
};

// A sensor frame to the on-board end and its command back, over loopback UDP.
void BM_LinkFrameRoundTrip(benchmark::State& state) {
  Pair link;
  const SensorFrame frame = TypicalFrame();
  CommandMsg answer;
  answer.command = Command{};
  for (auto _ : state) {
    link.sim.SendFrame(frame, 0.0);
    std::optional<std::pair<std::uint32_t, SensorFrame>> taken;
    while (!(taken = link.onboard->TakeFrame())) link.onboard->Pump(10);
    answer.ack_seq = taken->first;
    link.onboard->SendCommand(answer);
    while (!link.sim.TakeCommand()) link.sim.Pump(10);
  }
}
BENCHMARK(BM_LinkFrameRoundTrip)->Unit(benchmark::kMicrosecond);

// A 756 x 288 field down the stream (the camera runs at 50 a second).
void BM_LinkFieldOverStream(benchmark::State& state) {
  Pair link;
  FieldMsg field = PalField();
  std::uint32_t seq = 1;
  for (auto _ : state) {
    field.field_seq = seq;
    link.sim.SendField(field, 0.0);
    while (!link.onboard->TakeField(seq)) link.onboard->Pump(10);
    ++seq;
  }
  state.SetBytesProcessed(state.iterations() * 756 * 288);
  state.counters["fields_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LinkFieldOverStream)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace
}  // namespace heli::link
