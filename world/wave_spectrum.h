#pragma once
// The sea's wave spectrum: JONSWAP in frequency (Pierson-Moskowitz its gamma = 1 case) and
// cos-2s spreading in direction, and the seeded wave components a sea is summed from. Deep
// water throughout: a component's wavenumber is omega^2 / g.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace heli::world {

inline constexpr double kGravity = 9.80665;  ///< [m/s^2], as the plant's

/// The sea state and how it is summed (world/sea.yaml; a sea state by name from its table).
struct SeaSpectrumParams {
  double significant_height_m{0.88};  ///< Hs = 4 sqrt(m0)
  double peak_period_s{7.5};          ///< Tp: the spectrum's peak
  double peak_enhancement{3.3};       ///< JONSWAP gamma; 1 is Pierson-Moskowitz (fully developed)
  double direction_deg{30.0};         ///< mean direction the waves travel towards [deg from north]
  double spreading_exponent{10.0};    ///< s of cos^2s((theta - mean) / 2): wind sea ~5..15, swell 25+
  int components{96};                 ///< wave components summed
  double max_frequency_ratio{4.0};    ///< highest component's frequency over the peak's

  template <class V>
  void Visit(V& v) {
    v("significant_height_m", significant_height_m); v("peak_period_s", peak_period_s);
    v("peak_enhancement", peak_enhancement); v("direction_deg", direction_deg);
    v("spreading_exponent", spreading_exponent); v("components", components);
    v("max_frequency_ratio", max_frequency_ratio);
  }
  std::vector<std::string> Validate() const;
};

/// Pierson-Moskowitz in its Hs-Tp form, S(omega) [m^2 s/rad]: its integral over omega is Hs^2/16.
double PiersonMoskowitzDensity(double omega, double hs_m, double tp_s);

/// JONSWAP (DNV-RP-C205: sigma 0.07 below the peak, 0.09 above), normalized so that its integral
/// over omega is Hs^2/16 exactly (DNV's 1 - 0.287 ln(gamma) is that normalization's fit).
double JonswapDensity(double omega, double hs_m, double tp_s, double gamma);

/// The cos-2s spreading function D(theta - mean) [1/rad]: its integral over -pi..pi is 1.
double SpreadingDensity(double relative_direction_rad, double s);

/// One wave: elevation a cos(k . p_ne - omega t + phase), travelling towards `direction_rad`.
struct WaveComponent {
  double amplitude_m{0};
  double omega_rad_s{0};
  double direction_rad{0};       ///< from north through east
  double phase_rad{0};
  Eigen::Vector2d k_ne{0, 0};    ///< wavenumber vector [rad/m]: omega^2 / g along the direction
};

/// The spectrum's components, seeded: one placed at random in each of `components` bands of
/// equal width in log(omega), its amplitude sqrt(2 S(omega) d_omega); directions drawn from the
/// spreading, phases uniform. Their energy sum(a^2 / 2) is Hs^2/16 exactly.
std::vector<WaveComponent> SynthesizeComponents(const SeaSpectrumParams& params, std::uint64_t seed);

}  // namespace heli::world
