#include "vision/observer.h"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "core/rotation.h"

namespace heli::vision {
namespace {

StateVector HoverState() {
  StateVector x = StateVector::Zero();
  x[kNorth] = 1.2;
  x[kEast] = -0.4;
  x[kHeight] = 20.0;
  x[kHeading] = Rad(35);
  return x;
}

const TiltAngles kTilt{Rad(-2.9), Rad(2.2)};

TEST(ObserverTest, FeatureJacobianMatchesFiniteDifferences) {
  // GIVEN a hovering state and a ground feature in view
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  const StateVector x = HoverState();
  const Eigen::Vector3d feature(4.0, 2.5, 0.0);
  const auto p = ProjectFeature(x, kTilt, camera, k, feature);
  ASSERT_TRUE(p.has_value());
  ASSERT_TRUE(k.Contains(p->uv_px, 0));
  // THEN each column of H equals the central difference of the projection
  constexpr double kStep = 1e-6;
  constexpr double kTolPx = 1e-4;  // central differences of a smooth map, O(step^2) + round-off
  for (int i = 0; i < 8; ++i) {
    StateVector d = StateVector::Zero();
    d[i] = kStep;
    const Eigen::Vector2d fd =
        (ProjectFeature(x + d, kTilt, camera, k, feature)->uv_px - ProjectFeature(x - d, kTilt, camera, k, feature)->uv_px) /
        (2 * kStep);
    EXPECT_NEAR((fd - p->h.col(i)).norm(), 0.0, kTolPx) << "state " << i;
  }
}

TEST(ObserverTest, TiltJacobianMatchesFiniteDifferences) {
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  const StateVector x = HoverState();
  const Eigen::Vector3d feature(-3.0, 4.5, 0.0);
  const auto p = ProjectFeature(x, kTilt, camera, k, feature);
  constexpr double kStep = 1e-7;
  constexpr double kTolPx = 1e-3;  // central differences, px per rad
  for (int i = 0; i < 2; ++i) {
    TiltAngles plus = kTilt, minus = kTilt;
    (i == 0 ? plus.phi : plus.theta) += kStep;
    (i == 0 ? minus.phi : minus.theta) -= kStep;
    const Eigen::Vector2d fd = (ProjectFeature(x, plus, camera, k, feature)->uv_px -
                                ProjectFeature(x, minus, camera, k, feature)->uv_px) / (2 * kStep);
    EXPECT_NEAR((fd - p->h_tilt.col(i)).norm(), 0.0, kTolPx) << (i == 0 ? "roll" : "pitch");
  }
}

TEST(ObserverTest, GroundPointOfPixelInvertsProjection) {
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kOdd);
  const StateVector x = HoverState();
  const Eigen::Vector2d uv(100.5, 250.25);
  const auto ground = GroundPointOfPixel(x, kTilt, camera, k, uv);
  ASSERT_TRUE(ground.has_value());
  constexpr double kTolPx = 1e-9;  // exact geometry
  EXPECT_NEAR((ProjectFeature(x, kTilt, camera, k, *ground)->uv_px - uv).norm(), 0.0, kTolPx);
}

TEST(ObserverTest, ConvergesToTruthFromNoisyFeatureMeasurements) {
  // GIVEN features at known world points, a true state offset from the filter's start, and
  // pixel measurements with 0.3 px noise
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  StateVector truth = HoverState();
  ObserverParams params;
  StateVector x0 = truth;
  x0[kNorth] += 0.10;
  x0[kEast] -= 0.08;
  x0[kHeight] += 0.10;
  x0[kHeading] += Rad(0.3);
  Observer observer(params, x0, 0);
  std::mt19937 gen(5);
  std::normal_distribution<double> noise(0.0, 0.3);  // test data only, not simulation code
  const std::vector<Eigen::Vector3d> features = {{3, 2, 0}, {-4, 3, 0}, {5, -5, 0}, {-3, -4, 0}, {0, 6, 0}};
  // WHEN 50 cycles of 40 ms are filtered while the truth stands still
  for (int cycle = 1; cycle <= 50; ++cycle) {
    observer.Predict(cycle * 40000);
    std::vector<FeatureMeasurement> batch;
    for (const Eigen::Vector3d& f : features) {
      const Eigen::Vector2d z = ProjectFeature(truth, kTilt, camera, k, f)->uv_px + Eigen::Vector2d(noise(gen), noise(gen));
      batch.push_back({*ProjectFeature(observer.x(), kTilt, camera, k, f), z});
      ASSERT_LT(observer.FeatureNis(batch.back()), params.gate_chi2);
    }
    observer.UpdateFeatures(batch);
  }
  // THEN the estimate is within a centimetre-level band of the truth and inside its covariance
  constexpr double kPositionTol = 0.03;  // [m] 0.3 px at ~3 cm/px, averaged over 250 measurements
  EXPECT_NEAR(observer.x()[kNorth], truth[kNorth], kPositionTol);
  EXPECT_NEAR(observer.x()[kEast], truth[kEast], kPositionTol);
  EXPECT_NEAR(observer.x()[kHeight], truth[kHeight], kPositionTol);
  constexpr double kHeadingTol = 0.002;  // [rad]
  EXPECT_NEAR(observer.x()[kHeading], truth[kHeading], kHeadingTol);
  constexpr double kSigmas = 4.0;  // consistency: error within 4 sigma
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(std::abs(observer.x()[i] - truth[i]), kSigmas * std::sqrt(observer.p()(i, i)) + 1e-4) << i;
  }
}

