#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "sim/loads.h"

namespace heli::sim {
namespace {

constexpr double kDensity = 1.225;

// Hover thrust at fixed collective with the induced velocity k times momentum theory's:
// lambda = k y, 2 y^2 = C_T = (a s / 2)(theta0 / 3 + theta_tw / 4 - lambda / 2): a quadratic in y.
double ClosedFormThrust(const MainRotorParams& p, double theta0, double k_ground) {
  const double k = 0.5 * p.lift_slope * p.Solidity();
  const double t = theta0 / 3.0 + p.twist_rad / 4.0;
  const double b = 0.5 * k_ground * k;
  const double y = (-b + std::sqrt(b * b + 8.0 * k * t)) / 4.0;
  const double lambda = k_ground * y;
  const double omega_r = p.omega * p.radius;
  return k * (t - 0.5 * lambda) * kDensity * kPi * p.radius * p.radius * omega_r * omega_r;
}

double Thrust(const MainRotorParams& p, double theta0, double hub_height_m) {
  BladePitch pitch;
  pitch.theta0 = theta0;
  AirRelativeMotion air;
  air.air_density = kDensity;
  air.hub_height_m = hub_height_m;
  return ComputeMainRotor(p, pitch, air).thrust;
}

TEST(GroundEffectTest, HoverThrustAtFixedPitchMatchesCheesemanBennett) {
  // GIVEN the hovering rotor at 14 deg collective, hub one radius above the ground
  const MainRotorParams p;
  const double theta0 = Rad(14.0);
  // THEN its thrust is the closed form with k = 1 - (R / 4 z)^2 = 15/16, and more than out of it
  constexpr double kRelativeTol = 1e-9;  // the numerical disc integral is exact in hover
  const double ige = Thrust(p, theta0, p.radius);
  EXPECT_NEAR(ige / ClosedFormThrust(p, theta0, 15.0 / 16.0), 1.0, kRelativeTol);
  const double oge = Thrust(p, theta0, kOutOfGroundEffect);
  EXPECT_NEAR(oge / ClosedFormThrust(p, theta0, 1.0), 1.0, kRelativeTol);
  EXPECT_GT(ige, oge);
}

TEST(GroundEffectTest, HeldBelowTheMinimumHeightAndOffWhenDisabled) {
  MainRotorParams p;
  const double theta0 = Rad(14.0);
  const double at_limit = Thrust(p, theta0, p.ground_effect_min_height_ratio * p.radius);
  EXPECT_DOUBLE_EQ(Thrust(p, theta0, 0.3 * p.radius), at_limit);
  p.ground_effect = false;
  EXPECT_DOUBLE_EQ(Thrust(p, theta0, p.radius), Thrust(p, theta0, kOutOfGroundEffect));
}

TEST(GroundEffectTest, FadesWithForwardSpeed) {
  // GIVEN the rotor at one radius, in hover and at mu = 0.2
  const MainRotorParams p;
  BladePitch pitch;
  pitch.theta0 = Rad(12.0);
  AirRelativeMotion air;
  air.air_density = kDensity;
  air.v_air_body = Eigen::Vector3d(0.2 * p.omega * p.radius, 0, 0);
  const double oge = ComputeMainRotor(p, pitch, air).thrust;
  air.hub_height_m = p.radius;
  const double ige = ComputeMainRotor(p, pitch, air).thrust;
  // THEN the gain is far smaller than in hover (mu / lambda ~ 4 divides it by ~17)
  constexpr double kFadedGain = 0.005;  // relative thrust gain bound at mu = 0.2
  EXPECT_GT(ige, oge);
  EXPECT_LT(ige / oge - 1.0, kFadedGain);
}

}  // namespace
}  // namespace heli::sim
