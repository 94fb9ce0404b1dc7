#pragma once
// A BO 105-like linearized control response for the controller's tests (rows p' q' r' h'',
// columns collective lon lat pedal and p q r h'): the roll-pitch and collective-yaw couplings
// the inverse must take out, rounded from the design point at hover, sea level (hil::DesignPointAt).
#include "control/model_following.h"

namespace heli::control {

inline ControlResponse Bo105Like() {
  ControlResponse r;
  r.per_stick << 0.96, 10.9, 13.0, -1.37,
                 -0.55, -5.30, 1.88, 0.0,
                 3.30, 1.87, 2.24, 3.32,
                 12.4, -0.07, 0.01, 0.0;
  r.per_rate << -17.6, 4.82, -0.70, -0.02,
                -1.26, -4.73, -0.08, 0.01,
                -3.01, 0.99, -0.47, -0.03,
                0.01, 0.05, 0.0, -0.34;
  return r;
}

}  // namespace heli::control
