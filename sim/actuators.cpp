#include "sim/actuators.h"

#include <algorithm>

namespace heli::sim {

Eigen::Vector2d ServoDerivative(const ActuatorParams& p, double command, double piston, double rate,
                                const ServoHealth& health) {
  if (health.stuck) return {0.0, -2.0 * p.damping_ratio * p.natural_frequency_rad_s * rate};
  return heli::ServoDerivative(p, command, piston, rate, health.rate_limit_share);
}

double ServoOutput(double piston) { return std::clamp(piston, -1.0, 1.0); }

}  // namespace heli::sim
