// A boat under way against its own kinematics: the closed-form course integrated numerically.
#include "world/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "world/sea_surface.h"

namespace heli::world {
namespace {

TrajectoryParams UnderWayThroughATurn() {
  TrajectoryParams tr;
  tr.kind = "under_way";
  tr.centre_ne_m = {12.0, -5.0};
  tr.heading_deg = 20.0;
  tr.speed_mps = 4.0;
  tr.turn_start_s = 10.0;
  tr.turn_deg = 90.0;
  tr.turn_rate_dps = 3.0;
  return tr;
}

TEST(TrajectoryTest, UnderWayTheCourseIsItsHeadingAndSpeedIntegrated) {
  // GIVEN a boat at 4 m/s on 020, turning 90 deg to starboard at 3 deg/s from t = 10 s
  const TrajectoryParams tr = UnderWayThroughATurn();
  const SeaSurface calm;
  // WHEN its heading is integrated (midpoint rule, 1 ms) along d(ne)/dt = v (cos psi, sin psi)
  Eigen::Vector2d ne = tr.centre_ne_m;
  constexpr double kDt = 1e-3;
  for (int i = 0; i < 60'000; ++i) {
    const double t = i * kDt;
    const double psi = TrajectoryPose(tr, calm, t + 0.5 * kDt).heading_rad;
    ne += kDt * tr.speed_mps * Eigen::Vector2d(std::cos(psi), std::sin(psi));
    if ((i + 1) % 5000 == 0) {
      // THEN the closed form is where the integration is, every 5 s through the turn and after
      const ObjectPose pose = TrajectoryPose(tr, calm, t + kDt);
      EXPECT_LT((pose.p_ned.head<2>() - ne).norm(), 1e-6) << "t " << t + kDt;
    }
  }
  // AND the heading is 020 before, turning at 3 deg/s, and 110 once the 30 s turn is over
  EXPECT_NEAR(Deg(TrajectoryPose(tr, calm, 9.0).heading_rad), 20.0, 1e-9);
  EXPECT_NEAR(Deg(TrajectoryPose(tr, calm, 25.0).heading_rad), 65.0, 1e-9);
  EXPECT_NEAR(Deg(TrajectoryPose(tr, calm, 55.0).heading_rad), 110.0, 1e-9);
}

TEST(TrajectoryTest, AVelocityIsItsPositionsDerivative) {
  const SeaSurface calm;
  TrajectoryParams circle;
  circle.kind = "circle";
  TrajectoryParams drift;
  drift.kind = "drift";
  drift.velocity_ne_mps = {0.2, 0.35};
  for (const TrajectoryParams& tr : {UnderWayThroughATurn(), circle, drift}) {
    for (const double t : {3.0, 10.0, 27.0, 44.0}) {
      constexpr double kStep = 1e-5;
      const Eigen::Vector2d fd = (TrajectoryPose(tr, calm, t + kStep).p_ned.head<2>() -
                                  TrajectoryPose(tr, calm, t - kStep).p_ned.head<2>()) / (2 * kStep);
      EXPECT_LT((TrajectoryVelocity(tr, t) - fd).norm(), 1e-6) << tr.kind << " t " << t;
    }
  }
}

TEST(TrajectoryTest, ATurnOutOfRangeIsNamed) {
  TrajectoryParams tr = UnderWayThroughATurn();
  tr.turn_rate_dps = 0;
  tr.turn_start_s = -1;
  const std::vector<std::string> problems = tr.Validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("turn_start_s"), std::string::npos);
  EXPECT_NE(problems[1].find("turn_rate_dps"), std::string::npos);
}

}  // namespace
}  // namespace heli::world
