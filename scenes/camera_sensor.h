#pragma once
// What the CCD and frame grabber do to the scene radiance: lens vignetting, gain, photon shot
// noise and read noise, 8-bit quantization, and the frame grabber's lookup table to the
// paper's 45 gray levels. Seeded (stream "scenes.camera.noise") and deterministic.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/rng.h"
#include "core/signals.h"

namespace heli::scenes {

/// The camera's photometric effects (scenes/camera.yaml, `effects`).
struct CameraEffects {
  double gain{1.0};                   ///< video amplifier gain on the signal [-]
  double full_well_electrons{20000};  ///< electrons at full scale (255 DN) at unit gain: shot noise
  double read_noise_dn{0.8};          ///< readout and amplifier noise at the ADC [DN rms]
  double vignetting{0.3};             ///< share of the lens' natural cos^4 falloff (0 none, 1 all)
  int gray_levels{45};                ///< distinct outputs of the frame grabber's lookup table

  template <class V>
  void Visit(V& v) {
    v("gain", gain);
    v("full_well_electrons", full_well_electrons);
    v("read_noise_dn", read_noise_dn);
    v("vignetting", vignetting);
    v("gray_levels", gray_levels);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// Turns rendered radiance fields into the frame grabber's fields.
class CameraSensor {
 public:
  /// `geometry` gives each pixel's angle off the optical axis (for vignetting) and the field
  /// size; config::ConfigError when `effects` is invalid.
  CameraSensor(const CameraEffects& effects, const CameraGeometry& geometry, std::uint64_t seed);

  /// The field as digitized: radiance (0..255 DN at unit gain) times vignetting and gain, plus
  /// shot and read noise, rounded and clamped to 8 bits, through the gray-level table. Draws
  /// one Gaussian per pixel, row by row, from the noise stream.
  Image Expose(Image radiance);

 private:
  CameraEffects effects_;
  int width_px_;
  int height_px_;
  std::array<std::vector<float>, 2> vignetting_;  // relative illumination per pixel, by parity
  std::array<std::uint8_t, 256> lut_{};
  Rng noise_;
};

/// The frame grabber's table: 256 equal input bins to `levels` outputs spread over 0..255
/// (0 and 255 included).
std::array<std::uint8_t, 256> GrayLevelLut(int levels);

}  // namespace heli::scenes
