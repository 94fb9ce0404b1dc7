#pragma once
// The controller's design point, computed at start from the plant model: the trim and the
// linearized control response the model-following feedforward inverts.
#include <Eigen/Core>

#include "control/position_hold.h"
#include "sim/params.h"
#include "sim/trim.h"

namespace heli::hil {

/// The mixing's Jacobian at a servo position: commanded blade pitch [theta0 theta1s theta1c
/// theta0T, rad] per unit of the normalized servo positions [collective lon lat pedal].
Eigen::Matrix4d MixingJacobian(const sim::PlantParams& params, const Eigen::Vector4d& servo);

/// The trim and, from the quasi-steady linearization there, the angular and climb
/// accelerations per unit of stick and of the body rates and climb rate.
control::DesignPoint DesignPointAt(const sim::PlantParams& params, const sim::TrimResult& trim, double air_density);

}  // namespace heli::hil
