#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rotation.h"
#include "sim/plant.h"

namespace heli::sim {
namespace {

constexpr TimeUs kDtUs = 1000;

InitialCondition OnGround() {
  InitialCondition c;
  c.on_ground = true;
  c.heading_deg = 30;
  return c;
}

double Height(const Plant& p) { return -p.truth().p_ned.z(); }

TEST(GroundTest, StandsStillWithFlatPitch) {
  // GIVEN the helicopter on its skids, rotor turning at flat pitch
  const PlantParams params;
  Plant plant(params, OnGround(), kDtUs);
  const Command flat = plant.InitialCommand();
  const Eigen::Vector3d p0 = plant.truth().p_ned;
  // WHEN 10 s pass (after the first second, in which the gear settles)
  for (int k = 0; k < 1000; ++k) plant.Step(flat);
  const Eigen::Vector3d p_settled = plant.truth().p_ned;
  const double psi_settled = Euler321FromQuat(plant.truth().q_body_to_ned).psi;
  for (int k = 0; k < 10000; ++k) plant.Step(flat);
  // THEN it has not moved: no drift, no creep in yaw, resting on its skids
  constexpr double kDriftTolM = 0.01;  // the bound
  EXPECT_LT((plant.truth().p_ned - p_settled).head<2>().norm(), kDriftTolM);
  constexpr double kYawTol = 1e-3;  // [rad]
  EXPECT_NEAR(Euler321FromQuat(plant.truth().q_body_to_ned).psi, psi_settled, kYawTol);
  constexpr double kDeflectionTolM = 0.02;  // ~5 mm static deflection of 1e6 N/m contacts
  EXPECT_NEAR(Height(plant), -p0.z(), kDeflectionTolM);
  EXPECT_GT(plant.contacts(), 0);
  // and the IMU's specific force is the ground's reaction: one g up
  constexpr double kSpecificForceTol = 0.05;  // [m/s^2]
  EXPECT_NEAR(plant.truth().f_specific_body.z(), -params.environment.gravity, kSpecificForceTol);
}

TEST(GroundTest, LiftsOffAndLandsGently) {
  // GIVEN the helicopter on the ground
  const PlantParams params;
  Plant plant(params, OnGround(), kDtUs);
  const Command trim = plant.TrimCommand();
  const double standing = Height(plant);
  // WHEN collective is raised above the hover trim for 3 s
  Command up = trim;
  up.collective += 0.06;
  for (int k = 0; k < 3000; ++k) plant.Step(up);
  // THEN it lifted off
  const double lifted = Height(plant);
  EXPECT_GT(lifted, standing + 0.5);
  EXPECT_EQ(plant.contacts(), 0);
  // WHEN a pilot then lowers the collective to hold a 0.5 m/s descent (through the ground
  // cushion too) until the skids touch, and to flat pitch once they do
  constexpr double kSinkTargetMps = 0.5;
  constexpr double kSinkGain = 0.12;      // stick units per m/s of sink-rate error, as control.yaml
  constexpr double kSinkIntegral = 0.05;  // per m of accumulated error: lowers through the cushion
  double sink_error_integral = 0;
  Command down = trim;
  double touchdown_speed = 0;
  bool touched = false;
  int airborne_ms_after_touchdown = 0;
  for (int k = 0; k < 20000; ++k) {
    const double sink = plant.truth().v_ned.z();
    sink_error_integral += (kSinkTargetMps - sink) * 1e-3;
    down.collective = trim.collective - kSinkGain * (kSinkTargetMps - sink) - kSinkIntegral * sink_error_integral;
    plant.Step(touched ? plant.InitialCommand() : down);
    if (!touched && plant.contacts() > 0) {
      touched = true;
      touchdown_speed = sink;
      // the plant's own record of the strike: the sink rate the step that touched began with
      EXPECT_DOUBLE_EQ(plant.truth().contact_sink_rate_mps, sink);
    }
    if (touched && plant.contacts() == 0) ++airborne_ms_after_touchdown;
  }
  // THEN it landed at a gentle sink rate, did not bounce back into the air, and stands
  ASSERT_TRUE(touched);
  constexpr double kGentleSinkMps = 1.5;  // well within skid-gear design limits (~3 m/s)
  EXPECT_LT(touchdown_speed, kGentleSinkMps);
  constexpr int kBounceTolMs = 20;  // brief rocking from one skid to the other, not a hop
  EXPECT_LE(airborne_ms_after_touchdown, kBounceTolMs);
  constexpr double kStandTolM = 0.03;
  EXPECT_NEAR(Height(plant), standing, kStandTolM);
  EXPECT_GT(plant.contacts(), 0);
}

}  // namespace
}  // namespace heli::sim
