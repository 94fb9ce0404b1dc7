#include "vision/ncc.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <opencv2/core.hpp>

#include "core/check.h"
#include "core/config.h"
#include "vision/ncc_cross.h"

// The per-position arithmetic is plain C++; where the toolchain dispatches at load time
// (ifunc), an AVX2 copy of it runs on CPUs that have AVX2. Same IEEE operations (no FMA), so
// the same results either way.
#if (defined(__x86_64__) || defined(__i386__)) && defined(__gnu_linux__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define HELI_NCC_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef HELI_NCC_CLONES
#define HELI_NCC_CLONES
#endif

// Every kernel computes the raw cross term  sum T w  exactly in int32 (see kMaxTemplatePixels);
// with the window sums S_w, sum w^2 the Pearson numerator N sum T w - S_t S_w and the N^2 x
// variances are exact integers, held exactly in double (each product is below 2^53). So there is
// no cancellation, and no zero-mean template is needed: its values would not be integers. Only
// the last division and root are in float, the surface's own precision.

namespace heli::vision {

using namespace ncc_detail;

namespace {

// ---- window statistics at every position, laid out like the cross terms ----

struct WindowSums {
  std::vector<std::int32_t> sum;
  std::vector<std::int32_t> sum_sq;
};

// Column sums over the template height, slid down; their row sums slid across. Column sums of
// gray values fit uint16 (th <= 255) and squares of gray values fit uint16, which halves the
// widening work. (Sizes are copied to locals: int32 stores could alias the struct's ints,
// which would keep GCC from vectorizing.)
HELI_NCC_CLONES WindowSums BoxSums(const PackedWindow& w, int tw, int th) {
  const int width = w.width, nx = w.nx, ny = w.ny, pitch = w.pitch, stride = w.stride;
  const std::uint8_t* px = w.pixels.data();
  WindowSums s{std::vector<std::int32_t>(static_cast<size_t>(pitch) * ny, 0),
               std::vector<std::int32_t>(static_cast<size_t>(pitch) * ny, 0)};
  std::vector<std::uint16_t> col_v(width, 0);
  std::vector<std::int32_t> col_sq_v(width, 0);
  std::uint16_t* col = col_v.data();
  std::int32_t* col_sq = col_sq_v.data();
  for (int y = 0; y < th; ++y) {
    const std::uint8_t* row = px + static_cast<size_t>(y) * stride;
    for (int x = 0; x < width; ++x) {
      col[x] = static_cast<std::uint16_t>(col[x] + row[x]);
      col_sq[x] += static_cast<std::uint16_t>(row[x] * row[x]);
    }
  }
  for (int dy = 0; dy < ny; ++dy) {
    if (dy > 0) {
      const std::uint8_t* out_row = px + static_cast<size_t>(dy - 1) * stride;
      const std::uint8_t* in_row = px + static_cast<size_t>(dy + th - 1) * stride;
      for (int x = 0; x < width; ++x) {
        col[x] = static_cast<std::uint16_t>(col[x] + in_row[x] - out_row[x]);
        col_sq[x] += static_cast<std::uint16_t>(in_row[x] * in_row[x]) -
                     static_cast<std::uint16_t>(out_row[x] * out_row[x]);
      }
    }
    std::int32_t* sum = s.sum.data() + static_cast<size_t>(dy) * pitch;
    std::int32_t* sum_sq = s.sum_sq.data() + static_cast<size_t>(dy) * pitch;
    sum[0] = std::accumulate(col, col + tw, 0);
    sum_sq[0] = std::accumulate(col_sq, col_sq + tw, 0);
    for (int dx = 1; dx < nx; ++dx) {  // what slides in minus what slides out (vectorizes)
      sum[dx] = col[dx + tw - 1] - col[dx - 1];
      sum_sq[dx] = col_sq[dx + tw - 1] - col_sq[dx - 1];
    }
    // Both running sums in one loop, in registers (through memory, each step would wait for
    // the store of the one before).
    std::int32_t run = sum[0], run_sq = sum_sq[0];
    for (int dx = 1; dx < nx; ++dx) {
      run += sum[dx];
      run_sq += sum_sq[dx];
      sum[dx] = run;
      sum_sq[dx] = run_sq;
    }
  }
  return s;
}

// max - min under the template at every position (linear standardization only): sliding
// maxima and minima along rows, then down columns; the loops over positions vectorize.
std::vector<std::int32_t> BoxRanges(const PackedWindow& w, int tw, int th) {
  const int height = w.height, nx = w.nx, ny = w.ny, pitch = w.pitch, stride = w.stride;
  std::vector<std::uint8_t> row_max(static_cast<size_t>(height) * nx);
  std::vector<std::uint8_t> row_min(row_max.size());
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* px = w.pixels.data() + static_cast<size_t>(y) * stride;
    std::uint8_t* mx = row_max.data() + static_cast<size_t>(y) * nx;
    std::uint8_t* mn = row_min.data() + static_cast<size_t>(y) * nx;
    std::copy(px, px + nx, mx);
    std::copy(px, px + nx, mn);
    for (int c = 1; c < tw; ++c) {
      for (int dx = 0; dx < nx; ++dx) {
        mx[dx] = std::max(mx[dx], px[dx + c]);
        mn[dx] = std::min(mn[dx], px[dx + c]);
      }
    }
  }
  std::vector<std::int32_t> range(static_cast<size_t>(pitch) * ny, 0);
  std::vector<std::uint8_t> mx(nx), mn(nx);
  for (int dy = 0; dy < ny; ++dy) {
    std::copy_n(row_max.data() + static_cast<size_t>(dy) * nx, nx, mx.data());
    std::copy_n(row_min.data() + static_cast<size_t>(dy) * nx, nx, mn.data());
    for (int r = 1; r < th; ++r) {
      const std::uint8_t* rmx = row_max.data() + static_cast<size_t>(dy + r) * nx;
      const std::uint8_t* rmn = row_min.data() + static_cast<size_t>(dy + r) * nx;
      for (int dx = 0; dx < nx; ++dx) {
        mx[dx] = std::max(mx[dx], rmx[dx]);
        mn[dx] = std::min(mn[dx], rmn[dx]);
      }
    }
    for (int dx = 0; dx < nx; ++dx) range[static_cast<size_t>(dy) * pitch + dx] = mx[dx] - mn[dx];
  }
  return range;
}

// ---- the surface ----

// What every position shares: N, the template's sum, N^2 x its variance, its range.
struct TemplateTerms {
  double n{0};
  double sum_t{0};
  double var_t{0};
  double range_t{0};
};

TemplateTerms TermsOf(const NccTemplate& t) {
  const double n = static_cast<double>(t.width_px) * t.height_px;
  const double sum_t = static_cast<double>(t.sum);
  return {n, sum_t, n * static_cast<double>(t.sum_sq) - sum_t * sum_t,
          static_cast<double>(t.range)};
}

// Per position, num = N sum T w - S_t S_w (exact in double, then rounded to float) and
//   euclidean: den = var_t var_w       linear: den = var_t range_w
// (N^2 x variances, exact integers).
HELI_NCC_CLONES void Terms(const TemplateTerms& k, const std::int32_t* cross,
                           const std::int32_t* sum, const std::int32_t* second, bool linear,
                           int count, float* num, float* den) {
  for (int i = 0; i < count; ++i) {
    const double sum_w = sum[i];
    num[i] = static_cast<float>(k.n * cross[i] - k.sum_t * sum_w);
    den[i] = static_cast<float>(k.var_t * (linear ? second[i] : k.n * second[i] - sum_w * sum_w));
  }
}

// r = num / den x scale within +-bound, 0 where den = 0 (no contrast). den is 0 or at least 1
// (a non-negative integer or its root): arithmetic instead of a select keeps the division
// finite where den = 0 and lets GCC vectorize the loop.
HELI_NCC_CLONES void Ratios(const float* num, const float* den, float scale, float bound, int count,
                            float* r) {
  for (int i = 0; i < count; ++i) {
    const float contrast = den[i] > 0 ? 1.0f : 0.0f;
    r[i] =
        std::min(bound, std::max(-bound, num[i] * contrast / (den[i] + (1.0f - contrast)) * scale));
  }
}

// Correlation at every position: euclidean num / sqrt(den), linear num / den x range_t, 0 where
// template or window has no contrast. The roots go through cv::sqrt, which is vectorized where
// std::sqrt is not (it may set errno).
void Normalize(const NccTemplate& t, const PackedWindow& w, const std::vector<std::int32_t>& cross,
               cv::Mat& out) {
  const WindowSums s = BoxSums(w, t.width_px, t.height_px);
  const TemplateTerms k = TermsOf(t);
  const bool linear = t.standardization == Standardization::kLinear;
  const std::vector<std::int32_t> range =
      linear ? BoxRanges(w, t.width_px, t.height_px) : std::vector<std::int32_t>();
  const int count = w.pitch * w.ny;  // padding positions have zero sums: they come out 0
  std::vector<float> num(count), den(count);
  Terms(k, cross.data(), s.sum.data(), linear ? range.data() : s.sum_sq.data(), linear, count,
        num.data(), den.data());
  if (!linear) {
    cv::Mat d(1, count, CV_32F, den.data());
    cv::sqrt(d, d);
  }
  const float scale = linear ? static_cast<float>(k.range_t) : 1.0f;
  const float bound =
      linear ? std::numeric_limits<float>::infinity() : 1.0f;  // |r| <= 1 but for rounding
  out.create(w.ny, w.nx, CV_32F);
  for (int dy = 0; dy < w.ny; ++dy) {
    const size_t row = static_cast<size_t>(dy) * w.pitch;
    Ratios(num.data() + row, den.data() + row, scale, bound, w.nx, out.ptr<float>(dy));
  }
}

// ---- peak analysis ----

// Offset of the maximum of the least-squares quadratic through the 3x3 values around (x, y);
// separable parabolas where the quadratic has no maximum; each axis clamped to +-0.5 px.
Eigen::Vector2d SubPixel(const cv::Mat& s, int x, int y) {
  const auto z = [&](int i, int j) { return static_cast<double>(s.at<float>(y + j, x + i)); };
  double col[3] = {0, 0, 0}, row[3] = {0, 0, 0};  // sums over each column / row of the 3x3
  for (int j = -1; j <= 1; ++j) {
    for (int i = -1; i <= 1; ++i) {
      col[i + 1] += z(i, j);
      row[j + 1] += z(i, j);
    }
  }
  const double bx = (col[2] - col[0]) / 6, by = (row[2] - row[0]) / 6;
  const double dxx = (col[0] - 2 * col[1] + col[2]) / 6, dyy = (row[0] - 2 * row[1] + row[2]) / 6;
  const double exy = (z(1, 1) - z(1, -1) - z(-1, 1) + z(-1, -1)) / 4;
  const double det = 4 * dxx * dyy - exy * exy;
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  if (dxx < 0 && det > 0) {  // a true maximum: solve grad = 0
    d = Eigen::Vector2d((-bx * 2 * dyy + by * exy) / det, (-by * 2 * dxx + bx * exy) / det);
  } else {
    const double cx = z(-1, 0) - 2 * z(0, 0) + z(1, 0), cy = z(0, -1) - 2 * z(0, 0) + z(0, 1);
    if (cx < 0) d.x() = (z(-1, 0) - z(1, 0)) / (2 * cx);
    if (cy < 0) d.y() = (z(0, -1) - z(0, 1)) / (2 * cy);
  }
  return d.cwiseMax(-0.5).cwiseMin(0.5);
}

double NeighbourMean(const cv::Mat& s, cv::Point at) {
  double sum = 0;
  int count = 0;
  for (int j = std::max(0, at.y - 1); j <= std::min(s.rows - 1, at.y + 1); ++j) {
    for (int i = std::max(0, at.x - 1); i <= std::min(s.cols - 1, at.x + 1); ++i) {
      if (i == at.x && j == at.y) continue;
      sum += s.at<float>(j, i);
      ++count;
    }
  }
  return count > 0 ? sum / count : s.at<float>(at);
}

// The largest of row[from..to), or -inf when the range is empty. SSE2 (every x86-64 has it):
// GCC does not vectorize a float max on its own (NaN rules), and this runs on every row.
float RangeMax(const float* row, int from, int to) {
  float best = -std::numeric_limits<float>::infinity();
  int i = from;
#ifdef __SSE2__
  __m128 m = _mm_set1_ps(best);
  for (; i + 4 <= to; i += 4) m = _mm_max_ps(m, _mm_loadu_ps(row + i));
  float lanes[4];
  _mm_storeu_ps(lanes, m);
  best = std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
#endif
  for (; i < to; ++i) best = std::max(best, row[i]);
  return best;
}

struct Peaks {
  cv::Point at;  // the maximum, first in raster order on ties (as cv::minMaxLoc)
  double peak{0};
  double second{-1};  // the best local maximum farther than the radius (Chebyshev), -1 when none is
};

// Whether (x, y) is at least as high as each of its neighbours on the surface.
bool LocalMaximum(const cv::Mat& s, int x, int y) {
  const float v = s.at<float>(y, x);
  for (int j = std::max(0, y - 1); j <= std::min(s.rows - 1, y + 1); ++j) {
    const float* row = s.ptr<float>(j);
    for (int i = std::max(0, x - 1); i <= std::min(s.cols - 1, x + 1); ++i) {
      if (row[i] > v) return false;
    }
  }
  return true;
}

// The maximum from row maxima; then the second peak: the best *local maximum* outside the
// peak's square, another place the template fits. Not the best value there: where the peak is
// broad (magnified texture close to the ground) that is the peak's own flank, falling
// monotonically away from it, and would call a unique match ambiguous. A flank has no local
// maximum, the window's border included. Rows and positions that cannot beat the best so far
// are skipped before the neighbours are looked at.
Peaks FindPeaks(const cv::Mat& s, int radius_px) {
  std::vector<float> row_max(s.rows);
  Peaks p;
  for (int y = 0; y < s.rows; ++y) {
    row_max[y] = RangeMax(s.ptr<float>(y), 0, s.cols);
    if (y == 0 || row_max[y] > p.peak) {
      p.peak = row_max[y];
      p.at.y = y;
    }
  }
  const float* peak_row = s.ptr<float>(p.at.y);
  p.at.x = static_cast<int>(std::find(peak_row, peak_row + s.cols, row_max[p.at.y]) - peak_row);
  for (int y = 0; y < s.rows; ++y) {
    if (row_max[y] <= p.second) continue;
    const float* row = s.ptr<float>(y);
    const bool near_row = std::abs(y - p.at.y) <= radius_px;
    for (int x = 0; x < s.cols; ++x) {
      if (row[x] <= p.second || (near_row && std::abs(x - p.at.x) <= radius_px)) continue;
      if (LocalMaximum(s, x, y)) p.second = row[x];
    }
  }
  return p;
}

}  // namespace

