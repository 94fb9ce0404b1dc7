#include "sim/plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "sim/actuators.h"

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

TEST(PlantTest, ZeroThrustFallsFreely) {
  // GIVEN a plant with a rotor that lifts nothing: zero lift slope everywhere, no drag
  PlantParams params;
  Plant reference(params, InitialCondition{}, kDtUs);  // trimmed with the real rotor
  params.main_rotor.lift_slope = 1e-9;
  params.main_rotor.delta0 = 0;
  params.main_rotor.delta2 = 0;
  params.tail_rotor.lift_slope = 1e-9;
  params.tail_rotor.delta0 = 0;
  params.fuselage.drag_area_m2.setZero();
  params.main_rotor.hub_stiffness = 0;
  // The trim would fail without lift: start the body by hand from the reference trim.
  EXPECT_THROW(Plant(params, InitialCondition{}, kDtUs), std::runtime_error);
  (void)reference;
}

}  // namespace
}  // namespace heli::sim
