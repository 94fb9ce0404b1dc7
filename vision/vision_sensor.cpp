#include "vision/vision_sensor.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "core/check.h"
#include "core/config.h"
#include "core/rotation.h"

#include "vision/vision_image.h"

namespace heli::vision {
namespace {

// Integer top-left of a w x h box centred on a sub-pixel point (the centre of an even-sized
// box lies between pixels: top-left + (w - 1) / 2).
cv::Point TopLeftOf(const Eigen::Vector2d& centre_px, int w, int h) {
  return {static_cast<int>(std::lround(centre_px.x() - 0.5 * (w - 1))),
          static_cast<int>(std::lround(centre_px.y() - 0.5 * (h - 1)))};
}

Eigen::Vector2d CentreOf(const cv::Point& top_left, int w, int h) {
  return {top_left.x + 0.5 * (w - 1), top_left.y + 0.5 * (h - 1)};
}

bool Inside(const cv::Rect& box, const cv::Size& image) {
  return box.x >= 0 && box.y >= 0 && box.x + box.width <= image.width && box.y + box.height <= image.height;
}

PixelRect AsPixelRect(const cv::Rect& r) { return {r.x, r.y, r.width, r.height}; }

// The image pixel of the matched template's centre.
Eigen::Vector2d MatchedCentre(const cv::Rect& window, const NccMatch& m, const NccParams& ncc) {
  return Eigen::Vector2d(window.x, window.y) + m.offset_px +
         Eigen::Vector2d(0.5 * (ncc.template_width_px - 1), 0.5 * (ncc.template_height_px - 1));
}

// Whether the ground along the optical axis is nearer than the lens's near limit (flat ground at
// the estimated height): the field is out of focus there.
bool NearerThanFocus(const StateVector& x, const TiltAngles& tilt, const CameraGeometry& camera) {
  const CameraPoseEstimate pose = CameraPoseFromState(x, tilt, camera);
  const double axis_down = pose.r_cam_to_ned.col(2).z();
  const double height_m = -pose.p_cam_ned.z();
  return axis_down > 0 && height_m < camera.near_limit_m * axis_down;
}

// A match's mean brightness over its template's: the window's pixels under the template at the
// peak (its top-left `offset_px` rounded) against the template's own; 1 where it cannot tell
// (the template darker than `darkest_dn`).
double BrightnessRatio(const cv::Mat1b& templ, const cv::Mat& window, const Eigen::Vector2d& offset_px,
                       double darkest_dn) {
  const cv::Rect under(static_cast<int>(std::lround(offset_px.x())), static_cast<int>(std::lround(offset_px.y())),
                       templ.cols, templ.rows);
  const cv::Rect inside = under & cv::Rect(0, 0, window.cols, window.rows);
  const double templ_mean = cv::mean(templ)[0];
  if (inside.area() == 0 || templ_mean < darkest_dn) return 1.0;
  return cv::mean(window(inside))[0] / templ_mean;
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
    if (monitor_.AcceptHeading(observer_->HeadingNis(ahrs_.psi))) observer_->UpdateHeading(ahrs_.psi);
    ahrs_fresh_ = false;
  }
}

std::optional<cv::Rect> VisionSensor::SearchWindow(const Track& track, const FeatureProjection& predicted,
                                                   const cv::Size& image) const {
  const NccParams& ncc = params_.ncc;
  int w = ncc.window_width_px, h = ncc.window_height_px;
  if (track.dormant) {
    // The estimate has coasted since the feature was lost: search its 3-sigma ellipse.
    const Eigen::Matrix2d s = observer_->FeatureInnovationCovariance(predicted);
    const auto span = [&](int template_px, int window_px, double var) {
      const double range = std::min(std::ceil(3.0 * std::sqrt(var)), double(params_.tracking.recall_max_search_px));
      return std::max(window_px, template_px + 2 * static_cast<int>(range));  // NaN: the paper's
    };
    w = span(ncc.template_width_px, w, s(0, 0));
    h = span(ncc.template_height_px, h, s(1, 1));
  }
  const cv::Rect window(TopLeftOf(predicted.uv_px, w, h), cv::Size(w, h));
  if (Inside(window, image)) return window;
  if (!track.dormant) return std::nullopt;
  // A wide window may reach past the border: what of it is in the image, if the prediction and
  // the paper's search range around it are.
  const cv::Rect paper(TopLeftOf(predicted.uv_px, ncc.window_width_px, ncc.window_height_px),
                       cv::Size(ncc.window_width_px, ncc.window_height_px));
  if (!Inside(paper, image)) return std::nullopt;
  return window & cv::Rect(cv::Point(0, 0), image);
}

std::vector<VisionSensor::Search> VisionSensor::PlanSearches(const cv::Size& image_size, const FieldIntrinsics& k,
                                                             const TiltAngles& tilt) {
  std::vector<Search> searches;
  int dormant_searched = 0;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track& track = tracks_[i];
    FeatureReport report;
    report.id = track.id;
    const auto predicted = ProjectFeature(observer_->x(), tilt, camera_, k, track.p_ned);
    // Lost features are sought as long as this cycle's budget for them lasts (most recently lost first).
    const bool over_budget = track.dormant && dormant_searched >= params_.tracking.target_features;
    const auto window = predicted && !over_budget ? SearchWindow(track, *predicted, image_size) : std::nullopt;
    dormant_searched += track.dormant && window;
    const auto warp = window ? FittingWarp(track.patch, *predicted, k, track.p_ned) : std::nullopt;
    if (!warp) {
      // Left the view, or seen too differently from its patch: drop now (a dormant one waits).
      track.misses = params_.tracking.max_misses + 1;
      report.status = FeatureStatus::kDropped;
      reports_.push_back(report);
      continue;
    }
    report.predicted_uv_px = predicted->uv_px;
    report.status = FeatureStatus::kMissed;
    searches.push_back({i, reports_.size(), *predicted, *window, *warp});
    reports_.push_back(report);
  }
  return searches;
}