std::vector<std::string> NccParams::Validate() const {
  config::Problems p;
  p.Require(template_width_px >= 3 && template_width_px <= kMaxTemplateSide, "template_width_px",
            "must be in 3..255");
  p.Require(template_height_px >= 3 && template_height_px <= kMaxTemplateSide, "template_height_px",
            "must be in 3..255");
  // In 64 bits: a side beyond its range must not overflow the product it is judged by.
  p.Require(std::int64_t{template_width_px} * template_height_px <= kMaxTemplatePixels, "template_height_px",
            "template_width_px x template_height_px must be at most 32768 pixels");
  p.Require(window_width_px >= template_width_px, "window_width_px",
            "must be >= template_width_px");
  p.Require(window_height_px >= template_height_px, "window_height_px",
            "must be >= template_height_px");
  p.Require(standardization == "euclidean" || standardization == "linear", "standardization",
            "must be \"euclidean\" or \"linear\"");
  p.Require(peak_exclusion_px >= 1, "peak_exclusion_px", "must be >= 1");
  return p.Take();
}

Standardization NccParams::Mode() const {
  HELI_CHECK(standardization == "euclidean" || standardization == "linear",
             "unvalidated standardization '" << standardization << "'");
  return standardization == "linear" ? Standardization::kLinear : Standardization::kEuclidean;
}

