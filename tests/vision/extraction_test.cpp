#include "vision/extraction.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>
#include <vector>

#include "vision/vision_image.h"

namespace heli::vision {
namespace {

// The score's maximum sits about half a Gaussian sigma (1.25 px) inside a corner on each axis,
// plus the half pixel between an even-sized window's centre and its anchor pixel.
constexpr double kCornerTolerancePx = 3.0;
// Of the 12 corners below, those in the gaps between extraction windows may be missed.
constexpr int kMinCornersFound = 10;

constexpr int kFieldW = 756, kFieldH = 288;
constexpr std::uint8_t kDark = 40, kBright = 200;

// Sensor-like noise of +-2 gray levels (mt19937's top bits, the same on every library): far
// below the edge threshold after the median filter.
void AddNoise(cv::Mat& field, std::uint32_t seed) {
  std::mt19937 gen(seed);
  for (int y = 0; y < field.rows; ++y) {
    for (int x = 0; x < field.cols; ++x) {
      std::uint8_t& px = field.at<std::uint8_t>(y, x);
      px = cv::saturate_cast<std::uint8_t>(px + static_cast<int>(gen() >> 30) - 2);
    }
  }
}

// Three bright rectangles on a dark field, corners well inside the usable area.
struct RectangleField {
  std::vector<cv::Rect> rects{{100, 50, 120, 70}, {330, 120, 140, 90}, {560, 60, 100, 150}};
  cv::Mat image{kFieldH, kFieldW, CV_8UC1, cv::Scalar(kDark)};

  RectangleField() {
    for (const cv::Rect& r : rects) cv::rectangle(image, r, cv::Scalar(kBright), cv::FILLED);
    AddNoise(image, 5);
  }
  // Corners on the pixel grid's edges: between the last dark and first bright pixel.
  std::vector<Eigen::Vector2d> Corners() const {
    std::vector<Eigen::Vector2d> corners;
    for (const cv::Rect& r : rects) {
      for (double u : {r.x - 0.5, r.x + r.width - 0.5}) {
        for (double v : {r.y - 0.5, r.y + r.height - 0.5}) corners.emplace_back(u, v);
      }
    }
    return corners;
  }
};

double NearestDistance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& q : points) best = std::min(best, (p - q).norm());
  return best;
}

std::vector<Candidate> Extract(const cv::Mat& field, const std::vector<Eigen::Vector2d>& avoid = {},
                               double avoid_radius_px = 0) {
  const ExtractionParams params;
  return ExtractCandidates(field, params, params.edge_threshold, avoid, avoid_radius_px);
}

// A straight step edge through the field's centre at `angle_deg`, anti-aliased as a camera
// would see it (each pixel's gray is its covered fraction, approximated by the signed distance).
cv::Mat StraightEdgeField(double angle_deg) {
  const double a = angle_deg * CV_PI / 180;
  const Eigen::Vector2d normal(-std::sin(a), std::cos(a));
  cv::Mat field(kFieldH, kFieldW, CV_8UC1);
  for (int y = 0; y < kFieldH; ++y) {
    for (int x = 0; x < kFieldW; ++x) {
      const double d = normal.dot(Eigen::Vector2d(x - kFieldW / 2.0, y - kFieldH / 2.0));
      const double covered = std::clamp(d + 0.5, 0.0, 1.0);
      field.at<std::uint8_t>(y, x) =
          cv::saturate_cast<std::uint8_t>(kDark + (kBright - kDark) * covered);
    }
  }
  AddNoise(field, 9);
  return field;
}

TEST(ExtractionTest, CandidatesLandOnRectangleCorners) {
  // GIVEN three bright rectangles on a dark, slightly noisy field
  const RectangleField f;
  // WHEN candidates are extracted
  const std::vector<Candidate> candidates = Extract(f.image);
  // THEN each lies on a corner (none on the straight sides or in the flat areas), and most
  // corners are found
  ASSERT_GE(static_cast<int>(candidates.size()), kMinCornersFound);
  for (const Candidate& c : candidates) {
    EXPECT_LE(NearestDistance(c.uv_px, f.Corners()), kCornerTolerancePx)
        << "candidate at " << c.uv_px.transpose() << " score " << c.score;
  }
}

