#pragma once
// Forces and moments on the airframe: main rotor, tail rotor, fuselage and empennage. Pure functions of
// the parameters, the servo positions and the motion relative to the air. Gravity is not
// included (the rigid body adds it).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>

#include "sim/airframe.h"
#include "sim/main_rotor.h"
#include "sim/params.h"

namespace heli::sim {

/// The airframe's parts whose loads add up to the total (derivative breakdowns).
enum class Part : int { kMainRotor, kTailRotor, kFuselage, kTailplane, kFin };
inline constexpr int kParts = 5;
inline constexpr std::array<const char*, kParts> kPartNames = {"main_rotor", "tail_rotor", "fuselage", "tailplane",
                                                               "fin"};

/// Total aerodynamic loads on the airframe.
struct Loads {
  Eigen::Vector3d f_body{Eigen::Vector3d::Zero()};    ///< at the CG [N]
  Eigen::Vector3d tau_body{Eigen::Vector3d::Zero()};  ///< about the CG [N m]
  MainRotorLoads main_rotor;
  double tail_thrust{0};  ///< along body +y [N]
  double tail_torque{0};  ///< tail-rotor shaft torque [N m]
  double tail_rotor_speed{0};  ///< [rad/s]
  /// Each part's force at the CG and moment about it (Part order); they sum to the totals.
  std::array<AirframeLoads, kParts> parts{};
  /// Shaft power of both rotors [W]: what the engines deliver through the gearbox.
  double RotorPower(double main_rotor_speed) const { return main_rotor.torque * main_rotor_speed + tail_torque * tail_rotor_speed; }
};

/// Tail-rotor thrust and torque.
struct TailRotorLoads {
  double thrust{0};  ///< along body +y [N]
  double torque{0};  ///< [N m]
};

/// Blade pitch from the normalized servo positions (Command order).
BladePitch MixControls(const MixingParams& mixing, const Eigen::Vector4d& servo);

/// Tail rotor at `rotor_speed` [rad/s] with its own quasi-steady uniform inflow (its time
/// constant is a few ms): thrust along body +y, torque from the induced and profile power
/// (its reaction, ~1 % of the main rotor's hub moments, is left out).
TailRotorLoads ComputeTailRotor(const TailRotorParams& p, double theta0_tail, const AirRelativeMotion& air,
                                double rotor_speed);

/// Loads of main rotor, tail rotor, fuselage and empennage with the main rotor in `rotor`
/// at `main_rotor_speed` [rad/s] (the tail rotor geared to it).
Loads ComputeLoads(const PlantParams& p, const BladePitch& pitch, const AirRelativeMotion& air,
                   const MainRotorState& rotor, double main_rotor_speed);

/// The same with the quasi-steady main rotor at the nominal speed (trim, 8-state linearization).
Loads ComputeLoads(const PlantParams& p, const BladePitch& pitch, const AirRelativeMotion& air);

/// The same from the normalized servo positions (through the mixing).
Loads ComputeLoads(const PlantParams& p, const Eigen::Vector4d& servo, const AirRelativeMotion& air);

}  // namespace heli::sim