NccTemplate MakeTemplate(const cv::Mat& patch_u8, Standardization standardization) {
  HELI_CHECK(patch_u8.type() == CV_8UC1, "template patch must be CV_8UC1");
  HELI_CHECK(patch_u8.cols >= 1 && patch_u8.rows >= 1 && patch_u8.cols <= kMaxTemplateSide &&
                 patch_u8.rows <= kMaxTemplateSide &&
                 patch_u8.cols * patch_u8.rows <= kMaxTemplatePixels,
             "template " << patch_u8.cols << "x" << patch_u8.rows << " out of range");
  NccTemplate t;
  t.width_px = patch_u8.cols;
  t.height_px = patch_u8.rows;
  t.standardization = standardization;
  t.row_bytes = RoundUp(t.width_px, kChunkBytes);
  t.pixels.assign(static_cast<size_t>(t.row_bytes) * t.height_px, 0);
  int lo = 255, hi = 0;
  for (int y = 0; y < t.height_px; ++y) {
    const std::uint8_t* px = patch_u8.ptr<std::uint8_t>(y);
    std::copy(px, px + t.width_px, t.pixels.data() + static_cast<size_t>(y) * t.row_bytes);
    for (int x = 0; x < t.width_px; ++x) {
      t.sum += px[x];
      t.sum_sq += px[x] * px[x];
      lo = std::min<int>(lo, px[x]);
      hi = std::max<int>(hi, px[x]);
    }
  }
  t.range = hi - lo;
  return t;
}

