#pragma once
// The scene's light: the sun (direction), the sky's ambient share, moving cloud shadows and
// slow brightness changes over the run. `brightness` (SceneParams) is the radiance of an
// albedo-1 surface in sun and sky; in shadow it keeps `ambient_fraction` of that.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace heli::scenes {

/// Cloud shadows: a smooth seeded pattern drifting over the ground with the wind.
struct CloudParams {
  double cover{0.0};            ///< share of the ground in cloud shadow (0: clear sky)
  double scale_m{300.0};        ///< typical cloud size [m]
  Eigen::Vector2d velocity_ne_mps{4.0, 2.0};  ///< drift with the wind aloft [m/s]
  double edge_width{0.3};       ///< penumbra: the noise band over which shadow fades in (0..1 of its spread)

  template <class V>
  void Visit(V& v) {
    v("cover", cover); v("scale_m", scale_m); v("velocity_ne_mps", velocity_ne_mps); v("edge_width", edge_width);
  }
  std::vector<std::string> Validate() const;
};

/// The light's overall strength changing over time (a cloud over the sun, dusk): factors at
/// times, linear in between, held before the first and after the last.
struct BrightnessChange {
  double at_s{0};
  double factor{1};

  template <class V>
  void Visit(V& v) { v("at_s", at_s); v("factor", factor); }
  std::vector<std::string> Validate() const;
};

struct LightingParams {
  double sun_elevation_deg{55.0};  ///< above the horizon
  double sun_azimuth_deg{135.0};   ///< the direction the sun is in, from north through east
  double ambient_fraction{0.3};    ///< the sky's share of the light: what a shadow keeps
  CloudParams clouds;
  std::vector<BrightnessChange> brightness_changes;

  template <class V>
  void Visit(V& v) {
    v("sun_elevation_deg", sun_elevation_deg); v("sun_azimuth_deg", sun_azimuth_deg);
    v("ambient_fraction", ambient_fraction); v("clouds", clouds); v("brightness_changes", brightness_changes);
  }
  std::vector<std::string> Validate() const;

  /// The overall factor at t_s (1 without changes).
  double BrightnessFactorAt(double t_s) const;
  /// Unit vector toward the sun, NED.
  Eigen::Vector3d ToSunNed() const;
  /// Horizontal displacement of a shadow per metre of height, NED (away from the sun).
  Eigen::Vector2d ShadowOffsetPerMetre() const;
};

/// The cloud pattern's tile: smooth seeded noise over `tile_m`, as shadow depth 0..1 (1 full
/// shadow) with the cover's share of texels at least half shadowed. Empty without clouds.
cv::Mat1b MakeCloudShadowTexture(const CloudParams& clouds, std::uint64_t seed, double* tile_m);

}  // namespace heli::scenes
