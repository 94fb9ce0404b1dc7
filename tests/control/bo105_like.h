#pragma once
// A BO 105-like linearized control response for the controller's tests (rows p' q' r' h'',
// columns collective lon lat pedal and p q r h'): the roll-pitch and collective-yaw couplings
// the inverse must take out, magnitudes as heli-hil linearize gives at hover.
#include "control/model_following.h"

namespace heli::control {

inline ControlResponse Bo105Like() {
  ControlResponse r;
  r.per_stick << 1.2, -0.9, 14.0, 0.6,
                 -0.4, -5.5, 1.9, 0.5,
                 2.6, 1.4, 2.5, -3.2,
                 9.0, 0.05, 0.02, 0.0;
  r.per_rate << -17.6, 4.8, -0.7, 0.02,
                -1.3, -4.7, -0.08, 0.01,
                -3.0, 1.0, -0.47, -0.03,
                0.0, 0.05, 0.0, -0.34;
  return r;
}

}  // namespace heli::control
