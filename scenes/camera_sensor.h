#pragma once
// What the CCD and frame grabber do to the scene radiance: lens vignetting, gain, photon shot
// noise and read noise, 8-bit quantization, and the frame grabber's lookup table to the
// paper's 45 gray levels. The field program applies them in its last stage (field_shader.h),
// seeded (stream "scenes.camera.noise") and deterministic; this is their parameters and table.
#include <array>
#include <cstdint>
#include <string>
#include <vector>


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

/// The frame grabber's table: 256 equal input bins to `levels` outputs spread over 0..255
/// (0 and 255 included).
std::array<std::uint8_t, 256> GrayLevelLut(int levels);

}  // namespace heli::scenes
