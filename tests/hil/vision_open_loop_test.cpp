// The vision sensor open loop: fields rendered along prescribed trajectories (the truth known
// exactly), the attitude reference and radar altimeter sampled from the same truth through
// their models (noise and turn-on biases), the estimate compared with the truth at each
// field's exposure. No controller: what is measured is vision's own error through hover, a
// 90 deg yaw turn, a climb, a translation and occluders.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>

#include "core/rotation.h"
#include "hil/simulation.h"
#include "scenes/lazy_field.h"
#include "scenes/objects.h"
#include "scenes/renderer.h"
#include "sim/sensors.h"
#include "vision/vision_sensor.h"
#include "../scenes/scene_test_util.h"

namespace heli::hil {
namespace {

constexpr double kVisionPeriodS = 0.04;  // the paper's 40 ms cycle
constexpr double kExposureS = 0.002;
constexpr std::uint64_t kSeed = 3;

// The prescribed motion: the CG's position and the attitude at time t.
struct Motion {
  std::function<Eigen::Vector3d(double)> p_ned;
  std::function<double(double)> psi{[](double) { return 0.0; }};
  Eigen::Vector2d tilt_rad{Eigen::Vector2d::Zero()};  ///< roll, pitch (held)
};

// The truth at t, its velocity, acceleration, specific force and body rates by central
// differences of the motion (what the IMU model samples).
TruthState TruthAt(const Motion& m, double t_s) {
  constexpr double kStepS = 1e-3;
  TruthState truth;
  truth.t_us = UsFromSeconds(t_s);
  truth.p_ned = m.p_ned(t_s);
  truth.q_body_to_ned = QuatFromEuler321({m.psi(t_s), m.tilt_rad.y(), m.tilt_rad.x()});
  truth.v_ned = (m.p_ned(t_s + kStepS) - m.p_ned(t_s - kStepS)) / (2 * kStepS);
  truth.a_ned = (m.p_ned(t_s + kStepS) - 2.0 * truth.p_ned + m.p_ned(t_s - kStepS)) / (kStepS * kStepS);
  truth.f_specific_body = truth.q_body_to_ned.conjugate() * (truth.a_ned - Eigen::Vector3d(0, 0, 9.80665));
  truth.omega_body = Eigen::Vector3d(0, 0, (m.psi(t_s + kStepS) - m.psi(t_s - kStepS)) / (2 * kStepS));
  return truth;
}

struct OpenLoopRun {
  std::vector<double> t_s, error_m;  // horizontal estimate error per cycle
  std::vector<int> used;             // features used per cycle
  std::vector<Eigen::Vector2d> p_ne;         // the estimate ...
  std::vector<Eigen::Matrix2d> p_ne_cov;     // ... and its covariance [m^2]
  std::vector<double> target_error_m;  // moving-target mode: relative position error (-1: not seen)
  std::vector<double> target_velocity_error_mps;
  int target_fixes{0};               // moving-target mode: fields in which the square was found
  int placed{0};                     // features placed
  int recalled{0};                   // lost features found again (cycles x features)
  int max_tracked{0};                // features held after a cycle, at most
  double min_new_spacing_px{1e9};    // of a new feature from those held in its cycle
  std::vector<NavEstimate> navs;     // every cycle's estimate ...
  std::vector<std::vector<vision::FeatureReport>> reports;  // ... and its features' reports
  double pixels_drawn_share{1};      // drawn as the vision sensor asked: the share of the fields' pixels
  double max_used_mean_nis{0};       // the largest quality (mean NIS) of a feature that updated the estimate
  double ErrorMax(double from_s = 0, double to_s = 1e9) const {
    double m = 0;
    for (size_t i = 0; i < t_s.size(); ++i) {
      if (t_s[i] >= from_s && t_s[i] <= to_s) m = std::max(m, error_m[i]);
    }
    return m;
  }
  double ErrorRms() const {
    double sum = 0;
    for (const double e : error_m) sum += e * e;
    return std::sqrt(sum / static_cast<double>(error_m.size()));
  }
  // First time at or after from_s with features in use.
  double FirstUsedAfter(double from_s) const {
    for (size_t i = 0; i < t_s.size(); ++i) {
      if (t_s[i] >= from_s && used[i] > 0) return t_s[i];
    }
    return 1e9;
  }
  // The step of the estimate into cycle i, normalized by the covariance it stepped from: the
  // chi-square (2 dof) of a correction the filter's own uncertainty accounts for.
  double StepNis(size_t i) const {
    const Eigen::Vector2d step = p_ne[i] - p_ne[i - 1];
    return step.dot(p_ne_cov[i - 1].ldlt().solve(step));
  }
  size_t IndexAt(double t) const {
    return static_cast<size_t>(std::lower_bound(t_s.begin(), t_s.end(), t - 1e-9) - t_s.begin());
  }
  int MinUsed(double from_s, double to_s) const {
    int m = 1 << 30;
    for (size_t i = 0; i < t_s.size(); ++i) {
      if (t_s[i] >= from_s && t_s[i] <= to_s) m = std::min(m, used[i]);
    }
    return m;
  }
};

// Vision cycles every 40 ms over `duration_s`, each on an even field exposed over the last
// 2 ms before it (as the loop: 50 fields/s, vision on every other one), the default camera.
// `lazy_fill`: each field drawn as the vision sensor asks for it, the rest of it that value
// (none: drawn whole).
OpenLoopRun RunOpenLoop(const Motion& motion, double duration_s, const scenes::SceneParams& scene = {},
                        const vision::VisionParams& params = {},
                        std::optional<std::uint8_t> lazy_fill = std::nullopt) {
  const CameraGeometry camera;
  const auto renderer = scenes::Renderer::Create(scene, camera, kSeed, scenes::RenderBackend::kSoftware,
                                                 scenes::CameraEffects{});
  vision::VisionSensor sensor(params, camera, motion.p_ned(0).head<2>());
  sim::AhrsModel ahrs(sim::AhrsParams{}, kSeed, 1.0 / kVisionPeriodS);
  sim::AltimeterModel altimeter(sim::AltimeterParams{}, kSeed);
  const world::SeaSurface sea = world::MakeSea(scene.waves, kSeed);
  constexpr double kImuPeriodS = 0.005;  // 200 Hz
  sim::ImuModel imu(sim::ImuParams{}, kSeed, 1.0 / kImuPeriodS);
  double next_imu_s = kImuPeriodS;
  OpenLoopRun run;
  double pixels_drawn = 0, pixels = 0;
  for (double t = kVisionPeriodS; t <= duration_s + 1e-9; t += kVisionPeriodS) {
    for (; next_imu_s <= t + 1e-9; next_imu_s += kImuPeriodS) sensor.OnImu(imu.Sample(TruthAt(motion, next_imu_s)));
    const TimeUs end_us = UsFromSeconds(t), start_us = end_us - UsFromSeconds(kExposureS);
    const TruthState start = TruthAt(motion, SecondsFromUs(start_us)), end = TruthAt(motion, t);
    const TruthState mid = TruthAt(motion, SecondsFromUs((start_us + end_us) / 2));
    sensor.OnAhrs(ahrs.Sample(mid));
    sensor.OnAltimeter(altimeter.Sample(mid, sea));
    const scenes::FieldExposure exposure{
        scenes::ExposureMotion{CameraPoseOf(start, camera), CameraPoseOf(end, camera)}, FieldParity::kEven, start_us,
        end_us};
    Image field;
    NavEstimate nav;
    if (lazy_fill) {
      scenes::LazyField lazy(*renderer, exposure, *lazy_fill);
      nav = sensor.ProcessField(lazy);
      pixels_drawn += static_cast<double>(lazy.pixels_drawn());
      field = lazy.TakeImage();
    } else {
      field = renderer->RenderField(exposure);
      nav = sensor.ProcessField(field);
    }
    pixels += static_cast<double>(field.width) * field.height;
    run.navs.push_back(nav);
    run.reports.push_back(sensor.reports());
    run.t_s.push_back(t);
    run.error_m.push_back((nav.p_ne - mid.p_ned.head<2>()).norm());
    run.used.push_back(nav.features_used);
    run.target_fixes += nav.target.status == TargetStatus::kTracking;
    if (!scene.objects.empty()) {
      const scenes::ObjectPose target = scenes::PoseAt(scene.objects.front(), sea, SecondsFromUs(field.t_us()));
      const scenes::ObjectPose later = scenes::PoseAt(scene.objects.front(), sea, SecondsFromUs(field.t_us()) + 1e-3);
      const Eigen::Vector2d v_true = (later.p_ned - target.p_ned).head<2>() / 1e-3;
      const bool seen = nav.target.status == TargetStatus::kTracking;
      run.target_error_m.push_back(seen ? (nav.target.p_ne_from_target - (mid.p_ned - target.p_ned).head<2>()).norm() : -1);
      run.target_velocity_error_mps.push_back(seen ? (nav.target.v_target_ne - v_true).norm() : -1);
    }
    run.p_ne.push_back(nav.p_ne);
    run.p_ne_cov.push_back(nav.covariance.topLeftCorner<2, 2>());
    run.max_tracked = std::max(run.max_tracked, nav.features_tracked);
    for (const vision::FeatureReport& r : sensor.reports()) {
      run.recalled += r.status == vision::FeatureStatus::kRecalled;
      if (r.status == vision::FeatureStatus::kNew) {
        for (const vision::FeatureReport& held : sensor.reports()) {
          const bool was_held = held.status == vision::FeatureStatus::kTracked ||
                                held.status == vision::FeatureStatus::kMissed ||
                                held.status == vision::FeatureStatus::kRecalled;
          if (was_held) run.min_new_spacing_px = std::min(run.min_new_spacing_px, (held.measured_uv_px - r.measured_uv_px).norm());
        }
      }
      run.placed += r.status == vision::FeatureStatus::kNew;
      if (r.status == vision::FeatureStatus::kTracked) run.max_used_mean_nis = std::max(run.max_used_mean_nis, r.mean_nis);
    }
  }
  if (lazy_fill) run.pixels_drawn_share = pixels_drawn / pixels;
  return run;
}

Eigen::Vector3d At20m(double) { return {2.0, -1.0, -20.0}; }

// A shade from `side` covering `fraction` from start_s to end_s (0.25 s ramps).
scenes::SceneParams Occluded(const std::string& side, double fraction, double start_s, double end_s, double soft_px) {
  scenes::SceneParams scene;
  scenes::ImageOccluderParams o;
  o.side = side;
  o.fraction = fraction;
  o.start_s = start_s;
  o.end_s = end_s;
  o.ramp_s = 0.25;
  o.edge_softness_px = soft_px;
  o.radiance = 0.08;
  scene.image_occluders = {o};
  return scene;
}

TEST(VisionOpenLoopTest, HoverHoldsTheEstimateOnTheTruth) {
  const OpenLoopRun run = RunOpenLoop({At20m}, 8.0);
  // measured 0.021 m rms, 0.045 max: the AHRS tilt noise (0.05 deg at 20 m: 1.7 cm) dominates
  EXPECT_LT(run.ErrorRms(), 0.05);
  EXPECT_LT(run.ErrorMax(), 0.1);
  EXPECT_GE(run.MinUsed(1.0, 8.0), 6);
}

TEST(VisionOpenLoopTest, YawTurnOf90DegAt15DegPerSecond) {
  Motion m{At20m, [](double t) { return Rad(15.0) * std::clamp(t - 1.0, 0.0, 6.0); }};
  const OpenLoopRun run = RunOpenLoop(m, 9.0);
  EXPECT_LT(run.ErrorMax(), 0.15);  // measured 0.063 m
  EXPECT_GE(run.MinUsed(1.0, 9.0), 6) << "templates turn with the view: features survive the turn";
}

TEST(VisionOpenLoopTest, ClimbOf10mAt1mPerSecond) {
  Motion m{[](double t) { return Eigen::Vector3d(2.0, -1.0, -20.0 - std::clamp(t - 1.0, 0.0, 10.0)); }};
  const OpenLoopRun run = RunOpenLoop(m, 12.0);
  EXPECT_LT(run.ErrorMax(), 0.15);  // measured 0.059 m
  EXPECT_GE(run.MinUsed(1.0, 12.0), 4);
}

// The photometric monitor's peak and margin tests switched off: what flags a match unstable is
// then the template-change check alone.
vision::VisionParams TemplateCheckOnly() {
  vision::VisionParams p;
  p.photometric.peak_drop_min = 0.99;
  p.photometric.margin_drop_min = 1.99;
  return p;
}

bool AnyPhotometricFlag(const OpenLoopRun& run) {
  return std::any_of(run.navs.begin(), run.navs.end(),
                     [](const NavEstimate& n) { return (n.integrity_reasons & kIntegrityPhotometric) != 0; });
}

// Up from 20 to 30 m and down to 15 m at 2 m/s: patches refreshed at every 10 % of scale.
double HeightOfClimbAndDescent(double t) {
  return 20.0 + 2.0 * std::clamp(t - 1.0, 0.0, 5.0) - 2.0 * std::clamp(t - 7.0, 0.0, 7.5);
}

TEST(VisionOpenLoopTest, RefreshedPatchesStayOnTheirGroundThroughHeightChanges) {
  // GIVEN a climb and a descent, each feature's patch captured anew where its first patch is
  // found (not where the estimate predicts it: there it would take on the height's error)
  const OpenLoopRun run = RunOpenLoop(
      {[](double t) { return Eigen::Vector3d(2.0, -1.0, -HeightOfClimbAndDescent(t)); }}, 16.0, {}, TemplateCheckOnly());
  // THEN the estimate stays on the truth (measured 0.077 m max; 0.079 refreshed at the predicted
  // pixel: in this short climb the height's error stays small. Over the closed-loop
  // altitude_change scenario it is not: there the error was 0.128 m max, 0.080 m RMS, and is
  // 0.062 and 0.024 m now, which its criterion holds)
  EXPECT_LT(run.ErrorMax(), 0.1);
  EXPECT_GE(run.MinUsed(1.0, 16.0), 4);
  // AND on rigid ground every first patch is found where its feature is predicted: no match flagged
  EXPECT_FALSE(AnyPhotometricFlag(run));
}

TEST(VisionOpenLoopTest, TemplateChangeCheckDoesNotFlagRigidGroundInAYawTurn) {
  Motion m{At20m, [](double t) { return Rad(15.0) * std::clamp(t - 1.0, 0.0, 6.0); }};
  EXPECT_FALSE(AnyPhotometricFlag(RunOpenLoop(m, 9.0, {}, TemplateCheckOnly())));
}

// North at 2 m/s from 3 s, reached at 1 m/s^2 from 1 s: 20 m of ground pass under the camera.
double NorthOfTranslation(double t) {
  const double accelerating = std::clamp(t - 1.0, 0.0, 2.0), cruising = std::clamp(t - 3.0, 0.0, 8.0);
  return 0.5 * accelerating * accelerating + 2.0 * cruising;
}

TEST(VisionOpenLoopTest, TranslationAt2mPerSecond) {
  Motion m{[](double t) { return Eigen::Vector3d(2.0 + NorthOfTranslation(t), -1.0, -20.0); }};
  const OpenLoopRun run = RunOpenLoop(m, 11.0);
  // features pass through the view in ~8 s: the map is renewed all the time, and each new
  // feature inherits the estimate's error then (visual odometry: the error grows with distance)
  EXPECT_LT(run.ErrorMax(), 0.15);  // measured 0.051 m after 20 m
  EXPECT_GE(run.MinUsed(1.0, 11.0), 4);
}

TEST(VisionOpenLoopTest, HalfTheImageCoveredFromEitherSide) {
  for (const std::string side : {"left", "right"}) {
    const OpenLoopRun run = RunOpenLoop({At20m}, 9.0, Occluded(side, 0.5, 2.0, 7.0, 30.0));
    EXPECT_LT(run.ErrorMax(), 0.1) << side;  // measured 0.045 m
    EXPECT_GE(run.MinUsed(1.0, 9.0), 2) << side << ": the other half keeps features";
  }
}

TEST(VisionOpenLoopTest, TotalCoverFor2sCoastsAndReacquiresWithin1s) {
  // fully covered from 2.25 s to 4.25 s (hard edge), gone at 4.5 s
  const OpenLoopRun run = RunOpenLoop({At20m}, 8.0, Occluded("left", 1.0, 2.0, 4.5, 0.0));
  EXPECT_EQ(run.MinUsed(2.3, 4.2), 0) << "nothing to see";
  const double back_s = run.FirstUsedAfter(4.25);
  EXPECT_LT(back_s - 4.5, 1.0) << "re-acquired within 1 s of the shade leaving";
  // coasting on the last velocity estimate for 2 s (the constant-velocity model has nothing
  // else to go on), ...
  EXPECT_LT(run.ErrorMax(), 1.0);  // measured 0.16 m
  // ... then the lost features are found again: the estimate steps back onto the truth by no
  // more than its covariance allowed (chi-square 2 dof, 99.9 %) ...
  const size_t back = run.IndexAt(back_s);
  for (size_t i = back; i < back + 5; ++i) EXPECT_LT(run.StepNis(i), 13.8) << "at " << run.t_s[i] << " s";
  // ... and holds it as before the cover, not where coasting had taken it
  EXPECT_LT(run.ErrorMax(back_s + 0.2, 8.0), 0.06);  // measured 0.032 m (0.28 m before the cover left)
  EXPECT_GT(run.recalled, 0);
  EXPECT_LE(run.max_tracked, 8) << "recalled features take the places of new ones, not more";
  EXPECT_GE(run.min_new_spacing_px, 59.0) << "new features keep 60 px from every held one, recalled included";
}

TEST(VisionOpenLoopTest, AMapThatCannotBeFoundAgainDoesNotDelayReacquisition) {
  // GIVEN the 2 s total cover, during which the helicopter slides 2 m east unseen: the lost
  // features are now 70 px from where coasting predicts them, beyond the recall search
  const auto slide = [](double t) { return Eigen::Vector3d(2.0, -1.0 + std::clamp(t - 2.25, 0.0, 2.0), -20.0); };
  const OpenLoopRun run = RunOpenLoop({slide}, 8.0, Occluded("left", 1.0, 2.0, 4.5, 0.0));
  // THEN new features are placed once the wait for the map is over, well inside 1 s (measured
  // 0.34 s after the shade left; the estimate stays 2.2 m off: nothing seen could tell it)
  EXPECT_LT(run.FirstUsedAfter(4.25) - 4.5, 1.0);
  EXPECT_GE(run.MinUsed(5.5, 8.0), 4);
  EXPECT_EQ(run.recalled, 0) << "nothing of the old map matched where it is not";
}

TEST(VisionOpenLoopTest, ExtendedModeCoastsThroughATotalCoverOnTheImu) {
  // GIVEN the 2 s total cover above, with the helicopter drifting east at 0.5 m/s
  Motion m{[](double t) { return Eigen::Vector3d(2.0, -1.0 + 0.5 * t, -20.0); }};
  const scenes::SceneParams scene = Occluded("left", 1.0, 2.0, 4.5, 0.0);
  // WHEN seen in the seed mode and in the extended one
  vision::VisionParams extended_params;
  extended_params.observer.mode = "extended";
  const OpenLoopRun seed = RunOpenLoop(m, 8.0, scene);
  const OpenLoopRun extended = RunOpenLoop(m, 8.0, scene, extended_params);
  // THEN the IMU-driven prediction coasts closer to the truth (it knows the velocity from the
  // accelerometers integrated since, not from the last images alone)
  std::printf("coast error max: seed %.3f m, extended %.3f m; hover rms seed %.4f extended %.4f\n", seed.ErrorMax(),
              extended.ErrorMax(), seed.ErrorRms(), extended.ErrorRms());
  EXPECT_LT(extended.ErrorMax(), seed.ErrorMax());  // measured 0.094 m against 0.174 m
  EXPECT_LT(extended.ErrorMax(2.0, 4.6), 0.15);
  EXPECT_LT(extended.FirstUsedAfter(4.25) - 4.5, 1.0);
}

TEST(VisionOpenLoopTest, FeatureQualityAndAmbiguityRejectOnlyBadFeatures) {
  // Hovering, every feature's innovations are consistent: none is dropped for its history ...
  const OpenLoopRun consistent = RunOpenLoop({At20m}, 6.0);
  EXPECT_EQ(consistent.placed, 8);
  EXPECT_LT(consistent.max_used_mean_nis, 3.0);  // measured 1.8 (the filter's mean NIS is ~1.1)
  // ... but a bound below what consistent features show drops the worse half and replaces them
  vision::VisionParams strict;
  strict.tracking.quality_max_mean_nis = 1.1;
  const OpenLoopRun dropped = RunOpenLoop({At20m}, 6.0, {}, strict);
  EXPECT_GT(dropped.placed, 8) << "dropped features are replaced";
  // A match whose second peak comes close to its peak is ambiguous: on grass at 20 m the second
  // peak (the best other local maximum) is ~0.31 of the peak (median; 0.60 at most, hover's
  // features.csv), so a bound at 0.31 turns half the matches into misses
  vision::VisionParams unambiguous;
  unambiguous.tracking.max_second_peak_ratio = 0.31;
  EXPECT_GT(RunOpenLoop({At20m}, 6.0, {}, unambiguous).placed, 8);
}

// Down from 3 m (the camera 2 m over the grass, 1 m below the CG) at 0.5 m/s to 1.5 m, held
// for 1 s, and back up: the camera from 2 m to 0.5 m, nearer than its lens is sharp (0.7 m).
double HeightOfDipToTheSkids(double t) {
  return 3.0 - 0.5 * std::clamp(t - 1.0, 0.0, 3.0) + 0.5 * std::clamp(t - 5.0, 0.0, 3.0);
}

TEST(VisionOpenLoopTest, TracksDownToTheLensNearLimitAndNotNearer) {
  const OpenLoopRun run = RunOpenLoop({[](double t) { return Eigen::Vector3d(2.0, -1.0, -HeightOfDipToTheSkids(t)); }}, 9.0);
  // Down to 0.8 m the magnified grass's correlation peaks are broad, not ambiguous: tracked
  // (before the second peak was a local maximum, its flank tripped the ambiguity test below 0.95 m)
  EXPECT_GE(run.MinUsed(1.0, 3.4), 4);
  EXPECT_LT(run.ErrorMax(0.0, 3.4), 0.05);
  // Nearer than 0.6 m (the height estimate 0.1 m to spare): not looked at, and said why
  EXPECT_EQ(run.MinUsed(3.8, 5.2), 0);
  for (size_t i = run.IndexAt(3.8); i < run.IndexAt(5.2); ++i) {
    EXPECT_TRUE(run.navs[i].integrity_reasons & kIntegrityOutOfRange) << "at " << run.t_s[i] << " s";
    EXPECT_TRUE(run.reports[i].empty()) << "at " << run.t_s[i] << " s";
  }
  // Back up through it, the features are found again
  EXPECT_LT(run.FirstUsedAfter(5.2), 6.8);
  EXPECT_GE(run.MinUsed(7.5, 9.0), 4);
}

// The moving-target scene with the car and its square driving straight at `speed_mps` on
// `heading_deg`, passing under the start point at t = 2 s.
scenes::SceneParams DrivingCar(double heading_deg, double speed_mps) {
  scenes::SceneParams scene = scenes::test_util::LoadSceneFile("moving_target");
  const Eigen::Vector2d v = speed_mps * Eigen::Vector2d(std::cos(Rad(heading_deg)), std::sin(Rad(heading_deg)));
  for (auto* trajectory : {&scene.objects.front().trajectory, &scene.boxes.front().trajectory}) {
    trajectory->kind = "drift";
    trajectory->heading_deg = heading_deg;
    trajectory->velocity_ne_mps = v;
    trajectory->centre_ne_m = Eigen::Vector2d(2.0, -1.0) - 2.0 * v;
  }
  return scene;
}

TEST(VisionOpenLoopTest, MovingTargetFoundAndTrackedAtAnyOrientation) {
  for (const double heading_deg : {37.0, 80.0}) {
    // GIVEN the car driving under the hovering helicopter at 1 m/s (in view for ~12 s)
    const scenes::SceneParams scene = DrivingCar(heading_deg, 1.0);
    vision::VisionParams params;
    params.target.enabled = true;
    const OpenLoopRun run = RunOpenLoop({At20m}, 6.0, scene, params);
    // THEN the square is found in the first field and followed in every one (measured: rms
    // 0.036 m, max 0.063 m; the car's velocity within 0.04 m/s after 2 s)
    int seen = 0;
    double sum_sq = 0, max = 0, v_max = 0;
    for (size_t i = 0; i < run.t_s.size(); ++i) {
      if (run.target_error_m[i] < 0) continue;
      ++seen;
      sum_sq += run.target_error_m[i] * run.target_error_m[i];
      max = std::max(max, run.target_error_m[i]);
      if (run.t_s[i] > 2.0) v_max = std::max(v_max, run.target_velocity_error_mps[i]);
    }
    EXPECT_EQ(seen, static_cast<int>(run.t_s.size())) << heading_deg;
    std::printf("heading %.0f: target relative error rms %.3f max %.3f m, velocity error max %.3f m/s\n", heading_deg,
                std::sqrt(sum_sq / seen), max, v_max);
    EXPECT_LT(std::sqrt(sum_sq / seen), 0.05) << heading_deg;
    EXPECT_LT(max, 0.15) << heading_deg;
    EXPECT_LT(v_max, 0.1) << heading_deg;
  }
}

TEST(VisionOpenLoopTest, MovingTargetModeFindsNoSquareInGrass) {
  // the grass's darkest spots score 1.6 at most, the square 12 to 90 (the bound is 4)
  vision::VisionParams params;
  params.target.enabled = true;
  EXPECT_EQ(RunOpenLoop({At20m}, 3.0, {}, params).target_fixes, 0);
}

}  // namespace
}  // namespace heli::hil

