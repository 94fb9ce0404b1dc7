#pragma once
// One integer clock for the whole loop: microseconds since scenario start.
#include <cmath>
#include <cstdint>

namespace heli {

using TimeUs = std::int64_t;  ///< microseconds since scenario start

constexpr TimeUs kUsPerSecond = 1'000'000;

/// Seconds derived from the integer clock (never accumulated).
constexpr double SecondsFromUs(TimeUs t_us) { return static_cast<double>(t_us) * 1e-6; }

/// Nearest integer microsecond of a duration in seconds (config input only).
inline TimeUs UsFromSeconds(double t_s) { return static_cast<TimeUs>(std::llround(t_s * 1e6)); }

}  // namespace heli
