#pragma once
// A boat riding the waves: heave, roll and pitch, each a linear mode (natural period, damping)
// driven by the sea as its waterplane feels it (the "equivalent wave" model of seakeeping):
//   x'' + 2 zeta wn x' + wn^2 x = wn^2 x_wave(t)
// with x_wave the surface's elevation averaged over the waterplane (heave) or the slope of the
// plane that best fits the surface there, along the boat (pitch) and across it (roll). Long
// waves carry the boat with them (gain 1); near its natural period a mode resonates; waves short
// against the hull average out. Each component's response is its steady state at the encounter
// frequency omega - k . v: exact for a boat at constant velocity, quasi-steady while it turns.
#include <Eigen/Core>
#include <complex>
#include <string>
#include <vector>

#include "world/sea_surface.h"

namespace heli::world {

/// One mode of motion: its undamped natural period and damping ratio.
struct BoatModeParams {
  double natural_period_s{3.0};
  double damping_ratio{0.2};

  template <class V>
  void Visit(V& v) { v("natural_period_s", natural_period_s); v("damping_ratio", damping_ratio); }
  std::vector<std::string> Validate() const;
};

/// A hull's seakeeping (world/boats.yaml; the defaults are its lifeboat's).
struct BoatSeakeepingParams {
  double waterline_length_m{7.0};
  double waterline_beam_m{2.5};
  BoatModeParams heave{2.1, 0.25};
  BoatModeParams roll{3.0, 0.08};
  BoatModeParams pitch{1.9, 0.25};

  template <class V>
  void Visit(V& v) {
    v("waterline_length_m", waterline_length_m); v("waterline_beam_m", waterline_beam_m);
    v("heave", heave); v("roll", roll); v("pitch", pitch);
  }
  std::vector<std::string> Validate() const;
};

/// The boat's motion about its mean waterline: heave up, roll starboard down, pitch bow up.
struct BoatMotion {
  double heave_m{0}, heave_rate_mps{0};
  double roll_rad{0}, roll_rate_rad_s{0};
  double pitch_rad{0}, pitch_rate_rad_s{0};
};

/// Where the boat is: its waterplane's centre, heading and velocity over the ground.
struct BoatPlacement {
  Eigen::Vector2d p_ne{0, 0};
  double heading_rad{0};
  Eigen::Vector2d v_ne{0, 0};
};

/// A mode's steady-state gain for forcing at omega [rad/s] (negative: a phase turning the other way).
std::complex<double> ModeResponse(const BoatModeParams& mode, double omega_rad_s);

/// The waterplane's view of one component (kx along the boat, ky to starboard [rad/m]): the mean
/// elevation's share of the amplitude, and the best-fit plane's slope per metre of amplitude.
struct WaterplaneExcitation {
  double heave{1}, slope_x_per_m{0}, slope_y_per_m{0};
};
WaterplaneExcitation Excitation(double kx, double ky, double length_m, double beam_m);

/// The boat's motion at t_s, placed as `at` on `sea`.
BoatMotion BoatResponse(const SeaSurface& sea, const BoatSeakeepingParams& boat, const BoatPlacement& at, double t_s);

}  // namespace heli::world
