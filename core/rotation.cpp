#include "core/rotation.h"

#include <algorithm>
#include <cmath>

namespace heli {

Eigen::Quaterniond QuatFromEuler321(const Euler321& e) {
  return Eigen::AngleAxisd(e.psi, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(e.theta, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(e.phi, Eigen::Vector3d::UnitX());
}

Euler321 Euler321FromQuat(const Eigen::Quaterniond& q_body_to_ned) {
  const Eigen::Matrix3d r = q_body_to_ned.normalized().toRotationMatrix();
  Euler321 e;
  e.theta = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  e.phi = std::atan2(r(2, 1), r(2, 2));
  e.psi = std::atan2(r(1, 0), r(0, 0));
  return e;
}

double WrapPi(double angle) {
  double a = std::remainder(angle, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

}  // namespace heli
