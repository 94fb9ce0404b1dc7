#include "sim/sensors.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"

namespace heli::sim {
namespace {

const world::SeaSurface kFlat;  // calm: the ground at down = 0

TruthState Hovering(double height_m, double phi, double theta) {
  TruthState t;
  t.p_ned = Eigen::Vector3d(0, 0, -height_m);
  t.q_body_to_ned = QuatFromEuler321({0.3, theta, phi});
  t.f_specific_body = t.q_body_to_ned.conjugate() * Eigen::Vector3d(0, 0, -9.80665);
  return t;
}

TEST(AltimeterTest, SlantRangeAlongTheBodyDownAxis) {
  // GIVEN 20 m above flat ground, rolled 10 and pitched 5 deg
  const TruthState t = Hovering(20.0, Rad(10), Rad(5));
  // THEN the range along body z is h / (cos(theta) cos(phi)) (closed form)
  constexpr double kTol = 1e-9;
  EXPECT_NEAR(SlantRangeToGround(t), 20.0 / (std::cos(Rad(10)) * std::cos(Rad(5))), kTol);
}

TEST(AltimeterTest, OverWavesTheRangeEndsOnTheSurface) {
  // GIVEN 20 m above the mean sea surface of SS5, rolled 10 and pitched 5 deg, at t = 12.3 s
  world::SeaSpectrumParams ss5;
  ss5.significant_height_m = 3.25;
  ss5.peak_period_s = 9.7;
  const world::SeaSurface sea(ss5, 3);
  TruthState t = Hovering(20.0, Rad(10), Rad(5));
  t.t_us = 12'300'000;
  // THEN the point the range reaches along body z is on the water (its down is minus the
  // elevation there), and the range is not the flat sea's
  const double range = SlantRangeToSurface(t, sea);
  const Eigen::Vector3d p = t.p_ned + range * (t.q_body_to_ned * Eigen::Vector3d::UnitZ());
  constexpr double kOnTheSurface = 1e-8;  // [m], the fixed point's residual
  EXPECT_NEAR(p.z(), -sea.Elevation(p.head<2>(), 12.3), kOnTheSurface);
  EXPECT_GT(std::abs(range - SlantRangeToGround(t)), 0.01);
  // AND over a calm sea it is the flat ground's, bit for bit
  EXPECT_EQ(SlantRangeToSurface(t, kFlat), SlantRangeToGround(t));
}

TEST(AltimeterTest, NoiseFollowsFloorPlusProportionalModel) {
  AltimeterParams params;
  params.noise_floor_m = 0.05;
  params.noise_fraction = 0.01;
  AltimeterModel altimeter(params, 3);
  const TruthState t = Hovering(40.0, 0, 0);
  double sum = 0, sum_sq = 0;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) {
    const double e = altimeter.Sample(t, kFlat).range - 40.0;
    sum += e;
    sum_sq += e * e;
  }
  constexpr double kSigmaTol = 0.03;  // relative; 2e4 samples give 0.5 %
  EXPECT_NEAR(std::sqrt(sum_sq / kN) / (0.05 + 0.01 * 40.0), 1.0, kSigmaTol);
  EXPECT_NEAR(sum / kN, 0.0, 0.01);
}

TEST(AltimeterTest, DropoutsAndRangeLimitInvalidateSamples) {
  AltimeterParams params;
  params.dropout_probability = 0.2;
  AltimeterModel altimeter(params, 4);
  int invalid = 0;
  constexpr int kN = 10000;
  for (int i = 0; i < kN; ++i) invalid += !altimeter.Sample(Hovering(20, 0, 0), kFlat).valid;
  constexpr double kRateTol = 0.02;  // 5 standard errors at 1e4 samples
  EXPECT_NEAR(invalid / static_cast<double>(kN), 0.2, kRateTol);
  AltimeterModel limited(AltimeterParams{}, 4);
  EXPECT_FALSE(limited.Sample(Hovering(1000, 0, 0), kFlat).valid);
}

TEST(ImuTest, AtRestMeasuresGravityReactionWithQuantizedOutput) {
  // GIVEN an IMU with no noise but quantization and scale factor
  ImuParams params;
  params.gyro_noise_density = params.accel_noise_density = 0;
  params.gyro_bias_random_walk = params.accel_bias_random_walk = 0;
  params.gyro_turn_on_bias = params.accel_turn_on_bias = 0;
  params.accel_scale_factor_ppm = 0;
  params.accel_quantization = 0.01;
  ImuModel imu(params, 5, 200);
  const TruthState t = Hovering(20, 0, 0);
  const ImuSample s = imu.Sample(t);
  // THEN it reads one g up (the rotor's reaction), on the quantization grid
  constexpr double kTol = 0.005 + 1e-12;  // half a quantization step
  EXPECT_NEAR(s.f_body.z(), -9.80665, kTol);
  EXPECT_NEAR(std::remainder(s.f_body.z(), 0.01), 0.0, 1e-9);
  EXPECT_TRUE(s.valid);
}

TEST(ImuTest, LeverArmAddsTangentialAndCentripetalAcceleration) {
  // GIVEN an ideal IMU 1 m ahead of, 0.5 m right of and 0.3 m below the CG
  ImuParams params;
  params.gyro_noise_density = params.accel_noise_density = 0;
  params.gyro_bias_random_walk = params.accel_bias_random_walk = 0;
  params.gyro_turn_on_bias = params.accel_turn_on_bias = 0;
  params.gyro_scale_factor_ppm = params.accel_scale_factor_ppm = 0;
  params.gyro_quantization = params.accel_quantization = 0;
  params.p_imu_in_body = Eigen::Vector3d(1.0, 0.5, 0.3);
  ImuModel imu(params, 5, 200);
  // WHEN the body rolls at p = 0.2 rad/s and pitches up with q' = 1.5 rad/s^2
  TruthState t = Hovering(20, 0, 0);
  t.omega_body = Eigen::Vector3d(0.2, 0.0, 0.0);
  t.omega_dot_body = Eigen::Vector3d(0.0, 1.5, 0.0);
  const ImuSample s = imu.Sample(t);
  // THEN by components (hand-expanded): tangential q' x r = (q' r_z, 0, -q' r_x), centripetal
  // p x (p x r) = (0, -p^2 r_y, -p^2 r_z)
  const Eigen::Vector3d expected = t.f_specific_body + Eigen::Vector3d(1.5 * 0.3, -0.04 * 0.5, -1.5 * 1.0 - 0.04 * 0.3);
  EXPECT_NEAR((s.f_body - expected).norm(), 0.0, 1e-12);
}

TEST(ImuTest, GyroNoiseDensityGivesTheSampleSigma) {
  ImuParams params;
  params.gyro_turn_on_bias = 0;
  params.gyro_bias_random_walk = 0;
  params.gyro_scale_factor_ppm = 0;
  params.gyro_quantization = 0;
  constexpr double kRateHz = 200;
  ImuModel imu(params, 6, kRateHz);
  const TruthState t = Hovering(20, 0, 0);
  double sum_sq = 0;
  constexpr int kN = 20000;
  for (int i = 0; i < kN; ++i) sum_sq += std::pow(imu.Sample(t).omega_body.x(), 2);
  constexpr double kTol = 0.03;  // relative
  EXPECT_NEAR(std::sqrt(sum_sq / kN) / (params.gyro_noise_density * std::sqrt(kRateHz)), 1.0, kTol);
}

TEST(AhrsTest, LagIsFirstOrder) {
  // GIVEN a noise-free AHRS with a 0.1 s lag sampled at 50 Hz, and a 10 deg roll step
  AhrsParams params;
  params.roll_pitch_noise_deg = params.heading_noise_deg = 0;
  params.roll_pitch_bias_deg = params.heading_bias_deg = 0;
  params.lag_s = 0.1;
  AhrsModel ahrs(params, 7, 50);
  ahrs.Sample(Hovering(20, 0, 0));
  double phi = 0;
  for (int i = 0; i < 5; ++i) phi = ahrs.Sample(Hovering(20, Rad(10), 0)).phi;
  // THEN after 5 samples (one time constant) it shows 1 - 1/e of the step
  constexpr double kTol = 1e-9;  // exact discretization
  EXPECT_NEAR(phi, Rad(10) * (1 - std::exp(-1.0)), kTol);
}

TEST(SensorBiasTest, KnownBiasesAddToTheMeasurementsExactly) {
  // GIVEN noise-free, unscaled, unquantized sensors with no drawn biases and known ones set
  ImuParams imu;
  imu.gyro_noise_density = imu.gyro_turn_on_bias = imu.gyro_bias_random_walk = 0;
  imu.accel_noise_density = imu.accel_turn_on_bias = imu.accel_bias_random_walk = 0;
  imu.gyro_scale_factor_ppm = imu.accel_scale_factor_ppm = 0;
  imu.gyro_quantization = imu.accel_quantization = 0;
  imu.gyro_bias_rad_s = Eigen::Vector3d(1e-3, -2e-3, 3e-3);
  imu.accel_bias_mps2 = Eigen::Vector3d(0.05, 0.0, -0.1);
  AhrsParams ahrs;
  ahrs.roll_pitch_noise_deg = ahrs.heading_noise_deg = ahrs.roll_pitch_bias_deg = ahrs.heading_bias_deg = 0;
  ahrs.bias_deg = Eigen::Vector3d(0.5, -0.25, 2.0);
  AltimeterParams altimeter;
  altimeter.noise_floor_m = altimeter.noise_fraction = 0;
  altimeter.bias_m = -0.4;
  TruthState t = Hovering(30.0, Rad(4), Rad(-2));
  t.omega_body = Eigen::Vector3d(0.1, 0.0, -0.05);
  // WHEN each samples the truth
  const ImuSample i = ImuModel(imu, 5, 200).Sample(t);
  const AhrsSample a = AhrsModel(ahrs, 5, 50).Sample(t);
  const AltimeterSample r = AltimeterModel(altimeter, 5).Sample(t, kFlat);
  // THEN each reads the truth plus its bias
  constexpr double kTol = 1e-12;
  EXPECT_TRUE(i.omega_body.isApprox(t.omega_body + imu.gyro_bias_rad_s, kTol));
  EXPECT_TRUE(i.f_body.isApprox(t.f_specific_body + imu.accel_bias_mps2, kTol));
  EXPECT_NEAR(a.phi, Rad(4 + 0.5), kTol);
  EXPECT_NEAR(a.theta, Rad(-2 - 0.25), kTol);
  EXPECT_NEAR(a.psi, 0.3 + Rad(2.0), kTol);
  EXPECT_NEAR(r.range, SlantRangeToGround(t) - 0.4, kTol);
}

}  // namespace
}  // namespace heli::sim