TEST(ObserverTest, HeightAndHeadingMeasurementsPullTheState) {
  ObserverParams params;
  StateVector x0 = HoverState();
  Observer observer(params, x0, 0);
  for (int i = 1; i <= 100; ++i) {
    observer.Predict(i * 40000);
    observer.UpdateHeight(21.0);
    observer.UpdateHeading(x0[kHeading] + Rad(1.0));
  }
  constexpr double kTol = 0.02;  // converged to the repeated measurement
  EXPECT_NEAR(observer.x()[kHeight], 21.0, kTol);
  EXPECT_NEAR(observer.x()[kHeading], x0[kHeading] + Rad(1.0), kTol);
}

TEST(ObserverTest, OverAMovingSceneTheFeaturesCorrectOnlyTheHorizontalStates) {
  // GIVEN two extended observers with the same state, the features seen 0.8 px off their
  // prediction (water moving under them), and the height, heading and bias correlated with the
  // horizontal states by a prediction with the IMU
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  ObserverParams params;
  params.mode = "extended";
  Observer rigid(params, HoverState(), 0), moving(params, HoverState(), 0);
  const ImuSample imu{20000, Eigen::Vector3d(0.3, -0.2, -9.7), Eigen::Vector3d(0.01, 0.02, 0.03), true};
  for (Observer* o : {&rigid, &moving}) {
    o->PredictWithImu(imu, kTilt);
    o->Predict(40000);
  }
  std::vector<FeatureMeasurement> batch;
  for (const Eigen::Vector3d& f : {Eigen::Vector3d(3, 2, 0), Eigen::Vector3d(-4, 3, 0), Eigen::Vector3d(5, -5, 0)}) {
    const FeatureProjection predicted = *ProjectFeature(rigid.x(), kTilt, camera, k, f);
    batch.push_back({predicted, predicted.uv_px + Eigen::Vector2d(0.8, -0.5)});
  }
  const StateVector before = moving.x();
  const Eigen::Vector3d bias_before = moving.bias();
  const HorizontalSolution solved = moving.SolveFeatures(batch);
  // WHEN one takes them as over rigid ground and the other over a scene moving among itself
  rigid.UpdateFeatures(batch, FeatureScene::kRigid);
  moving.UpdateFeatures(batch, FeatureScene::kMovesAmongItself);
  // THEN over the moving scene the height, heading, their rates and the bias are as predicted
  for (const int i : {int{kHeight}, int{kHeading}, int{kHeightRate}, int{kHeadingRate}}) {
    EXPECT_EQ(moving.x()[i], before[i]) << "state " << i;
  }
  EXPECT_EQ(moving.bias(), bias_before);
  ASSERT_NE(rigid.x()[kHeight], before[kHeight]);  // (the rigid update does move the height)
  // AND north, east and their rates and covariance are the full update's (Schmidt: the gain's
  // rows of the corrected states unchanged), the position's change the closed-form solution's
  constexpr double kTol = 1e-9;
  for (const int i : {int{kNorth}, int{kEast}, int{kNorthRate}, int{kEastRate}}) {
    EXPECT_NEAR(moving.x()[i], rigid.x()[i], kTol) << "state " << i;
  }
  EXPECT_NEAR((moving.x().head<2>() - before.head<2>() - solved.dp_ne).norm(), 0.0, kTol);
  EXPECT_NEAR((moving.p().topLeftCorner<2, 2>() - solved.p_ne).norm(), 0.0, kTol);
  // AND what it did not correct keeps at least its predicted uncertainty
  EXPECT_GE(moving.p()(kHeight, kHeight), rigid.p()(kHeight, kHeight));
}

}  // namespace
}  // namespace heli::vision

