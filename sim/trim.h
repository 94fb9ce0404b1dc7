#pragma once
// Hover trim with SUNDIALS KINSOL: the servo positions and attitude for which forces and
// moments balance with zero velocity and rates.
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
  Loads loads;      ///< at the trim point
  double residual_norm{0};  ///< max-norm of the scaled force/moment residual
};

/// Trims hover at the given air density (still air, zero rates). Throws TrimError
/// when KINSOL does not converge or the trim lies outside the servo travel.
TrimResult TrimHover(const PlantParams& params, double air_density);

/// The scaled residual of the six equilibrium equations at x = (servo[4], theta, phi).
Eigen::Matrix<double, 6, 1> HoverResidual(const PlantParams& params, double air_density,
                                          const Eigen::Matrix<double, 6, 1>& x);

}  // namespace heli::sim
