#include "vision/extraction.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/check.h"
#include "core/config.h"

namespace heli::vision {
namespace {

// Candidate top-left corners (whole pixels) whose patch and search window fit in the field.
struct TopLeftRange {
  int x_lo{0}, x_hi{-1}, y_lo{0}, y_hi{-1};
  bool empty() const { return x_hi < x_lo || y_hi < y_lo; }
};

// Room on each side of a candidate for a centred box of `room_px` (rounded up).
int Margin(int room_px, int candidate_px) { return (std::max(room_px - candidate_px, 0) + 1) / 2; }

TopLeftRange Admissible(cv::Size field, const ExtractionParams& p) {
  const int mx = Margin(std::max(p.search_width_px, p.patch_size_px), p.candidate_width_px);
  const int my = Margin(std::max(p.search_height_px, p.patch_size_px), p.candidate_height_px);
  return {mx, field.width - p.candidate_width_px - mx, my,
          field.height - p.candidate_height_px - my};
}

// The score of a candidate is read at its "anchor" pixel: the one nearest its centre (for even
// sizes, right of and below it).
cv::Point AnchorOffset(const ExtractionParams& p) {
  return {p.candidate_width_px / 2, p.candidate_height_px / 2};
}

Eigen::Vector2d CentreOfAnchor(cv::Point anchor, const ExtractionParams& p) {
  const cv::Point top_left = anchor - AnchorOffset(p);
  return {top_left.x + (p.candidate_width_px - 1) / 2.0,
          top_left.y + (p.candidate_height_px - 1) / 2.0};
}

// Per pixel of edges above threshold: weight 1 and the doubled-angle vector (cos 2t, sin 2t),
// from the gradient without trigonometry. Three planes and arithmetic in place of selects, so
// that the loop vectorizes.
void OrientationPlanes(const cv::Mat& gx, const cv::Mat& gy, double threshold, cv::Mat planes[3]) {
  const float threshold_sq = static_cast<float>(threshold * threshold);
  for (int i = 0; i < 3; ++i) planes[i].create(gx.size(), CV_32F);
  for (int y = 0; y < gx.rows; ++y) {
    const std::int16_t* px = gx.ptr<std::int16_t>(y);
    const std::int16_t* py = gy.ptr<std::int16_t>(y);
    float* n = planes[0].ptr<float>(y);
    float* c = planes[1].ptr<float>(y);
    float* s = planes[2].ptr<float>(y);
    for (int x = 0; x < gx.cols; ++x) {
      const float fx = px[x], fy = py[x];
      const float m2 = fx * fx + fy * fy;
      const float strong = m2 > threshold_sq ? 1.0f : 0.0f;
      const float weight = strong / (m2 + (1.0f - strong));  // 1 / m2 on strong edges, else 0
      n[x] = strong;
      c[x] = (fx * fx - fy * fy) * weight;
      s[x] = 2.0f * fx * fy * weight;
    }
  }
}

// The meeting score from the Gaussian-weighted sums of the planes: weight n, vector (c, s).
float Score(float n, float c, float s) { return std::max(0.0f, 0.5f * (n - std::sqrt(c * c + s * s))); }

int KernelSize(double sigma_px) { return 2 * static_cast<int>(std::ceil(3 * sigma_px)) + 1; }

// The meeting score (smaller eigenvalue of the weighted orientation tensor) on a grid of every
// other pixel: the planes averaged over 2 x 2 pixels, then blurred by sigma / 2 (the blur of
// a quarter of the pixels, a quarter of the cost; RefinedScore gives full-resolution values).
// Score pixel (i, j) is the mean of field pixels (2i..2i+1, 2j..2j+1).
void MeetingScore(const cv::Mat& field, const ExtractionParams& p, double threshold,
                  ExtractionWorkspace& ws) {
  const cv::Mat* smooth = &field;
  if (p.median_ksize > 1) {
    cv::medianBlur(field, ws.smooth, p.median_ksize);
    smooth = &ws.smooth;
  }
  cv::Sobel(*smooth, ws.gx, CV_16S, 1, 0, 3);
  cv::Sobel(*smooth, ws.gy, CV_16S, 0, 1, 3);
  OrientationPlanes(ws.gx, ws.gy, threshold, ws.planes);
  const double half_sigma = 0.5 * p.meet_sigma_px;
  const cv::Size half_size(field.cols / 2, field.rows / 2);
  for (int i = 0; i < 3; ++i) {
    cv::resize(ws.planes[i], ws.half[i], half_size, 0, 0, cv::INTER_AREA);
    const int k = KernelSize(half_sigma);
    cv::GaussianBlur(ws.half[i], ws.half[i], cv::Size(k, k), half_sigma, half_sigma, cv::BORDER_REPLICATE);
  }
  ws.score.create(half_size, CV_32F);
  for (int y = 0; y < ws.score.rows; ++y) {
    const float* n = ws.half[0].ptr<float>(y);
    const float* c = ws.half[1].ptr<float>(y);
    const float* s = ws.half[2].ptr<float>(y);
    float* out = ws.score.ptr<float>(y);
    for (int x = 0; x < ws.score.cols; ++x) out[x] = Score(n[x], c[x], s[x]);
  }
  ws.kernel = cv::getGaussianKernel(KernelSize(p.meet_sigma_px), p.meet_sigma_px, CV_32F);
}

// The full-resolution score at field pixel `at`: the planes' sums under the separable
// Gaussian (GaussianBlur's kernel, the border replicated), at that one pixel.
float RefinedScore(const ExtractionWorkspace& ws, cv::Point at) {
  const int r = ws.kernel.rows / 2;
  const float* k = ws.kernel.ptr<float>(0);
  float sums[3] = {0, 0, 0};
  for (int dy = -r; dy <= r; ++dy) {
    const int y = std::clamp(at.y + dy, 0, ws.planes[0].rows - 1);
    float row[3] = {0, 0, 0};
    for (int dx = -r; dx <= r; ++dx) {
      const int x = std::clamp(at.x + dx, 0, ws.planes[0].cols - 1);
      for (int i = 0; i < 3; ++i) row[i] += k[dx + r] * ws.planes[i].at<float>(y, x);
    }
    for (int i = 0; i < 3; ++i) sums[i] += k[dy + r] * row[i];
  }
  return Score(sums[0], sums[1], sums[2]);
}

// The full-resolution maximum of `window` (in anchor pixels) nearest the coarse maximum at
// half-resolution pixel `coarse`: the best of the 4 pixels it averages and their neighbours,
// then uphill to a local maximum inside the window.
std::pair<cv::Point, float> Refine(const ExtractionWorkspace& ws, const cv::Rect& window, cv::Point coarse) {
  std::pair<cv::Point, float> best{cv::Point(-1, -1), -1.0f};
  const cv::Rect half_field(cv::Point(0, 0), ws.score.size());
  const auto consider = [&](cv::Point at) {
    // Within the window, and off what Suppress zeroed (near tracked features, clipped spots).
    const cv::Point cell(at.x / 2, at.y / 2);
    if (!window.contains(at) || !half_field.contains(cell) || ws.score.at<float>(cell) <= 0.0f) return;
    const float score = RefinedScore(ws, at);
    if (score > best.second) best = {at, score};
  };
  for (int y = 2 * coarse.y - 1; y <= 2 * coarse.y + 2; ++y) {
    for (int x = 2 * coarse.x - 1; x <= 2 * coarse.x + 2; ++x) consider({x, y});
  }
  constexpr int kMaxSteps = 8;  // a maximum lies within a pixel or two of the coarse one
  for (int step = 0; step < kMaxSteps && best.second >= 0; ++step) {
    const cv::Point from = best.first;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) consider(from + cv::Point(dx, dy));
    }
    if (best.first == from) break;
  }
  return best;
}

