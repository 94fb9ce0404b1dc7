#include "sim/plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/rotation.h"
#include "sim/rotor_system.h"
#include "sim/atmosphere.h"

namespace heli::sim {
namespace {

constexpr TimeUs kDtUs = 1000;

// Servos at rest at `position`, the rotor in equilibrium in still air: the servos' own
// dynamics do not depend on the rotor's.
RotorSystem ServosAt(const PlantParams& plant, const Eigen::Vector4d& position) {
  return RotorSystem(plant, SteadyRotorSystem(plant, position, AirRelativeMotion{}));
}

TEST(ServoTest, SmallStepFollowsTheSecondOrderClosedForm) {
  // GIVEN servos at rest and a step small enough that the rate limit is never reached
  const PlantParams plant;
  const ActuatorParams& params = plant.actuators;
  RotorSystem servos = ServosAt(plant, Eigen::Vector4d::Zero());
  constexpr double kStep = 0.01;
  const Eigen::Vector4d step = Eigen::Vector4d::Constant(kStep);
  const double w = params.natural_frequency_rad_s, z = params.damping_ratio;
  const double wd = w * std::sqrt(1 - z * z);
  // THEN every millisecond the position is the underdamped step response
  constexpr double kTol = 1e-7;  // CVODE tolerances, relative to a 0.01 step
  for (int k = 0; k < 200; ++k) {
    servos.Advance(k * kDtUs, (k + 1) * kDtUs, step, AirRelativeMotion{});
    const double t = (k + 1) * 1e-3;
    const double x = kStep * (1 - std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t)));
    ASSERT_NEAR(servos.state().ServoPosition()[0], x, kTol) << "t = " << t;
  }
}

TEST(ServoTest, SecondStepFollowsTheSuperposedClosedForm) {
  // GIVEN servos at rest, a small step at 0 and a second one at 50 ms (a new controller
  // command: CVODE starts afresh there)
  const PlantParams plant;
  const ActuatorParams& params = plant.actuators;
  RotorSystem servos = ServosAt(plant, Eigen::Vector4d::Zero());
  constexpr double kFirst = 0.01, kSecond = -0.004;
  constexpr int kSecondAtTick = 50;
  const double w = params.natural_frequency_rad_s, z = params.damping_ratio;
  const double wd = w * std::sqrt(1 - z * z);
  const auto response = [&](double t) {  // the unit step response of the linear servo
    return t <= 0 ? 0.0 : 1 - std::exp(-z * w * t) * (std::cos(wd * t) + z / std::sqrt(1 - z * z) * std::sin(wd * t));
  };
  // THEN every millisecond the position is the sum of both steps' responses (linear below the rate limit)
  constexpr double kTol = 1e-7;  // CVODE tolerances, relative to a 0.01 step
  for (int k = 0; k < 200; ++k) {
    const double command = k < kSecondAtTick ? kFirst : kFirst + kSecond;
    servos.Advance(k * kDtUs, (k + 1) * kDtUs, Eigen::Vector4d::Constant(command), AirRelativeMotion{});
    const double t = (k + 1) * 1e-3;
    const double x = kFirst * response(t) + kSecond * response(t - kSecondAtTick * 1e-3);
    ASSERT_NEAR(servos.state().ServoPosition()[0], x, kTol) << "t = " << t;
  }
}

