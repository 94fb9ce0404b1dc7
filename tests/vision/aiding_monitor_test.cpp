// The aiding sensors' plausibility monitors, each against a constructed case it must catch and
// a nominal one it must not flag.
#include "vision/aiding_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.h"
#include "core/rotation.h"

namespace heli::vision {
namespace {

constexpr TimeUs kAltimeterPeriodUs = 40'000, kAhrsPeriodUs = 20'000, kImuPeriodUs = 5'000, kCycleUs = 40'000;

AltimeterSample Altimeter(TimeUs t_us, double range, bool valid = true) { return {t_us, range, valid}; }

AhrsSample Ahrs(TimeUs t_us, double phi, double theta, double psi) { return {t_us, phi, theta, psi, true}; }

// A helicopter turning at a steady yaw rate with a steady roll and pitch, sampled by perfect
// sensors (the gyros' rates are the Euler angles' through the 3-2-1 kinematics), or with
// `gyro_bias` added and each sensor's noise.
struct SteadyTurn {
  double phi{Rad(3.0)}, theta{Rad(2.0)}, psi_rate{Rad(10.0)};
  Eigen::Vector3d gyro_bias{Eigen::Vector3d::Zero()};
  Eigen::Vector3d accel_bias{Eigen::Vector3d::Zero()};
  double noise{0};  ///< 1: the default sensors' noise (gyro 4.4e-5 rad/s/sqrt(Hz), AHRS 0.05/0.2 deg)

