#include "world/wave_spectrum.h"

#include <cmath>

#include "core/config.h"
#include "core/rng.h"
#include "core/rotation.h"

namespace heli::world {

std::vector<std::string> SeaSpectrumParams::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(significant_height_m) && significant_height_m >= 0 && significant_height_m <= 20,
            "significant_height_m", "must be in 0..20 m");
  p.Require(std::isfinite(peak_period_s) && peak_period_s >= 1 && peak_period_s <= 30, "peak_period_s",
            "must be in 1..30 s");
  p.Require(std::isfinite(peak_enhancement) && peak_enhancement >= 1 && peak_enhancement <= 10, "peak_enhancement",
            "must be in 1..10 (1: Pierson-Moskowitz; 3.3 the JONSWAP mean)");
  p.Require(std::isfinite(direction_deg) && std::abs(direction_deg) <= 360, "direction_deg", "must be within +-360 deg");
  p.Require(std::isfinite(spreading_exponent) && spreading_exponent >= 1 && spreading_exponent <= 100,
            "spreading_exponent", "must be in 1..100");
  p.Require(components >= 8 && components <= 1024, "components", "must be in 8..1024");
  p.Require(std::isfinite(max_frequency_ratio) && max_frequency_ratio >= 2 && max_frequency_ratio <= 10,
            "max_frequency_ratio", "must be in 2..10");
  return p.Take();
}

double PiersonMoskowitzDensity(double omega, double hs_m, double tp_s) {
  if (!(omega > 0)) return 0.0;
  const double wp = 2.0 * kPi / tp_s;
  const double r4 = std::pow(wp / omega, 4);
  return 5.0 / 16.0 * hs_m * hs_m * r4 / omega * std::exp(-1.25 * r4);
}

namespace {

// The peak enhancement factor gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)) at w / wp = x.
double PeakEnhancement(double x, double gamma) {
  const double sigma = x <= 1.0 ? 0.07 : 0.09;
  return std::pow(gamma, std::exp(-0.5 * std::pow((x - 1.0) / sigma, 2)));
}

// PM's share of m0 above w / wp = x (closed form: 1 - exp(-5/4 x^-4)).
double PiersonMoskowitzTailShare(double x) { return -std::expm1(-1.25 / std::pow(x, 4)); }

// The factor that makes PM times the enhancement hold Hs^2/16: the shape scales with Tp, so it
// depends on gamma alone. Simpson over 0.3..20 wp (the enhancement is 1 beyond), PM's closed-form
// tail above (below 0.3 wp, PM holds exp(-150) of m0).
double JonswapNormalization(double gamma) {
  thread_local double cached_gamma = -1.0, cached_factor = 1.0;
  if (gamma == cached_gamma) return cached_factor;
  constexpr double kLow = 0.3, kHigh = 20.0;
  constexpr int kIntervals = 40000;  // even; the peak's sigma (0.07 wp) spans ~140 of them
  const double h = (kHigh - kLow) / kIntervals;
  double sum = 0.0;
  for (int i = 0; i <= kIntervals; ++i) {
    const double x = kLow + h * i;
    const double f = PiersonMoskowitzDensity(x, 4.0, 2.0 * kPi) * PeakEnhancement(x, gamma);  // m0 = 1
    sum += f * (i == 0 || i == kIntervals ? 1.0 : (i % 2 ? 4.0 : 2.0));
  }
  const double m0 = sum * h / 3.0 + PiersonMoskowitzTailShare(kHigh);
  cached_gamma = gamma;
  cached_factor = 1.0 / m0;
  return cached_factor;
}

}  // namespace

double JonswapDensity(double omega, double hs_m, double tp_s, double gamma) {
  if (!(omega > 0)) return 0.0;
  const double x = omega * tp_s / (2.0 * kPi);
  return JonswapNormalization(gamma) * PiersonMoskowitzDensity(omega, hs_m, tp_s) * PeakEnhancement(x, gamma);
}

double SpreadingDensity(double relative_direction_rad, double s) {
  const double c = std::exp(std::lgamma(s + 1.0) - std::lgamma(s + 0.5)) / (2.0 * std::sqrt(kPi));
  return c * std::pow(std::cos(0.5 * std::remainder(relative_direction_rad, 2.0 * kPi)), 2.0 * s);
}

namespace {

// A direction relative to the mean drawn from cos^2s(d / 2) by rejection (accepts ~1/sqrt(pi s)).
double DrawRelativeDirection(Rng& rng, double s) {
  for (;;) {
    const double d = kPi * (2.0 * rng.Uniform() - 1.0);
    if (rng.Uniform() < std::pow(std::cos(0.5 * d), 2.0 * s)) return d;
  }
}

}  // namespace

std::vector<WaveComponent> SynthesizeComponents(const SeaSpectrumParams& p, std::uint64_t seed) {
  std::vector<WaveComponent> out;
  if (p.significant_height_m <= 0) return out;
  Rng rng = Rng::ForStream(seed, "world.sea.components");
  // Bands of equal width in log(omega) from 0.3 wp (below, exp(-150) of m0) to the top: 2.7 %
  // of the frequency each at 96 components, so that the peak (sigma 7 % of wp) has a few and the
  // tail, where a boat's roll and pitch resonate, as many per octave.
  const double wp = 2.0 * kPi / p.peak_period_s;
  const double log_lo = std::log(0.3 * wp), log_step = std::log(p.max_frequency_ratio / 0.3) / p.components;
  double energy = 0.0;
  for (int i = 0; i < p.components; ++i) {
    const double lo = std::exp(log_lo + log_step * i), hi = std::exp(log_lo + log_step * (i + 1));
    WaveComponent c;
    c.omega_rad_s = lo + (hi - lo) * rng.Uniform();
    c.amplitude_m = std::sqrt(2.0 * JonswapDensity(c.omega_rad_s, p.significant_height_m, p.peak_period_s,
                                                   p.peak_enhancement) * (hi - lo));
    c.direction_rad = Rad(p.direction_deg) + DrawRelativeDirection(rng, p.spreading_exponent);
    c.phase_rad = 2.0 * kPi * rng.Uniform();
    const double k = c.omega_rad_s * c.omega_rad_s / kGravity;
    c.k_ne = k * Eigen::Vector2d(std::cos(c.direction_rad), std::sin(c.direction_rad));
    energy += 0.5 * c.amplitude_m * c.amplitude_m;
    out.push_back(c);
  }
  // The sum's m0 is the state's exactly: the tail above the band and the draw's scatter shared out.
  const double scale = std::sqrt(p.significant_height_m * p.significant_height_m / 16.0 / energy);
  for (WaveComponent& c : out) c.amplitude_m *= scale;
  return out;
}

}  // namespace heli::world
