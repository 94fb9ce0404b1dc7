#pragma once
// Frames and rotations. Attitude is a Hamilton quaternion q_body_to_ned; Euler angles
// (3-2-1: yaw psi, pitch theta, roll phi) are for input and display only.
#include <Eigen/Geometry>

namespace heli {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

/// Euler 3-2-1 angles [rad].
struct Euler321 {
  double psi{0};    ///< yaw (heading) [rad]
  double theta{0};  ///< pitch [rad]
  double phi{0};    ///< roll [rad]
};

/// q_body_to_ned from yaw, pitch, roll.
Eigen::Quaterniond QuatFromEuler321(const Euler321& e);

/// Yaw, pitch, roll of q_body_to_ned (pitch in [-pi/2, pi/2]).
Euler321 Euler321FromQuat(const Eigen::Quaterniond& q_body_to_ned);

/// Angle wrapped to (-pi, pi].
double WrapPi(double angle);

inline double Rad(double deg) { return deg / kDegPerRad; }
inline double Deg(double rad) { return rad * kDegPerRad; }

}  // namespace heli
