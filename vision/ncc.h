#pragma once
// 2-D normalized cross-correlation of a small template over a search window, full search: the
// paper's tracking measure. Computed directly, not through a DFT: the cross term in exact
// integer arithmetic (integer dot products with AVX512-VNNI, AVX-VNNI or AVX2 where the CPU has
// them, chosen at run time; portable C++ elsewhere), the window sums from running sums. Every
// kernel gives the same integers, so results do not depend on the machine.
//
// Linear standardization (the paper's alternative to the Euclidean one): template and window
// deviations from their means are divided by their gray-value ranges (max - min) instead of
// their Euclidean norms, and the score is scaled so that the template against itself scores 1:
//   score = cov(T, w) x range_T / (var(T) x range_w).
// Any gain/offset copy of the template scores 1; unlike Pearson's, the score is not bounded by 1.
#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace heli::vision {

/// How template and window are standardized before they are correlated.
enum class Standardization : std::uint8_t {
  kEuclidean,  ///< Pearson: deviations from the mean over their Euclidean norm (TM_CCOEFF_NORMED)
  kLinear,     ///< deviations over the gray-value range (max - min); see above
};

/// Correlation settings of the tracker (YAML `ncc`).
struct NccParams {
  int template_width_px{30};  ///< the paper's 30 x 28 template
  int template_height_px{28};
  int window_width_px{80};  ///< the paper's 80 x 52 search window
  int window_height_px{52};
  std::string standardization{"euclidean"};  ///< "euclidean" or "linear"
  int peak_exclusion_px{3};  ///< second_peak is a local maximum farther than this from the peak

  template <class V>
  void Visit(V& v) {
    v("template_width_px", template_width_px);
    v("template_height_px", template_height_px);
    v("window_width_px", window_width_px);
    v("window_height_px", window_height_px);
    v("standardization", standardization);
    v("peak_exclusion_px", peak_exclusion_px);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
  Standardization Mode() const;               ///< `standardization` as the enum (valid params)
};

/// A template prepared once for repeated matching; MakeTemplate fills every field.
struct NccTemplate {
  int width_px{0};
  int height_px{0};
  Standardization standardization{Standardization::kEuclidean};
  int row_bytes{0};                  ///< row pitch of `pixels` (a multiple of 32)
  std::vector<std::uint8_t> pixels;  ///< gray values, rows zero-padded to row_bytes
  std::int64_t sum{0};               ///< of the gray values
  std::int64_t sum_sq{0};            ///< of their squares
  int range{0};                      ///< max - min gray value
};

/// The template of an 8-bit gray patch (CV_8UC1, sides up to 255, at most 32768 pixels).
NccTemplate MakeTemplate(const cv::Mat& patch_u8,
                         Standardization standardization = Standardization::kEuclidean);

/// The best match of a template in a search window.
struct NccMatch {
  /// Sub-pixel position of the template's top-left pixel in the window (u right, v down).
  Eigen::Vector2d offset_px{Eigen::Vector2d::Zero()};
  double peak{0};          ///< correlation at the best integer position
  /// Best local maximum of the correlation farther than the exclusion radius: another place the
  /// template fits, not the flank of a broad peak (-1: none).
  double second_peak{-1};
  double sharpness{0};     ///< peak minus the mean of its (up to 8) neighbours
  bool valid{false};       ///< peak > 0 and not on the surface's border (the maximum is bracketed)
};

/// Full search of `tmpl` over `window_u8` (CV_8UC1, at least the template's size).
NccMatch MatchInWindow(const NccTemplate& tmpl, const cv::Mat& window_u8,
                       int peak_exclusion_px = 3);

/// The instruction sets the cross term can be computed with (all give identical results).
enum class NccKernel : std::uint8_t { kAuto, kPortable, kAvx2, kAvxVnni, kAvx512Vnni };

/// Whether this CPU can run `kernel` (kAuto and kPortable always).
bool NccKernelSupported(NccKernel kernel);

/// Correlation at every integer position, as cv::matchTemplate lays it out:
/// (window - template + 1) columns and rows of CV_32F; 0 where the window has no contrast.
void CorrelationSurface(const NccTemplate& tmpl, const cv::Mat& window_u8, cv::Mat& out_f32,
                        NccKernel kernel = NccKernel::kAuto);

}  // namespace heli::vision
