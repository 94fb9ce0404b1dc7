#pragma once
// The sea's surface: the sum of its wave components over the mean surface (down = 0), as the
// radar altimeter, the boats and the renderer see it. Linear (Airy) waves in deep water.
#include <Eigen/Core>
#include <vector>

#include "world/wave_spectrum.h"

namespace heli::world {

/// The water at a point: its height above the mean surface, slope and vertical velocity.
struct SeaPoint {
  double elevation_m{0};                 ///< up from the mean surface
  Eigen::Vector2d slope_ne{0, 0};        ///< d(elevation) / d(north, east)
  double vertical_velocity_mps{0};       ///< up
};

/// A seeded sea: its components fixed at construction; evaluation is pure.
class SeaSurface {
 public:
  SeaSurface() = default;  ///< a calm sea: a flat surface at down = 0
  explicit SeaSurface(std::vector<WaveComponent> components) : components_(std::move(components)) {}
  SeaSurface(const SeaSpectrumParams& params, std::uint64_t seed) : SeaSurface(SynthesizeComponents(params, seed)) {}

  /// The water at p_ne at time t_s.
  SeaPoint At(const Eigen::Vector2d& p_ne, double t_s) const;
  /// Its elevation alone (the altimeter's many beam samples want no more).
  double Elevation(const Eigen::Vector2d& p_ne, double t_s) const;

  const std::vector<WaveComponent>& components() const { return components_; }
  bool calm() const { return components_.empty(); }

 private:
  std::vector<WaveComponent> components_;
};

}  // namespace heli::world
