#include "sim/trim.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "sim/atmosphere.h"

namespace heli::sim {
namespace {

constexpr double kSeaLevelDensity = 1.225;

TEST(TrimTest, HoverBalancesForcesAndMoments) {
  // GIVEN the BO 105 defaults at sea level
  const PlantParams params;
  // WHEN trimmed in hover
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  // THEN the residual vanishes
  constexpr double kResidualTol = 1e-9;  // KINSOL converges to 1e-12 on the scaled residual
  EXPECT_LT(trim.residual_norm, kResidualTol);
  const double weight = params.mass.mass * params.environment.gravity;
  constexpr double kThrustTol = 0.01;  // thrust carries the weight up to the tilt's cosine
  EXPECT_NEAR(trim.loads.main_rotor.thrust / weight, 1.0, kThrustTol);
}

TEST(TrimTest, HoverMatchesFlightTestWithinModelFidelity) {
  // GIVEN the reference hover trim (Padfield flight test, bo105.md)
  const PlantParams params;
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  const BladePitch pitch = MixControls(params.mixing, trim.servo);
  // THEN collective and tail collective match within a degree, and the attitudes have the
  // reference signs (nose up; left roll against the tail rotor's side force)
  constexpr double kCollectiveTolDeg = 1.0;  // uniform-inflow blade element vs. flight test
  EXPECT_NEAR(Deg(pitch.theta0), 14.26, kCollectiveTolDeg);
  // 1.7 deg low: no fin blockage or tip loss yet, and the uniform-inflow main-rotor torque is
  // 337 kW against the measured 393 kW (the flight-dynamics issue replaces this model)
  constexpr double kTailTolDeg = 2.0;
  EXPECT_NEAR(Deg(pitch.theta0_tail), 10.57, kTailTolDeg);
  EXPECT_GT(trim.theta, 0.0);
  EXPECT_LT(trim.phi, 0.0);
  constexpr double kAttitudeTolDeg = 0.5;  // Helisim's hover attitudes, no fuselage moments here
  EXPECT_NEAR(Deg(trim.theta), 2.25, kAttitudeTolDeg);
  EXPECT_NEAR(Deg(trim.phi), -2.60, kAttitudeTolDeg);
}

TEST(TrimTest, InflowMatchesMomentumTheory) {
  // GIVEN the trimmed hover
  const PlantParams params;
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  // THEN lambda_0 = sqrt(C_T / 2) (momentum theory in hover)
  const MainRotorParams& r = params.main_rotor;
  const double omega_r = r.omega * r.radius;
  const double ct = trim.loads.main_rotor.thrust / (kSeaLevelDensity * kPi * r.radius * r.radius * omega_r * omega_r);
  constexpr double kInflowTol = 1e-6;  // Newton iteration converges to 1e-12
  EXPECT_NEAR(trim.loads.main_rotor.inflow, std::sqrt(ct / 2.0), kInflowTol);
  constexpr double kReferenceCtTol = 1e-4;  // bo105.md: C_T ~ 0.0049 at 2200 kg
  EXPECT_NEAR(ct, 0.0049, kReferenceCtTol);
}

TEST(AtmosphereTest, IsaDensityAtSeaLevelAndAltitude) {
  constexpr double kDensityTol = 1e-3;  // table values to four digits
  EXPECT_NEAR(IsaDensity(0.0), 1.2250, kDensityTol);
  EXPECT_NEAR(IsaDensity(1000.0), 1.1117, kDensityTol);
}

}  // namespace
}  // namespace heli::sim
