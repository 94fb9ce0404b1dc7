#include "vision/photometric.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"

namespace heli::vision {
namespace {
// Without a second peak (no other local maximum in the window: a small window, or a broad peak
// filling it) the margin is not judged.
constexpr double kNoSecondPeak = -0.5;
}  // namespace

std::vector<std::string> PhotometricParams::Validate() const {
  config::Problems p;
  p.Require(memory_cycles >= 1, "memory_cycles", "must be >= 1");
  p.Require(min_matches >= 2, "min_matches", "must be >= 2");
  p.Require(peak_drop_sigmas > 0, "peak_drop_sigmas", "must be > 0");
  p.Require(peak_drop_min >= 0 && peak_drop_min < 1, "peak_drop_min", "must be in [0, 1)");
  p.Require(margin_drop_sigmas > 0, "margin_drop_sigmas", "must be > 0");
  p.Require(margin_drop_min >= 0 && margin_drop_min < 2, "margin_drop_min", "must be in [0, 2)");
  return p.Take();
}

void PeakHistory::Moments::Add(double x, double memory) {
  ++n;
  const double w = std::max(1.0 / n, 1.0 / memory);
  const double d = x - mean;
  mean += w * d;
  variance = (1.0 - w) * (variance + w * d * d);  // West's weighted update
}

bool PeakHistory::Moments::Below(double x, double sigmas, double min_drop) const {
  return mean - x > std::max(sigmas * std::sqrt(variance), min_drop);
}

bool PeakHistory::Unstable(const PhotometricParams& p, double peak, double second_peak) const {
  if (peak_.n < p.min_matches) return false;
  if (peak_.Below(peak, p.peak_drop_sigmas, p.peak_drop_min)) return true;
  return second_peak > kNoSecondPeak && margin_.n >= p.min_matches &&
         margin_.Below(peak - second_peak, p.margin_drop_sigmas, p.margin_drop_min);
}

void PeakHistory::Add(const PhotometricParams& p, double peak, double second_peak) {
  peak_.Add(peak, p.memory_cycles);
  if (second_peak > kNoSecondPeak) margin_.Add(peak - second_peak, p.memory_cycles);
}

}  // namespace heli::vision
