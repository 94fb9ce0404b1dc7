#include "scenes/lighting.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"
#include "core/rng.h"
#include "core/rotation.h"
#include "scenes/procedural.h"

namespace heli::scenes {
namespace {

constexpr int kCloudTexturePx = 256;
constexpr double kCloudTileScales = 8.0;  // the tile holds ~8 clouds across: no visible repeat below ~2 km

double Smoothstep(double x) {
  const double t = std::clamp(x, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace

std::vector<std::string> CloudParams::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(cover) && cover >= 0 && cover < 1, "cover", "must be in 0..1 (below 1)");
  p.Require(std::isfinite(scale_m) && scale_m >= 10 && scale_m <= 1e4, "scale_m", "must be in 10..1e4 m");
  p.Require(velocity_ne_mps.allFinite() && velocity_ne_mps.norm() < 100, "velocity_ne_mps", "must be below 100 m/s");
  p.Require(std::isfinite(edge_width) && edge_width > 0 && edge_width <= 1, "edge_width", "must be in (0, 1]");
  return p.Take();
}

std::vector<std::string> BrightnessChange::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(at_s) && at_s >= 0, "at_s", "must be >= 0");
  // At most 1 (raise `brightness` to brighten): radiance stays within full scale, so motion
  // blur's 8-bit sub-exposures hold what a single exposure would.
  p.Require(std::isfinite(factor) && factor >= 0 && factor <= 1, "factor", "must be in 0..1");
  return p.Take();
}

std::vector<std::string> LightingParams::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(sun_elevation_deg) && sun_elevation_deg > 5 && sun_elevation_deg <= 90, "sun_elevation_deg",
            "must be in (5, 90] deg (shadows grow without bound at the horizon)");
  p.Require(std::isfinite(sun_azimuth_deg), "sun_azimuth_deg", "must be finite");
  p.Require(std::isfinite(ambient_fraction) && ambient_fraction >= 0 && ambient_fraction <= 1, "ambient_fraction",
            "must be in 0..1");
  p.Nest("clouds", clouds.Validate());
  for (size_t i = 0; i < brightness_changes.size(); ++i) {
    p.Nest("brightness_changes." + std::to_string(i), brightness_changes[i].Validate());
    if (i > 0) {
      p.Require(brightness_changes[i].at_s > brightness_changes[i - 1].at_s,
                "brightness_changes." + std::to_string(i) + ".at_s", "must be after the previous change");
    }
  }
  return p.Take();
}

double LightingParams::BrightnessFactorAt(double t_s) const {
  if (brightness_changes.empty()) return 1.0;
  if (t_s <= brightness_changes.front().at_s) return brightness_changes.front().factor;
  for (size_t i = 1; i < brightness_changes.size(); ++i) {
    const BrightnessChange& a = brightness_changes[i - 1];
    const BrightnessChange& b = brightness_changes[i];
    if (t_s <= b.at_s) return a.factor + (b.factor - a.factor) * (t_s - a.at_s) / (b.at_s - a.at_s);
  }
  return brightness_changes.back().factor;
}

Eigen::Vector3d LightingParams::ToSunNed() const {
  const double az = Rad(sun_azimuth_deg), el = Rad(sun_elevation_deg);
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el)};
}

Eigen::Vector2d LightingParams::ShadowOffsetPerMetre() const {
  const double away = Rad(sun_azimuth_deg) + kPi;
  return Eigen::Vector2d(std::cos(away), std::sin(away)) / std::tan(Rad(sun_elevation_deg));
}

cv::Mat1b MakeCloudShadowTexture(const CloudParams& clouds, std::uint64_t seed, double* tile_m) {
  *tile_m = kCloudTileScales * clouds.scale_m;
  if (clouds.cover <= 0.0) return {};
  Rng rng = Rng::ForStream(seed, "scenes.clouds");
  const cv::Mat1f noise = TileableFbm(kCloudTexturePx, static_cast<int>(kCloudTileScales), 0.45, rng);
  // The threshold at the noise's (1 - cover) quantile: exactly `cover` of the texels are
  // shadowed at least half.
  std::vector<float> sorted(noise.begin(), noise.end());
  std::sort(sorted.begin(), sorted.end());
  const double threshold = sorted[static_cast<size_t>((1.0 - clouds.cover) * (sorted.size() - 1))];
  double spread = 0;
  for (const float x : sorted) spread += x * x;
  spread = std::sqrt(spread / sorted.size());  // 1 for normalized noise
  cv::Mat1b out(noise.size());
  for (int r = 0; r < noise.rows; ++r) {
    for (int c = 0; c < noise.cols; ++c) {
      const double s = Smoothstep((noise(r, c) - threshold) / (clouds.edge_width * spread) + 0.5);
      out(r, c) = static_cast<std::uint8_t>(std::lround(255.0 * s));
    }
  }
  return out;
}

}  // namespace heli::scenes