TEST(ExtractionTest, PassesOverCornersOfClippedAreas) {
  // GIVEN the rectangles' field with the middle one clipped white (a glint: 255, no texture)
  RectangleField f;
  const cv::Rect glint = f.rects[1];
  f.image(glint).setTo(255);
  // WHEN candidates are extracted with and without the clipped-share rule
  ExtractionParams off;
  off.max_clipped_share = 1.0;
  const std::vector<Candidate> with_rule = Extract(f.image);
  const std::vector<Candidate> without_rule =
      ExtractCandidates(f.image, off, off.edge_threshold, {}, 0);
  // THEN without it the glint's corners are candidates, with it none is (a corner window
  // holds a quarter of clipped pixels), and the other rectangles' corners still are
  const auto on_glint = [&](const std::vector<Candidate>& found) {
    return std::count_if(found.begin(), found.end(), [&](const Candidate& c) {
      return std::abs(c.uv_px.x() - glint.x) < 20 || std::abs(c.uv_px.x() - (glint.x + glint.width)) < 20
                 ? std::abs(c.uv_px.y() - glint.y) < 20 || std::abs(c.uv_px.y() - (glint.y + glint.height)) < 20
                 : false;
    });
  };
  EXPECT_GE(on_glint(without_rule), 2);
  EXPECT_EQ(on_glint(with_rule), 0);
  EXPECT_GE(static_cast<int>(with_rule.size()), 6);
}

TEST(ExtractionTest, NothingOnStraightEdgesOrFlatField) {
  for (double angle_deg : {0.0, 90.0, 30.0, 67.0}) {
    // GIVEN a field crossed by one long straight edge
    // WHEN candidates are extracted THEN there are none: the edge constrains one direction only
    EXPECT_TRUE(Extract(StraightEdgeField(angle_deg)).empty()) << angle_deg << " deg";
  }
  // GIVEN a flat noisy field WHEN extracted THEN nothing
  cv::Mat flat(kFieldH, kFieldW, CV_8UC1, cv::Scalar(120));
  AddNoise(flat, 3);
  EXPECT_TRUE(Extract(flat).empty());
}

TEST(ExtractionTest, ThresholdAboveEveryEdgeFindsNothing) {
  // GIVEN the rectangles (edge magnitude at most 4 x 160 x sqrt(2) at a corner)
  const RectangleField f;
  const ExtractionParams params;
  // WHEN the threshold exceeds every edge's magnitude
  const double above_every_edge = 4.0 * (kBright - kDark) * std::sqrt(2.0) + 1;
  // THEN nothing is found, while the default threshold finds corners
  EXPECT_TRUE(ExtractCandidates(f.image, params, above_every_edge, {}, 0).empty());
  EXPECT_FALSE(ExtractCandidates(f.image, params, params.edge_threshold, {}, 0).empty());
}

TEST(ExtractionTest, AvoidListIsRespected) {
  // GIVEN the rectangles and the first three candidates as features already tracked
  const RectangleField f;
  const std::vector<Candidate> all = Extract(f.image);
  ASSERT_GE(all.size(), 3u);
  const std::vector<Eigen::Vector2d> tracked{all[0].uv_px, all[1].uv_px, all[2].uv_px};
  const double radius_px = 25;
  // WHEN extracting again around them
  const std::vector<Candidate> fresh = Extract(f.image, tracked, radius_px);
  // THEN no candidate is within the radius of a tracked feature, and the other corners remain
  for (const Candidate& c : fresh) EXPECT_GT(NearestDistance(c.uv_px, tracked), radius_px);
  EXPECT_GE(fresh.size(), all.size() - tracked.size());
}

