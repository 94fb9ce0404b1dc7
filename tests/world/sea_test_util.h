#pragma once
// A sea state for the world's tests.
#include "world/wave_spectrum.h"

namespace heli::world::test_util {

/// Hs and Tp with the spectrum's other defaults (JONSWAP gamma 3.3 unless given, 96 components).
inline SeaSpectrumParams SeaState(double hs_m, double tp_s, double gamma = 3.3, int components = 96) {
  SeaSpectrumParams p;
  p.significant_height_m = hs_m;
  p.peak_period_s = tp_s;
  p.peak_enhancement = gamma;
  p.components = components;
  return p;
}

}  // namespace heli::world::test_util