bool NccKernelSupported(NccKernel kernel) { return CpuHas(kernel); }

void CorrelationSurface(const NccTemplate& tmpl, const cv::Mat& window_u8, cv::Mat& out_f32,
                        NccKernel kernel) {
  const PackedWindow w = Pack(window_u8, tmpl);
  Normalize(tmpl, w, CrossTerms(tmpl, w, kernel), out_f32);
}

NccMatch MatchInWindow(const NccTemplate& tmpl, const cv::Mat& window_u8, int peak_exclusion_px) {
  cv::Mat surface;
  CorrelationSurface(tmpl, window_u8, surface);
  const Peaks peaks = FindPeaks(surface, peak_exclusion_px);
  const cv::Point at = peaks.at;
  NccMatch m;
  m.peak = peaks.peak;
  m.offset_px = Eigen::Vector2d(at.x, at.y);
  m.second_peak = peaks.second;
  m.sharpness = peaks.peak - NeighbourMean(surface, at);
  const bool interior = at.x > 0 && at.y > 0 && at.x < surface.cols - 1 && at.y < surface.rows - 1;
  m.valid =
      interior && peaks.peak > 0;  // 0 everywhere when template or every window lacks contrast
  if (interior) m.offset_px += SubPixel(surface, at.x, at.y);
  return m;
}

}  // namespace heli::vision