TEST(ExtractionTest, CandidatesAreRankedSeparatedAndFitTheirWindows) {
  // GIVEN a textured field (smooth noise and shapes)
  std::mt19937 gen(17);
  cv::Mat coarse(kFieldH / 8, kFieldW / 8, CV_8UC1);
  for (int i = 0; i < static_cast<int>(coarse.total()); ++i)
    coarse.data[i] = static_cast<std::uint8_t>(gen() >> 24);
  cv::Mat field;
  cv::resize(coarse, field, cv::Size(kFieldW, kFieldH), 0, 0, cv::INTER_CUBIC);
  const ExtractionParams params;
  // WHEN extracted
  const std::vector<Candidate> c = Extract(field);
  // THEN best first, at most one per window, apart, with room for search window and patch
  ASSERT_FALSE(c.empty());
  EXPECT_LE(static_cast<int>(c.size()), params.windows_across * params.windows_down);
  const double half_w = (std::max(params.search_width_px, params.patch_size_px) - 1) / 2.0;
  const double half_h = (std::max(params.search_height_px, params.patch_size_px) - 1) / 2.0;
  for (size_t i = 0; i < c.size(); ++i) {
    if (i > 0) { EXPECT_GE(c[i - 1].score, c[i].score); }
    EXPECT_GE(c[i].score, params.min_score);
    EXPECT_GE(c[i].uv_px.x() - half_w, 0.0);
    EXPECT_LE(c[i].uv_px.x() + half_w, kFieldW - 1.0);
    EXPECT_GE(c[i].uv_px.y() - half_h, 0.0);
    EXPECT_LE(c[i].uv_px.y() + half_h, kFieldH - 1.0);
    for (size_t j = 0; j < i; ++j)
      EXPECT_GE((c[i].uv_px - c[j].uv_px).norm(), params.min_separation_px);
  }
}

TEST(ExtractionTest, CoarseToFineSearchFindsFullResolutionScoreMaxima) {
  // GIVEN a textured field, extracted through a workspace (which keeps the orientation planes)
  std::mt19937 gen(23);
  cv::Mat coarse(kFieldH / 6, kFieldW / 6, CV_8UC1);
  for (int i = 0; i < static_cast<int>(coarse.total()); ++i) coarse.data[i] = static_cast<std::uint8_t>(gen() >> 24);
  cv::Mat field;
  cv::resize(coarse, field, cv::Size(kFieldW, kFieldH), 0, 0, cv::INTER_CUBIC);
  AddNoise(field, 3);
  const ExtractionParams params;
  ExtractionWorkspace ws;
  const std::vector<Candidate> found = ExtractCandidates(field, params, params.edge_threshold, {}, 0, ws);
  ASSERT_GE(found.size(), 10u);
  // WHEN the score is computed the plain way: every plane blurred at full resolution
  cv::Mat1f blurred[3];
  const int k = 2 * static_cast<int>(std::ceil(3 * params.meet_sigma_px)) + 1;
  for (int i = 0; i < 3; ++i) {
    cv::GaussianBlur(ws.planes[i], blurred[i], cv::Size(k, k), params.meet_sigma_px, params.meet_sigma_px,
                     cv::BORDER_REPLICATE);
  }
  const auto score = [&](int x, int y) {
    const double c = blurred[1](y, x), s = blurred[2](y, x);
    return std::max(0.0, 0.5 * (blurred[0](y, x) - std::sqrt(c * c + s * s)));
  };
  // THEN each candidate's score is that score at its anchor pixel (the centre plus half a
  // pixel, for even sizes), and a local maximum of it in an extraction window that holds it
  const std::vector<cv::Rect> windows = ExtractionWindows(field.size(), params);
  for (const Candidate& c : found) {
    const cv::Point a(static_cast<int>(std::lround(c.uv_px.x() + 0.5)), static_cast<int>(std::lround(c.uv_px.y() + 0.5)));
    EXPECT_NEAR(c.score, score(a.x, a.y), 1e-5) << c.uv_px.transpose();
    const bool local_maximum = std::any_of(windows.begin(), windows.end(), [&](const cv::Rect& w) {
      if (!w.contains(a)) return false;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const cv::Point n = a + cv::Point(dx, dy);
          if (w.contains(n) && score(n.x, n.y) > c.score + 1e-5) return false;
        }
      }
      return true;
    });
    EXPECT_TRUE(local_maximum) << c.uv_px.transpose();
  }
}

