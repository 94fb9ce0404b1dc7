#pragma once
// Servo actuators: one second-order servo per channel with rate and position limits (the
// plant integrates them with the rotor states, sim/rotor_system.h).
#include <Eigen/Core>

#include "sim/params.h"

namespace heli::sim {

/// d/dt of one servo's (piston, internal rate) toward `command`, normalized (the command
/// clamped to -1..1): the piston moves at the internal rate clipped to the rate limit.
Eigen::Vector2d ServoDerivative(const ActuatorParams& p, double command, double piston, double rate);

/// The servo's output: the piston held at the travel stops (-1..1). The piston state itself
/// may pass a stop by the response's overshoot (under 5 % at damping 0.7) and comes back on
/// its own: a hard stop inside the integrated equations would chatter CVODE's corrector.
double ServoOutput(double piston);

}  // namespace heli::sim
