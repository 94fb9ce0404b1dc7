#pragma once
// Seeded random streams: one per named noise source, derived from the scenario seed and the
// stream's name, so adding a stream changes no other. Our own samplers on mt19937_64, since
// std::normal_distribution differs between standard libraries.
#include <cstdint>
#include <random>
#include <string_view>

namespace heli {

/// SplitMix64's finalizer: a fixed 64-bit mix (how streams and other seeded keys are derived).
std::uint64_t SplitMix64(std::uint64_t x);

/// A named, reproducible random stream.
class Rng {
 public:
  /// The stream for `name` under scenario `seed` (e.g. "sim.imu.gyro").
  static Rng ForStream(std::uint64_t seed, std::string_view name);

  explicit Rng(std::uint64_t state_seed) : engine_(state_seed) {}

  double Uniform();          ///< in [0, 1)
  double Gaussian();         ///< standard normal (Marsaglia-Tsang ziggurat, 128 layers)
  std::uint64_t Bits() { return engine_(); }  ///< 64 raw bits

 private:
  double GaussianTail(std::int64_t hz, int iz);

  std::mt19937_64 engine_;
};

}  // namespace heli
