#include "vision/ncc.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

namespace heli::vision {
namespace {

// OpenCV computes the cross term through a float DFT; ours is exact. Their difference on
// 30x28 templates stays near 1e-6, so 1e-4 is loose for OpenCV yet catches any formula slip.
constexpr double kOpenCvTolerance = 1e-4;
// Quadratic peak fit on a band-limited pattern: bias of a few hundredths of a pixel.
constexpr double kSubPixelTolerancePx = 0.1;
// The contract: the fit moves at most half a pixel from the integer peak (farther, another
// integer position would be nearer).
constexpr double kMaxSubPixelStepPx = 0.5;
// A periodic pattern repeats exactly inside the window: only gray-level rounding separates
// the copies.
constexpr double kPeriodicPeakGap = 0.02;
// Smooth random texture: beyond 3 px the correlation is noise of ~0.1, far below a true match
// (the peak's own neighbours, within 3 px, are above 0.7).
constexpr double kUniqueMinPeakGap = 0.5;
// An exact copy: exact integer sums, then a float division and root (the surface is float).
constexpr double kExactCopyTolerance = 1e-6;

constexpr int kTemplateW = 30, kTemplateH = 28, kWindowW = 80, kWindowH = 52;

// Uniform gray noise from a locally seeded generator (top byte of mt19937: identical on every
// standard library, unlike std::uniform_int_distribution).
cv::Mat RandomImage(int rows, int cols, std::uint32_t seed) {
  std::mt19937 gen(seed);
  cv::Mat img(rows, cols, CV_8UC1);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x)
      img.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(gen() >> 24);
  }
  return img;
}

// A smooth band-limited pattern (periods 9..29 px) rendered analytically at (x + shift_x, y +
// shift_y).
cv::Mat SmoothPattern(int rows, int cols, double shift_x = 0, double shift_y = 0) {
  constexpr double k2Pi = 2 * std::numbers::pi;
  cv::Mat img(rows, cols, CV_8UC1);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const double u = x + shift_x, v = y + shift_y;
      const double g = 128 + 40 * std::cos(k2Pi * (u / 17 + v / 23)) +
                       30 * std::cos(k2Pi * (u / 11 - v / 13) + 1.0) +
                       25 * std::sin(k2Pi * (v / 9 + u / 29) + 2.0);
      img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(std::lround(g));
    }
  }
  return img;
}

double MaxAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  EXPECT_EQ(a.size(), b.size());
  return cv::norm(a, b, cv::NORM_INF);
}

cv::Mat OpenCvSurface(const cv::Mat& window, const cv::Mat& patch) {
  cv::Mat out;
  cv::matchTemplate(window, patch, out, cv::TM_CCOEFF_NORMED);
  return out;
}

std::vector<NccKernel> SupportedKernels() {
  std::vector<NccKernel> kernels;
  for (NccKernel k :
       {NccKernel::kPortable, NccKernel::kAvx2, NccKernel::kAvxVnni, NccKernel::kAvx512Vnni}) {
    if (NccKernelSupported(k)) kernels.push_back(k);
  }
  return kernels;
}

TEST(NccTest, EqualsOpenCvAtEveryPositionOnRandomInputs) {
  for (NccKernel kernel : SupportedKernels()) {
    for (std::uint32_t seed = 1; seed <= 5; ++seed) {
      // GIVEN a random template and a random search window
      const cv::Mat patch = RandomImage(kTemplateH, kTemplateW, seed);
      const cv::Mat window = RandomImage(kWindowH, kWindowW, 1000 + seed);
      // WHEN both correlate them
      cv::Mat ours;
      CorrelationSurface(MakeTemplate(patch), window, ours, kernel);
      // THEN every position agrees
      EXPECT_LE(MaxAbsDiff(ours, OpenCvSurface(window, patch)), kOpenCvTolerance)
          << "kernel " << static_cast<int>(kernel) << " seed " << seed;
    }
  }
}

TEST(NccTest, EqualsOpenCvOnSmoothTexture) {
  // GIVEN a template cut from a smooth texture and a window elsewhere in it (values near +-1)
  const cv::Mat image = SmoothPattern(120, 160);
  const cv::Mat patch = image(cv::Rect(61, 37, kTemplateW, kTemplateH)).clone();
  const cv::Mat window = image(cv::Rect(40, 20, kWindowW, kWindowH));
  for (NccKernel kernel : SupportedKernels()) {
    // WHEN we correlate
    cv::Mat ours;
    CorrelationSurface(MakeTemplate(patch), window, ours, kernel);
    // THEN it matches OpenCV
    EXPECT_LE(MaxAbsDiff(ours, OpenCvSurface(window, patch)), kOpenCvTolerance);
  }
}