  Eigen::Vector3d BodyRates() const {
    return {-psi_rate * std::sin(theta), psi_rate * std::sin(phi) * std::cos(theta),
            psi_rate * std::cos(phi) * std::cos(theta)};
  }
  // Feeds the monitor from t0 to t1 (the estimate's heading the true one at each cycle).
  void Fly(AidingMonitor& m, TimeUs t0_us, TimeUs t1_us, Rng& rng) const {
    for (TimeUs t = t0_us; t < t1_us; t += kImuPeriodUs) {
      const double psi = psi_rate * SecondsFromUs(t);
      ImuSample imu;
      imu.t_us = t;
      imu.valid = true;
      imu.omega_body = BodyRates() + gyro_bias + noise * 4.4e-5 * std::sqrt(200.0) * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
      // Turning on the spot: the specific force is gravity's reaction, in body axes.
      const Eigen::Quaterniond q = QuatFromEuler321({psi, theta, phi});
      imu.f_body = q.conjugate() * Eigen::Vector3d(0, 0, -9.80665) + accel_bias +
                   noise * 1e-3 * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
      m.OnImu(imu);
      if (t % kAhrsPeriodUs == 0) {
        m.OnAhrs(Ahrs(t, phi + noise * Rad(0.05) * rng.Gaussian(), theta + noise * Rad(0.05) * rng.Gaussian(),
                      WrapPi(psi + noise * Rad(0.2) * rng.Gaussian())));
      }
      // Its range follows the helicopter's small heave (never the same twice), with its noise.
      const double heave_m = 0.01 * std::sin(SecondsFromUs(t));
      if (t % kAltimeterPeriodUs == 0) m.OnAltimeter(Altimeter(t, 20.0 + heave_m + noise * 0.03 * rng.Gaussian()));
      if (t % kCycleUs == 0) {
        m.OnHeadingEstimate(t, WrapPi(psi + noise * Rad(0.05) * rng.Gaussian()));
        // The seed observer's velocity noise in hover (0.1 m/s).
        const Eigen::Vector3d v = noise * Eigen::Vector3d(0.1 * rng.Gaussian(), 0.1 * rng.Gaussian(), 0.03 * rng.Gaussian());
        m.OnVelocityEstimate(t, v, psi, true);
      }
    }
  }
};

TEST(AidingMonitorTest, AnAltimeterWithoutAValidReturnForItsTimeoutIsSilentUntilItReturns) {
  const MonitorParams p;  // 0.5 s
  AidingMonitor m(p);
  TimeUs t = 0;
  for (; t < 2'000'000; t += kAltimeterPeriodUs) m.OnAltimeter(Altimeter(t, 20.0 + 1e-3 * (t % 7)));
  EXPECT_EQ(m.Faults(t), 0u);
  // Invalid returns from here: 0.48 s after the last valid one not yet silent, 0.52 s after it is
  const TimeUs last_valid = t - kAltimeterPeriodUs;
  for (; t <= last_valid + 520'000; t += kAltimeterPeriodUs) m.OnAltimeter(Altimeter(t, 0.0, false));
  EXPECT_EQ(m.Faults(last_valid + 480'000) & kAltimeterSilent, 0u);
  EXPECT_NE(m.Faults(last_valid + 520'000) & kAltimeterSilent, 0u);
  m.OnAltimeter(Altimeter(last_valid + 560'000, 20.01));
  EXPECT_EQ(m.Faults(last_valid + 560'000) & kAltimeterSilent, 0u);
}

TEST(AidingMonitorTest, ARangeRepeatedToTheBitIsStuckAndLeftOut) {
  const MonitorParams p;  // 8 samples
  AidingMonitor m(p);
  for (int i = 0; i < 7; ++i) m.OnAltimeter(Altimeter(i * kAltimeterPeriodUs, 20.125));
  EXPECT_EQ(m.Faults(7 * kAltimeterPeriodUs), 0u);  // 7 alike: could still be chance
  EXPECT_TRUE(m.AcceptHeight());
  m.OnAltimeter(Altimeter(7 * kAltimeterPeriodUs, 20.125));
  EXPECT_NE(m.Faults(8 * kAltimeterPeriodUs) & kAltimeterStuck, 0u);
  EXPECT_FALSE(m.AcceptHeight());
  m.OnAltimeter(Altimeter(8 * kAltimeterPeriodUs, 20.126));
  EXPECT_EQ(m.Faults(9 * kAltimeterPeriodUs) & kAltimeterStuck, 0u);
}

TEST(AidingMonitorTest, AHeadingOutsideTheGateIsLeftOutAndInconsistentAfterFiveInARowUntil25Inside) {
  const MonitorParams p;
  AidingMonitor m(p);
  // Four outside, then inside: each of the four left out, the sensor never inconsistent
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(m.AcceptHeading(100.0, true));
  EXPECT_TRUE(m.AcceptHeading(1.0, true));
  EXPECT_EQ(m.Faults(0) & kHeadingInconsistent, 0u);
  // Five outside in a row: inconsistent; then even samples inside are left out until 25 are
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(m.AcceptHeading(100.0, true));
  EXPECT_NE(m.Faults(0) & kHeadingInconsistent, 0u);
  for (int i = 0; i < 24; ++i) EXPECT_FALSE(m.AcceptHeading(1.0, true)) << i;
  EXPECT_TRUE(m.AcceptHeading(1.0, true));
  EXPECT_EQ(m.Faults(0) & kHeadingInconsistent, 0u);
}

TEST(AidingMonitorTest, AHeadingTakenWithoutItsGateIsUsedHoweverFarOutButNotWhenFrozen) {
  // GIVEN a scene moving among itself (the estimate's heading turns with it): no gate
  AidingMonitor m{MonitorParams{}};
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(m.AcceptHeading(100.0, false));
  EXPECT_EQ(m.Faults(0) & kHeadingInconsistent, 0u);
  // AND a frozen heading is still left out
  for (int i = 0; i < 8; ++i) m.OnAhrs(Ahrs(i * kAhrsPeriodUs, Rad(1.0 + 0.01 * i), Rad(2.0), Rad(33.0)));
  EXPECT_FALSE(m.AcceptHeading(0.0, false));
}

TEST(AidingMonitorTest, AHeadingRepeatedToTheBitIsFrozen) {
  AidingMonitor m{MonitorParams{}};
  for (int i = 0; i < 8; ++i) m.OnAhrs(Ahrs(i * kAhrsPeriodUs, Rad(1.0 + 0.01 * i), Rad(2.0), Rad(33.0)));
  EXPECT_NE(m.Faults(8 * kAhrsPeriodUs) & kHeadingFrozen, 0u);
  EXPECT_FALSE(m.AcceptHeading(0.0, true));
}

TEST(AidingMonitorTest, PerfectSensorsInASteadyBankedTurnFlagNothing) {
  // GIVEN a 10 deg/s turn at 3 deg of roll and 2 of pitch: 0.35 deg/s of it in roll rate
  AidingMonitor m{MonitorParams{}};
  Rng rng(1);
  SteadyTurn{}.Fly(m, 0, 10'000'000, rng);
  EXPECT_EQ(m.Faults(10'000'000), 0u);
}

TEST(AidingMonitorTest, NoisySensorsInHoverFlagNothingOverTenMinutes) {
  AidingMonitor m{MonitorParams{}};
  Rng rng(7);
  SteadyTurn hover;
  hover.psi_rate = 0;
  hover.noise = 1;
  for (TimeUs t = 0; t < 600'000'000; t += 1'000'000) {
    hover.Fly(m, t, t + 1'000'000, rng);
    ASSERT_EQ(m.Faults(t + 1'000'000), 0u) << "at " << SecondsFromUs(t) << " s";
  }
}

TEST(AidingMonitorTest, AGyroBiasStepBeyondTheLimitIsFoundWithinTheWindowAndOneBelowIsNot) {
  // GIVEN the turn flown 4 s clean, then a 1.5 deg/s bias on the roll gyro, with noise
  const MonitorParams p;  // 2 s window, 1 deg/s
  Rng rng(3);
  SteadyTurn turn;
  turn.noise = 1;
  AidingMonitor m(p);
  turn.Fly(m, 0, 4'000'000, rng);
  ASSERT_EQ(m.Faults(4'000'000), 0u);
  turn.gyro_bias = Eigen::Vector3d(Rad(1.5), 0, 0);
  // THEN it is found once two thirds of the window hold it (1.5 x 2/3 = 1), within the window
  TimeUs found_us = -1;
  for (TimeUs t = 4'000'000; t < 7'000'000 && found_us < 0; t += kCycleUs) {
    turn.Fly(m, t, t + kCycleUs, rng);
    if (m.Faults(t + kCycleUs) & kGyroBias) found_us = t + kCycleUs;
  }
  ASSERT_GT(found_us, 0) << "never found";
  EXPECT_NEAR(SecondsFromUs(found_us) - 4.0, 2.0 * 2.0 / 3.0, 0.15);
  // AND a 0.5 deg/s bias on the yaw gyro is not (below the limit)
  AidingMonitor below(p);
  turn.gyro_bias = Eigen::Vector3d(0, 0, Rad(0.5));
  turn.Fly(below, 0, 10'000'000, rng);
  EXPECT_EQ(below.Faults(10'000'000) & kGyroBias, 0u);
}

TEST(AidingMonitorTest, AnAccelerometerBiasStepBeyondTheLimitIsFoundWithinItsWindowAndOneBelowIsNot) {
  // GIVEN the turn flown 6 s clean, then 0.3 m/s^2 on the x accelerometer, with noise
  const MonitorParams p;  // 5 s window, 0.15 m/s^2
  Rng rng(4);
  SteadyTurn turn;
  turn.noise = 1;
  AidingMonitor m(p);
  turn.Fly(m, 0, 6'000'000, rng);
  ASSERT_EQ(m.Faults(6'000'000), 0u);
  turn.accel_bias = Eigen::Vector3d(0.3, 0, 0);
  TimeUs found_us = -1;
  for (TimeUs t = 6'000'000; t < 12'000'000 && found_us < 0; t += kCycleUs) {
    turn.Fly(m, t, t + kCycleUs, rng);
    if (m.Faults(t + kCycleUs) & kAccelBias) found_us = t + kCycleUs;
  }
  // THEN it is found within the window (the least-squares slope of a ramp begun inside it)
  ASSERT_GT(found_us, 0) << "never found";
  EXPECT_LT(SecondsFromUs(found_us) - 6.0, 5.0);
  // AND 0.1 m/s^2 down is not, over 20 s
  AidingMonitor below(p);
  turn.accel_bias = Eigen::Vector3d(0, 0, 0.1);
  turn.Fly(below, 0, 20'000'000, rng);
  EXPECT_EQ(below.Faults(20'000'000) & kAccelBias, 0u);
}

TEST(AidingMonitorTest, FiveCyclesWithoutAFieldInTheLast25MakeTheCameraSilentUntilTheWindowHoldsNone) {
  AidingMonitor m{MonitorParams{}};
  // Every fifth cycle missing: 5 in a window of 25 only once 21 cycles have passed.
  for (int i = 0; i < 20; ++i) {
    m.OnField(i % 5 == 4 ? FieldArrival::kMissing : FieldArrival::kNew);
    EXPECT_EQ(m.Faults(i * kCycleUs) & kCameraSilent, 0u) << "cycle " << i;
  }
  for (int i = 20; i < 25; ++i) m.OnField(i % 5 == 4 ? FieldArrival::kMissing : FieldArrival::kNew);
  EXPECT_NE(m.Faults(25 * kCycleUs) & kCameraSilent, 0u);
  // Fields again: silent while a missing one is in the window (24 cycles after the last), then not.
  for (int i = 0; i < 24; ++i) {
    m.OnField(FieldArrival::kNew);
    EXPECT_NE(m.Faults((26 + i) * kCycleUs) & kCameraSilent, 0u) << "cycle " << i;
  }
  m.OnField(FieldArrival::kNew);
  EXPECT_EQ(m.Faults(51 * kCycleUs), 0u);
}

TEST(AidingMonitorTest, OneRepeatedFieldIsAFrozenCameraForAWindow) {
  AidingMonitor m{MonitorParams{}};
  for (int i = 0; i < 30; ++i) m.OnField(FieldArrival::kNew);
  EXPECT_EQ(m.Faults(0), 0u);
  m.OnField(FieldArrival::kStale);
  EXPECT_EQ(m.Faults(0), kCameraFrozen);
  for (int i = 0; i < 24; ++i) m.OnField(FieldArrival::kNew);
  EXPECT_EQ(m.Faults(0), kCameraFrozen);
  m.OnField(FieldArrival::kNew);
  EXPECT_EQ(m.Faults(0), 0u);
}

TEST(AidingMonitorTest, ABrightnessStepIsFoundOnTheSecondCycleBeyondTheLimitAndItsTemplatesRecaptured) {
  AidingMonitor m{MonitorParams{}};
  for (double r : {1.0, 1.1, 0.9, 1.25, 0.8}) m.OnBrightnessRatio(r);  // within x1.3: light changes
  EXPECT_EQ(m.Faults(0), 0u);
  m.OnBrightnessRatio(0.5);
  EXPECT_EQ(m.Faults(0), 0u);  // one cycle: not yet
  EXPECT_FALSE(m.RecaptureTemplate(0.5));
  m.OnBrightnessRatio(0.5);
  EXPECT_EQ(m.Faults(0), kCameraBrightness);
  EXPECT_TRUE(m.RecaptureTemplate(0.5));
  EXPECT_FALSE(m.RecaptureTemplate(1.0));  // one captured anew already
  // Recaptured, the ratios are 1 again: steady after two cycles.
  m.OnBrightnessRatio(1.0);
  EXPECT_EQ(m.Faults(0), kCameraBrightness);
  m.OnBrightnessRatio(1.0);
  EXPECT_EQ(m.Faults(0), 0u);
  // A step up the same way.
  m.OnBrightnessRatio(2.0);
  m.OnBrightnessRatio(2.0);
  EXPECT_EQ(m.Faults(0), kCameraBrightness);
}

TEST(MonitorParamsTest, ImpossibleValuesAreRefusedByName) {
  MonitorParams p;
  p.stuck_samples = 1;
  p.gyro_window_s = 0;
  p.camera_missing_cycles = 26;
  p.brightness_ratio_limit = 1.0;
  const auto problems = p.Validate();
  ASSERT_EQ(problems.size(), 4u);
  EXPECT_NE(problems[0].find("stuck_samples"), std::string::npos);
  EXPECT_NE(problems[1].find("gyro_window_s"), std::string::npos);
  EXPECT_NE(problems[2].find("camera_missing_cycles"), std::string::npos);
  EXPECT_NE(problems[3].find("brightness_ratio_limit"), std::string::npos);
}

}  // namespace
}  // namespace heli::vision