TEST(ServoTest, ACutRateLimitRampsAtItsShareAndAStuckServoHoldsWhileTheOthersMove) {
  // GIVEN servos at rest, the lateral cyclic's rate limit cut to a tenth (0.2 /s), the pedal
  // stuck, and a step of 0.5 on all four
  const PlantParams plant;
  RotorSystem servos = ServosAt(plant, Eigen::Vector4d::Zero());
  ServoHealths health;
  health[2].rate_limit_share = 0.1;
  health[3].stuck = true;
  servos.SetServoHealth(health);
  const Eigen::Vector4d step = Eigen::Vector4d::Constant(0.5);
  for (int k = 0; k < 1000; ++k) servos.Advance(k * kDtUs, (k + 1) * kDtUs, step, AirRelativeMotion{});
  // THEN after 1 s the healthy ones are there, the slow one has ramped at 0.2 /s (once its
  // internal rate passed the limit, within the first ~10 ms), the stuck one has not moved
  const Eigen::Vector4d x = servos.state().ServoPosition();
  EXPECT_NEAR(x[0], 0.5, 1e-4);
  EXPECT_NEAR(x[1], 0.5, 1e-4);
  EXPECT_NEAR(x[2], 0.2, 2e-3);
  EXPECT_EQ(x[3], 0.0);
  // AND freed, the stuck one follows as a healthy servo from rest
  servos.SetServoHealth({});
  for (int k = 1000; k < 1500; ++k) servos.Advance(k * kDtUs, (k + 1) * kDtUs, step, AirRelativeMotion{});
  EXPECT_NEAR(servos.state().ServoPosition()[3], 0.5, 1e-3);
  EXPECT_NEAR(servos.state().ServoPosition()[2], 0.5, 1e-3);  // 0.2 left at the full rate: 0.15 s
}

TEST(RotorSystemTest, TheBodysMotionIsLinearOverTheInterval) {
  // GIVEN the rotor in a hover equilibrium and the body rolling up over 2 ms
  const PlantParams plant;
  AirRelativeMotion start, middle, end;
  start.omega_body = Eigen::Vector3d::Zero();
  end.omega_body = Eigen::Vector3d(0.4, -0.2, 0.1);  // [rad/s]
  end.v_air_body = Eigen::Vector3d(1.0, 0.5, -0.3);  // [m/s]
  middle.omega_body = 0.5 * end.omega_body;
  middle.v_air_body = 0.5 * end.v_air_body;
  const Eigen::Vector4d trim = Eigen::Vector4d(0.1, 0.05, 0.0, 0.0);
  RotorSystem whole(plant, SteadyRotorSystem(plant, trim, start));
  RotorSystem halves(plant, SteadyRotorSystem(plant, trim, start));
  RotorSystem held(plant, SteadyRotorSystem(plant, trim, start));
  // WHEN one advances over the whole interval, one over its halves (through the midpoint's
  // motion), and one with the end's motion held
  whole.Advance(0, 2 * kDtUs, trim, start, end);
  halves.Advance(0, kDtUs, trim, start, middle);
  halves.Advance(kDtUs, 2 * kDtUs, trim, middle, end);
  held.Advance(0, 2 * kDtUs, trim, end);
  // THEN the whole and the halves agree to CVODE's tolerances, and differ from the held motion
  const auto flapping = [](const RotorSystem& r) { return r.state().rotor.beta_rate; };
  constexpr double kTol = 1e-6;  // [rad/s] CVODE's error on the flap rates (abs 1e-7, rel 1e-7)
  EXPECT_LT((flapping(whole) - flapping(halves)).norm(), kTol);
  EXPECT_GT((flapping(whole) - flapping(held)).norm(), 100 * kTol);
}

