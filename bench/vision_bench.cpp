// Vision front end microbenchmarks: one template match (ours against OpenCV's on the same
// inputs, both on one core) and the feature extraction of one field.
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "vision/extraction.h"
#include "vision/ncc.h"

namespace heli::vision {
namespace {

constexpr int kFieldW = 756, kFieldH = 288;

// A ground-like field: smooth gray noise, a few bright and dark shapes, sensor noise. Fixed
// seed; mt19937's raw output (the same on every standard library).
cv::Mat SyntheticField() {
  std::mt19937 gen(2024);
  const auto byte = [&gen] { return static_cast<int>(gen() >> 24); };
  cv::Mat coarse(kFieldH / 8, kFieldW / 8, CV_8UC1);
  for (int y = 0; y < coarse.rows; ++y) {
    for (int x = 0; x < coarse.cols; ++x)
      coarse.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(60 + byte() / 2);
  }
  cv::Mat field;
  cv::resize(coarse, field, cv::Size(kFieldW, kFieldH), 0, 0, cv::INTER_CUBIC);
  for (int i = 0; i < 40; ++i) {
    const cv::Point corner(byte() * kFieldW / 256, byte() * kFieldH / 256);
    const cv::Size size(10 + byte() / 4, 8 + byte() / 6);
    const cv::Scalar gray(byte() < 128 ? 30 : 220);
    if (i % 3 == 0) {
      cv::circle(field, corner, size.height / 2, gray, cv::FILLED);
    } else {
      cv::rectangle(field, cv::Rect(corner, size), gray, cv::FILLED);
    }
  }
  for (int y = 0; y < kFieldH; ++y) {
    for (int x = 0; x < kFieldW; ++x) {
      std::uint8_t& px = field.at<std::uint8_t>(y, x);
      px = cv::saturate_cast<std::uint8_t>(px + (byte() - 128) / 32);
    }
  }
  return field;
}

// The tracking case: a 30x28 template cut from the field, searched for in the 80x52 window
// around it (true offset (23, 13)).
struct TrackInputs {
  cv::Mat field = SyntheticField();
  cv::Mat patch = field(cv::Rect(300, 120, 30, 28)).clone();
  cv::Mat window = field(cv::Rect(277, 107, 80, 52));
};

const TrackInputs& Inputs() {
  static const TrackInputs inputs;
  return inputs;
}

void BM_TrackNcc(benchmark::State& state) {
  cv::setNumThreads(1);
  const NccTemplate tmpl = MakeTemplate(Inputs().patch);
  for (auto _ : state) benchmark::DoNotOptimize(MatchInWindow(tmpl, Inputs().window));
}
BENCHMARK(BM_TrackNcc);

// The correlation surface alone, per instruction set the CPU has (arg: NccKernel).
void BM_NccSurfaceKernel(benchmark::State& state) {
  const auto kernel = static_cast<NccKernel>(state.range(0));
  if (!NccKernelSupported(kernel)) {
    state.SkipWithError("kernel not supported on this CPU");
    return;
  }
  const NccTemplate tmpl = MakeTemplate(Inputs().patch);
  cv::Mat surface;
  for (auto _ : state) {
    CorrelationSurface(tmpl, Inputs().window, surface, kernel);
    benchmark::DoNotOptimize(surface.data);
  }
}
BENCHMARK(BM_NccSurfaceKernel)
    ->Arg(static_cast<int>(NccKernel::kPortable))
    ->Arg(static_cast<int>(NccKernel::kAvx2))
    ->Arg(static_cast<int>(NccKernel::kAvxVnni))
    ->Arg(static_cast<int>(NccKernel::kAvx512Vnni));

void BM_TrackOpenCV(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::Mat surface;
  for (auto _ : state) {
    cv::matchTemplate(Inputs().window, Inputs().patch, surface, cv::TM_CCOEFF_NORMED);
    double peak = 0;
    cv::Point at;
    cv::minMaxLoc(surface, nullptr, &peak, nullptr, &at);
    benchmark::DoNotOptimize(peak);
    benchmark::DoNotOptimize(at);
  }
}
BENCHMARK(BM_TrackOpenCV);

void BM_Extract(benchmark::State& state) {
  cv::setNumThreads(1);
  const ExtractionParams params;
  const cv::Mat field = SyntheticField();
  std::size_t found = 0;
  for (auto _ : state) {
    const std::vector<Candidate> c = ExtractCandidates(field, params, params.edge_threshold, {}, 0);
    found = c.size();
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["candidates"] = static_cast<double>(found);
}
BENCHMARK(BM_Extract)->Unit(benchmark::kMillisecond);

// As the vision sensor runs it: the field-sized buffers kept from field to field.
void BM_ExtractReusingWorkspace(benchmark::State& state) {
  cv::setNumThreads(1);
  const ExtractionParams params;
  const cv::Mat field = SyntheticField();
  ExtractionWorkspace workspace;
  std::size_t found = 0;
  for (auto _ : state) {
    const std::vector<Candidate> c =
        ExtractCandidates(field, params, params.edge_threshold, {}, 0, workspace);
    found = c.size();
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["candidates"] = static_cast<double>(found);
}
BENCHMARK(BM_ExtractReusingWorkspace)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace heli::vision
