#include "vision/integrity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "core/rotation.h"

namespace heli::vision {
namespace {

StateVector HoverState() {
  StateVector x = StateVector::Zero();
  x[kNorth] = 1.0;
  x[kEast] = -2.0;
  x[kHeight] = 20.0;
  x[kHeading] = Rad(20);
  return x;
}

const TiltAngles kLevel{0.0, 0.0};

// Eight ground features spread over the view, two in each quadrant.
std::vector<Eigen::Vector3d> Features() {
  std::vector<Eigen::Vector3d> out;
  for (const double n : {-6.0, -2.5, 2.5, 6.0}) {
    for (const double e : {-4.0, 4.0}) out.emplace_back(1.0 + n, -2.0 + e + 0.3 * n, 0.0);
  }
  return out;
}

// The features seen from the true state x_true, predicted from the observer's, with pixel noise.
std::vector<FeatureMeasurement> Measure(const Observer& observer, const StateVector& x_true, std::mt19937& rng,
                                        double noise_px) {
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  std::normal_distribution<double> noise(0.0, noise_px);
  std::vector<FeatureMeasurement> out;
  for (const Eigen::Vector3d& f : Features()) {
    const auto predicted = ProjectFeature(observer.x(), kLevel, camera, k, f);
    const auto seen = ProjectFeature(x_true, kLevel, camera, k, f);
    out.push_back({*predicted, seen->uv_px + Eigen::Vector2d(noise(rng), noise(rng))});
  }
  return out;
}

const Eigen::Vector2d kCentre(0.5 * 755, 0.5 * 287);

// An observer after 4 s of tracking the eight features (its covariance settled), predicted to
// the next image.
Observer SettledObserver() {
  const ObserverParams params;
  Observer observer(params, HoverState(), 0);
  std::mt19937 rng(1);
  for (TimeUs t = 40000; t <= 4000000; t += 40000) {
    observer.Predict(t);
    observer.UpdateFeatures(Measure(observer, HoverState(), rng, params.pixel_noise_px));
  }
  observer.Predict(4040000);
  return observer;
}

TEST(IntegrityTest, AxisMultipleBoundsATwoDimensionalNormalError) {
  // GIVEN a correlated 2-D normal error and the multiple for p = 1 %
  EXPECT_NEAR(AxisMultiple(std::exp(-0.5 * 9.0)), 3.0, 1e-12);  // the closed form: P(chi2_2 > k^2) = exp(-k^2/2)
  EXPECT_EQ(AxisMultiple(1.0), 0.0);
  Eigen::Matrix2d p;
  p << 0.04, 0.015, 0.015, 0.01;
  const Eigen::Matrix2d l = p.llt().matrixL();
  const double bound = AxisMultiple(0.01) * MajorSigma(p);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  int beyond = 0;
  constexpr int kDraws = 200000;
  for (int i = 0; i < kDraws; ++i) beyond += (l * Eigen::Vector2d(n(rng), n(rng))).norm() > bound;
  // THEN the error's norm passes the bound no more often than p (4 sigma of the binomial above)
  EXPECT_LE(beyond, 0.01 * kDraws + 4 * std::sqrt(0.01 * kDraws));
  // ... and the major axis is the larger eigenvalue's
  EXPECT_NEAR(MajorSigma(p), std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(p).eigenvalues().maxCoeff()),
              1e-12);
}

TEST(IntegrityTest, SolveFeaturesIsTheUpdateWithoutMakingIt) {
  // GIVEN an observer and eight measurements of a state 0.2 m off
  Observer observer = SettledObserver();
  StateVector x_true = observer.x();
  x_true[kNorth] += 0.2;
  std::mt19937 rng(5);
  const auto m = Measure(observer, x_true, rng, 0.35);
  const HorizontalSolution solved = observer.SolveFeatures(m);
  const StateVector before = observer.x();
  // WHEN the update is made
  observer.UpdateFeatures(m);
  // THEN its position change and covariance are what the solution said (Joseph form there)
  EXPECT_NEAR((observer.x().head<2>() - before.head<2>() - solved.dp_ne).norm(), 0.0, 1e-9);
  EXPECT_NEAR((observer.p().topLeftCorner<2, 2>() - solved.p_ne).norm(), 0.0, 1e-9);
  EXPECT_EQ(observer.SolveFeatures({}).dp_ne, Eigen::Vector2d::Zero());
}

TEST(IntegrityTest, NominalMeasurementsAreNotExcluded) {
  // GIVEN 300 cycles of noise-only measurements (12 hypotheses each at 1e-5)
  const IntegrityParams params;
  std::mt19937 rng(11);
  for (int i = 0; i < 300; ++i) {
    const Observer observer = SettledObserver();
    const SnapshotCheck check = CheckSnapshot(observer, Measure(observer, observer.x(), rng, 0.35), {}, kCentre, Eigen::Matrix2d::Zero(), params);
    // THEN nothing is found, and the HPL is finite and within the alert limit
    ASSERT_TRUE(check.excluded.empty()) << "cycle " << i;
    EXPECT_GT(check.hpl_m, 0.0);
    EXPECT_LT(check.hpl_m, params.alert_limit_m);
  }
}

TEST(IntegrityTest, APhotometricallyUnstableMatchWidensTheProtectionLevelByItsPrior) {
  // GIVEN noise-only measurements, all flagged unstable by the photometric monitor (the
  // single-feature hypotheses alone: no image halves)
  IntegrityParams params;
  params.region_min_features = 1000;
  std::mt19937 rng(5);
  const Observer observer = SettledObserver();
  const auto m = Measure(observer, observer.x(), rng, 0.35);
  std::vector<bool> unstable(m.size(), false);
  const SnapshotCheck plain = CheckSnapshot(observer, m, unstable, kCentre, Eigen::Matrix2d::Zero(), params);
  unstable.assign(m.size(), true);
  const SnapshotCheck flagged = CheckSnapshot(observer, m, unstable, kCentre, Eigen::Matrix2d::Zero(), params);
  // THEN they are still used (nothing excluded), and the bound grows, but no more than the
  // missed-detection multiple does (1e-2 against 1e-4: sqrt(-2 ln(p / prior)), p the risk per feature)
  EXPECT_TRUE(flagged.excluded.empty());
  EXPECT_GT(flagged.hpl_m, plain.hpl_m);
  const double risk = params.integrity_risk / 4 / static_cast<double>(m.size());
  const double ratio = AxisMultiple(risk / params.unstable_feature_fault_probability) /
                       AxisMultiple(risk / params.feature_fault_probability);
  EXPECT_LT(flagged.hpl_m, ratio * plain.hpl_m);
}

TEST(IntegrityTest, ASingleWrongMatchIsExcluded) {
  // GIVEN one feature matched 4 px off (a wrong match among repeated texture)
  const IntegrityParams params;
  std::mt19937 rng(7);
  const Observer observer = SettledObserver();
  auto m = Measure(observer, observer.x(), rng, 0.35);
  m[5].uv_px += Eigen::Vector2d(3.0, -2.5);
  const SnapshotCheck check = CheckSnapshot(observer, m, {}, kCentre, Eigen::Matrix2d::Zero(), params);
  // THEN it alone is left out
  ASSERT_EQ(check.excluded.size(), 1u);
  EXPECT_EQ(check.excluded[0], 5u);
  EXPECT_EQ(check.reasons, kIntegrityFeatureExcluded);
}

TEST(IntegrityTest, AnImageHalfMovingTogetherIsExcluded) {
  // GIVEN the features left of the image's centre all shifted by 2.5 px together (a vehicle, a
  // shadow's edge), each within the innovation gate alone
  const IntegrityParams params;
  std::mt19937 rng(9);
  const Observer observer = SettledObserver();
  auto m = Measure(observer, observer.x(), rng, 0.35);
  std::vector<size_t> left;
  for (size_t i = 0; i < m.size(); ++i) {
    if (m[i].uv_px.x() < kCentre.x()) {
      m[i].uv_px += Eigen::Vector2d(2.5, 0.0);
      left.push_back(i);
      EXPECT_LT(observer.FeatureNis(m[i]), ObserverParams{}.gate_chi2);
    }
  }
  ASSERT_GE(left.size(), 2u);
  const SnapshotCheck check = CheckSnapshot(observer, m, {}, kCentre, Eigen::Matrix2d::Zero(), params);
  // THEN that half is left out
  EXPECT_EQ(check.reasons, kIntegrityRegionExcluded);
  EXPECT_EQ(check.excluded, left);
}

// A hover seen by the integrity monitor: the IMU at rest at 200 Hz, the AHRS level, and at
// 25 Hz an estimate that drifts at `drift_mps` north from `drift_from_s` on (a scene moving
// under the helicopter), its accelerometers biased by `bias_mps2` north from `bias_from_s`.
struct HoverRun {
  double drift_mps{0}, drift_from_s{1e9};
  double bias_mps2{0}, bias_from_s{1e9};
  double untrusted_from_s{1e9};  ///< the accelerometers' monitor finds them biased from then on
  double exclusions_from_s{1e9};  ///< every 10th estimate has a feature excluded from then on (not rigid)
  double duration_s{30};
  std::vector<IntegrityFinding> findings;
  std::vector<bool> moves_among_itself;  ///< SceneMovesAmongItself after each
  std::vector<double> errors_m;  ///< the estimate's true error at each
};

void Fly(HoverRun& run) {
  const IntegrityParams params;
  IntegrityMonitor monitor(params, 20.0);
  std::mt19937 rng(13);
  std::normal_distribution<double> noise(0.0, 0.01);
  StateMatrix p = StateMatrix::Zero();
  p.diagonal() << 0.014 * 0.014, 0.014 * 0.014, 0.01, 1e-5, 0.185 * 0.185, 0.185 * 0.185, 0.01, 1e-4;
  AhrsSample ahrs;
  ahrs.valid = true;
  for (TimeUs t = 0; t <= UsFromSeconds(run.duration_s); t += 5000) {
    const double t_s = SecondsFromUs(t);
    ImuSample imu;
    imu.t_us = t;
    imu.valid = true;
    imu.f_body = Eigen::Vector3d(t_s >= run.bias_from_s ? run.bias_mps2 : 0.0, 0.0, -kStandardGravity);
    ahrs.t_us = t;
    monitor.OnAhrs(ahrs);
    monitor.OnImu(imu);
    if (t % 40000 != 0) continue;
    StateVector x = StateVector::Zero();
    const double error = run.drift_mps * std::max(0.0, t_s - run.drift_from_s);
    x[kNorth] = error + noise(rng);
    x[kEast] = noise(rng);
    x[kHeight] = 20;
    const bool trusted = t_s < run.untrusted_from_s;
    SnapshotCheck snapshot;
    if (t_s >= run.exclusions_from_s && (t / 40000) % 10 == 0) snapshot.reasons = kIntegrityFeatureExcluded;
    run.findings.push_back(monitor.Judge(t, x, p, Eigen::Matrix2d::Zero(), NavStatus::kTracking, snapshot, trusted));
    run.moves_among_itself.push_back(monitor.SceneMovesAmongItself(t));
    run.errors_m.push_back(std::hypot(x[kNorth], x[kEast]));
  }
}

TEST(IntegrityMonitorTest, ANominalHoverIsUsableAndCovered) {
  HoverRun run;
  Fly(run);
  for (size_t i = 0; i < run.findings.size(); ++i) {
    const IntegrityFinding& f = run.findings[i];
    ASSERT_EQ(f.status, Integrity::kUsable) << "estimate " << i << " reasons " << f.reasons;
    EXPECT_LT(f.hpl_m, IntegrityParams{}.alert_limit_m);
    EXPECT_GT(f.hpl_m, run.errors_m[i]);
  }
}

TEST(IntegrityMonitorTest, TheSceneMovingIsFoundBeforeTheErrorReachesTheAlertLimit) {
  // GIVEN the features start to move at 1.25 m/s (ripples on water) 10 s into a hover
  HoverRun run;
  run.drift_mps = 1.25, run.drift_from_s = 10.0;
  Fly(run);
  // THEN every estimate is covered by its HPL or unusable, it is found (unusable, scene_moves)
  // while the error is still below the alert limit, and it stays found
  std::optional<size_t> found;
  for (size_t i = 0; i < run.findings.size(); ++i) {
    const IntegrityFinding& f = run.findings[i];
    if (f.status != Integrity::kUnusable) { EXPECT_GT(f.hpl_m, run.errors_m[i]) << "estimate " << i; }
    if (!found && f.status == Integrity::kUnusable) found = i;
    if (found) {
      ASSERT_EQ(f.status, Integrity::kUnusable) << "estimate " << i;
      EXPECT_TRUE(f.reasons & kIntegritySceneMoves);
    }
  }
  ASSERT_TRUE(found.has_value());
  EXPECT_LT(run.errors_m[*found], 0.5);
}

TEST(IntegrityMonitorTest, AnAccelerometerBiasStepIsNotTakenForTheScene) {
  // GIVEN a 0.05 m/s^2 bias step (beyond the 0.03 allowed for) while the scene holds still
  HoverRun run;
  run.bias_mps2 = 0.05, run.bias_from_s = 10.0;
  Fly(run);
  // THEN the estimate stays usable
  for (const IntegrityFinding& f : run.findings) ASSERT_EQ(f.status, Integrity::kUsable) << f.reasons;
}

TEST(IntegrityMonitorTest, AStepOfTheSceneIsNotBlamedOnTheAccelerometersAfterwards) {
  // GIVEN the scene found moving at 10 s, and 5 s later the accelerometers' own monitor, which
  // judges their velocity against the estimate's, takes the step for their bias
  HoverRun run;
  run.drift_mps = 1.25, run.drift_from_s = 10.0, run.untrusted_from_s = 15.0;
  Fly(run);
  // THEN the estimate stays unusable for the scene: a solution from a window ago sees no
  // lasting difference, so the step was the scene's
  for (size_t i = 15 * 25 + 1; i < run.findings.size(); ++i) {
    ASSERT_EQ(run.findings[i].status, Integrity::kUnusable) << "estimate " << i;
    EXPECT_TRUE(run.findings[i].reasons & kIntegritySceneMoves);
  }
}

TEST(IntegrityMonitorTest, AnAccelerometerBiasFoundByItsMonitorClearsTheSceneFinding) {
  // GIVEN a 0.5 m/s^2 bias step at 10 s over a still scene: taken first for the scene moving,
  // then found by the accelerometers' monitor at 12.5 s
  HoverRun run;
  run.bias_mps2 = 0.5, run.bias_from_s = 10.0, run.untrusted_from_s = 12.5;
  Fly(run);
  bool found = false;
  for (size_t i = 10 * 25; i < 12 * 25; ++i) found = found || (run.findings[i].reasons & kIntegritySceneMoves);
  EXPECT_TRUE(found);
  // THEN once they are found, the still, rigid scene is not blamed: no inertial check, degraded
  for (size_t i = 13 * 25; i < run.findings.size(); ++i) {
    ASSERT_EQ(run.findings[i].status, Integrity::kDegraded) << "estimate " << i;
    EXPECT_EQ(run.findings[i].reasons, kIntegrityNoInertialCheck);
  }
}

TEST(IntegrityMonitorTest, OnlyAMovingSceneThatIsNotRigidMovesAmongItself) {
  // GIVEN water under the helicopter from 10 s (found moving), its features now and then
  // excluded from 5 s on (not one rigid body): it moves among itself once found
  HoverRun water;
  water.drift_mps = 1.25, water.drift_from_s = 10.0, water.exclusions_from_s = 5.0;
  Fly(water);
  // AND the same drift with no exclusion (a rigid scene: one body moving) does not; nor a
  // nominal hover with exclusions (a still scene with wrong matches)
  HoverRun rigid;
  rigid.drift_mps = 1.25, rigid.drift_from_s = 10.0;
  Fly(rigid);
  HoverRun still;
  still.exclusions_from_s = 5.0;
  Fly(still);
  for (size_t i = 0; i < water.findings.size(); ++i) {
    const bool found = (water.findings[i].reasons & kIntegritySceneMoves) != 0;
    EXPECT_EQ(water.moves_among_itself[i], found) << "estimate " << i;
    EXPECT_FALSE(rigid.moves_among_itself[i]) << "estimate " << i;
    EXPECT_FALSE(still.moves_among_itself[i]) << "estimate " << i;
  }
  EXPECT_TRUE(water.moves_among_itself.back());
}

TEST(IntegrityMonitorTest, WithoutTrustedAccelerometersThereIsNoInertialCheck) {
  const IntegrityParams params;
  IntegrityMonitor monitor(params, 20.0);
  StateMatrix p = StateMatrix::Identity() * 1e-4;
  const IntegrityFinding f = monitor.Judge(0, StateVector::Zero(), p, Eigen::Matrix2d::Zero(), NavStatus::kTracking, {}, false);
  EXPECT_EQ(f.status, Integrity::kDegraded);
  EXPECT_EQ(f.reasons, kIntegrityNoInertialCheck);
  // ... a lost estimate is unusable, a coasted one degraded
  EXPECT_EQ(monitor.Judge(40000, StateVector::Zero(), p, Eigen::Matrix2d::Zero(), NavStatus::kLost, {}, true).status, Integrity::kUnusable);
  EXPECT_TRUE(monitor.Judge(80000, StateVector::Zero(), p, Eigen::Matrix2d::Zero(), NavStatus::kCoasting, {}, true).reasons & kIntegrityCoasting);
}

TEST(IntegrityParamsTest, ValidatesItsRanges) {
  IntegrityParams p;
  EXPECT_TRUE(p.Validate().empty());
  p.integrity_risk = 0;
  p.inertial_reference_max_s = 0.5;
  const auto problems = p.Validate();
  ASSERT_EQ(problems.size(), 2u);
}

}  // namespace
}  // namespace heli::vision