// The half-resolution pixels whose field pixels all lie in `window` (at least one).
cv::Rect HalfOf(const cv::Rect& window, cv::Size half_size) {
  const int x0 = (window.x + 1) / 2, y0 = (window.y + 1) / 2;
  const int x1 = std::max(x0, (window.x + window.width) / 2 - 1), y1 = std::max(y0, (window.y + window.height) / 2 - 1);
  return cv::Rect(cv::Point(x0, y0), cv::Point(std::min(x1, half_size.width - 1) + 1, std::min(y1, half_size.height - 1) + 1));
}

// Zeroes the (half-resolution) score of every candidate whose centre is within radius_px of a
// point: half-resolution pixel (i, j) stands for the anchors around (2i + 0.5, 2j + 0.5).
void Suppress(cv::Mat& score, const std::vector<Eigen::Vector2d>& points_px, double radius_px,
              const ExtractionParams& p) {
  const Eigen::Vector2d anchor_minus_centre =
      Eigen::Vector2d(AnchorOffset(p).x, AnchorOffset(p).y) - CentreOfAnchor(AnchorOffset(p), p);
  radius_px *= 0.5;
  for (const Eigen::Vector2d& point : points_px) {
    const Eigen::Vector2d a =
        0.5 * (point + anchor_minus_centre) - Eigen::Vector2d(0.25, 0.25);  // the anchor there, half resolution
    const int x0 = std::max(0, static_cast<int>(std::floor(a.x() - radius_px)));
    const int x1 = std::min(score.cols - 1, static_cast<int>(std::ceil(a.x() + radius_px)));
    const int y0 = std::max(0, static_cast<int>(std::floor(a.y() - radius_px)));
    const int y1 = std::min(score.rows - 1, static_cast<int>(std::ceil(a.y() + radius_px)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        if ((Eigen::Vector2d(x, y) - a).norm() <= radius_px) score.at<float>(y, x) = 0;
      }
    }
  }
}

