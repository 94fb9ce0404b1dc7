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
  // Anti-windup: the integral stops where the demand is saturated and the error would push it further.
  const bool saturated = (demand >= limit && error > 0) || (demand <= 0 && error < 0);
  return {(x.torque - load_torque) / p.rotor_polar_inertia_kg_m2,
          (delivered - x.torque) / p.engine_time_constant_s,
          saturated ? 0.0 : p.governor_integral_gain * error};
}

}  // namespace heli::sim
