#include "scenes/camera_sensor.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/config.h"

namespace heli::scenes {
namespace {

constexpr double kFullScaleDn = 255.0;

// Relative illumination (1 - s) + s cos^4(theta) of every pixel of a field, theta the angle
// between the pixel's ray and the optical axis.
std::vector<float> VignettingMap(const FieldIntrinsics& k, double strength) {
  std::vector<float> map(static_cast<size_t>(k.width_px) * k.height_px);
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      const Eigen::Vector3d ray = k.Ray(Eigen::Vector2d(u, v));
      const double cos2 = 1.0 / ray.squaredNorm();  // ray.z() == 1
      map[static_cast<size_t>(v) * k.width_px + u] =
          static_cast<float>((1.0 - strength) + strength * cos2 * cos2);
    }
  }
  return map;
}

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

CameraSensor::CameraSensor(const CameraEffects& effects, const CameraGeometry& geometry,
                           std::uint64_t seed)
    : effects_(effects), noise_(Rng::ForStream(seed, "scenes.camera.noise")) {
  config::ThrowIfAny("camera.effects", effects.Validate());
  for (const FieldParity parity : {FieldParity::kEven, FieldParity::kOdd}) {
    const FieldIntrinsics k = MakeFieldIntrinsics(geometry, parity);
    vignetting_[static_cast<size_t>(parity)] = VignettingMap(k, effects.vignetting);
    width_px_ = k.width_px;
    height_px_ = k.height_px;
  }
  lut_ = GrayLevelLut(effects.gray_levels);
}

Image CameraSensor::Expose(Image radiance) {
  HELI_CHECK(radiance.width == width_px_ && radiance.height == height_px_,
             "field is " << radiance.width << "x" << radiance.height << ", the camera's "
                         << width_px_ << "x" << height_px_);
  const std::vector<float>& relative = vignetting_[static_cast<size_t>(radiance.parity)];
  const double electrons_per_dn = effects_.full_well_electrons / kFullScaleDn;
  const double gain = effects_.gain;
  const double read_var = effects_.read_noise_dn * effects_.read_noise_dn;
  for (int v = 0; v < radiance.height; ++v) {
    std::uint8_t* row = radiance.pixels.data() + static_cast<size_t>(v) * radiance.stride;
    const float* illumination = relative.data() + static_cast<size_t>(v) * width_px_;
    for (int u = 0; u < radiance.width; ++u) {
      // Signal in DN at unit gain; shot noise is Poisson in electrons (Gaussian here, fine
      // above a few electrons), read noise adds at the ADC.
      const double signal_dn = row[u] * static_cast<double>(illumination[u]);
      const double sigma_dn = std::sqrt(gain * gain * signal_dn / electrons_per_dn + read_var);
      const double dn = gain * signal_dn + sigma_dn * noise_.Gaussian();
      row[u] = lut_[static_cast<size_t>(std::clamp<long>(std::lround(dn), 0, 255))];
    }
  }
  return radiance;
}

}  // namespace heli::scenes
