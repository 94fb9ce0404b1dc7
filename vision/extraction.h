#pragma once
// Feature extraction on one field, as the paper: median filter -> Sobel magnitude and
// direction -> threshold on the magnitude -> windows where edges of different orientations
// meet, the best one in each of a set of overlapping extraction windows.
//
// Where edges meet: each above-threshold edge pixel contributes its orientation theta (unit
// weight, whatever its contrast) to an orientation tensor, Gaussian-weighted around the
// candidate point:  J = sum w (cos t, sin t)(cos t, sin t)^T.  Its smaller eigenvalue,
//   score = (n - |(sum w cos 2t, sum w sin 2t)|) / 2,   n = sum w  (weights sum to 1),
// is 0 on a straight edge of any direction and grows with the share of edge pixels that
// constrain the least constrained direction: 0..0.5, about 0.12 at a clean right angle. A small
// Gaussian keeps the maximum on the meeting point (a flat 30x28 box would push it half a
// window away, where the box holds the most of both arms).
#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace heli::vision {

/// Extraction settings (YAML `extraction`).
struct ExtractionParams {
  int median_ksize{3};            ///< median filter aperture (odd)
  double edge_threshold{100};     ///< initial; on 3x3 Sobel |g|: a step of d grays gives 4 d
  double edge_threshold_min{40};  ///< bounds of the adapted threshold
  double edge_threshold_max{400};
  double edge_threshold_step{1.25};  ///< factor per adaptation step (> 1)
  int features_few{8};               ///< fewer tracked: lower the threshold
  int features_many{16};             ///< more tracked: raise it
  double meet_sigma_px{2.5};         ///< Gaussian scale at which orientations are compared
  double min_score{0.05};            ///< candidates below this are dropped (0..0.5)
  int windows_across{8};             ///< the paper's 24 extraction windows of 90 x 75
  int windows_down{3};
  int window_width_px{90};  ///< in candidate centres: where one window may propose
  int window_height_px{75};
  int candidate_width_px{30};  ///< the template cut around a candidate
  int candidate_height_px{28};
  int patch_size_px{48};    ///< the stored patch (for rotated templates) must fit the field
  int search_width_px{80};  ///< ... and so must the tracker's search window
  int search_height_px{52};
  double min_separation_px{20};  ///< between candidates (overlapping windows see the same point)
  /// Candidates whose window holds more than this share of clipped pixels (0 or 255: glints,
  /// a saturated sky) are passed over: their texture is cut off, not seen.
  double max_clipped_share{0.2};

  template <class V>
  void Visit(V& v) {
    v("median_ksize", median_ksize);
    v("edge_threshold", edge_threshold);
    v("edge_threshold_min", edge_threshold_min);
    v("edge_threshold_max", edge_threshold_max);
    v("edge_threshold_step", edge_threshold_step);
    v("features_few", features_few);
    v("features_many", features_many);
    v("meet_sigma_px", meet_sigma_px);
    v("min_score", min_score);
    v("windows_across", windows_across);
    v("windows_down", windows_down);
    v("window_width_px", window_width_px);
    v("window_height_px", window_height_px);
    v("candidate_width_px", candidate_width_px);
    v("candidate_height_px", candidate_height_px);
    v("patch_size_px", patch_size_px);
    v("search_width_px", search_width_px);
    v("search_height_px", search_height_px);
    v("min_separation_px", min_separation_px);
    v("max_clipped_share", max_clipped_share);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// A proposed feature: the centre of a candidate_width x candidate_height window whose
/// top-left is a whole pixel (centre = top-left + (size - 1) / 2).
struct Candidate {
  Eigen::Vector2d uv_px{Eigen::Vector2d::Zero()};  ///< centre, u right, v down
  double score{0};                                 ///< meeting score, 0..0.5
};

/// Field-sized buffers ExtractCandidates reuses when given the same workspace again (fresh
/// ones each call cost page faults: about a millisecond per field). Contents are scratch.
struct ExtractionWorkspace {
  cv::Mat smooth, gx, gy;
  cv::Mat planes[3];  ///< weight and doubled-angle vector per field pixel
  cv::Mat half[3];    ///< the planes at half resolution, blurred
  cv::Mat score;      ///< the meeting score at half resolution
  cv::Mat kernel;     ///< the full-resolution Gaussian, for the refinement
};

/// Candidates of one 8-bit field (CV_8UC1), best first: at most one per extraction window,
/// none within avoid_radius_px of `avoid_uv_px` (features already tracked), none closer than
/// min_separation_px to a better one, none on clipped areas (max_clipped_share), all with
/// room for the patch and search window.
std::vector<Candidate> ExtractCandidates(const cv::Mat& field_u8, const ExtractionParams& params,
                                         double edge_threshold,
                                         const std::vector<Eigen::Vector2d>& avoid_uv_px,
                                         double avoid_radius_px);

/// The same, with buffers kept in `workspace` between calls (same results).
std::vector<Candidate> ExtractCandidates(const cv::Mat& field_u8, const ExtractionParams& params,
                                         double edge_threshold,
                                         const std::vector<Eigen::Vector2d>& avoid_uv_px,
                                         double avoid_radius_px, ExtractionWorkspace& workspace);

/// The extraction windows of a field of `size`, as rectangles of anchor pixels (a candidate's
/// anchor is the pixel right of and below its centre, for even sizes: centre + half a pixel);
/// each proposes the best candidate anchored inside it.
std::vector<cv::Rect> ExtractionWindows(cv::Size size, const ExtractionParams& params);

/// The next edge threshold: lower (by edge_threshold_step) when fewer than features_few are
/// tracked, higher when more than features_many, within [edge_threshold_min, edge_threshold_max].
double AdaptThreshold(double threshold, int features_tracked, const ExtractionParams& params);

}  // namespace heli::vision
