#pragma once
// Trim with SUNDIALS KINSOL: the servo positions and attitude for which forces and moments
// balance in steady straight flight (zero rates): airspeed, climb rate, sideslip, hover included.
#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/loads.h"
#include "sim/params.h"

namespace heli::sim {

/// No trim exists for the asked condition (or KINSOL found none).
class TrimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A solved trim point.
struct TrimResult {
  Eigen::Vector4d servo{Eigen::Vector4d::Zero()};  ///< Command order, normalized
  double theta{0};  ///< pitch attitude [rad]
  double phi{0};    ///< roll attitude [rad]
  Eigen::Vector3d v_body{Eigen::Vector3d::Zero()};  ///< air velocity in body axes (zero in hover) [m/s]
  Loads loads;      ///< at the trim point
  MainRotorState rotor;     ///< the quasi-steady flapping and inflow at the trim point
  double residual_norm{0};  ///< max-norm of the scaled force/moment residual
  double cg_height_m{kOutOfGroundEffect};  ///< the height it was trimmed at (ground effect)
};

/// A steady, straight flight condition relative to the air (rates zero).
struct FlightCondition {
  double speed_mps{0};       ///< horizontal airspeed [m/s]
  double climb_rate_mps{0};  ///< vertical airspeed, up positive [m/s]
  double sideslip_rad{0};    ///< body sideslip asin(v / |v|), positive: air from the right
  /// When set, the horizontal air velocity's direction from the nose (positive to the right)
  /// instead of the sideslip: sideslip then follows from the attitude (hover in a wind).
  std::optional<double> track_from_heading_rad;
  double cg_height_m{kOutOfGroundEffect};  ///< above the ground (ground effect)
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// Trims the condition with KINSOL: servo positions, pitch and roll for which forces and
/// moments balance. Continues from hover in airspeed steps, each from the last solution.
/// Throws TrimError when KINSOL does not converge or the trim lies outside the servo travel.
TrimResult TrimFlight(const PlantParams& params, double air_density, const FlightCondition& condition);

/// Level flight with zero sideslip at a horizontal airspeed [m/s].
TrimResult TrimFlight(const PlantParams& params, double air_density, double speed_mps,
                      double cg_height_m = kOutOfGroundEffect);

/// TrimFlight at zero airspeed.
TrimResult TrimHover(const PlantParams& params, double air_density, double cg_height_m = kOutOfGroundEffect);

/// Hover over the ground at `heading_rad` in a steady wind (the air's velocity, NED).
TrimResult TrimHoverInWind(const PlantParams& params, double air_density, const Eigen::Vector3d& wind_ned,
                           double heading_rad, double cg_height_m = kOutOfGroundEffect);

/// Body-axis air velocity of the condition at pitch theta and roll phi.
Eigen::Vector3d FlightVelocityBody(const FlightCondition& condition, double theta, double phi);

/// Body-axis air velocity of level flight at `speed_mps` with zero sideslip at pitch theta and
/// roll phi: (u, 0, w) with the velocity horizontal, w = u tan(theta) / cos(phi).
Eigen::Vector3d LevelFlightVelocityBody(double speed_mps, double theta, double phi);

/// The scaled residual of the six equilibrium equations at x = (servo[4], theta, phi).
Eigen::Matrix<double, 6, 1> FlightResidual(const PlantParams& params, double air_density,
                                           const FlightCondition& condition, const Eigen::Matrix<double, 6, 1>& x);

}  // namespace heli::sim