namespace heli::hil {
namespace {

// Every output of two runs of the vision sensor, bit for bit: the estimates and each cycle's
// feature reports.
void ExpectSameOutputs(const OpenLoopRun& a, const OpenLoopRun& b) {
  ASSERT_EQ(a.navs.size(), b.navs.size());
  for (size_t i = 0; i < a.navs.size(); ++i) {
    const NavEstimate &x = a.navs[i], &y = b.navs[i];
    SCOPED_TRACE("cycle at t = " + std::to_string(a.t_s[i]) + " s");
    EXPECT_EQ(x.p_ne, y.p_ne);
    EXPECT_EQ(x.v_ne, y.v_ne);
    EXPECT_EQ(x.height, y.height);
    EXPECT_EQ(x.psi, y.psi);
    EXPECT_EQ(x.covariance, y.covariance);
    EXPECT_EQ(x.features_used, y.features_used);
    EXPECT_EQ(x.features_tracked, y.features_tracked);
    EXPECT_EQ(x.status, y.status);
    EXPECT_EQ(x.hpl_m, y.hpl_m);
    EXPECT_EQ(x.integrity, y.integrity);
    EXPECT_EQ(x.integrity_reasons, y.integrity_reasons);
    EXPECT_EQ(x.target.status, y.target.status);
    EXPECT_EQ(x.target.p_ne_from_target, y.target.p_ne_from_target);
    EXPECT_EQ(x.target.score, y.target.score);
    ASSERT_EQ(a.reports[i].size(), b.reports[i].size());
    for (size_t n = 0; n < a.reports[i].size(); ++n) {
      const vision::FeatureReport &r = a.reports[i][n], &q = b.reports[i][n];
      EXPECT_EQ(r.id, q.id);
      EXPECT_EQ(r.status, q.status);
      EXPECT_EQ(r.predicted_uv_px, q.predicted_uv_px);
      EXPECT_EQ(r.measured_uv_px, q.measured_uv_px);
      EXPECT_EQ(r.peak, q.peak);
      EXPECT_EQ(r.second_peak, q.second_peak);
      EXPECT_EQ(r.nis, q.nis);
      EXPECT_EQ(r.mean_nis, q.mean_nis);
    }
  }
}

// The undrawn pixels poisoned black and white: had the vision sensor read one pixel it did
// not ask for, a correlation, a patch or an extraction would differ from the whole field's.
void ExpectReadsOnlyWhatItAsks(const Motion& motion, double duration_s, const scenes::SceneParams& scene = {},
                               const vision::VisionParams& params = {}) {
  const OpenLoopRun whole = RunOpenLoop(motion, duration_s, scene, params);
  const OpenLoopRun black = RunOpenLoop(motion, duration_s, scene, params, 0);
  const OpenLoopRun white = RunOpenLoop(motion, duration_s, scene, params, 255);
  ExpectSameOutputs(whole, black);
  ExpectSameOutputs(whole, white);
  EXPECT_LT(black.pixels_drawn_share, 1.0);  // some of it was left undrawn
}

TEST(VisionOpenLoopTest, WindowedFieldsReadNothingBeyondTheirWindowsInAYawTurn) {
  // Tracking, templates warped and patches refreshed as the view turns; new features placed.
  ExpectReadsOnlyWhatItAsks({At20m, [](double t) { return Rad(15.0) * std::clamp(t - 0.5, 0.0, 3.0); }}, 4.0);
}

TEST(VisionOpenLoopTest, WindowedFieldsReadNothingBeyondTheirWindowsThroughATotalCover) {
  // Features lost, sought again over their wide recall windows, the whole field extracted.
  ExpectReadsOnlyWhatItAsks({At20m}, 4.5, Occluded("left", 1.0, 1.0, 2.5, 0.0));
}

TEST(VisionOpenLoopTest, WindowedFieldsReadNothingBeyondTheirWindowsTrackingTheTarget) {
  // The moving target acquired over the whole field, then tracked in its region (the car
  // blurred by its motion).
  vision::VisionParams params;
  params.target.enabled = true;
  const scenes::SceneParams scene = DrivingCar(37.0, 1.0);
  EXPECT_GT(RunOpenLoop({At20m}, 2.0, scene, params, 0).target_fixes, 10);
  ExpectReadsOnlyWhatItAsks({At20m}, 2.0, scene, params);
}

}  // namespace
}  // namespace heli::hil
