#include "world/sea_surface.h"

#include <cmath>

namespace heli::world {

SeaPoint SeaSurface::At(const Eigen::Vector2d& p_ne, double t_s) const {
  SeaPoint s;
  for (const WaveComponent& c : components_) {
    const double phase = c.k_ne.dot(p_ne) - c.omega_rad_s * t_s + c.phase_rad;
    const double cos_phase = std::cos(phase), sin_phase = std::sin(phase);
    s.elevation_m += c.amplitude_m * cos_phase;
    s.slope_ne -= c.amplitude_m * sin_phase * c.k_ne;
    s.vertical_velocity_mps += c.amplitude_m * c.omega_rad_s * sin_phase;
  }
  return s;
}

double SeaSurface::Elevation(const Eigen::Vector2d& p_ne, double t_s) const {
  double elevation_m = 0.0;
  for (const WaveComponent& c : components_) {
    elevation_m += c.amplitude_m * std::cos(c.k_ne.dot(p_ne) - c.omega_rad_s * t_s + c.phase_rad);
  }
  return elevation_m;
}

}  // namespace heli::world
