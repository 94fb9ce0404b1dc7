// Template change: the used features' references sought in the view and their patches
// captured anew where the reference is found (Matthews, Ishikawa and Baker).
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

}  // namespace heli::vision
