#include "sim/rigid_body.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"

namespace heli::sim {
namespace {

constexpr double kDt = 1e-3;
constexpr double kGravity = 9.80665;

TEST(RigidBodyTest, FreeFallIsBallistic) {
  // GIVEN a body thrown forward and up, no loads but gravity
  BodyKinematics start;
  start.p_ned = Eigen::Vector3d(0, 0, -100);
  start.v_ned = Eigen::Vector3d(5, -2, -10);
  RigidBody body(MassParams{}, kGravity, start);
  // WHEN 3 s pass
  constexpr int kSteps = 3000;
  for (int k = 0; k < kSteps; ++k) body.Step(kDt);
  // THEN position and velocity are the closed form p0 + v0 t + g t^2 / 2, v0 + g t; ODE's
  // semi-implicit Euler is exact in velocity and off by g t dt / 2 in position
  const double t = kSteps * kDt;
  const Eigen::Vector3d g(0, 0, kGravity);
  const BodyKinematics end = body.State();
  constexpr double kVelocityTol = 1e-9;
  EXPECT_NEAR((end.v_ned - (start.v_ned + g * t)).norm(), 0.0, kVelocityTol);
  const double position_error_bound = 0.5 * kGravity * t * kDt + 1e-9;  // first-order method
  EXPECT_LE((end.p_ned - (start.p_ned + start.v_ned * t + 0.5 * g * t * t)).norm(), position_error_bound);
}

// Euler's equations for a torque-free body, RK4: an independent integrator.
Eigen::Vector3d EulerRate(const Eigen::Matrix3d& inertia, const Eigen::Vector3d& w) {
  return inertia.inverse() * (-w.cross(inertia * w));
}

TEST(RigidBodyTest, TorqueFreeSpinConservesMomentumAndMatchesEulersEquations) {
  // GIVEN the BO 105 inertia (with Ixz) spinning about a general axis, in zero gravity
  const MassParams m;
  Eigen::Matrix3d inertia;
  inertia << m.ixx, 0, -m.ixz, 0, m.iyy, 0, -m.ixz, 0, m.izz;
  BodyKinematics start;
  start.q_body_to_ned = QuatFromEuler321({0.2, 0.1, -0.3});
  start.omega_body = Eigen::Vector3d(0.8, -0.3, 0.5);
  RigidBody body(m, 0.0, start);
  const Eigen::Vector3d h0_ned = start.q_body_to_ned * (inertia * start.omega_body);
  const double energy0 = 0.5 * start.omega_body.dot(inertia * start.omega_body);
  // WHEN 5 s pass in ODE and in the reference (RK4 at 0.25 ms on the body rates)
  Eigen::Vector3d w = start.omega_body;
  constexpr double kH = 2.5e-4;
  for (int k = 0; k < 5000; ++k) {
    body.Step(kDt);
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector3d k1 = EulerRate(inertia, w);
      const Eigen::Vector3d k2 = EulerRate(inertia, w + 0.5 * kH * k1);
      const Eigen::Vector3d k3 = EulerRate(inertia, w + 0.5 * kH * k2);
      const Eigen::Vector3d k4 = EulerRate(inertia, w + kH * k3);
      w += kH / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  const BodyKinematics end = body.State();
  // THEN the body rates follow Euler's equations, and angular momentum (in NED) and kinetic
  // energy are conserved to the first-order stepping's accuracy
  constexpr double kRateTol = 5e-3;  // [rad/s] ODE's first-order step with the gyroscopic term
  EXPECT_LT((end.omega_body - w).norm(), kRateTol);
  const Eigen::Vector3d h_ned = end.q_body_to_ned * (inertia * end.omega_body);
  constexpr double kMomentumTol = 3e-3;  // relative: ODE's first-order gyroscopic step drifts ~0.1 % in 5 s
  EXPECT_LT((h_ned - h0_ned).norm() / h0_ned.norm(), kMomentumTol);
  EXPECT_NEAR(0.5 * end.omega_body.dot(inertia * end.omega_body) / energy0, 1.0, kMomentumTol);
}

}  // namespace
}  // namespace heli::sim
