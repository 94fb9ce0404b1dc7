// The feature map: features dropped, recalled and placed, and the map's own error.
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

bool VisionSensor::Inconsistent(const Track& track) const {
  const TrackingParams& p = params_.tracking;
  return track.matches >= p.quality_min_matches && track.mean_nis > p.quality_max_mean_nis;
}

bool VisionSensor::Rejected(const Track& track) const {
  return track.misses > params_.tracking.max_misses || Inconsistent(track);
}

void VisionSensor::RetireBeyondTarget() {
  // Recalled features can take the count past the target: the youngest placed go (they know
  // least about where the map was), and are forgotten, not kept for recall.
  const auto target = static_cast<size_t>(params_.tracking.target_features);
  if (tracks_.size() <= target) return;
  std::stable_sort(tracks_.begin(), tracks_.end(), [](const Track& a, const Track& b) { return a.id < b.id; });
  for (size_t i = target; i < tracks_.size(); ++i) ReportOf(tracks_[i].id).status = FeatureStatus::kDropped;
  tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(target), tracks_.end());
}

void VisionSensor::DropRejectedTracks(TimeUs t_us) {
  const TrackingParams& p = params_.tracking;
  std::vector<Track> kept;
  for (Track& track : tracks_) {
    if (track.dormant) {  // sought and not found again: back to the map, unreported
      std::erase_if(reports_, [&track](const FeatureReport& r) { return r.id == track.id; });
      dormant_.push_back(std::move(track));
      continue;
    }
    if (!Rejected(track)) {
      kept.push_back(std::move(track));
      continue;
    }
    ReportOf(track.id).status = FeatureStatus::kDropped;
    // Kept for recall: lost while consistent, to low correlation (covered) or leaving the view,
    // not to the gate (it may move).
    if (p.recall_s > 0 && track.matches > 0 && !Inconsistent(track) && !track.gated_out) {
      track.dormant = true;
      track.lost_us = t_us;
      dormant_.push_back(std::move(track));
    }
  }
  tracks_ = std::move(kept);
  RetireBeyondTarget();
  // Oldest first: the map forgets what was lost longest ago, and holds a bounded number.
  std::stable_sort(dormant_.begin(), dormant_.end(), [](const Track& a, const Track& b) { return a.lost_us < b.lost_us; });
  std::erase_if(dormant_, [&](const Track& t) { return SecondsFromUs(t_us - t.lost_us) > p.recall_s; });
  constexpr size_t kMaxDormant = 64;
  if (dormant_.size() > kMaxDormant) dormant_.erase(dormant_.begin(), dormant_.end() - kMaxDormant);
}

bool VisionSensor::CoastingWithAMap(int used) const {
  // The horizontal position's variance along its worst direction (the 2x2 block's larger eigenvalue).
  const Eigen::Matrix2d p = observer_->p().topLeftCorner<2, 2>();
  const double position_var = 0.5 * (p(0, 0) + p(1, 1)) + std::hypot(0.5 * (p(0, 0) - p(1, 1)), p(0, 1));
  return used == 0 && !dormant_.empty() && position_var > std::pow(params_.tracking.placement_position_sigma_m, 2);
}

bool VisionSensor::WaitForRecall(TimeUs t_us) {
  if (!recall_wait_since_us_) recall_wait_since_us_ = t_us;
  return SecondsFromUs(t_us - *recall_wait_since_us_) < params_.tracking.recall_wait_s;
}

