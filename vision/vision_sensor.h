#pragma once
// The vision sensor: per vision cycle, track the features held in world coordinates at the
// observer's predicted pixels, update the 4D observer with the matches that pass the gate,
// drop the bad ones, and place new features from extraction where too few are tracked.
#include <optional>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/field_pixels.h"
#include "core/signals.h"
#include "vision/aiding_monitor.h"
#include "vision/extraction.h"
#include "vision/feature_patch.h"
#include "vision/integrity.h"
#include "vision/ncc.h"
#include "vision/observer.h"
#include "vision/photometric.h"
#include "vision/target_tracker.h"

namespace heli::vision {

/// Feature management (vision/vision.yaml, `tracking`).
struct TrackingParams {
  int target_features{8};        ///< new features are placed while fewer are tracked
  double min_peak{0.8};          ///< a match below this correlation peak is a miss
  /// A match whose second peak (the best other local maximum beyond ncc.peak_exclusion_px)
  /// reaches this share of its peak is ambiguous (repeated texture): a miss. A stripe's ridge
  /// falls away from the peak without another maximum; extraction's corner score keeps
  /// straight edges out.
  double max_second_peak_ratio{0.95};
  int max_misses{2};             ///< consecutive misses (low peak or gated out) before dropping
  double new_feature_spacing_px{60};  ///< new features keep this far from tracked ones
  double lost_after_s{1.0};      ///< coasting longer than this without features is "lost"
  /// New features are placed only while the height is known this well: a feature's world
  /// position inherits the height error at its placement (the map's scale).
  double placement_height_sigma_m{0.08};
  /// A used feature's patch is captured anew (where its reference is found) once the view has
  /// turned this much since, or its scale changed by this share, on a match at least this good.
  double patch_refresh_rotation_deg{15.0};
  double patch_refresh_scale{0.1};
  double patch_refresh_min_peak{0.9};
  /// A used feature's reference (its first appearance) is sought this often, and at each
  /// refresh: the template-change check (see VisionSensor::CheckAndRefreshPatches).
  double reference_check_s{1.0};
  /// The reference passes to the patch in use once the view magnifies it more than this: the
  /// warped patch then lacks the view's detail and correlates poorly and ambiguously (at 2.4 m,
  /// an 18 m reference peaked at 0.93 with a second peak of 0.93).
  double reference_max_magnification{2.0};
  /// Feature quality from its innovation history: the mean NIS of its used matches, weighting
  /// the last `quality_memory_cycles` most (exponential). A feature whose mean exceeds
  /// `quality_max_mean_nis` (2 dof: 2 when consistent) after `quality_min_matches` matches
  /// moves, or was placed wrong (on a raised object): it is dropped.
  double quality_memory_cycles{10};
  double quality_max_mean_nis{6.0};
  int quality_min_matches{5};
  /// A feature lost to misses (covered, a total loss) is kept in the map this long and sought
  /// again wherever it is predicted to be in view, over a window spanning its prediction's
  /// 3-sigma ellipse (at least the paper's, at most this far each way): found again after a
  /// total loss, it re-anchors the estimate on where it was, not where coasting took it.
  double recall_s{10.0};
  int recall_max_search_px{60};
  /// While the horizontal position is known worse than this (1-sigma, coasting) and the map
  /// holds lost features, new ones are not placed for up to `recall_wait_s` from when the
  /// image offers candidates again: they would inherit the coasted error, and outvote the
  /// lost features found again.
  double placement_position_sigma_m{0.1};
  double recall_wait_s{0.5};

