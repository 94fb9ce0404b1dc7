#include "sim/plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "sim/actuators.h"
#include "sim/atmosphere.h"

namespace heli::sim {
namespace {

constexpr TimeUs kDtUs = 1000;

TEST(ServoBankTest, StepResponseIsFirstOrder) {
  // GIVEN a servo at 0 and a unit step command
  ActuatorParams params;
  ServoBank servos(params, Eigen::Vector4d::Zero());
  const Eigen::Vector4d step(1.0, -0.5, 0.25, 0.0);
  // WHEN integrated for one time constant in 1 ms steps
  const int steps = static_cast<int>(std::lround(params.time_constant_s * 1e3));
  for (int k = 0; k < steps; ++k) servos.Advance(k * kDtUs, (k + 1) * kDtUs, step);
  // THEN each channel reached 1 - 1/e of its step (closed form)
  constexpr double kTol = 1e-5;  // CVODE tolerances 1e-8 relative
  const double fraction = 1.0 - std::exp(-1.0);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(servos.position()[i], fraction * step[i], kTol) << i;
}

TEST(PlantTest, TrimmedHoverStaysPut) {
  // GIVEN the plant started in trimmed hover and the trim command held
  const PlantParams params;
  Plant plant(params, InitialCondition{}, kDtUs);
  const Command trim = plant.TrimCommand();
  // WHEN one second is simulated
  for (int k = 0; k < 1000; ++k) plant.Step(trim);
  // THEN it has hardly moved (the trim is an equilibrium of the full model)
  constexpr double kDriftTol = 0.02;  // [m] first-order ODE stepping of an unstable hover
  EXPECT_LT((plant.truth().p_ned - Eigen::Vector3d(0, 0, -20)).norm(), kDriftTol);
  constexpr double kRateTol = 0.01;  // [rad/s]
  EXPECT_LT(plant.truth().omega_body.norm(), kRateTol);
}

// An independent rigid-body integrator: Newton-Euler with the full inertia tensor, RK4,
// the same loads function, servos by their closed-form first-order response.
struct NewtonEulerState {
  Eigen::Vector3d p_ned, v_ned, omega_body;
  Eigen::Quaterniond q_body_to_ned;
};

NewtonEulerState Derivative(const PlantParams& params, const NewtonEulerState& x,
                            const Eigen::Vector4d& servo) {
  AirRelativeMotion air;
  air.v_air_body = x.q_body_to_ned.conjugate() * x.v_ned;
  air.omega_body = x.omega_body;
  air.air_density = IsaDensity(-x.p_ned.z());
  const Loads loads = ComputeLoads(params, servo, air);
  Eigen::Matrix3d inertia;
  inertia << params.mass.ixx, 0, -params.mass.ixz, 0, params.mass.iyy, 0, -params.mass.ixz, 0,
      params.mass.izz;
  NewtonEulerState d;
  d.p_ned = x.v_ned;
  d.v_ned = x.q_body_to_ned * loads.f_body / params.mass.mass +
            Eigen::Vector3d(0, 0, params.environment.gravity);
  d.omega_body = inertia.inverse() * (loads.tau_body - x.omega_body.cross(inertia * x.omega_body));
  const Eigen::Quaterniond w(0, x.omega_body.x(), x.omega_body.y(), x.omega_body.z());
  d.q_body_to_ned.coeffs() = 0.5 * (x.q_body_to_ned * w).coeffs();
  return d;
}

NewtonEulerState Add(const NewtonEulerState& x, const NewtonEulerState& d, double h) {
  NewtonEulerState y;
  y.p_ned = x.p_ned + h * d.p_ned;
  y.v_ned = x.v_ned + h * d.v_ned;
  y.omega_body = x.omega_body + h * d.omega_body;
  y.q_body_to_ned.coeffs() = x.q_body_to_ned.coeffs() + h * d.q_body_to_ned.coeffs();
  y.q_body_to_ned.normalize();
  return y;
}

TEST(PlantTest, RigidBodyMatchesIndependentNewtonEuler) {
  // GIVEN the trimmed plant and a doublet-like input: collective up, cyclic and pedal offsets
  const PlantParams params;
  Plant plant(params, InitialCondition{}, kDtUs);
  Command input = plant.TrimCommand();
  input.collective += 0.05;
  input.lon_cyclic += 0.02;
  input.lat_cyclic -= 0.02;
  input.pedal += 0.05;
  NewtonEulerState x{plant.truth().p_ned, plant.truth().v_ned, plant.truth().omega_body,
                     plant.truth().q_body_to_ned};
  const Eigen::Vector4d servo0 = plant.truth().servo;
  const Eigen::Vector4d target(input.collective, input.lon_cyclic, input.lat_cyclic, input.pedal);
  // WHEN both integrate 0.5 s (the reference with RK4 at 0.25 ms)
  constexpr int kSteps = 500;
  for (int k = 0; k < kSteps; ++k) plant.Step(input);
  constexpr double kH = 2.5e-4;
  const double tau = params.actuators.time_constant_s;
  auto servo_at = [&](double t) { return (target + (servo0 - target) * std::exp(-t / tau)).eval(); };
  for (int i = 0; i < kSteps * 4; ++i) {
    const double t = i * kH;
    const NewtonEulerState k1 = Derivative(params, x, servo_at(t));
    const NewtonEulerState k2 = Derivative(params, Add(x, k1, kH / 2), servo_at(t + kH / 2));
    const NewtonEulerState k3 = Derivative(params, Add(x, k2, kH / 2), servo_at(t + kH / 2));
    const NewtonEulerState k4 = Derivative(params, Add(x, k3, kH), servo_at(t + kH));
    NewtonEulerState sum;
    sum.p_ned = k1.p_ned + 2 * k2.p_ned + 2 * k3.p_ned + k4.p_ned;
    sum.v_ned = k1.v_ned + 2 * k2.v_ned + 2 * k3.v_ned + k4.v_ned;
    sum.omega_body = k1.omega_body + 2 * k2.omega_body + 2 * k3.omega_body + k4.omega_body;
    sum.q_body_to_ned.coeffs() = k1.q_body_to_ned.coeffs() + 2 * k2.q_body_to_ned.coeffs() +
                                 2 * k3.q_body_to_ned.coeffs() + k4.q_body_to_ned.coeffs();
    x = Add(x, sum, kH / 6);
  }
  // THEN the ODE body followed the same motion: it moved visibly, and agrees to the
  // first-order error of ODE's 1 ms step
  const TruthState& truth = plant.truth();
  EXPECT_GT(truth.omega_body.norm(), 0.05);  // the input did excite the body
  constexpr double kRateTol = 0.01;          // [rad/s] ~2 % of the rates reached
  EXPECT_LT((truth.omega_body - x.omega_body).norm(), kRateTol);
  constexpr double kVelocityTol = 0.02;      // [m/s]
  EXPECT_LT((truth.v_ned - x.v_ned).norm(), kVelocityTol);
  constexpr double kAttitudeTol = 0.003;     // [rad]
  EXPECT_LT(truth.q_body_to_ned.angularDistance(x.q_body_to_ned), kAttitudeTol);
}

}  // namespace
}  // namespace heli::sim
