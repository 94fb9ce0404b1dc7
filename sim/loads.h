#pragma once
// Forces and moments on the airframe: main rotor, tail rotor, fuselage and empennage. Pure functions of
// the parameters, the servo positions and the motion relative to the air. Gravity is not
// included (the rigid body adds it).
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

/// Height of the main-rotor hub above the ground for a CG height and attitude.
double HubHeight(const MainRotorParams& rotor, double cg_height_m, const Eigen::Quaterniond& q_body_to_ned);

/// Main-rotor state and loads (about the CG, body axes).
struct MainRotorLoads {
  Eigen::Vector3d f_body{Eigen::Vector3d::Zero()};
  Eigen::Vector3d tau_body{Eigen::Vector3d::Zero()};
  double thrust{0};      ///< [N]
  double torque{0};      ///< shaft torque [N m]
  double inflow{0};      ///< induced inflow ratio lambda_0
  double beta0{0};       ///< coning [rad]
  double beta1c{0};      ///< longitudinal flapping, positive: disc tilted forward [rad]
  double beta1s{0};      ///< lateral flapping, positive: disc tilted left [rad]
};

/// Total aerodynamic loads on the airframe.
struct Loads {
  Eigen::Vector3d f_body{Eigen::Vector3d::Zero()};    ///< at the CG [N]
  Eigen::Vector3d tau_body{Eigen::Vector3d::Zero()};  ///< about the CG [N m]
  MainRotorLoads main_rotor;
  double tail_thrust{0};  ///< along body +y [N]
};

/// Blade pitch from the normalized servo positions (Command order).
BladePitch MixControls(const MixingParams& mixing, const Eigen::Vector4d& servo);

/// Uniform induced inflow from blade-element thrust and Glauert momentum theory.
double SolveInflow(double thrust_slope_term, double half_lift_solidity, double mu, double mu_z,
                   double* ct_out);

/// Quasi-steady hingeless main rotor, hover to 120 kt: blade element integrated over the disc,
/// centre-spring first-harmonic flapping by harmonic balance (advance ratio, cyclic, pitch and
/// roll rate), uniform Glauert inflow, hub forces from the tilted lift and profile drag, spring
/// hub moments (sim/main_rotor.cpp).
MainRotorLoads ComputeMainRotor(const MainRotorParams& p, const BladePitch& pitch,
                                const AirRelativeMotion& air);

/// Tail-rotor thrust along body +y with its own uniform inflow.
double ComputeTailThrust(const TailRotorParams& p, double theta0_tail, const AirRelativeMotion& air);

/// Loads of main rotor, tail rotor, fuselage and empennage together, from blade pitch.
Loads ComputeLoads(const PlantParams& p, const BladePitch& pitch, const AirRelativeMotion& air);

/// The same from the normalized servo positions (through the mixing).
Loads ComputeLoads(const PlantParams& p, const Eigen::Vector4d& servo, const AirRelativeMotion& air);

}  // namespace heli::sim