  template <class V>
  void Visit(V& v) {
    v("target_features", target_features); v("min_peak", min_peak); v("max_misses", max_misses);
    v("new_feature_spacing_px", new_feature_spacing_px); v("lost_after_s", lost_after_s);
    v("placement_height_sigma_m", placement_height_sigma_m);
    v("patch_refresh_rotation_deg", patch_refresh_rotation_deg); v("patch_refresh_scale", patch_refresh_scale);
    v("patch_refresh_min_peak", patch_refresh_min_peak); v("reference_check_s", reference_check_s);
    v("reference_max_magnification", reference_max_magnification);
    v("max_second_peak_ratio", max_second_peak_ratio);
    v("quality_memory_cycles", quality_memory_cycles); v("quality_max_mean_nis", quality_max_mean_nis);
    v("quality_min_matches", quality_min_matches);
    v("recall_s", recall_s); v("recall_max_search_px", recall_max_search_px);
    v("placement_position_sigma_m", placement_position_sigma_m); v("recall_wait_s", recall_wait_s);
  }
  std::vector<std::string> Validate() const;
  /// Whether a match is one the tracker takes: valid, at least min_peak, not ambiguous.
  bool Takes(const NccMatch& m) const;
};

/// All vision parameters.
struct VisionParams {
  NccParams ncc;
  ExtractionParams extraction;
  ObserverParams observer;
  TrackingParams tracking;
  PhotometricParams photometric;
  TargetParams target;
  MonitorParams monitor;
  IntegrityParams integrity;

  template <class V>
  void Visit(V& v) {
    v("ncc", ncc); v("extraction", extraction); v("observer", observer); v("tracking", tracking);
    v("photometric", photometric); v("target", target); v("monitor", monitor); v("integrity", integrity);
  }
  std::vector<std::string> Validate() const;
};

/// What became of a feature in a cycle.
enum class FeatureStatus : std::uint8_t { kNew, kTracked, kMissed, kDropped, kRecalled };

/// One feature in one cycle, for telemetry (features.csv).
struct FeatureReport {
  int id{0};
  FeatureStatus status{FeatureStatus::kNew};
  Eigen::Vector2d predicted_uv_px{Eigen::Vector2d::Zero()};
  Eigen::Vector2d measured_uv_px{Eigen::Vector2d::Zero()};
  double peak{0};
  double second_peak{-1};  ///< best other local maximum of the correlation (-1: none)
  double nis{0};           ///< normalized innovation squared (0 when not matched)
  double mean_nis{0};      ///< the feature's quality: its innovation history (see TrackingParams)
};

/// The on-board vision sensor. Sees only sensor signals and camera fields.
class VisionSensor {
 public:
  /// `start_ne`: the reference point the estimate starts from (the run's start point).
  VisionSensor(const VisionParams& params, const CameraGeometry& camera, const Eigen::Vector2d& start_ne);

  void OnAhrs(const AhrsSample& sample);
  void OnAltimeter(const AltimeterSample& sample);
  /// The IMU's samples (the extended mode's prediction; the seed mode ignores them).
  void OnImu(const ImuSample& sample);
  /// One vision cycle on a field; the estimate belongs to the field's exposure time. It asks
  /// for the pixels it reads, in batches: the search windows, the references' windows and the
  /// patches to refresh, and the whole field only when it extracts new features (or acquires
  /// the moving target). A field with no pixels (none was delivered), no newer than the last
  /// one (the camera repeats itself) or taken nearer the ground than the lens is sharp is not
  /// looked at: the estimate coasts, to the field's time or, for a repeated one, to the newest
  /// aiding sample's (nor is the moving target sought).
  NavEstimate ProcessField(FieldPixels& field);
  /// The same on a whole field.
  NavEstimate ProcessField(const Image& field);

  /// The features of the last cycle.
  const std::vector<FeatureReport>& reports() const { return reports_; }

