#pragma once
// Wind: steady wind, Dryden turbulence (MIL-F-8785C, low-altitude form) and discrete
// 1-cosine gusts. Seeded ("sim.wind.turbulence"), deterministic, stepped once per tick.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/time.h"

namespace heli::sim {

/// Dryden turbulence, low-altitude form (below 1000 ft): intensity from the wind speed at
/// 20 ft, scale lengths from the height.
struct TurbulenceParams {
  double w20_kt{0};                ///< wind speed at 20 ft setting the intensity (0: no turbulence)
  double min_advection_mps{2.0};   ///< frozen turbulence is carried past the body at least this fast
  double min_height_m{3.0};        ///< scale lengths are evaluated no lower than this

  template <class V>
  void Visit(V& v) {
    v("w20_kt", w20_kt); v("min_advection_mps", min_advection_mps); v("min_height_m", min_height_m);
  }
  std::vector<std::string> Validate() const;
};

/// A discrete 1-cosine gust: v(t) = A/2 (1 - cos(2 pi (t - start) / duration)).
struct GustParams {
  double start_s{0};
  double duration_s{2.0};
  double amplitude_mps{5.0};   ///< peak horizontal speed added to the wind
  double from_deg{0};          ///< the direction it blows from (0: from north)
  double vertical_mps{0};      ///< peak vertical component, down positive

  template <class V>
  void Visit(V& v) {
    v("start_s", start_s); v("duration_s", duration_s); v("amplitude_mps", amplitude_mps);
    v("from_deg", from_deg); v("vertical_mps", vertical_mps);
  }
  std::vector<std::string> Validate() const;
};

/// Dryden intensities and scale lengths at a height (MIL-F-8785C low altitude).
struct DrydenScales {
  double sigma_u, sigma_v, sigma_w;  ///< [m/s]
  double length_u, length_v, length_w;  ///< [m]
};
DrydenScales DrydenLowAltitude(double w20_kt, double height_m);

/// The air's velocity at the helicopter.
class WindModel {
 public:
  WindModel(const Eigen::Vector3d& steady_ned, const TurbulenceParams& turbulence,
            const std::vector<GustParams>& gusts, std::uint64_t seed);

  /// Advances the turbulence by dt at the given height and returns the wind at t_us (NED).
  Eigen::Vector3d Step(TimeUs t_us, double dt_s, double height_m);
  const Eigen::Vector3d& wind_ned() const { return wind_ned_; }

 private:
  Eigen::Vector3d steady_ned_;
  TurbulenceParams turbulence_;
  std::vector<GustParams> gusts_;
  Rng rng_;
  double u_{0};                               ///< first-order longitudinal state [m/s]
  Eigen::Vector2d v_state_{0, 0}, w_state_{0, 0};  ///< second-order lateral and vertical states
  Eigen::Vector3d wind_ned_{Eigen::Vector3d::Zero()};
};

}  // namespace heli::sim