TEST(NccTest, KernelsGiveBitIdenticalSurfaces) {
  // GIVEN one template and window (a window ROI of a larger image: not continuous)
  const cv::Mat image = RandomImage(100, 120, 7);
  const NccTemplate tmpl = MakeTemplate(RandomImage(kTemplateH, kTemplateW, 8));
  const cv::Mat window = image(cv::Rect(13, 11, kWindowW, kWindowH));
  cv::Mat reference;
  CorrelationSurface(tmpl, window, reference, NccKernel::kPortable);
  for (NccKernel kernel : SupportedKernels()) {
    // WHEN each kernel computes the surface
    cv::Mat s;
    CorrelationSurface(tmpl, window, s, kernel);
    // THEN the results are equal to the bit (exact integer cross terms)
    EXPECT_EQ(cv::norm(s, reference, cv::NORM_INF), 0.0) << "kernel " << static_cast<int>(kernel);
  }
}

TEST(NccTest, FindsTemplateCutFromShiftedImageAtIntegerOffset) {
  // GIVEN a texture, a template cut from it at (50, 40), and a second image shifted by (7, -4)
  // with noise added
  const cv::Mat image = SmoothPattern(140, 180) / 2 + RandomImage(140, 180, 3) / 2;
  const cv::Mat patch = image(cv::Rect(50, 40, kTemplateW, kTemplateH)).clone();
  cv::Mat shifted = cv::Mat::zeros(image.size(), CV_8UC1);
  image(cv::Rect(0, 4, 173, 136)).copyTo(shifted(cv::Rect(7, 0, 173, 136)));
  cv::Mat noisy;
  cv::addWeighted(shifted, 0.9, RandomImage(140, 180, 4), 0.1, 0, noisy);
  // WHEN the template is searched for in a window of the shifted image at (30, 20)
  const NccMatch m =
      MatchInWindow(MakeTemplate(patch), noisy(cv::Rect(30, 20, kWindowW, kWindowH)));
  // THEN it is found at (50 + 7 - 30, 40 - 4 - 20)
  EXPECT_TRUE(m.valid);
  EXPECT_EQ(std::lround(m.offset_px.x()), 27);
  EXPECT_EQ(std::lround(m.offset_px.y()), 16);
  EXPECT_GT(m.peak, 0.9);
  EXPECT_GT(m.sharpness, 0.0);
}

TEST(NccTest, RecoversSubPixelShift) {
  const Eigen::Vector2d shift_px(0.3, -0.2);
  // GIVEN a template of a band-limited pattern and a window of the pattern rendered at
  // (x + 0.3, y - 0.2): its content sits 0.3 px left of and 0.2 px below the original
  const cv::Mat image = SmoothPattern(120, 160);
  const cv::Mat patch = image(cv::Rect(60, 40, kTemplateW, kTemplateH)).clone();
  const cv::Mat moved = SmoothPattern(120, 160, shift_px.x(), shift_px.y());
  // WHEN it is searched for in a window at (35, 25)
  const NccMatch m =
      MatchInWindow(MakeTemplate(patch), moved(cv::Rect(35, 25, kWindowW, kWindowH)));
  // THEN the offset is (60 - 35, 40 - 25) minus the shift, to sub-pixel accuracy
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.offset_px.x(), 25 - shift_px.x(), kSubPixelTolerancePx);
  EXPECT_NEAR(m.offset_px.y(), 15 - shift_px.y(), kSubPixelTolerancePx);
}

// An elongated Gaussian bump (major axis along the diagonal) centred at (cx, cy): its correlation
// peak is tilted, so the fit's cross term matters.
cv::Mat DiagonalBlob(int rows, int cols, double cx, double cy) {
  constexpr double kMajorPx = 4.0, kMinorPx = 2.0;
  cv::Mat img(rows, cols, CV_8UC1);
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      const double a = (x - cx + y - cy) / std::sqrt(2.0), b = (x - cx - y + cy) / std::sqrt(2.0);
      const double g =
          50 +
          180 * std::exp(-0.5 * (a * a / (kMajorPx * kMajorPx) + b * b / (kMinorPx * kMinorPx)));
      img.at<std::uint8_t>(y, x) = cv::saturate_cast<std::uint8_t>(std::lround(g));
    }
  }
  return img;
}

TEST(NccTest, RecoversSubPixelShiftOfTiltedPeak) {
  // GIVEN a template holding a diagonal blob at its centre (14.5, 13.5)
  const NccTemplate tmpl = MakeTemplate(DiagonalBlob(kTemplateH, kTemplateW, 14.5, 13.5));
  for (const Eigen::Vector2d& shift_px :
       {Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(-0.4, 0.35), Eigen::Vector2d(0.45, -0.3),
        Eigen::Vector2d(-0.2, -0.4)}) {
    // WHEN it is searched for in a window with the blob at (40, 25) + shift
    const NccMatch m =
        MatchInWindow(tmpl, DiagonalBlob(kWindowH, kWindowW, 40 + shift_px.x(), 25 + shift_px.y()));
    // THEN the template's top-left is found at (25.5, 11.5) + shift
    ASSERT_TRUE(m.valid);
    EXPECT_NEAR(m.offset_px.x(), 25.5 + shift_px.x(), kSubPixelTolerancePx) << shift_px.transpose();
    EXPECT_NEAR(m.offset_px.y(), 11.5 + shift_px.y(), kSubPixelTolerancePx) << shift_px.transpose();
  }
}