// Share of the candidate window centred at `centre` whose pixels are clipped (0 or 255).
double ClippedShare(const cv::Mat& field, const Eigen::Vector2d& centre, const ExtractionParams& p) {
  const cv::Rect box(static_cast<int>(std::lround(centre.x() - 0.5 * (p.candidate_width_px - 1))),
                     static_cast<int>(std::lround(centre.y() - 0.5 * (p.candidate_height_px - 1))),
                     p.candidate_width_px, p.candidate_height_px);
  int clipped = 0;
  for (int y = box.y; y < box.y + box.height; ++y) {
    const std::uint8_t* row = field.ptr<std::uint8_t>(y);
    for (int x = box.x; x < box.x + box.width; ++x) clipped += (row[x] == 0 || row[x] == 255) ? 1 : 0;
  }
  return static_cast<double>(clipped) / box.area();
}

// Offset of window i of n spread evenly over `slack` pixels (centred when alone).
int Spread(int i, int n, int slack) {
  return n > 1 ? static_cast<int>(std::lround(static_cast<double>(i) * slack / (n - 1)))
               : slack / 2;
}

// The extraction windows as rectangles of anchor pixels, spread over the admissible range
// (overlapping where they do not fit side by side).
std::vector<cv::Rect> AnchorWindows(const TopLeftRange& r, const ExtractionParams& p) {
  const int span_x = r.x_hi - r.x_lo + 1, span_y = r.y_hi - r.y_lo + 1;
  const int w = std::min(p.window_width_px, span_x), h = std::min(p.window_height_px, span_y);
  std::vector<cv::Rect> windows;
  for (int j = 0; j < p.windows_down; ++j) {
    for (int i = 0; i < p.windows_across; ++i) {
      const cv::Point top_left(r.x_lo + Spread(i, p.windows_across, span_x - w),
                               r.y_lo + Spread(j, p.windows_down, span_y - h));
      windows.emplace_back(top_left + AnchorOffset(p), cv::Size(w, h));
    }
  }
  return windows;
}

// Best first; a candidate closer than min_separation_px to a better one is dropped.
std::vector<Candidate> RankAndSeparate(std::vector<Candidate> found, double min_separation_px) {
  std::stable_sort(found.begin(), found.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score > b.score; });
  std::vector<Candidate> kept;
  for (const Candidate& c : found) {
    const bool apart = std::none_of(kept.begin(), kept.end(), [&](const Candidate& k) {
      return (k.uv_px - c.uv_px).norm() < min_separation_px;
    });
    if (apart) kept.push_back(c);
  }
  return kept;
}

}  // namespace