std::vector<VisionSensor::Match> VisionSensor::MatchTracks(const cv::Mat& image, const std::vector<Search>& searches) {
  const NccParams& ncc = params_.ncc;
  std::vector<Match> matches;
  std::vector<double> ratios;  // the matches' brightness against their templates
  for (const Search& search : searches) {
    Track& track = tracks_[search.track];
    FeatureReport& report = reports_[search.report];
    const cv::Mat1b templ_pixels =
        WarpTemplate(track.patch, search.patch_from_template, ncc.template_width_px, ncc.template_height_px);
    const NccTemplate templ = MakeTemplate(templ_pixels, ncc.Mode());
    const NccMatch m = MatchInWindow(templ, image(search.window), ncc.peak_exclusion_px);
    track.peak = m.peak;
    report.peak = m.peak;
    report.second_peak = m.second_peak;
    const Eigen::Vector2d uv = MatchedCentre(search.window, m, ncc);
    report.measured_uv_px = uv;
    if (!params_.tracking.Takes(m)) continue;
    // An unstable match is used, its wrong-match hypothesis the likelier; a stable one joins the history.
    const bool unstable = track.template_changed || track.photometry.Unstable(params_.photometric, m.peak, m.second_peak);
    if (!unstable) track.photometry.Add(params_.photometric, m.peak, m.second_peak);
    matches.push_back({search.track, {search.predicted, uv}, unstable});
    track.brightness = BrightnessRatio(templ_pixels, image(search.window), m.offset_px,
                                       params_.monitor.brightness_darkest_template_dn);
    ratios.push_back(track.brightness);
  }
  if (static_cast<int>(ratios.size()) >= params_.monitor.brightness_min_matches) {
    std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
    monitor_.OnBrightnessRatio(ratios[ratios.size() / 2]);
  }
  return matches;
}

