#pragma once
// Trim with SUNDIALS KINSOL: the servo positions and attitude for which forces and moments
// balance in steady level flight (zero rates, no sideslip) at a true airspeed, hover included.
#include <Eigen/Core>
#include <stdexcept>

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

/// Trims steady level flight at the given true airspeed [m/s] (still air, zero rates, zero
/// sideslip, horizontal flight path) and air density. Continues from hover in steps, each from
/// the last solution. Throws TrimError when KINSOL does not converge or the trim lies outside
/// the servo travel.
/// `cg_height_m` above the ground sets the ground effect (default: out of ground effect).
TrimResult TrimFlight(const PlantParams& params, double air_density, double speed_mps,
                      double cg_height_m = kOutOfGroundEffect);

/// TrimFlight at zero airspeed.
TrimResult TrimHover(const PlantParams& params, double air_density, double cg_height_m = kOutOfGroundEffect);

/// Body-axis air velocity of level flight at `speed_mps` with zero sideslip at pitch theta and
/// roll phi: (u, 0, w) with the velocity horizontal, w = u tan(theta) / cos(phi).
Eigen::Vector3d LevelFlightVelocityBody(double speed_mps, double theta, double phi);

/// The scaled residual of the six equilibrium equations at x = (servo[4], theta, phi).
Eigen::Matrix<double, 6, 1> FlightResidual(const PlantParams& params, double air_density, double speed_mps,
                                           const Eigen::Matrix<double, 6, 1>& x,
                                           double cg_height_m = kOutOfGroundEffect);

/// FlightResidual at zero airspeed.
Eigen::Matrix<double, 6, 1> HoverResidual(const PlantParams& params, double air_density,
                                          const Eigen::Matrix<double, 6, 1>& x);

}  // namespace heli::sim
