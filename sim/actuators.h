#pragma once
// Servo actuators: one servo per channel (core/servo_model.h) with its faults and the travel's
// stops (the plant integrates them with the rotor states, sim/rotor_system.h).
#include <Eigen/Core>
#include <array>

#include "sim/params.h"

namespace heli::sim {

/// A servo's own faults (a scenario's `faults:`): its rate limit cut to a share of its own (a
/// failed pump or a blocked valve), or the piston held where it is (a jammed valve).
struct ServoHealth {
  double rate_limit_share{1.0};
  bool stuck{false};
  bool operator==(const ServoHealth&) const = default;
};
/// The four servos', Command order.
using ServoHealths = std::array<ServoHealth, 4>;

/// d/dt of one servo's (piston, internal rate) toward `command`: the servo model's
/// (core/servo_model.h) with its health. Stuck, the piston stays and its internal rate dies
/// away (it moves again from rest when freed).
Eigen::Vector2d ServoDerivative(const ActuatorParams& p, double command, double piston, double rate,
                                const ServoHealth& health);

/// The servo's output: the piston held at the travel stops (-1..1). The piston state itself
/// may pass a stop by the response's overshoot (under 5 % at damping 0.7) and comes back on
/// its own: a hard stop inside the integrated equations would chatter CVODE's corrector.
double ServoOutput(double piston);

}  // namespace heli::sim
