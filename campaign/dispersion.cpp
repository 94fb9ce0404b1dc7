#include "campaign/dispersion.h"

#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "core/config.h"
#include "core/rng.h"

namespace heli::campaign {
namespace {

// A truncated normal whose interval holds little of the mass is redrawn this often at most:
// with the mean inside it (Validate), a thousandth of a sigma on one side takes ~2500 draws.
constexpr int kMaxNormalDraws = 1'000'000;

double Draw(const NormalDraw& d, Rng& rng) {
  for (int i = 0; i < kMaxNormalDraws; ++i) {
    const double x = d.mean + d.sigma * rng.Gaussian();
    if ((!d.low || x >= *d.low) && (!d.high || x <= *d.high)) return x;
  }
  throw std::runtime_error("a truncated normal draw found no value inside its bounds");
}

double Draw(const UniformDraw& d, Rng& rng) { return d.low + (d.high - d.low) * rng.Uniform(); }

double Draw(const ScalarDraw& d, Rng& rng) { return d.normal ? Draw(*d.normal, rng) : Draw(*d.uniform, rng); }

const std::string& Draw(const ChoiceDraw& d, Rng& rng) {
  std::vector<double> weights = d.weights.empty() ? std::vector<double>(d.values.size(), 1.0) : d.weights;
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  const double u = rng.Uniform() * total;
  double cumulative = 0;
  for (size_t i = 0; i < weights.size(); ++i) {
    cumulative += weights[i];
    if (u < cumulative) return d.values[i];
  }
  return d.values.back();  // u within rounding of the total
}

int FormsGiven(const Dispersion& d) {
  return (d.normal ? 1 : 0) + (d.uniform ? 1 : 0) + (d.choice ? 1 : 0) + (d.wind ? 1 : 0);
}

// A speed cannot be negative: its draw's lowest value at least 0.
std::vector<std::string> NonNegative(const ScalarDraw& d) {
  config::Problems p;
  if (d.uniform) p.Require(d.uniform->low >= 0, "uniform.low", "must be >= 0 (a speed)");
  if (d.normal) p.Require(d.normal->low && *d.normal->low >= 0, "normal.low", "must be given and >= 0 (a speed)");
  return p.Take();
}

}  // namespace

std::vector<std::string> NormalDraw::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(mean), "mean", "must be finite");
  p.Require(sigma >= 0 && std::isfinite(sigma), "sigma", "must be >= 0");
  if (low && high) p.Require(*low < *high, "high", "must be > low");
  if (low) p.Require(*low <= mean, "low", "must be <= mean: the truncation excludes the mean");
  if (high) p.Require(*high >= mean, "high", "must be >= mean: the truncation excludes the mean");
  return p.Take();
}

std::vector<std::string> UniformDraw::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(low), "low", "must be finite");
  p.Require(std::isfinite(high) && high > low, "high", "must be > low");
  return p.Take();
}

std::vector<std::string> ChoiceDraw::Validate() const {
  config::Problems p;
  p.Require(!values.empty(), "values", "must hold at least one value");
  p.Require(weights.empty() || weights.size() == values.size(), "weights", "must be one per value (or none: equal)");
  bool non_negative = true;
  for (const double w : weights) non_negative = non_negative && w >= 0 && std::isfinite(w);
  p.Require(non_negative, "weights", "must be >= 0");
  p.Require(weights.empty() || std::accumulate(weights.begin(), weights.end(), 0.0) > 0, "weights",
            "must not all be 0");
  return p.Take();
}

std::vector<std::string> ScalarDraw::Validate() const {
  config::Problems p;
  p.Require((normal ? 1 : 0) + (uniform ? 1 : 0) == 1, "normal|uniform", "give exactly one of the two");
  if (normal) p.Nest("normal", normal->Validate());
  if (uniform) p.Nest("uniform", uniform->Validate());
  return p.Take();
}

std::vector<std::string> WindDraw::Validate() const {
  config::Problems p;
  p.Nest("speed_mps", speed_mps.Validate());
  p.Nest("speed_mps", NonNegative(speed_mps));
  p.Nest("from_deg", from_deg.Validate());
  return p.Take();
}

std::vector<std::string> Dispersion::Validate() const {
  config::Problems p;
  p.Require(!key.empty(), "key", "must name a configuration key (as --set does)");
  p.Require(FormsGiven(*this) == 1, "normal|uniform|choice|wind", "give exactly one of the four");
  if (normal) p.Nest("normal", normal->Validate());
  if (uniform) p.Nest("uniform", uniform->Validate());
  if (choice) p.Nest("choice", choice->Validate());
  if (wind) p.Nest("wind", wind->Validate());
  return p.Take();
}

std::uint64_t RunSeed(std::uint64_t campaign_seed, long index) {
  return SplitMix64(campaign_seed ^ SplitMix64(static_cast<std::uint64_t>(index) + 0x9e3779b97f4a7c15ULL));
}

std::vector<DrawnValue> DrawRun(const std::vector<Dispersion>& dispersions, std::uint64_t campaign_seed, long index) {
  std::vector<DrawnValue> drawn;
  const std::string run = "campaign.run." + std::to_string(index) + ".";
  for (const Dispersion& d : dispersions) {
    // One stream per run and key (and per part of a wind): the order of the list does not matter.
    const auto stream = [&](const std::string& part) { return Rng::ForStream(campaign_seed, run + d.key + part); };
    Rng rng = stream("");
    std::string text;
    if (d.normal) text = config::ExactText(Draw(*d.normal, rng));
    if (d.uniform) text = config::ExactText(Draw(*d.uniform, rng));
    if (d.choice) text = Draw(*d.choice, rng);
    if (d.wind) {
      Rng speed_rng = stream(".speed_mps"), from_rng = stream(".from_deg");
      const double speed = Draw(d.wind->speed_mps, speed_rng);
      const double from = Draw(d.wind->from_deg, from_rng) * std::numbers::pi / 180.0;
      text = std::string("[").append(config::ExactText(-speed * std::cos(from)));  // (GCC 12 warns of "[" + ...)
      text.append(", ").append(config::ExactText(-speed * std::sin(from))).append(", 0]");
    }
    drawn.push_back({d.key, text});
  }
  return drawn;
}

}  // namespace heli::campaign
