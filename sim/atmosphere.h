#pragma once
// International Standard Atmosphere, troposphere.

namespace heli::sim {

/// ISA air density at a geopotential altitude [kg/m^3] (valid below 11 km).
double IsaDensity(double altitude_m);

}  // namespace heli::sim