TEST(ExtractionTest, RepeatableAndWorkspaceChangesNothing) {
  // GIVEN the rectangles and a workspace used for an unrelated field first
  const RectangleField f;
  const ExtractionParams params;
  ExtractionWorkspace workspace;
  ExtractCandidates(StraightEdgeField(30), params, params.edge_threshold, {}, 0, workspace);
  // WHEN extracted twice, with and without the workspace
  const std::vector<Candidate> a = Extract(f.image);
  const std::vector<Candidate> b =
      ExtractCandidates(f.image, params, params.edge_threshold, {}, 0, workspace);
  // THEN bit-equal results
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].uv_px, b[i].uv_px);
    EXPECT_EQ(a[i].score, b[i].score);
  }
}

TEST(ExtractionTest, ThresholdAdaptationIsMonotoneAndBounded) {
  const ExtractionParams p;
  for (double t = p.edge_threshold_min; t <= p.edge_threshold_max; t += 7.5) {
    double previous = 0;
    for (int n = 0; n <= 3 * p.features_many; ++n) {
      // GIVEN a threshold and a number of tracked features WHEN adapted
      const double next = AdaptThreshold(t, n, p);
      // THEN it stays within bounds, never falls as more features are tracked, falls when few
      // are tracked and rises when many are (unless at a bound)
      EXPECT_GE(next, p.edge_threshold_min);
      EXPECT_LE(next, p.edge_threshold_max);
      EXPECT_GE(next, previous) << "t " << t << " n " << n;
      if (n < p.features_few) { EXPECT_TRUE(next < t || next == p.edge_threshold_min); }
      if (n > p.features_many) { EXPECT_TRUE(next > t || next == p.edge_threshold_max); }
      if (n >= p.features_few && n <= p.features_many) { EXPECT_EQ(next, t); }
      previous = next;
    }
  }
}

TEST(ExtractionParamsTest, ValidateCatchesBadParams) {
  // GIVEN the defaults and a set of broken params
  EXPECT_TRUE(ExtractionParams{}.Validate().empty());
  ExtractionParams bad;
  bad.median_ksize = 4;           // even
  bad.edge_threshold = 500;       // above edge_threshold_max
  bad.edge_threshold_step = 1.0;  // would never adapt
  bad.min_score = 0;              // would propose flat windows
  bad.search_height_px = 20;      // smaller than the candidate
  // WHEN validated THEN each problem is named
  const std::vector<std::string> problems = bad.Validate();
  ASSERT_EQ(problems.size(), 5u);
  for (const char* key :
       {"median_ksize", "edge_threshold", "edge_threshold_step", "min_score", "search_height_px"}) {
    EXPECT_TRUE(std::any_of(problems.begin(), problems.end(), [key](const std::string& s) {
      return s.rfind(std::string(key) + ":", 0) == 0;
    })) << key;
  }
}

TEST(VisionImageTest, AsMatWrapsTheImageWithoutCopying) {
  // GIVEN an image whose rows are padded (stride > width)
  Image image;
  image.width = 5;
  image.height = 3;
  image.stride = 8;
  image.pixels.assign(static_cast<size_t>(image.stride) * image.height, 0);
  image.pixels[1 * 8 + 4] = 99;
  // WHEN wrapped
  const cv::Mat m = AsMat(image);
  // THEN it shares the pixels and addresses them as (row, col)
  EXPECT_EQ(m.cols, 5);
  EXPECT_EQ(m.rows, 3);
  EXPECT_EQ(m.data, image.pixels.data());
  EXPECT_EQ(m.at<std::uint8_t>(1, 4), 99);
}

}  // namespace
}  // namespace heli::vision