std::vector<std::string> ExtractionParams::Validate() const {
  config::Problems p;
  p.Require(median_ksize >= 1 && median_ksize <= 7 && median_ksize % 2 == 1, "median_ksize",
            "must be odd, 1..7 (1: no median filter)");
  p.Require(edge_threshold_min > 0, "edge_threshold_min", "must be > 0");
  p.Require(edge_threshold_max >= edge_threshold_min, "edge_threshold_max",
            "must be >= edge_threshold_min");
  p.Require(edge_threshold >= edge_threshold_min && edge_threshold <= edge_threshold_max,
            "edge_threshold", "must be within edge_threshold_min..edge_threshold_max");
  p.Require(edge_threshold_step > 1, "edge_threshold_step", "must be > 1");
  p.Require(features_few >= 0, "features_few", "must be >= 0");
  p.Require(features_many >= features_few, "features_many", "must be >= features_few");
  p.Require(meet_sigma_px >= 0.5 && meet_sigma_px <= 10, "meet_sigma_px", "must be in 0.5..10");
  p.Require(min_score > 0 && min_score <= 0.5, "min_score", "must be in (0, 0.5]");
  p.Require(windows_across >= 1, "windows_across", "must be >= 1");
  p.Require(windows_down >= 1, "windows_down", "must be >= 1");
  p.Require(window_width_px >= 1, "window_width_px", "must be >= 1");
  p.Require(window_height_px >= 1, "window_height_px", "must be >= 1");
  p.Require(candidate_width_px >= 3, "candidate_width_px", "must be >= 3");
  p.Require(candidate_height_px >= 3, "candidate_height_px", "must be >= 3");
  p.Require(patch_size_px >= 1, "patch_size_px", "must be >= 1");
  p.Require(search_width_px >= candidate_width_px, "search_width_px",
            "must be >= candidate_width_px");
  p.Require(search_height_px >= candidate_height_px, "search_height_px",
            "must be >= candidate_height_px");
  p.Require(min_separation_px >= 0, "min_separation_px", "must be >= 0");
  p.Require(max_clipped_share >= 0 && max_clipped_share <= 1, "max_clipped_share", "must be in 0..1");
  return p.Take();
}

std::vector<Candidate> ExtractCandidates(const cv::Mat& field_u8, const ExtractionParams& params,
                                         double edge_threshold,
                                         const std::vector<Eigen::Vector2d>& avoid_uv_px,
                                         double avoid_radius_px) {
  ExtractionWorkspace workspace;
  return ExtractCandidates(field_u8, params, edge_threshold, avoid_uv_px, avoid_radius_px,
                           workspace);
}

std::vector<Candidate> ExtractCandidates(const cv::Mat& field_u8, const ExtractionParams& params,
                                         double edge_threshold,
                                         const std::vector<Eigen::Vector2d>& avoid_uv_px,
                                         double avoid_radius_px, ExtractionWorkspace& workspace) {
  HELI_CHECK(field_u8.type() == CV_8UC1, "field must be CV_8UC1");
  HELI_CHECK(edge_threshold > 0, "edge threshold " << edge_threshold << " must be > 0");
  HELI_CHECK(avoid_radius_px >= 0, "avoid radius " << avoid_radius_px << " must be >= 0");
  const TopLeftRange range = Admissible(field_u8.size(), params);
  if (range.empty()) return {};  // field too small for a patch and its search window
  MeetingScore(field_u8, params, edge_threshold, workspace);
  cv::Mat& score = workspace.score;
  Suppress(score, avoid_uv_px, avoid_radius_px, params);
  std::vector<Candidate> found;
  constexpr int kTriesPerWindow = 3;  // past clipped spots to the window's next best
  for (const cv::Rect& window : AnchorWindows(range, params)) {
    const cv::Rect half = HalfOf(window, score.size());
    for (int attempt = 0; attempt < kTriesPerWindow; ++attempt) {
      double coarse = 0;
      cv::Point at;
      cv::minMaxLoc(score(half), nullptr, &coarse, nullptr, &at);
      if (coarse <= 0) break;
      const auto [anchor, best] = Refine(workspace, window, half.tl() + at);
      if (best < params.min_score) break;
      const Eigen::Vector2d centre = CentreOfAnchor(anchor, params);
      if (ClippedShare(field_u8, centre, params) <= params.max_clipped_share) {
        found.push_back({centre, best});
        break;
      }
      Suppress(score, {centre}, std::max(params.min_separation_px, 2.0), params);  // at least its own cells
    }
  }
  return RankAndSeparate(std::move(found), params.min_separation_px);
}

std::vector<cv::Rect> ExtractionWindows(cv::Size size, const ExtractionParams& params) {
  const TopLeftRange range = Admissible(size, params);
  return range.empty() ? std::vector<cv::Rect>{} : AnchorWindows(range, params);
}

double AdaptThreshold(double threshold, int features_tracked, const ExtractionParams& params) {
  double next = threshold;
  if (features_tracked < params.features_few) next = threshold / params.edge_threshold_step;
  if (features_tracked > params.features_many) next = threshold * params.edge_threshold_step;
  return std::clamp(next, params.edge_threshold_min, params.edge_threshold_max);
}

}  // namespace heli::vision