std::vector<bool> VisionSensor::UpdateWithMatches(const std::vector<Match>& matches,
                                                  const Eigen::Vector2d& image_centre_px) {
  // Gate each match against the prediction, check the accepted ones' integrity together, then
  // update with those it keeps.
  std::vector<FeatureMeasurement> accepted;
  std::vector<bool> unstable;
  std::vector<size_t> accepted_tracks;
  std::vector<bool> used(tracks_.size(), false);
  for (const Match& match : matches) {
    Track& track = tracks_[match.track];
    const FeatureMeasurement& m = match.measurement;
    const double nis = observer_->FeatureNis(m);
    FeatureReport& report = ReportOf(track.id);
    report.nis = nis;
    track.gated_out = nis > params_.observer.gate_chi2;
    if (track.gated_out) continue;
    report.status = track.dormant ? FeatureStatus::kRecalled : FeatureStatus::kTracked;
    used[match.track] = true;
    accepted.push_back(m);
    unstable.push_back(match.photometric_unstable);
    accepted_tracks.push_back(match.track);
  }
  snapshot_ = CheckSnapshot(*observer_, accepted, unstable, image_centre_px, map_cov_, params_.integrity);
  for (size_t i = 0; i < accepted.size(); ++i) {
    const bool excluded = std::find(snapshot_.excluded.begin(), snapshot_.excluded.end(), i) != snapshot_.excluded.end();
    if (unstable[i] && !excluded) snapshot_.reasons |= kIntegrityPhotometric;
  }
  for (const size_t i : snapshot_.excluded) {
    // Found faulty: a miss, as one outside the gate (it does not count towards its quality).
    Track& track = tracks_[accepted_tracks[i]];
    used[accepted_tracks[i]] = false;
    track.gated_out = true;
    ReportOf(track.id).status = FeatureStatus::kMissed;
  }
  std::vector<FeatureMeasurement> kept;
  for (size_t i = 0; i < accepted.size(); ++i) {
    if (used[accepted_tracks[i]]) kept.push_back(accepted[i]);
  }
  observer_->UpdateFeatures(kept);
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track& track = tracks_[i];
    track.misses = used[i] ? 0 : track.misses + 1;
    track.dormant = track.dormant && !used[i];
  }
  UpdateQuality(used);
  return used;
}

void VisionSensor::UpdateQuality(const std::vector<bool>& used) {
  // The plain mean over the first matches, then an exponential memory: a new feature is judged
  // on what it has shown, an old one on its recent history.
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (!used[i]) continue;
    Track& track = tracks_[i];
    FeatureReport& report = ReportOf(track.id);
    ++track.matches;
    const double weight = std::max(1.0 / track.matches, 1.0 / params_.tracking.quality_memory_cycles);
    track.mean_nis += weight * (report.nis - track.mean_nis);
    report.mean_nis = track.mean_nis;
  }
}

void VisionSensor::CheckAndRefreshPatches(FieldPixels& field, const cv::Mat& image, const FieldIntrinsics& k,
                                          const TiltAngles& tilt, TimeUs t_us, const std::vector<bool>& used) {
  const TrackingParams& p = params_.tracking;
  const StateVector& x = observer_->x();
  struct Check {
    size_t track;
    ReferenceSearch search;
    bool refresh;  // its patch is due to be captured anew
  };
  std::vector<Check> refresh;
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track& track = tracks_[i];
    if (!used[i]) continue;
    const bool recapture = monitor_.RecaptureTemplate(track.brightness);  // the image's brightness stepped
    const double turned = std::abs(WrapPi(x[kHeading] - track.patch.x[kHeading]));
    const double scale = x[kHeight] / track.patch.x[kHeight];
    const bool refresh_due = track.peak >= p.patch_refresh_min_peak &&
                             (recapture || turned >= Rad(p.patch_refresh_rotation_deg) ||
                              std::abs(scale - 1.0) >= p.patch_refresh_scale);
    const bool check_due = refresh_due || t_us - track.reference_checked_us >= UsFromSeconds(p.reference_check_s);
    if (!check_due) continue;
    const auto search = PlanReferenceSearch(track, k, tilt, image.size());
    if (search) refresh.push_back({i, *search, refresh_due});
  }
  if (refresh.empty()) return;
  std::vector<PixelRect> windows;
  for (const Check& c : refresh) windows.push_back(AsPixelRect(c.search.window));
  field.Ask(windows);
  std::vector<std::pair<size_t, Eigen::Vector2d>> captures;  // track, where its patch is taken
  for (const Check& c : refresh) {
    Track& track = tracks_[c.track];
    if (c.search.reference_from_patch) track.reference = track.patch;
    const auto found = FindReference(image, track, c.search);
    // Not found, or found where the feature is not predicted: the feature's matches have left
    // its first appearance (drifted off it, or the ground itself changes). Suspect until a
    // check finds it again; a patch due is not taken from other ground than the feature's.
    track.template_changed = !found || found->nis > params_.observer.gate_chi2;
    track.reference_checked_us = t_us;
    if (c.refresh && !track.template_changed) captures.emplace_back(c.track, found->uv_px);
  }
  std::vector<PixelRect> footprints;
  for (const auto& [i, uv] : captures) footprints.push_back(PatchFootprint(uv, params_.extraction.patch_size_px));
  field.Ask(footprints);
  for (const auto& [i, uv] : captures) {
    auto patch = CapturePatch(image, uv, params_.extraction.patch_size_px, x, tilt);
    if (patch) tracks_[i].patch = std::move(*patch);
  }
}

