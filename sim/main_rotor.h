#pragma once
// Hingeless main rotor: centre-spring multi-blade flapping with its dynamics, Pitt-Peters
// dynamic inflow (uniform plus first harmonic), blade-element loads integrated over the disc.
// Pure functions: the plant integrates the state with CVODE; trim and the 8-state
// linearization use its equilibrium (the quasi-steady rotor).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>

#include "sim/params.h"

namespace heli::sim {

/// Blade pitch angles [rad], Padfield's conventions: theta = theta0 + theta1s sin(psi) +
/// theta1c cos(psi), azimuth psi from the tail, anticlockwise seen from above.
struct BladePitch {
  double theta0{0};
  double theta1s{0};
  double theta1c{0};
  double theta0_tail{0};
};

/// A height that means "far from the ground": no ground effect.
inline constexpr double kOutOfGroundEffect = std::numeric_limits<double>::infinity();

/// The body's motion relative to the air.
struct AirRelativeMotion {
  Eigen::Vector3d v_air_body{Eigen::Vector3d::Zero()};  ///< CG velocity minus wind, body axes
  Eigen::Vector3d omega_body{Eigen::Vector3d::Zero()};
  double air_density{1.225};
  double hub_height_m{kOutOfGroundEffect};  ///< main-rotor hub above the ground (ground effect)
};

/// The main rotor's dynamic states in multi-blade coordinates (shaft axes).
struct MainRotorState {
  Eigen::Vector3d beta{Eigen::Vector3d::Zero()};       ///< coning, beta1c (disc forward), beta1s (left) [rad]
  Eigen::Vector3d beta_rate{Eigen::Vector3d::Zero()};  ///< their time derivatives [rad/s]
  /// Pitt-Peters inflow (nu0, lambda1c, lambda1s) in units of Omega R: the induced inflow is
  /// lambda(r, psi) = k_ground nu0 + r (lambda1c cos psi + lambda1s sin psi), nu0 its value out of
  /// ground effect (Cheeseman-Bennett's k scales the uniform part).
  Eigen::Vector3d inflow{Eigen::Vector3d::Zero()};
};

/// Time derivative of a MainRotorState, field by field [per second].
struct MainRotorRates {
  Eigen::Vector3d beta{Eigen::Vector3d::Zero()};
  Eigen::Vector3d beta_rate{Eigen::Vector3d::Zero()};
  Eigen::Vector3d inflow{Eigen::Vector3d::Zero()};
};

/// Main-rotor loads (about the CG, body axes) and the disc they come from.
struct MainRotorLoads {
  Eigen::Vector3d f_body{Eigen::Vector3d::Zero()};
  Eigen::Vector3d tau_body{Eigen::Vector3d::Zero()};
  double thrust{0};      ///< along the shaft [N]
  double torque{0};      ///< shaft torque [N m]
  double inflow{0};      ///< uniform induced inflow ratio lambda_0 (ground effect included)
  double beta0{0};       ///< coning [rad]
  double beta1c{0};      ///< longitudinal flapping, positive: disc tilted forward [rad]
  double beta1s{0};      ///< lateral flapping, positive: disc tilted left [rad]
};

/// Height of the main-rotor hub above the ground for a CG height and attitude.
double HubHeight(const MainRotorParams& rotor, double cg_height_m, const Eigen::Quaterniond& q_body_to_ned);

/// Loads at a rotor state and speed [rad/s]; with `rates`, also the state's time derivative.
MainRotorLoads EvaluateMainRotor(const MainRotorParams& p, const BladePitch& pitch, const AirRelativeMotion& air,
                                 const MainRotorState& state, double rotor_speed, MainRotorRates* rates = nullptr);

/// The equilibrium of the flapping and inflow equations (zero rates) for the pitch and motion.
MainRotorState QuasiSteadyMainRotor(const MainRotorParams& p, const BladePitch& pitch, const AirRelativeMotion& air,
                                    double rotor_speed);

/// Loads of the quasi-steady rotor at the nominal speed (trim, 8-state linearization).
MainRotorLoads ComputeMainRotor(const MainRotorParams& p, const BladePitch& pitch, const AirRelativeMotion& air);

/// Uniform induced inflow of a rotor whose C_T = k (T - (lambda0 - mu_z) / 2), from Glauert's
/// momentum equation (the tail rotor's model); C_T in `ct_out`.
double SolveInflow(double thrust_slope_term, double half_lift_solidity, double mu, double mu_z, double* ct_out);

}  // namespace heli::sim