 private:
  struct Track {
    int id;
    Eigen::Vector3d p_ned;
    FeaturePatch patch;  ///< its appearance; each cycle's template is warped from it
    /// Its appearance when placed: the template-change check's reference while it fits the
    /// view, then the last patch that passed the check (see CheckAndRefreshPatches).
    FeaturePatch reference;
    TimeUs reference_checked_us{0};  ///< when the reference was last sought
    /// The last check found the reference outside the feature's innovation gate, or not at all:
    /// its matches are bounded as the likelier wrong ones until a check finds it again.
    bool template_changed{false};
    int misses{0};
    double peak{0};      ///< of the last match
    double mean_nis{0};  ///< exponentially weighted over its used matches
    int matches{0};      ///< used matches so far
    bool dormant{false}; ///< lost, sought again this cycle (see TrackingParams::recall_s)
    bool gated_out{false};  ///< its last match failed the innovation gate
    TimeUs lost_us{0};   ///< when it was lost (dormant)
    double brightness{1};  ///< its last match's mean over its template's (a brightness step)
    PeakHistory photometry{};  ///< its stable matches' correlation peaks
    /// Its world position's horizontal error covariance: the estimate's whole error when it was
    /// placed (the filter's and the map's), and the placement's own through the height, heading
    /// and tilt [m^2]. The filter takes the position as exact; the integrity monitor does not.
    Eigen::Matrix2d map_cov{Eigen::Matrix2d::Zero()};
  };
  struct Match {
    size_t track;
    FeatureMeasurement measurement;  ///< the prediction it was searched at, and where it was found
    bool photometric_unstable{false};  ///< its correlation unlike its feature's history
  };
  /// Where and with what a track is sought this cycle.
  struct Search {
    size_t track;
    size_t report;  ///< its report's index
    FeatureProjection predicted;
    cv::Rect window;
    Eigen::Matrix2d patch_from_template;
  };

  bool Initialize(TimeUs t_us);
  /// A cycle without a field to look at: predicted to t_us and aided, no feature sought.
  NavEstimate Coast(TimeUs t_us);
  /// How this cycle's field came (the camera monitor's input).
  FieldArrival ArrivalOf(const Image& image) const;
  /// To the field's time: through the IMU samples up to it (extended) or at constant velocity.
  void PredictTo(TimeUs t_us, const TiltAngles& tilt);
  void ApplyAidingMeasurements();
  /// Each track's search, reported; those that cannot be sought are dropped. `image_size`:
  /// the field's (its pixels are not read).
  std::vector<Search> PlanSearches(const cv::Size& image_size, const FieldIntrinsics& k, const TiltAngles& tilt);
  std::vector<Match> MatchTracks(const cv::Mat& image, const std::vector<Search>& searches);
  /// Where a track is sought; none when that is not wholly in the image.
  std::optional<cv::Rect> SearchWindow(const Track& track, const FeatureProjection& predicted,
                                       const cv::Size& image_size) const;
  /// Gated, checked for integrity (what it finds faulty is left out), then the update.
  /// `image_centre_px`: where the integrity check's image halves meet.
  std::vector<bool> UpdateWithMatches(const std::vector<Match>& matches, const Eigen::Vector2d& image_centre_px);
  /// Each used track's mean NIS, from this cycle's (in its report).
  void UpdateQuality(const std::vector<bool>& used);
  /// Inconsistent with the estimate over its recent matches (its quality).
  bool Inconsistent(const Track& track) const;
  /// Missed too often, or inconsistent.
  bool Rejected(const Track& track) const;
  /// Rejected tracks leave; those lost to misses, and dormant ones not found again, wait in
  /// the map until recall_s has passed.
  void DropRejectedTracks(TimeUs t_us);
  /// Each used feature's reference sought (the template-change check) at least every
  /// tracking.reference_check_s, and its patch captured anew where its view has turned or
  /// scaled (or the image's brightness stepped): centred where its reference is found, not where
  /// it is predicted, so that it neither walks with the matches' noise nor takes on the
  /// estimate's error; not at all where the reference is not found.
  void CheckAndRefreshPatches(FieldPixels& field, const cv::Mat& image, const FieldIntrinsics& k,
                              const TiltAngles& tilt, TimeUs t_us, const std::vector<bool>& used);
  /// Where a refresh checks the track's reference, and through which warp: the paper's window
  /// around its prediction; none when that is not in the image or the feature not in view.
  struct ReferenceSearch {
    FeatureProjection predicted;
    cv::Rect window;
    Eigen::Matrix2d patch_from_template;
    bool reference_from_patch;  ///< the reference no longer serves: the patch in use takes its place
  };
  std::optional<ReferenceSearch> PlanReferenceSearch(const Track& track, const FieldIntrinsics& k, const TiltAngles& tilt,
                                                     const cv::Size& image_size) const;
  /// d(patch pixel) / d(template pixel) where the template fits inside `patch` with a pixel to
  /// spare; none otherwise (the feature seen too differently from the patch, or out of view).
  std::optional<Eigen::Matrix2d> FittingWarp(const FeaturePatch& patch, const FeatureProjection& predicted,
                                             const FieldIntrinsics& k, const Eigen::Vector3d& p_ned) const;
  /// The template-change check (the drift-corrected template update of Matthews, Ishikawa and
  /// Baker, 2004): the track's reference, warped into this view, sought in its window; found
  /// where the tracker would take a match (peak, ambiguity), with its innovation against the
  /// feature's prediction.
  struct ReferenceMatch {
    Eigen::Vector2d uv_px;
    double nis;
  };
  std::optional<ReferenceMatch> FindReference(const cv::Mat& image, const Track& track,
                                              const ReferenceSearch& search) const;
  FeatureReport& ReportOf(int id);
  /// `coasting_with_map`: CoastingWithAMap this cycle (placing may wait for recall).
  void AddFeatures(FieldPixels& field, const cv::Mat& image, const FieldIntrinsics& k, const TiltAngles& tilt,
                   TimeUs t_us, bool coasting_with_map);
  /// No feature used this cycle, the position uncertain, lost features in the map.
  bool CoastingWithAMap(int used) const;
  /// While coasting with a map: whether placing is still held back for its features.
  bool WaitForRecall(TimeUs t_us);
  /// Drops the youngest tracks beyond target_features (recall can bring back more).
  void RetireBeyondTarget();
  NavEstimate MakeEstimate(TimeUs t_us, int used) const;
  /// A new feature's map_cov, placed at pixel uv from the state and the tilt.
  Eigen::Matrix2d PlacementCovariance(const FieldIntrinsics& k, const TiltAngles& tilt, const Eigen::Vector2d& uv) const;
  /// The estimate's map_cov_ from this cycle's used features.
  void UpdateMapCovariance(const std::vector<bool>& used);
  /// The cycle's estimate judged by the monitor (its heading and velocity), with its findings.
  /// `unseen_reasons`: why a field was not looked at (integrity reason bits; none: 0).
  NavEstimate MonitoredEstimate(TimeUs t_us, int used, std::uint32_t unseen_reasons = 0);
  /// The estimate's velocity, north east down [m/s].
  Eigen::Vector3d VelocityNed() const;