namespace heli::vision {
namespace {

TEST(ExtendedObserverTest, ImuPropagationJacobianMatchesFiniteDifferences) {
  // GIVEN a moving state with a bias, a tilted attitude and a specific force
  FilterVector x = FilterVector::Zero();
  x.head<8>() = HoverState();
  x[kNorthRate] = 1.5;
  x[kEastRate] = -0.7;
  x[kHeightRate] = 0.3;
  x[kHeadingRate] = 0.2;
  x.tail<3>() = Eigen::Vector3d(0.05, -0.03, 0.02);
  const Eigen::Vector3d f_body(0.8, -0.4, -9.9);
  constexpr double kDt = 0.005;
  const FilterMatrix f = PropagateImuJacobian(x, f_body, kTilt, kDt);
  // THEN each column equals the central difference of the propagation
  constexpr double kStep = 1e-6;
  for (int i = 0; i < kFilterStates; ++i) {
    FilterVector d = FilterVector::Zero();
    d[i] = kStep;
    const FilterVector fd =
        (PropagateImu(x + d, f_body, kTilt, kDt) - PropagateImu(x - d, f_body, kTilt, kDt)) / (2 * kStep);
    EXPECT_LT((fd - f.col(i)).cwiseAbs().maxCoeff(), 1e-8) << "column " << i;
  }
  // AND a level, still hover with the force of gravity stays put
  FilterVector still = FilterVector::Zero();
  still[kHeight] = 20.0;
  EXPECT_LT((PropagateImu(still, Eigen::Vector3d(0, 0, -9.80665), TiltAngles{}, 1.0) - still).norm(), 1e-12);
}

TEST(ExtendedObserverTest, HeadingRateOfBodyRatesIsTheEulerKinematics) {
  // level: the yaw rate itself; rolled: the pitch rate's share; pitched: over cos theta
  EXPECT_NEAR(HeadingRateOfBodyRates({0.1, 0.2, 0.3}, TiltAngles{}), 0.3, 1e-15);
  const TiltAngles tilt{Rad(10), Rad(5)};
  EXPECT_NEAR(HeadingRateOfBodyRates({0.1, 0.2, 0.3}, tilt),
              (0.2 * std::sin(Rad(10)) + 0.3 * std::cos(Rad(10))) / std::cos(Rad(5)), 1e-15);
}

TEST(ExtendedObserverTest, EstimatesTheAccelerometerBiasFromTheFeatures) {
  // GIVEN a still hover, an accelerometer reading gravity plus a bias, and features at known
  // points measured with 0.3 px noise every 40 ms
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  const StateVector truth = HoverState();
  const Eigen::Vector3d bias(0.04, -0.03, 0.02);
  ObserverParams params;
  params.mode = "extended";
  Observer observer(params, truth, 0);
  const Eigen::Matrix3d r_body_to_ned = QuatFromEuler321({truth[kHeading], kTilt.theta, kTilt.phi}).toRotationMatrix();
  const Eigen::Vector3d f_true = r_body_to_ned.transpose() * Eigen::Vector3d(0, 0, -9.80665);
  std::mt19937 gen(9);
  std::normal_distribution<double> noise(0.0, 0.3);  // test data only
  const std::vector<Eigen::Vector3d> features = {{3, 2, 0}, {-4, 3, 0}, {5, -5, 0}, {-3, -4, 0}, {0, 6, 0}};
  // WHEN 60 s are filtered, the IMU at 200 Hz, images at 25 Hz, the radar height each image
  for (int cycle = 1; cycle <= 1500; ++cycle) {
    for (int i = 1; i <= 8; ++i) {
      ImuSample s;
      s.t_us = (cycle - 1) * 40000 + i * 5000;
      s.f_body = f_true + bias;
      s.valid = true;
      observer.PredictWithImu(s, kTilt);
    }
    observer.Predict(cycle * 40000);
    observer.UpdateHeight(truth[kHeight]);
    std::vector<FeatureMeasurement> batch;
    for (const Eigen::Vector3d& f : features) {
      const Eigen::Vector2d z = ProjectFeature(truth, kTilt, camera, k, f)->uv_px + Eigen::Vector2d(noise(gen), noise(gen));
      batch.push_back({*ProjectFeature(observer.x(), kTilt, camera, k, f), z});
    }
    observer.UpdateFeatures(batch);
  }
  // THEN the bias is found (its effect in NED: what holds the estimate still) and the state
  // stays on the truth
  const Eigen::Vector3d bias_ned = r_body_to_ned * (observer.bias() - bias);
  EXPECT_LT(bias_ned.head<2>().norm(), 0.003) << observer.bias().transpose();
  EXPECT_LT(std::abs(bias_ned.z()), 0.003) << observer.bias().transpose();
  EXPECT_NEAR(observer.x()[kNorth], truth[kNorth], 0.02);
  EXPECT_NEAR(observer.x()[kEast], truth[kEast], 0.02);
  EXPECT_LT(observer.x().segment<3>(kNorthRate).norm(), 0.02);
}

}  // namespace
}  // namespace heli::vision

