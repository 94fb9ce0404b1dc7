#include "scenes/camera_sensor.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/config.h"

namespace heli::scenes {
namespace {

constexpr double kFullScaleDn = 255.0;

}  // namespace

std::vector<std::string> CameraEffects::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(gain) && gain > 0 && gain <= 100, "gain", "must be in (0, 100]");
  p.Require(std::isfinite(full_well_electrons) && full_well_electrons >= 255 &&
                full_well_electrons <= 1e7,
            "full_well_electrons", "must be in 255..1e7 (at least one electron per DN)");
  p.Require(std::isfinite(read_noise_dn) && read_noise_dn >= 0 && read_noise_dn <= 100,
            "read_noise_dn", "must be in 0..100 DN");
  p.Require(std::isfinite(vignetting) && vignetting >= 0 && vignetting <= 1, "vignetting",
            "must be in 0..1");
  p.Require(gray_levels >= 2 && gray_levels <= 256, "gray_levels", "must be in 2..256");
  return p.Take();
}

std::array<std::uint8_t, 256> GrayLevelLut(int levels) {
  HELI_CHECK(levels >= 2 && levels <= 256, "levels " << levels);
  std::array<std::uint8_t, 256> lut{};
  for (int dn = 0; dn < 256; ++dn) {
    const int level = dn * levels / 256;
    lut[static_cast<size_t>(dn)] = static_cast<std::uint8_t>(std::lround(level * kFullScaleDn / (levels - 1)));
  }
  return lut;
}

}  // namespace heli::scenes