  VisionParams params_;
  CameraGeometry camera_;
  Eigen::Vector2d start_ne_;
  std::optional<Observer> observer_;
  std::optional<TargetTracker> target_;  ///< moving-target mode
  std::vector<Track> tracks_;
  std::vector<Track> dormant_;  ///< lost features kept for recall, oldest first
  std::vector<FeatureReport> reports_;
  AidingMonitor monitor_;  ///< the aiding sensors' plausibility
  IntegrityMonitor integrity_;
  SnapshotCheck snapshot_;  ///< this cycle's (none when no feature updated it)
  /// The estimate's error from its map: the mean of its used features' map_cov (their errors
  /// taken as one: features placed together share the estimate's error then) [m^2].
  Eigen::Matrix2d map_cov_{Eigen::Matrix2d::Zero()};
  bool captured_{false};  ///< a feature has updated the estimate
  AhrsSample ahrs_;
  AltimeterSample altimeter_;
  std::vector<ImuSample> imu_;  ///< received, not yet used by the prediction
  bool ahrs_fresh_{false}, altimeter_fresh_{false};
  TimeUs newest_sample_us_{0};             ///< of any aiding sample received
  std::optional<TimeUs> last_image_us_;    ///< the newest field looked at
  double edge_threshold_;
  ExtractionWorkspace extraction_workspace_;  ///< field-sized buffers kept between cycles
  int next_id_{0};
  TimeUs last_used_us_{0};
  std::optional<TimeUs> recall_wait_since_us_;  ///< candidates offered while waiting for recall
};

}  // namespace heli::vision
