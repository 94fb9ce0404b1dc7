// The tracking stage: where each feature is sought, its match, the observer's update with the
// matches that pass the gate, and each feature's quality from its innovations.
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
  // Water's features brighten and darken with its glints: a moving scene's say nothing of the camera.
  if (static_cast<int>(ratios.size()) >= params_.monitor.brightness_min_matches &&
      !integrity_.SceneMovesAmongItself(observer_->time())) {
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
  observer_->UpdateFeatures(kept, integrity_.SceneMovesAmongItself(observer_->time()) ? FeatureScene::kMovesAmongItself
                                                                                      : FeatureScene::kRigid);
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

FeatureReport& VisionSensor::ReportOf(int id) {
  const auto it = std::find_if(reports_.begin(), reports_.end(), [id](const FeatureReport& r) { return r.id == id; });
  HELI_CHECK(it != reports_.end(), "no report for feature " << id);
  return *it;
}

}  // namespace heli::vision
