// Rotor speed and the engines: the governor's closed forms and the plant's response.
#include "sim/engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/plant.h"

namespace heli::sim {
namespace {

constexpr TimeUs kDtUs = 1000;

TEST(EngineTest, TrimIsAnEquilibriumAndTheGovernorActsOnTheSpeedError) {
  // GIVEN the engines trimmed at the nominal speed for a 7600 N m load
  const EngineParams p;
  constexpr double kOmega = 44.4, kLoad = 7600.0;
  const EngineState trim = TrimEngine(p, kOmega, kLoad);
  // THEN nothing moves
  EXPECT_EQ(EngineDerivative(p, kOmega, trim, kLoad), Eigen::Vector3d::Zero());
  // AND a slow rotor gets more torque demanded (proportional and integral), the rotor
  // decelerates by the torque imbalance over its inertia
  EngineState slow = trim;
  slow.rotor_speed = kOmega - 0.5;
  const Eigen::Vector3d d = EngineDerivative(p, kOmega, slow, kLoad + 500.0);
  EXPECT_DOUBLE_EQ(d[0], -500.0 / p.rotor_polar_inertia_kg_m2);
  EXPECT_DOUBLE_EQ(d[1], p.governor_gain * 0.5 / p.engine_time_constant_s);
  EXPECT_DOUBLE_EQ(d[2], p.governor_integral_gain * 0.5);
}

TEST(EngineTest, DemandIsLimitedByThePowerAndTheIntegralDoesNotWindUp) {
  // GIVEN a slow rotor whose demand exceeds the available power
  const EngineParams p;
  constexpr double kOmega = 44.4;
  const double limit = 1e3 * p.max_power_kw / 40.0;
  EngineState x{40.0, limit, limit + 1000.0};
  // THEN the engines hold the limit torque and the integral, wound up past the limit, is pulled
  // back (back-calculation at Ki / Kp: Ki e + Ki / Kp (limit - demand) = -Ki / Kp * 1000)
  const Eigen::Vector3d d = EngineDerivative(p, kOmega, x, 0.0);
  EXPECT_DOUBLE_EQ(d[1], 0.0);
  EXPECT_NEAR(d[2], -p.governor_integral_gain / p.governor_gain * 1000.0, 1e-9);
  // AND at the limit it rests, however large the speed error (no windup, no switch)
  x.governor_integral = limit;
  EXPECT_NEAR(EngineDerivative(p, kOmega, x, 0.0)[2], 0.0, 1e-9);
  // AND with the rotor held, nothing moves at all
  EngineParams held = p;
  held.hold_rotor_speed = true;
  EXPECT_EQ(EngineDerivative(held, kOmega, x, 0.0), Eigen::Vector3d::Zero());
}

// Rotor speed and power over 6 s after a collective step of `step` from the hover trim.
struct SpeedResponse {
  double min_omega, max_omega, final_omega, power_before_w, power_after_w;
};

SpeedResponse CollectiveStep(const PlantParams& params, double step) {
  Plant plant(params, InitialCondition{}, kDtUs);
  Command c = plant.TrimCommand();
  SpeedResponse r{1e9, 0, 0, plant.truth().rotor_power_w, 0};
  c.collective += step;
  for (int k = 0; k < 6000; ++k) {
    plant.Step(c);
    r.min_omega = std::min(r.min_omega, plant.truth().rotor_omega);
    r.max_omega = std::max(r.max_omega, plant.truth().rotor_omega);
  }
  r.final_omega = plant.truth().rotor_omega;
  r.power_after_w = plant.truth().rotor_power_w;
  return r;
}

TEST(EngineTest, GovernorHoldsRotorSpeedThroughACollectiveStep) {
  // GIVEN the plant in trimmed hover and a collective step up (about 1 deg of blade pitch)
  const PlantParams params;
  const SpeedResponse r = CollectiveStep(params, 0.12);
  const double omega = params.main_rotor.omega;
  // THEN the rotor droops while the engines spool up, by a few per cent at most, and the
  // isochronous governor brings it back to the nominal speed
  EXPECT_LT(r.min_omega, omega * (1 - 1e-3));
  EXPECT_GT(r.min_omega, omega * 0.97);
  EXPECT_LT(r.max_omega, omega * 1.01);
  EXPECT_NEAR(r.final_omega, omega, 2e-3 * omega);
  // AND the climb takes more power
  EXPECT_GT(r.power_after_w, r.power_before_w * 1.05);
}

TEST(EngineTest, HoldRotorSpeedKeepsOmegaExactlyNominal) {
  // GIVEN the option to hold the rotor speed
  PlantParams params;
  params.engine.hold_rotor_speed = true;
  // WHEN the same step is flown
  const SpeedResponse r = CollectiveStep(params, 0.12);
  // THEN Omega never moves
  EXPECT_EQ(r.min_omega, params.main_rotor.omega);
  EXPECT_EQ(r.max_omega, params.main_rotor.omega);
}

}  // namespace
}  // namespace heli::sim