std::optional<VisionSensor::ReferenceSearch> VisionSensor::PlanReferenceSearch(const Track& track, const FieldIntrinsics& k,
                                                                               const TiltAngles& tilt,
                                                                               const cv::Size& image_size) const {
  const auto predicted = ProjectFeature(observer_->x(), tilt, camera_, k, track.p_ned);
  if (!predicted) return std::nullopt;
  const auto window = SearchWindow(track, *predicted, image_size);  // the paper's: the track is in use
  if (!window) return std::nullopt;
  // The reference serves while the template fits in it and the view does not magnify it past
  // tracking.reference_max_magnification (in a climb the template stops fitting first).
  const auto reference = FittingWarp(track.reference, *predicted, k, track.p_ned);
  const double patch_px_per_template_px = reference ? std::sqrt(std::abs(reference->determinant())) : 0.0;
  if (reference && patch_px_per_template_px >= 1.0 / params_.tracking.reference_max_magnification) {
    return ReferenceSearch{*predicted, *window, *reference, false};
  }
  // Past what the reference serves for, the patch in use takes its place: the last appearance
  // that passed (it just matched).
  const auto current = FittingWarp(track.patch, *predicted, k, track.p_ned);
  if (!current) return std::nullopt;
  return ReferenceSearch{*predicted, *window, *current, true};
}

std::optional<Eigen::Matrix2d> VisionSensor::FittingWarp(const FeaturePatch& patch, const FeatureProjection& predicted,
                                                         const FieldIntrinsics& k, const Eigen::Vector3d& p_ned) const {
  const NccParams& ncc = params_.ncc;
  const auto warp = PatchFromTemplate(patch, predicted, camera_, k, p_ned);
  if (!warp || !TemplateFitsPatch(patch, *warp, ncc.template_width_px, ncc.template_height_px, 1.0)) {
    return std::nullopt;
  }
  return warp;
}

std::optional<VisionSensor::ReferenceMatch> VisionSensor::FindReference(const cv::Mat& image, const Track& track,
                                                                         const ReferenceSearch& search) const {
  const NccParams& ncc = params_.ncc;
  const cv::Mat1b templ =
      WarpTemplate(track.reference, search.patch_from_template, ncc.template_width_px, ncc.template_height_px);
  const NccMatch m = MatchInWindow(MakeTemplate(templ, ncc.Mode()), image(search.window), ncc.peak_exclusion_px);
  if (!params_.tracking.Takes(m)) return std::nullopt;
  const Eigen::Vector2d uv = MatchedCentre(search.window, m, ncc);
  return ReferenceMatch{uv, observer_->FeatureNis({search.predicted, uv})};
}

FeatureReport& VisionSensor::ReportOf(int id) {
  const auto it = std::find_if(reports_.begin(), reports_.end(), [id](const FeatureReport& r) { return r.id == id; });
  HELI_CHECK(it != reports_.end(), "no report for feature " << id);
  return *it;
}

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
    Track track{next_id_++, *p_ned, *patch, *patch, t_us, false, 0};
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
  monitor_.OnHeadingEstimate(t_us, observer_->x()[kHeading]);
  monitor_.OnVelocityEstimate(t_us, VelocityNed(), observer_->x()[kHeading], used > 0);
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
