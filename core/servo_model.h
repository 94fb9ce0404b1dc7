#pragma once
// The servo actuator's model, one for everyone who needs it: the plant integrates it (sim/, with
// the rotor's states), and the on-board servo monitor drives a nominal copy of it on the
// commands sent (control/servo_monitor.h). Second order toward the command (clamped to the
// travel, -1..1, normalized), the piston moving at the internal rate clipped to the rate limit.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace heli {

/// The servo's dynamics. Assumption (no public BO 105 servo data): 6.4 Hz natural frequency,
/// damping 0.7 (about 35 ms equivalent delay, a hydraulic booster's), full travel in 1 s at
/// the rate limit.
struct ServoModel {
  double natural_frequency_rad_s{40.0};
  double damping_ratio{0.7};
  double rate_limit_per_s{2.0};  ///< normalized units per second (travel -1..1 is 2 units)

  template <class V>
  void Visit(V& v) {
    v("natural_frequency_rad_s", natural_frequency_rad_s); v("damping_ratio", damping_ratio);
    v("rate_limit_per_s", rate_limit_per_s);
  }
  std::vector<std::string> Validate() const;
};

/// The piston's velocity at internal rate `rate`: clipped to the rate limit, times `rate_limit_share`
/// (a servo whose rate limit was cut, sim/actuators.h).
double ServoPistonRate(const ServoModel& servo, double rate, double rate_limit_share = 1.0);

/// d/dt of the internal rate toward `command` (clamped to -1..1) from `piston` at `rate`.
double ServoRateDerivative(const ServoModel& servo, double command, double piston, double rate);

/// d/dt of (piston, internal rate): the two above.
Eigen::Vector2d ServoDerivative(const ServoModel& servo, double command, double piston, double rate,
                                double rate_limit_share = 1.0);

}  // namespace heli
