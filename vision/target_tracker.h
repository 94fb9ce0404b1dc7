#pragma once
// Moving-target mode (the paper's feasibility study): a dark square of known side, lying at a
// known height above the ground (a car's roof), found in any position and orientation by
// correlation with ternary masks (-1 over the square, +1 over a ring around it, 0 on a guard
// band along its edges and beyond), tracked from field to field, and turned into the
// helicopter's position relative to it by intersecting its pixel's ray with the square's
// plane. A constant-velocity filter smooths that relative position and gives its rate; the
// target's own velocity is the helicopter's (from the 4D observer) minus that rate.
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/field_pixels.h"
#include "core/signals.h"
#include "vision/integrity.h"
#include "vision/observer.h"

namespace heli::vision {

/// The target and how it is sought (vision/vision.yaml, `target`).
struct TargetParams {
  bool enabled{false};          ///< the mode is on: every field is searched for the square
  double side_m{1.0};           ///< the square's side (known a priori)
  double height_m{1.46};        ///< its plane above the ground (a car's roof)
  double guard_m{0.06};         ///< half-width of the zero band along its edges (blur, perspective)
  double surround_m{0.25};      ///< width of the +1 ring outside it (stays on the roof)
  int orientations{12};         ///< mask orientations over 90 deg (the square's symmetry)
  int candidates{4};            ///< best spots examined when acquiring (the masks' response on a grid)
  double min_score{4.0};        ///< (mean ring - mean square) / pooled std-dev to accept
  double min_contrast_dn{20.0}; ///< ... and at least this gray-value difference
  double track_search_m{0.4};   ///< tracking: the square is sought this far around its prediction
  double lost_after_s{1.0};     ///< coasting longer than this: acquired afresh over the whole field
  double measurement_sigma_m{0.04};  ///< 1-sigma of one relative-position fix
  double accel_noise{1.5};      ///< relative white-acceleration noise [m/s^2/sqrt(Hz)]
  /// The fix's integrity (the protection level of the relative position): the prior of a wrong
  /// detection per fix, and the errors common to every fix, which the filter does not average
  /// down: the attitude reference's roll and pitch offset, and the square's height above the
  /// ground as far as it is known a priori.
  double fault_probability{1e-4};
  double tilt_bias_sigma_deg{0.1};
  double height_sigma_m{0.05};

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled); v("side_m", side_m); v("height_m", height_m); v("guard_m", guard_m);
    v("surround_m", surround_m); v("orientations", orientations); v("candidates", candidates);
    v("min_score", min_score); v("min_contrast_dn", min_contrast_dn); v("track_search_m", track_search_m);
    v("lost_after_s", lost_after_s); v("measurement_sigma_m", measurement_sigma_m); v("accel_noise", accel_noise);
    v("fault_probability", fault_probability); v("tilt_bias_sigma_deg", tilt_bias_sigma_deg);
    v("height_sigma_m", height_sigma_m);
  }
  std::vector<std::string> Validate() const;
};

/// A ternary mask: pixel offsets from its centre over the square (-1) and the ring (+1), and
/// those of the zero band between them.
struct TernaryMask {
  std::vector<cv::Point> minus, plus, guard;
  /// The -1 and +1 pixels again, as runs along rows: offsets dy and dx0..dx1 (inclusive).
  struct Run {
    int dy, dx0, dx1;
  };
  std::vector<Run> minus_runs, plus_runs;
  int half_width_px{0}, half_height_px{0};  ///< extent of the ring around the centre
};

/// The mask of a square of `side_m` turned by `orientation_rad` (from the image's u axis toward
/// v, in metres on the square's plane) seen at `m_per_px_u`, `m_per_px_v`.
TernaryMask MakeTernaryMask(const TargetParams& p, double orientation_rad, double m_per_px_u, double m_per_px_v);

/// The mask's response at a pixel: (mean over +1 - mean over -1) / pooled standard deviation
/// (+1 DN^2 against flat images), and the plain difference of the means [DN].
struct MaskResponse {
  double score{0};
  double contrast_dn{0};
  double ring_mean_dn{0};  ///< mean over +1
};
MaskResponse Respond(const cv::Mat1b& image, const TernaryMask& mask, const cv::Point& centre);

/// Respond over a region, from its integral images: a sum over a run of a row costs four
/// look-ups, not a read per pixel. The same responses as Respond, exactly (integer sums).
class RegionSums {
 public:
  /// Reads only `region` of `image` (clipped to it).
  RegionSums(const cv::Mat1b& image, const cv::Rect& region);
  /// Respond(image, mask, centre), for a mask that lies in the region there.
  MaskResponse Respond(const TernaryMask& mask, const cv::Point& centre) const;

 private:
  /// Sums of gray values and their squares over `runs` around `centre`.
  void Add(const std::vector<TernaryMask::Run>& runs, const cv::Point& centre, long& sum, long& sum_sq) const;
  cv::Point origin_;    ///< the region's top left in the image
  cv::Mat1i sum_;       ///< (rows + 1) x (cols + 1)
  cv::Mat1d sum_sq_;    ///< squares: whole numbers, exact in double
};

