#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "core/rotation.h"

namespace heli {
namespace {

TEST(RotationTest, EulerRoundTripAndAxisMeaning) {
  // GIVEN yaw 30, pitch 10, roll -5 deg
  const Euler321 e{Rad(30), Rad(10), Rad(-5)};
  const Eigen::Quaterniond q = QuatFromEuler321(e);
  const Euler321 back = Euler321FromQuat(q);
  constexpr double kTol = 1e-12;  // exact up to round-off
  EXPECT_NEAR(back.psi, e.psi, kTol);
  EXPECT_NEAR(back.theta, e.theta, kTol);
  EXPECT_NEAR(back.phi, e.phi, kTol);
  // THEN pure yaw turns the nose (body x) from north towards east, pure pitch raises it
  const Eigen::Vector3d nose_yawed = QuatFromEuler321({Rad(90), 0, 0}) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(nose_yawed.y(), 1.0, kTol);
  const Eigen::Vector3d nose_pitched = QuatFromEuler321({0, Rad(30), 0}) * Eigen::Vector3d::UnitX();
  EXPECT_LT(nose_pitched.z(), 0.0);  // up is -down
}

TEST(RotationTest, WrapPi) {
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(WrapPi(3 * kPi / 2), -kPi / 2, kTol);
  EXPECT_NEAR(WrapPi(-kPi), kPi, kTol);
}

TEST(RngTest, SameStreamSameNumbersOtherStreamOtherNumbers) {
  Rng a = Rng::ForStream(7, "sim.imu.gyro");
  Rng b = Rng::ForStream(7, "sim.imu.gyro");
  Rng c = Rng::ForStream(7, "sim.imu.accel");
  Rng d = Rng::ForStream(8, "sim.imu.gyro");
  for (int i = 0; i < 100; ++i) {
    const double x = a.Gaussian();
    EXPECT_EQ(x, b.Gaussian());
    EXPECT_NE(x, c.Gaussian());
    EXPECT_NE(x, d.Gaussian());
  }
}

TEST(RngTest, GaussianHasUnitMomentsAndUniformIsInRange) {
  Rng rng = Rng::ForStream(1, "test");
  constexpr int kN = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.Gaussian();
    sum += x;
    sum_sq += x * x;
  }
  constexpr double kMomentTol = 0.01;  // ~4.5 standard errors at 2e5 samples
  EXPECT_NEAR(sum / kN, 0.0, kMomentTol);
  EXPECT_NEAR(sum_sq / kN, 1.0, kMomentTol);
  // and its tails are the normal's (a broken ziggurat layer shows here first)
  Rng tails = Rng::ForStream(2, "test.tails");
  constexpr int kTailN = 1000000;
  int beyond1 = 0, beyond2 = 0, beyond3 = 0;
  for (int i = 0; i < kTailN; ++i) {
    const double x = std::abs(tails.Gaussian());
    beyond1 += x > 1.0;
    beyond2 += x > 2.0;
    beyond3 += x > 3.0;
  }
  constexpr double kTailTol = 0.08;  // relative: 4 standard errors of the 3-sigma count (2700 +- 52)
  EXPECT_NEAR(beyond1 / (0.317311 * kTailN), 1.0, kTailTol);
  EXPECT_NEAR(beyond2 / (0.0455003 * kTailN), 1.0, kTailTol);
  EXPECT_NEAR(beyond3 / (0.0026998 * kTailN), 1.0, kTailTol);
  for (int i = 0; i < 1000; ++i) {
    const double u = rng.Uniform();
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

}  // namespace
}  // namespace heli