TEST(RotorSystemTest, AFailedIntegrationIsADivergenceNotAnInternalError) {
  // GIVEN the rotor system in equilibrium and air motion that is not a number (the body's
  // state having blown up)
  const PlantParams plant;
  RotorSystem rotor = ServosAt(plant, Eigen::Vector4d::Zero());
  AirRelativeMotion air;
  air.v_air_body = Eigen::Vector3d::Constant(std::nan(""));
  // THEN CVODE's failure comes back as the simulation's divergence, naming CVODE's reason
  try {
    rotor.Advance(0, kDtUs, Eigen::Vector4d::Zero(), air);
    FAIL() << "no exception";
  } catch (const DivergenceError& e) {
    EXPECT_NE(std::string(e.what()).find("CVODE) failed at t = "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("CV_"), std::string::npos) << e.what();
  }
}

TEST(ServoTest, LargeStepIsRateLimitedAndStopsAtTheTravelLimit) {
  // GIVEN a full-travel step from -1 to a command beyond +1
  const PlantParams plant;
  const ActuatorParams& params = plant.actuators;
  RotorSystem servos = ServosAt(plant, Eigen::Vector4d::Constant(-1.0));
  const Eigen::Vector4d beyond = Eigen::Vector4d::Constant(1.5);  // clamped to +1
  double max_rate = 0, max_position = -1, previous = -1;
  for (int k = 0; k < 2000; ++k) {
    servos.Advance(k * kDtUs, (k + 1) * kDtUs, beyond, AirRelativeMotion{});
    max_rate = std::max(max_rate, (servos.state().ServoPosition()[0] - previous) / 1e-3);
    max_position = std::max(max_position, servos.state().ServoPosition()[0]);
    previous = servos.state().ServoPosition()[0];
  }
  // THEN it moves no faster than the rate limit, reaches it, and never passes the stop
  constexpr double kRateTol = 1e-4;  // [1/s] CVODE error at the limit corner: 1e-8 of position per 1 ms tick
  EXPECT_LE(max_rate, params.rate_limit_per_s + kRateTol);
  EXPECT_GT(max_rate, 0.99 * params.rate_limit_per_s);
  constexpr double kStopTol = 1e-6;
  EXPECT_LE(max_position, 1.0 + kStopTol);
  EXPECT_NEAR(servos.state().ServoPosition()[0], 1.0, 1e-3);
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
  // WHEN both integrate 0.5 s (the reference with RK4 at 0.25 ms, fed the plant's own servo
  // positions, interpolated between ticks)
  constexpr int kSteps = 500;
  std::vector<Eigen::Vector4d> servo{plant.truth().servo};
  for (int k = 0; k < kSteps; ++k) {
    plant.Step(input);
    servo.push_back(plant.truth().servo);
  }
  constexpr double kH = 2.5e-4;
  auto servo_at = [&](double t) {
    const double ticks = t / 1e-3;
    const size_t i = std::min(static_cast<size_t>(ticks), servo.size() - 2);
    const double f = ticks - static_cast<double>(i);
    return ((1 - f) * servo[i] + f * servo[i + 1]).eval();
  };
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

TEST(PlantTest, TrimmedHoverInASteadyWindStaysPut) {
  // GIVEN a 10 m/s wind from the north-east, the plant started facing north
  PlantParams params;
  params.environment.wind_ned = Eigen::Vector3d(-7.07, -7.07, 0.0);
  Plant plant(params, InitialCondition{}, kDtUs);
  const Command trim = plant.TrimCommand();
  // WHEN one second is simulated with the trim held
  for (int k = 0; k < 1000; ++k) plant.Step(trim);
  // THEN it hovers over the same point: trimmed against the wind, not in still air
  constexpr double kDriftTol = 0.05;  // [m] an unstable hover's first second
  EXPECT_LT((plant.truth().p_ned - Eigen::Vector3d(0, 0, -20)).norm(), kDriftTol);
  EXPECT_LT(plant.truth().omega_body.norm(), 0.02);
}

TEST(PlantTest, AngularAccelerationIsTheRateOfChangeOfTheBodyRates) {
  // GIVEN the plant in hover with a lateral and a pedal input (rates build up over 0.3 s)
  const PlantParams params;
  Plant plant(params, InitialCondition{}, kDtUs);
  Command c = plant.TrimCommand();
  c.lat_cyclic += 0.1;
  c.pedal -= 0.1;
  for (int k = 0; k < 300; ++k) plant.Step(c);
  // WHEN stepped once more
  const Eigen::Vector3d w0 = plant.truth().omega_body;
  const Eigen::Vector3d w_dot0 = plant.truth().omega_dot_body;
  plant.Step(c);
  const Eigen::Vector3d w_dot1 = plant.truth().omega_dot_body;
  // THEN the rate change over the step is the trapezoid of the angular accelerations
  // reported before and after it (Euler's equation with the loads)
  const Eigen::Vector3d finite_difference = (plant.truth().omega_body - w0) / 1e-3;
  constexpr double kTol = 0.02;  // [rad/s^2]: the step's coupling lag against accelerations ~ 1
  EXPECT_GT(w_dot0.norm(), 0.2);
  EXPECT_LT((finite_difference - 0.5 * (w_dot0 + w_dot1)).norm(), kTol);
}

}  // namespace
}  // namespace heli::sim