TEST(NccTest, SubPixelOffsetStaysWithinHalfPixelOfIntegerPeak) {
  std::mt19937 gen(4);
  const auto edge_with_noise = [&gen](int rows, int cols, int edge_col) {
    cv::Mat img(rows, cols, CV_8UC1);
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x)
        img.at<std::uint8_t>(y, x) =
            static_cast<std::uint8_t>((x < edge_col ? 60 : 180) + (gen() >> 30));
    }
    return img;
  };
  for (int trial = 0; trial < 10; ++trial) {
    // GIVEN a vertical edge with faint noise in template and window: a ridge along v, where a
    // quadratic fit can put its vertex anywhere
    const NccTemplate tmpl = MakeTemplate(edge_with_noise(kTemplateH, kTemplateW, 15));
    const cv::Mat window = edge_with_noise(kWindowH, kWindowW, 40);
    // WHEN matched
    const NccMatch m = MatchInWindow(tmpl, window);
    cv::Mat s;
    CorrelationSurface(tmpl, window, s);
    cv::Point at;
    cv::minMaxLoc(s, nullptr, nullptr, nullptr, &at);
    // THEN the sub-pixel offset stays within half a pixel of the best integer position
    EXPECT_LE(std::abs(m.offset_px.x() - at.x), kMaxSubPixelStepPx);
    EXPECT_LE(std::abs(m.offset_px.y() - at.y), kMaxSubPixelStepPx);
  }
}

TEST(NccTest, FlatWindowGivesZeroAndInvalidNotNaN) {
  // GIVEN a textured template and a window of one gray value
  const NccTemplate tmpl = MakeTemplate(RandomImage(kTemplateH, kTemplateW, 11));
  const cv::Mat flat(kWindowH, kWindowW, CV_8UC1, cv::Scalar(77));
  for (Standardization mode : {Standardization::kEuclidean, Standardization::kLinear}) {
    NccTemplate t = tmpl;
    t.standardization = mode;
    // WHEN we correlate
    cv::Mat s;
    CorrelationSurface(t, flat, s);
    const NccMatch m = MatchInWindow(t, flat);
    // THEN the surface is all zeros (no NaN) and the match is invalid
    EXPECT_EQ(cv::countNonZero(s), 0);
    EXPECT_FALSE(std::isnan(m.peak));
    EXPECT_FALSE(std::isnan(m.offset_px.x()) || std::isnan(m.offset_px.y()));
    EXPECT_FALSE(m.valid);
  }
}

TEST(NccTest, FlatTemplateIsInvalid) {
  // GIVEN a template of one gray value and a textured window
  const NccTemplate tmpl = MakeTemplate(cv::Mat(kTemplateH, kTemplateW, CV_8UC1, cv::Scalar(200)));
  // WHEN it is searched for
  const NccMatch m = MatchInWindow(tmpl, RandomImage(kWindowH, kWindowW, 12));
  // THEN there is no match
  EXPECT_FALSE(m.valid);
  EXPECT_EQ(m.peak, 0.0);
}

TEST(NccTest, SecondPeakFarBelowPeakOnUniquePattern) {
  // GIVEN a smooth random texture (its correlation falls off over a few pixels) and a template
  // cut from inside the window
  cv::Mat window;
  cv::GaussianBlur(RandomImage(kWindowH, kWindowW, 21), window, cv::Size(0, 0), 1.2);
  const cv::Mat patch = window(cv::Rect(20, 10, kTemplateW, kTemplateH)).clone();
  // WHEN it is searched for
  const NccMatch m = MatchInWindow(MakeTemplate(patch), window);
  // THEN the peak is the exact copy and nothing else comes close
  EXPECT_NEAR(m.peak, 1.0, kExactCopyTolerance);
  EXPECT_LT(m.second_peak, m.peak - kUniqueMinPeakGap);
}

