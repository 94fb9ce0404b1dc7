#include "core/servo_model.h"

#include <algorithm>

#include "core/config.h"

namespace heli {

std::vector<std::string> ServoModel::Validate() const {
  config::Problems p;
  p.Require(natural_frequency_rad_s > 1 && natural_frequency_rad_s < 1000, "natural_frequency_rad_s",
            "must be in 1..1000 rad/s");
  p.Require(damping_ratio > 0 && damping_ratio < 5, "damping_ratio", "must be in (0, 5)");
  p.Require(rate_limit_per_s > 0, "rate_limit_per_s", "must be > 0");
  return p.Take();
}

double ServoPistonRate(const ServoModel& servo, double rate, double rate_limit_share) {
  const double limit = servo.rate_limit_per_s * rate_limit_share;
  return std::clamp(rate, -limit, limit);
}

double ServoRateDerivative(const ServoModel& servo, double command, double piston, double rate) {
  const double w = servo.natural_frequency_rad_s;
  const double target = std::clamp(command, -1.0, 1.0);
  return w * w * (target - piston) - 2.0 * servo.damping_ratio * w * rate;
}

Eigen::Vector2d ServoDerivative(const ServoModel& servo, double command, double piston, double rate,
                                double rate_limit_share) {
  return {ServoPistonRate(servo, rate, rate_limit_share), ServoRateDerivative(servo, command, piston, rate)};
}

}  // namespace heli