void VisionSensor::AddFeatures(FieldPixels& field, const cv::Mat& image, const FieldIntrinsics& k,
                               const TiltAngles& tilt, TimeUs t_us, bool coasting_with_map) {
  const int wanted = params_.tracking.target_features - static_cast<int>(tracks_.size());
  edge_threshold_ = AdaptThreshold(edge_threshold_, static_cast<int>(tracks_.size()), params_.extraction);
  if (wanted <= 0) return;
  if (std::sqrt(observer_->p()(kHeight, kHeight)) > params_.tracking.placement_height_sigma_m) return;
  std::vector<Eigen::Vector2d> avoid;
  for (const FeatureReport& r : reports_) {
    const bool held = r.status == FeatureStatus::kTracked || r.status == FeatureStatus::kMissed ||
                      r.status == FeatureStatus::kRecalled;
    if (held) avoid.push_back(r.measured_uv_px);
  }
  field.AskAll();  // extraction reads the whole field
  const std::vector<Candidate> candidates =
      ExtractCandidates(image, params_.extraction, edge_threshold_, avoid, params_.tracking.new_feature_spacing_px,
                        extraction_workspace_);
  if (candidates.empty() || (coasting_with_map && WaitForRecall(t_us))) return;
  const int tw = params_.ncc.template_width_px;
  const int th = params_.ncc.template_height_px;
  int added = 0;
  for (const Candidate& c : candidates) {
    if (added >= wanted) break;
    const cv::Rect box(TopLeftOf(c.uv_px, tw, th), cv::Size(tw, th));
    if (!Inside(box, image.size())) continue;
    const Eigen::Vector2d centre = CentreOf(box.tl(), tw, th);
    const auto p_ned = GroundPointOfPixel(observer_->x(), tilt, camera_, k, centre);
    auto patch = CapturePatch(image, centre, params_.extraction.patch_size_px, observer_->x(), tilt);
    if (!p_ned || !patch) continue;
    Track track{.id = next_id_++, .p_ned = *p_ned, .patch = *patch, .reference = *patch, .reference_checked_us = t_us};
    track.map_cov = PlacementCovariance(k, tilt, centre);
    FeatureReport report;
    report.id = track.id;
    report.status = FeatureStatus::kNew;
    report.measured_uv_px = centre;
    report.predicted_uv_px = centre;
    reports_.push_back(report);
    tracks_.push_back(std::move(track));
    ++added;
  }
}

Eigen::Matrix2d VisionSensor::PlacementCovariance(const FieldIntrinsics& k, const TiltAngles& tilt,
                                                  const Eigen::Vector2d& uv) const {
  // The ground point's Jacobian by central differences over the state and the tilt; the
  // state's error through the filter's covariance, the tilt's through its noise, and the map's
  // error the estimate already carries.
  const StateVector x = observer_->x();
  const auto point = [&](const StateVector& xs, const TiltAngles& ts) {
    const auto p = GroundPointOfPixel(xs, ts, camera_, k, uv);
    return p ? Eigen::Vector2d(p->head<2>()) : Eigen::Vector2d(x[kNorth], x[kEast]);
  };
  constexpr double kStep = 1e-6;
  Eigen::Matrix<double, 2, 8> j_x;
  for (int i = 0; i < 8; ++i) {
    StateVector plus = x, minus = x;
    plus[i] += kStep, minus[i] -= kStep;
    j_x.col(i) = (point(plus, tilt) - point(minus, tilt)) / (2 * kStep);
  }
  Eigen::Matrix2d j_tilt;
  for (int i = 0; i < 2; ++i) {
    TiltAngles plus = tilt, minus = tilt;
    (i == 0 ? plus.phi : plus.theta) += kStep;
    (i == 0 ? minus.phi : minus.theta) -= kStep;
    j_tilt.col(i) = (point(x, plus) - point(x, minus)) / (2 * kStep);
  }
  // Before the first capture the map is anchored at the start point, where the estimate began
  // (the helicopter in its start hover or on its spot there, as the observer's start assumes):
  // its position known as at the start, not as far as the filter has coasted since, unseeing.
  StateMatrix p = observer_->p();
  if (!captured_) {
    p.topRows<2>().setZero();
    p.leftCols<2>().setZero();
    p.topLeftCorner<2, 2>() = std::pow(params_.observer.initial_position_sigma_m, 2) * Eigen::Matrix2d::Identity();
  }
  const double tilt_var = std::pow(Rad(params_.observer.tilt_noise_deg), 2);
  return j_x * p * j_x.transpose() + tilt_var * j_tilt * j_tilt.transpose() + map_cov_;
}

void VisionSensor::UpdateMapCovariance(const std::vector<bool>& used) {
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  int n = 0;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (!used[i]) continue;
    sum += tracks_[i].map_cov;
    ++n;
  }
  if (n > 0) map_cov_ = sum / n;  // coasting: the map the estimate last stood on
  captured_ = captured_ || n > 0;
}

}  // namespace heli::vision