TEST(NccTest, SecondPeakCloseToPeakOnPeriodicPattern) {
  // GIVEN a pattern of period 10 px in both directions and a template cut from it
  cv::Mat window(kWindowH, kWindowW, CV_8UC1);
  for (int y = 0; y < kWindowH; ++y) {
    for (int x = 0; x < kWindowW; ++x) {
      const double g = 128 + 60 * std::sin(2 * std::numbers::pi * x / 10) *
                                 std::cos(2 * std::numbers::pi * y / 10);
      window.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::lround(g));
    }
  }
  const cv::Mat patch = window(cv::Rect(20, 10, kTemplateW, kTemplateH)).clone();
  // WHEN it is searched for
  const NccMatch m = MatchInWindow(MakeTemplate(patch), window);
  // THEN another period matches as well as the true position
  EXPECT_GT(m.second_peak, m.peak - kPeriodicPeakGap);
}

// A window of coarse texture (a blur of 5 px: the grass seen from under a metre), whose
// correlation peak is broad: 4 px from the peak it is still above the ambiguity test's 0.95.
cv::Mat CoarseTexture() {
  cv::Mat window;
  cv::GaussianBlur(RandomImage(kWindowH, kWindowW, 23), window, cv::Size(0, 0), 5.0);
  cv::normalize(window, window, 0, 255, cv::NORM_MINMAX);
  return window;
}

TEST(NccTest, BroadPeakFlankIsNotASecondPeak) {
  // GIVEN coarse texture and a template cut from it, whose peak's flank beyond the exclusion
  // radius is as high as the ambiguity test
  const cv::Mat window = CoarseTexture();
  const cv::Rect at(25, 12, kTemplateW, kTemplateH);
  const NccTemplate tmpl = MakeTemplate(window(at).clone());
  cv::Mat surface;
  CorrelationSurface(tmpl, window, surface);
  constexpr int kBeyondRadiusPx = 4;
  const double flank = std::max(surface.at<float>(at.y, at.x + kBeyondRadiusPx),
                                surface.at<float>(at.y + kBeyondRadiusPx, at.x));
  ASSERT_GT(flank, 0.95);
  // WHEN it is searched for
  const NccMatch m = MatchInWindow(tmpl, window);
  // THEN the second peak is another place, not the flank: the match is not ambiguous
  EXPECT_NEAR(m.peak, 1.0, kExactCopyTolerance);
  EXPECT_LT(m.second_peak, flank);
  EXPECT_LT(m.second_peak, 0.95 * m.peak);
}

TEST(NccTest, CopyBesideBroadPeakIsTheSecondPeak) {
  // GIVEN the same coarse texture with a second copy of the template elsewhere in the window
  cv::Mat window = CoarseTexture();
  const cv::Mat patch = window(cv::Rect(5, 12, kTemplateW, kTemplateH)).clone();
  patch.copyTo(window(cv::Rect(45, 12, kTemplateW, kTemplateH)));
  // WHEN it is searched for
  const NccMatch m = MatchInWindow(MakeTemplate(patch), window);
  // THEN both copies score 1: the second peak is the other copy
  EXPECT_NEAR(m.peak, 1.0, kExactCopyTolerance);
  EXPECT_NEAR(m.second_peak, 1.0, kExactCopyTolerance);
}

TEST(NccTest, LinearStandardizationScoresGainOffsetCopyOne) {
  // GIVEN a template with values 0..100 and a window holding 2 x template + 20 at (33, 9)
  cv::Mat patch = RandomImage(kTemplateH, kTemplateW, 31);
  patch = patch * (100.0 / 255.0);
  cv::Mat window = RandomImage(kWindowH, kWindowW, 32);
  cv::Mat copy;
  patch.convertTo(copy, CV_8U, 2.0, 20.0);
  copy.copyTo(window(cv::Rect(33, 9, kTemplateW, kTemplateH)));
  for (Standardization mode : {Standardization::kEuclidean, Standardization::kLinear}) {
    // WHEN either standardization searches for it
    const NccMatch m = MatchInWindow(MakeTemplate(patch, mode), window);
    // THEN the copy scores 1 at its position
    EXPECT_NEAR(m.peak, 1.0, kExactCopyTolerance) << static_cast<int>(mode);
    EXPECT_EQ(std::lround(m.offset_px.x()), 33);
    EXPECT_EQ(std::lround(m.offset_px.y()), 9);
  }
}

TEST(NccParamsTest, ValidateCatchesBadParams) {
  // GIVEN the defaults and a set of broken params
  EXPECT_TRUE(NccParams{}.Validate().empty());
  NccParams bad;
  bad.window_width_px = 20;  // narrower than the template
  bad.standardization = "manhattan";
  bad.peak_exclusion_px = 0;
  // WHEN validated THEN each problem is named
  const std::vector<std::string> problems = bad.Validate();
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].find("window_width_px"), std::string::npos);
  EXPECT_NE(problems[1].find("standardization"), std::string::npos);
  EXPECT_NE(problems[2].find("peak_exclusion_px"), std::string::npos);
  EXPECT_EQ(NccParams{}.Mode(), Standardization::kEuclidean);
}

}  // namespace
}  // namespace heli::vision
