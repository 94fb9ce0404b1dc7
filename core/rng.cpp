#include "core/rng.h"

#include <cmath>

namespace heli {
namespace {

// FNV-1a over the name, then SplitMix64 to mix in the seed: a fixed, documented derivation.
std::uint64_t Fnv1a(std::string_view s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

Rng Rng::ForStream(std::uint64_t seed, std::string_view name) {
  return Rng(SplitMix64(seed ^ SplitMix64(Fnv1a(name))));
}

double Rng::Uniform() {
  // 53 random bits into [0, 1).
  return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
}

namespace {

// Ziggurat tables (Marsaglia & Tsang 2000, 128 layers), computed once from their closed form.
struct ZigguratTables {
  double kn[128];  // acceptance thresholds on |hz| (as doubles of 31-bit integers)
  double wn[128];  // layer widths per integer step
  double fn[128];  // the density at the layers' edges
  ZigguratTables() {
    constexpr double kM1 = 2147483648.0;  // 2^31
    double dn = 3.442619855899, tn = dn;
    constexpr double kVn = 9.91256303526217e-3;
    const double q = kVn / std::exp(-0.5 * dn * dn);
    kn[0] = (dn / q) * kM1;
    kn[1] = 0;
    wn[0] = q / kM1;
    wn[127] = dn / kM1;
    fn[0] = 1.0;
    fn[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(kVn / dn + std::exp(-0.5 * dn * dn)));
      kn[i + 1] = (dn / tn) * kM1;
      tn = dn;
      fn[i] = std::exp(-0.5 * dn * dn);
      wn[i] = dn / kM1;
    }
  }
};

const ZigguratTables& Tables() {
  static const ZigguratTables tables;
  return tables;
}

constexpr double kTailStart = 3.442619855899;

}  // namespace

double Rng::Gaussian() {
  const ZigguratTables& t = Tables();
  // Layer from the low bits, signed 32-bit value from the high bits: independent bits.
  const std::uint64_t u = engine_();
  const int iz = static_cast<int>(u & 127);
  const std::int64_t hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(u >> 32));
  if (static_cast<double>(hz < 0 ? -hz : hz) < t.kn[iz]) return static_cast<double>(hz) * t.wn[iz];
  return GaussianTail(hz, iz);
}

double Rng::GaussianTail(std::int64_t hz, int iz) {
  const ZigguratTables& t = Tables();
  for (;;) {
    const double x = static_cast<double>(hz) * t.wn[iz];
    if (iz == 0) {  // the base layer's tail beyond r, by Marsaglia's exponential method
      double xt = 0, yt = 0;
      do {
        xt = -std::log(1.0 - Uniform()) / kTailStart;
        yt = -std::log(1.0 - Uniform());
      } while (yt + yt < xt * xt);
      return hz > 0 ? kTailStart + xt : -kTailStart - xt;
    }
    if (t.fn[iz] + Uniform() * (t.fn[iz - 1] - t.fn[iz]) < std::exp(-0.5 * x * x)) return x;
    const std::uint64_t u = engine_();
    iz = static_cast<int>(u & 127);
    hz = static_cast<std::int32_t>(static_cast<std::uint32_t>(u >> 32));
    if (static_cast<double>(hz < 0 ? -hz : hz) < t.kn[iz]) return static_cast<double>(hz) * t.wn[iz];
  }
}

}  // namespace heli