/// The square's centre to a fraction of a pixel: the centroid of darkness (the ring's mean
/// minus the gray value, clipped to 0..contrast) over the mask's square, band and ring. The
/// mask's response is flat over the band's width, so its peak only says which pixel.
Eigen::Vector2d DarknessCentroid(const cv::Mat1b& image, const TernaryMask& mask, const cv::Point& centre);

/// Where the square was found in a field.
struct SquareDetection {
  Eigen::Vector2d uv_px{Eigen::Vector2d::Zero()};  ///< its centre, sub-pixel
  double orientation_rad{0};                       ///< of its edges, in [0, pi/2)
  MaskResponse response;
};

/// The covariance of the error common to every relative fix (the helicopter from the square,
/// north and east) at the detection's pixel `uv_px`: the attitude reference's tilt offset, the
/// square's height above the ground and the observer's height and heading errors (`x`, `p`),
/// through the fix's Jacobian.
Eigen::Matrix2d TargetFixSystematicCovariance(const TargetParams& params, const CameraGeometry& camera,
                                              const FieldIntrinsics& k, const StateVector& x, const StateMatrix& p,
                                              const TiltAngles& tilt, const Eigen::Vector2d& uv_px);

class TargetTracker {
 public:
  /// `integrity`: the risk, false-alarm probability and alert limit its fixes are judged by.
  TargetTracker(const TargetParams& params, const IntegrityParams& integrity, const CameraGeometry& camera);

  /// One field: seek the square (around its prediction while tracked, else everywhere), check
  /// the fix (a wrong detection is left out: coasting) and update the relative filter; `x`, `p`
  /// are the 4D observer's state and covariance at the field's time.
  TargetEstimate Process(const cv::Mat1b& image, const FieldIntrinsics& k, const StateVector& x, const StateMatrix& p,
                         const TiltAngles& tilt, TimeUs t_us);
  /// The same on a field drawn on request: it asks for the region around the prediction while
  /// tracked, the whole field while acquiring.
  TargetEstimate Process(FieldPixels& field, const FieldIntrinsics& k, const StateVector& x, const StateMatrix& p,
                         const TiltAngles& tilt, TimeUs t_us);

  const std::optional<SquareDetection>& last_detection() const { return detection_; }

  /// While tracking, the region the next Process on a field at `t_us` would read around its
  /// prediction, judged from `x` (the observer's state before the cycle's updates): asked for
  /// early, with the search windows, it is drawn in the same pass; Process asks again for
  /// exactly what it reads. None while acquiring (the whole field).
  std::optional<PixelRect> ExpectedRegion(const FieldIntrinsics& k, const StateVector& x, const TiltAngles& tilt,
                                          TimeUs t_us) const;

 private:
  /// Where the square is sought around a prediction of the helicopter from the target, how
  /// far each way (track_search_m at the square's depth) [px], and the region that search reads.
  struct TrackedSearch {
    cv::Point start;
    int range_u{0}, range_v{0};
    PixelRect region;
  };
  std::optional<TrackedSearch> Around(const Eigen::Vector2d& from_target_ne, const FieldIntrinsics& k,
                                      const StateVector& on_plane, const TiltAngles& tilt) const;
  /// `field`: asked for what is read (none: `image` is whole).
  TargetEstimate Run(const cv::Mat1b& image, FieldPixels* field, const FieldIntrinsics& k, const StateVector& x,
                     const StateMatrix& p, const TiltAngles& tilt, TimeUs t_us);
  /// The best mask response over `range_u`, `range_v` around each start. What that reads must be
  /// in `image` already; `field` (when not null) is asked for the one mask's footprint the
  /// centroid is taken again around, which lies up to a mask's extent beyond it.
  std::optional<SquareDetection> Seek(const cv::Mat1b& image, FieldPixels* field, const std::vector<cv::Point>& starts,
                                      int range_u, int range_v, const std::vector<double>& orientations, double mu,
                                      double mv) const;
  /// Acquiring: the `candidates` best spots for the square, on a grid `step_u`, `step_v` apart.
  std::vector<cv::Point> AcquisitionSpots(const cv::Mat1b& image, double mu, double mv, int step_u, int step_v) const;
  void Predict(TimeUs t_us);
  /// The filter updated with a fix (not applied).
  std::pair<Eigen::Vector4d, Eigen::Matrix4d> Updated(const Eigen::Vector2d& p_ne_from_target) const;
  /// `measured`: a fix updated the filter this field; `excluded`: one was found and left out.
  TargetEstimate Estimate(const StateVector& x, bool measured, bool excluded) const;

  TargetParams params_;
  IntegrityParams integrity_;
  CameraGeometry camera_;
  bool started_{false};
  Eigen::Vector4d r_{Eigen::Vector4d::Zero()};  ///< helicopter from target: north, east, their rates
  Eigen::Matrix4d p_{Eigen::Matrix4d::Identity()};
  TimeUs t_us_{0}, last_fix_us_{0};
  double orientation_rad_{0};
  std::optional<SquareDetection> detection_;
  Eigen::Matrix2d systematic_{Eigen::Matrix2d::Zero()};  ///< at the last fix
  double fix_hpl_m_{0};  ///< the last fix's check
};

}  // namespace heli::vision
