#include "sim/engine.h"

#include <algorithm>

namespace heli::sim {
namespace {

double MaxTorque(const EngineParams& p, double rotor_speed) {
  return 1e3 * p.max_power_kw / std::max(rotor_speed, 1.0);  // power limit; Omega > 1 rad/s in flight
}

}  // namespace

EngineState TrimEngine(const EngineParams& /*p*/, double nominal_speed, double load_torque) {
  return {nominal_speed, load_torque, load_torque};
}

double GovernorDemand(const EngineParams& p, double nominal_speed, const EngineState& x) {
  return x.governor_integral + p.governor_gain * (nominal_speed - x.rotor_speed);
}

Eigen::Vector3d EngineDerivative(const EngineParams& p, double nominal_speed, const EngineState& x,
                                 double load_torque) {
  if (p.hold_rotor_speed) return Eigen::Vector3d::Zero();
  const double error = nominal_speed - x.rotor_speed;
  const double demand = GovernorDemand(p, nominal_speed, x);
  const double limit = MaxTorque(p, x.rotor_speed);
  const double delivered = std::clamp(demand, 0.0, limit);
  // Anti-windup by back-calculation: where the demand is clipped, the integral tracks the clip at
  // the PI's own rate Ki / Kp, so held at the power limit it settles on the limit (without a
  // proportional gain it tracks at 1 / tau_e and settles Ki e tau_e above it). Continuous in
  // the state (a switch that stops the integral chatters across the limit and stalls CVODE:
  // full collective in still air at the power limit, CV_TOO_MUCH_WORK at 1.9 s).
  const double tracking_per_s =
      p.governor_gain > 0 ? p.governor_integral_gain / p.governor_gain : 1.0 / p.engine_time_constant_s;
  return {(x.torque - load_torque) / p.rotor_polar_inertia_kg_m2,
          (delivered - x.torque) / p.engine_time_constant_s,
          p.governor_integral_gain * error + tracking_per_s * (delivered - demand)};
}

}  // namespace heli::sim