namespace heli::vision {
namespace {

TEST(SeaSurfaceStatesTest, TheTransitionIsTheResonatorsExponentialAndItsNoiseVanLoans) {
  // GIVEN the resonator x'' = -w^2 x - 2 zeta w x' + n, n white of the intensity that makes its
  // stationary standard deviation sigma (4 zeta w^3 sigma^2, from the Lyapunov equation)
  constexpr double kSigma = 0.22, kTp = 7.5, kZeta = 0.25, kDt = 0.04;
  const double w = 2 * std::numbers::pi / kTp;
  Eigen::Matrix2d a;
  a << 0, 1, -w * w, -2 * kZeta * w;
  const double intensity = 4 * kZeta * w * w * w * kSigma * kSigma;
  // WHEN its transition over dt is taken in closed form
  const SurfaceTransition t = SeaSurfaceTransition(kSigma, kTp, kZeta, kDt);
  // THEN F is exp(A dt), and Q is Van Loan's: exp of [[-A, G G^T], [0, A^T]] dt gives F^-1 Q
  const Eigen::Matrix2d f = (a * kDt).exp();
  EXPECT_LT((t.f - f).norm(), 1e-12);
  Eigen::Matrix4d van_loan = Eigen::Matrix4d::Zero();
  van_loan.topLeftCorner<2, 2>() = -a;
  van_loan(1, 3) = intensity;
  van_loan.bottomRightCorner<2, 2>() = a.transpose();
  const Eigen::Matrix4d e = (van_loan * kDt).exp();
  const Eigen::Matrix2d q = e.bottomRightCorner<2, 2>().transpose() * e.topRightCorner<2, 2>();
  EXPECT_LT((t.q - q).norm(), 1e-10 * q.norm() + 1e-15);
  // AND over a long time it forgets: the noise is the stationary covariance diag(sigma^2, w^2 sigma^2)
  const SurfaceTransition forgotten = SeaSurfaceTransition(kSigma, kTp, kZeta, 1e3);
  EXPECT_NEAR(forgotten.q(0, 0), kSigma * kSigma, 1e-12);
  EXPECT_NEAR(forgotten.q(1, 1), w * w * kSigma * kSigma, 1e-12);
  EXPECT_NEAR(forgotten.q(0, 1), 0.0, 1e-12);
}

// The extended observer hovering at 20 m above the mean sea with the IMU reading a still hover,
// the radar altimeter ranging to a swell of standard deviation `swell_sigma_m` (three
// components about Tp 7.5 s) with 0.1 m of noise at 10 Hz for 120 s: the height's RMS error
// against the truth over the last 60 s.
struct SwellRun {
  double error_rms_m;  ///< the height's against the truth over the last 60 s
  double sigma_m;      ///< the filter's own 1-sigma of it at the end
};
SwellRun HeightErrorOverASwell(double model_sigma_m, double swell_sigma_m) {
  ObserverParams params;
  params.mode = "extended";
  params.sea_elevation_sigma_m = model_sigma_m;
  StateVector x0 = HoverState();
  Observer observer(params, x0, 0);
  std::mt19937 gen(7);
  std::normal_distribution<double> noise(0.0, 0.1);  // test data only, not simulation code
  const double periods[3] = {6.5, 7.5, 8.7}, phases[3] = {0.3, 2.1, 4.4};
  const double amplitude = swell_sigma_m * std::sqrt(2.0 / 3.0);  // three sines of equal share
  const TiltAngles level{0.0, 0.0};
  double sum_sq = 0;
  int n = 0;
  for (int i = 1; i <= 12000; ++i) {  // the IMU at 100 Hz, the altimeter at 10 Hz
    const TimeUs t_us = i * 10'000;
    const double t = SecondsFromUs(t_us);
    observer.PredictWithImu(ImuSample{t_us, Eigen::Vector3d(0, 0, -kStandardGravity), Eigen::Vector3d::Zero(), true},
                            level);
    if (i % 10 != 0) continue;
    double elevation = 0;
    for (int c = 0; c < 3; ++c) elevation += amplitude * std::sin(2 * std::numbers::pi * t / periods[c] + phases[c]);
    observer.UpdateHeight(x0[kHeight] - elevation + noise(gen));
    if (t > 60) sum_sq += std::pow(observer.x()[kHeight] - x0[kHeight], 2), ++n;
  }
  return {std::sqrt(sum_sq / n), std::sqrt(observer.p()(kHeight, kHeight))};
}

TEST(SeaSurfaceStatesTest, OverASwellTheHeightIsAboveTheMeanSurfaceNotTheWaves) {
  // GIVEN a swell of 0.22 m standard deviation (SS3) under the altimeter
  // WHEN the observer knows the sea, and when it does not
  const SwellRun with_sea = HeightErrorOverASwell(0.22, 0.22);
  const SwellRun over_land = HeightErrorOverASwell(0.0, 0.22);
  const SwellRun calm = HeightErrorOverASwell(0.22, 0.0);
  std::printf("height error over a swell: with the sea %.4f m (filter's sigma %.4f), without %.4f m, calm %.4f m\n",
              with_sea.error_rms_m, with_sea.sigma_m, over_land.error_rms_m, calm.error_rms_m);
  // THEN without the sea's states the height follows the waves (their 0.22 m, and the bias
  // they pull more), with them it stays nearer the mean surface: the error under half of that,
  // and within the filter's own sigma (the IMU's noise over a wave period sets it: measured
  // 0.11 m against 0.30 m, sigma 0.19 m)
  EXPECT_GT(over_land.error_rms_m, 0.2);
  EXPECT_LT(with_sea.error_rms_m, 0.5 * over_land.error_rms_m);
  EXPECT_LT(with_sea.error_rms_m, with_sea.sigma_m);
  // AND over a calm sea it is as good
  EXPECT_LT(calm.error_rms_m, with_sea.sigma_m);
}

}  // namespace
}  // namespace heli::vision
