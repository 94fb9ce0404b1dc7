// The vision sensor's cycle: the aiding sensors, the field's stages in order, the estimate and its
// monitors. The stages are in feature_tracking.cpp, template_change.cpp and feature_map.cpp.
#include "vision/vision_sensor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "core/check.h"
#include "core/config.h"
#include "core/rotation.h"
#include "vision/search_geometry.h"
#include "vision/vision_image.h"

namespace heli::vision {
namespace {

// Whether the ground along the optical axis is nearer than the lens's near limit (flat ground at
// the estimated height): the field is out of focus there.
bool NearerThanFocus(const StateVector& x, const TiltAngles& tilt, const CameraGeometry& camera) {
  const CameraPoseEstimate pose = CameraPoseFromState(x, tilt, camera);
  const double axis_down = pose.r_cam_to_ned.col(2).z();
  const double height_m = -pose.p_cam_ned.z();
  return axis_down > 0 && height_m < camera.near_limit_m * axis_down;
}

}  // namespace

bool TrackingParams::Takes(const NccMatch& m) const {
  const bool ambiguous = m.second_peak >= max_second_peak_ratio * m.peak;
  return m.valid && m.peak >= min_peak && !ambiguous;
}

std::vector<std::string> TrackingParams::Validate() const {
  config::Problems p;
  p.Require(target_features >= 1 && target_features <= 256, "target_features", "must be in 1..256");
  p.Require(min_peak > 0 && min_peak < 1, "min_peak", "must be in (0, 1)");
  p.Require(max_second_peak_ratio > 0 && max_second_peak_ratio <= 1, "max_second_peak_ratio", "must be in (0, 1]");
  p.Require(quality_memory_cycles >= 1, "quality_memory_cycles", "must be >= 1");
  p.Require(quality_max_mean_nis > 0, "quality_max_mean_nis", "must be > 0");
  p.Require(quality_min_matches >= 1, "quality_min_matches", "must be >= 1");
  p.Require(recall_s >= 0, "recall_s", "must be >= 0 (0: lost features are forgotten)");
  p.Require(recall_max_search_px >= 1 && recall_max_search_px <= 200, "recall_max_search_px", "must be in 1..200");
  p.Require(placement_position_sigma_m > 0, "placement_position_sigma_m", "must be > 0");
  p.Require(recall_wait_s >= 0, "recall_wait_s", "must be >= 0");
  p.Require(max_misses >= 0, "max_misses", "must be >= 0");
  p.Require(new_feature_spacing_px >= 0, "new_feature_spacing_px", "must be >= 0");
  p.Require(lost_after_s > 0, "lost_after_s", "must be > 0");
  p.Require(placement_height_sigma_m > 0, "placement_height_sigma_m", "must be > 0");
  p.Require(patch_refresh_rotation_deg > 0 && patch_refresh_rotation_deg <= 90, "patch_refresh_rotation_deg",
            "must be in (0, 90] deg");
  p.Require(patch_refresh_scale > 0 && patch_refresh_scale <= 0.5, "patch_refresh_scale", "must be in (0, 0.5]");
  p.Require(patch_refresh_min_peak > 0 && patch_refresh_min_peak < 1, "patch_refresh_min_peak",
            "must be in (0, 1)");
  p.Require(reference_check_s > 0, "reference_check_s", "must be > 0");
  p.Require(reference_max_magnification >= 1, "reference_max_magnification", "must be >= 1");
  return p.Take();
}

std::vector<std::string> VisionParams::Validate() const {
  config::Problems p;
  p.Nest("ncc", ncc.Validate());
  p.Nest("extraction", extraction.Validate());
  p.Nest("observer", observer.Validate());
  p.Nest("tracking", tracking.Validate());
  p.Nest("photometric", photometric.Validate());
  p.Nest("target", target.Validate());
  p.Nest("monitor", monitor.Validate());
  p.Nest("integrity", integrity.Validate());
  return p.Take();
}

VisionSensor::VisionSensor(const VisionParams& params, const CameraGeometry& camera,
                           const Eigen::Vector2d& start_ne)
    : params_(params), camera_(camera), start_ne_(start_ne), monitor_(params.monitor),
      integrity_(params.integrity, params.monitor.imu_gap_ms),
      edge_threshold_(params.extraction.edge_threshold) {
  if (params.target.enabled) target_.emplace(params.target, params.integrity, camera);
}

void VisionSensor::OnAhrs(const AhrsSample& sample) {
  newest_sample_us_ = std::max(newest_sample_us_, sample.t_us);
  monitor_.OnAhrs(sample);
  integrity_.OnAhrs(sample);
  if (!sample.valid) return;
  ahrs_ = sample;
  ahrs_fresh_ = true;
}

void VisionSensor::OnImu(const ImuSample& sample) {
  newest_sample_us_ = std::max(newest_sample_us_, sample.t_us);
  monitor_.OnImu(sample);
  integrity_.OnImu(sample);
  if (!sample.valid || params_.observer.Mode() != ObserverMode::kExtended) return;
  imu_.push_back(sample);
  // Before the observer starts only the latest matters (its force is held from it).
  constexpr size_t kMaxWaiting = 400;  // 2 s at 200 Hz
  if (!observer_ && imu_.size() > kMaxWaiting) imu_.erase(imu_.begin());
}

void VisionSensor::PredictTo(TimeUs t_us, const TiltAngles& tilt) {
  if (observer_->mode() == ObserverMode::kExtended) {
    double rate_sum = 0;
    int used = 0;
    for (const ImuSample& s : imu_) {
      if (s.t_us > t_us) continue;
      // One already behind the filter only sets the force held from now on.
      const bool ahead = s.t_us > observer_->time();
      observer_->PredictWithImu(s, tilt);
      if (!ahead) continue;
      rate_sum += HeadingRateOfBodyRates(s.omega_body, tilt);
      ++used;
    }
    std::erase_if(imu_, [t_us](const ImuSample& s) { return s.t_us <= t_us; });
    observer_->Predict(t_us);
    if (used > 0) observer_->UpdateHeadingRate(rate_sum / used);
    return;
  }
  observer_->Predict(t_us);
}

void VisionSensor::OnAltimeter(const AltimeterSample& sample) {
  newest_sample_us_ = std::max(newest_sample_us_, sample.t_us);
  monitor_.OnAltimeter(sample);
  if (!sample.valid) return;
  altimeter_ = sample;
  altimeter_fresh_ = true;
}

bool VisionSensor::Initialize(TimeUs t_us) {
  if (observer_) return true;
  if (!ahrs_.valid || !altimeter_.valid) return false;
  StateVector x0 = StateVector::Zero();
  x0[kNorth] = start_ne_.x();
  x0[kEast] = start_ne_.y();
  x0[kHeight] = altimeter_.range * std::cos(ahrs_.theta) * std::cos(ahrs_.phi);
  x0[kHeading] = ahrs_.psi;
  observer_.emplace(params_.observer, x0, t_us);
  last_used_us_ = t_us;
  return true;
}

void VisionSensor::ApplyAidingMeasurements() {
  // Radio height is a slant range along the body's down axis: the vertical height is its
  // projection through roll and pitch. Each aiding sample passes its plausibility monitor (a
  // stuck or inconsistent sensor is left out while it lasts).
  if (altimeter_fresh_) {
    const double height_m = altimeter_.range * std::cos(ahrs_.theta) * std::cos(ahrs_.phi);
    if (monitor_.AcceptHeight()) observer_->UpdateHeight(height_m);
    altimeter_fresh_ = false;
  }
  if (ahrs_fresh_) {
    // Over a scene moving among itself the estimate's heading turns with the water: the AHRS's
    // is then the only one, taken without its gate (a frozen one is still left out).
    const bool gate = !integrity_.SceneMovesAmongItself(observer_->time());
    if (monitor_.AcceptHeading(observer_->HeadingNis(ahrs_.psi), gate)) observer_->UpdateHeading(ahrs_.psi);
    ahrs_fresh_ = false;
  }
}

Eigen::Vector3d VisionSensor::VelocityNed() const {
  const StateVector& x = observer_->x();
  return {x[kNorthRate], x[kEastRate], -x[kHeightRate]};
}

NavEstimate VisionSensor::MakeEstimate(TimeUs t_us, int used) const {
  NavEstimate nav;
  nav.t_us = t_us;
  nav.available_us = t_us;
  if (!observer_) return nav;  // kLost until the aiding sensors have reported
  nav.aided = true;
  const StateVector& x = observer_->x();
  nav.p_ne = Eigen::Vector2d(x[kNorth], x[kEast]);
  nav.v_ne = Eigen::Vector2d(x[kNorthRate], x[kEastRate]);
  nav.height = x[kHeight];
  nav.height_rate = x[kHeightRate];
  nav.psi = x[kHeading];
  nav.psi_rate = x[kHeadingRate];
  nav.covariance = observer_->p();
  nav.features_used = used;
  nav.features_tracked = static_cast<int>(tracks_.size());
  const bool lost = SecondsFromUs(t_us - last_used_us_) > params_.tracking.lost_after_s;
  nav.status = used > 0 ? NavStatus::kTracking : (lost ? NavStatus::kLost : NavStatus::kCoasting);
  return nav;
}

NavEstimate VisionSensor::ProcessField(const Image& field) {
  WholeField whole(field);
  return ProcessField(whole);
}

FieldArrival VisionSensor::ArrivalOf(const Image& image) const {
  if (image.width == 0) return FieldArrival::kMissing;
  return last_image_us_ && image.t_us() <= *last_image_us_ ? FieldArrival::kStale : FieldArrival::kNew;
}

NavEstimate VisionSensor::Coast(TimeUs t_us) {
  if (!Initialize(t_us)) return MakeEstimate(t_us, 0);
  t_us = std::max(t_us, observer_->time());
  PredictTo(t_us, TiltAngles{ahrs_.phi, ahrs_.theta});
  ApplyAidingMeasurements();
  return MonitoredEstimate(t_us, 0);
}

NavEstimate VisionSensor::MonitoredEstimate(TimeUs t_us, int used, std::uint32_t unseen_reasons) {
  // The gyros and accelerometers are judged against the estimate only where the scene holds
  // still as one body: over water it moves with the scene, and so would their findings.
  const bool scene_moves = integrity_.SceneMovesAmongItself(t_us);
  if (!scene_moves) monitor_.OnHeadingEstimate(t_us, observer_->x()[kHeading]);
  monitor_.OnVelocityEstimate(t_us, VelocityNed(), observer_->x()[kHeading], used > 0 && !scene_moves);
  NavEstimate nav = MakeEstimate(t_us, used);
  nav.sensor_faults = monitor_.Faults(t_us);
  const IntegrityFinding integrity = integrity_.Judge(t_us, observer_->x(), observer_->p(), map_cov_, nav.status,
                                                      used > 0 ? snapshot_ : SnapshotCheck{{}, unseen_reasons, 0},
                                                      (nav.sensor_faults & kAccelBias) == 0);
  nav.hpl_m = integrity.hpl_m;
  nav.integrity = integrity.status;
  nav.integrity_reasons = integrity.reasons;
  return nav;
}

NavEstimate VisionSensor::ProcessField(FieldPixels& field) {
  const TimeUs t_us = field.image().t_us();
  reports_.clear();
  const FieldArrival arrival = ArrivalOf(field.image());
  monitor_.OnField(arrival);
  // Nothing to place features on or to track in: a repeated field would hold the estimate
  // where it was (its features found where they were) while the helicopter moves.
  if (arrival == FieldArrival::kMissing) return Coast(t_us);
  if (arrival == FieldArrival::kStale) return Coast(newest_sample_us_);
  last_image_us_ = t_us;
  if (!Initialize(t_us)) return MakeEstimate(t_us, 0);
  const TiltAngles tilt{ahrs_.phi, ahrs_.theta};
  PredictTo(t_us, tilt);
  ApplyAidingMeasurements();
  // Too near the ground to be sharp: not looked at, the features kept for when it is again.
  if (NearerThanFocus(observer_->x(), tilt, camera_)) return MonitoredEstimate(t_us, 0, kIntegrityOutOfRange);
  const FieldIntrinsics k = MakeFieldIntrinsics(camera_, field.image().parity);
  const cv::Mat image = AsMat(field.image());  // its pixels read only where asked for
  // The map's lost features are sought with the tracked ones (and before new ones are placed).
  for (auto it = dormant_.rbegin(); it != dormant_.rend(); ++it) tracks_.push_back(std::move(*it));
  dormant_.clear();
  const std::vector<Search> searches = PlanSearches(image.size(), k, tilt);
  std::vector<PixelRect> windows;
  for (const Search& search : searches) windows.push_back(AsPixelRect(search.window));
  if (target_) {
    // The target's region in the same pass, a tile or two to spare for the update's shift of the state.
    constexpr int kTargetMarginPx = 8;
    const auto region = target_->ExpectedRegion(k, observer_->x(), tilt, t_us);
    if (region) windows.push_back(region->Grown(kTargetMarginPx));
  }
  field.Ask(windows);
  const std::vector<Match> matches = MatchTracks(image, searches);
  const Eigen::Vector2d image_centre_px(0.5 * (image.cols - 1), 0.5 * (image.rows - 1));
  const std::vector<bool> used_tracks = UpdateWithMatches(matches, image_centre_px);
  const int used = static_cast<int>(std::count(used_tracks.begin(), used_tracks.end(), true));
  if (used > 0) last_used_us_ = t_us;
  UpdateMapCovariance(used_tracks);
  CheckAndRefreshPatches(field, image, k, tilt, t_us, used_tracks);
  DropRejectedTracks(t_us);
  // The wait for the map's features is timed from the first candidates of one coasting spell.
  const bool coasting_with_map = CoastingWithAMap(used);
  if (!coasting_with_map) recall_wait_since_us_.reset();
  AddFeatures(field, image, k, tilt, t_us, coasting_with_map);
  NavEstimate nav = MonitoredEstimate(t_us, used);
  if (target_) nav.target = target_->Process(field, k, observer_->x(), observer_->p(), tilt, t_us);
  return nav;
}

}  // namespace heli::vision
