#pragma once
// Rotor speed and the engines: the rotor's polar inertia between the engines' torque and the
// rotors' load; a first-order engine lag on an isochronous PI governor's demand, limited by the
// available power. Pure functions of the state; the plant integrates them with CVODE.
#include <Eigen/Core>

#include "sim/params.h"

namespace heli::sim {

/// Engine and rotor-speed states.
struct EngineState {
  double rotor_speed{0};        ///< main-rotor speed Omega [rad/s]
  double torque{0};             ///< engines' torque at the main-rotor shaft [N m]
  double governor_integral{0};  ///< the governor's integral term [N m]

  Eigen::Vector3d AsVector() const { return {rotor_speed, torque, governor_integral}; }
  static EngineState FromVector(const Eigen::Vector3d& x) { return {x[0], x[1], x[2]}; }
};

/// The steady state at the nominal speed carrying `load_torque` [N m at the main shaft].
EngineState TrimEngine(const EngineParams& p, double nominal_speed, double load_torque);

/// The governor's torque demand, before the engines' lag [N m].
double GovernorDemand(const EngineParams& p, double nominal_speed, const EngineState& x);

/// d/dt of (rotor_speed, torque, governor_integral) under the rotors' `load_torque` [N m at the
/// main shaft]; all zero with hold_rotor_speed.
Eigen::Vector3d EngineDerivative(const EngineParams& p, double nominal_speed, const EngineState& x,
                                 double load_torque);

}  // namespace heli::sim
