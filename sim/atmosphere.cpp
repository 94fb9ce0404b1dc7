#include "sim/atmosphere.h"

#include <cmath>

namespace heli::sim {

double IsaDensity(double altitude_m) {
  constexpr double kT0 = 288.15;        // sea-level temperature [K]
  constexpr double kP0 = 101325.0;      // sea-level pressure [Pa]
  constexpr double kLapse = 0.0065;     // [K/m]
  constexpr double kR = 287.05287;      // specific gas constant of air [J/(kg K)]
  constexpr double kG0 = 9.80665;
  const double t = kT0 - kLapse * altitude_m;
  const double p = kP0 * std::pow(t / kT0, kG0 / (kR * kLapse));
  return p / (kR * t);
}

}  // namespace heli::sim
