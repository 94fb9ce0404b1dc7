#include "sim/actuators.h"

#include <algorithm>

namespace heli::sim {

Eigen::Vector2d ServoDerivative(const ActuatorParams& p, double command, double piston, double rate,
                                const ServoHealth& health) {
  const double w = p.natural_frequency_rad_s;
  if (health.stuck) return {0.0, -2.0 * p.damping_ratio * w * rate};
  const double target = std::clamp(command, -1.0, 1.0);
  const double limit = p.rate_limit_per_s * health.rate_limit_share;
  return {std::clamp(rate, -limit, limit), w * w * (target - piston) - 2.0 * p.damping_ratio * w * rate};
}

double ServoOutput(double piston) { return std::clamp(piston, -1.0, 1.0); }

}  // namespace heli::sim
