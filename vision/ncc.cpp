#include "vision/ncc.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <opencv2/core.hpp>

#include "core/check.h"
#include "core/config.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define HELI_NCC_X86 1
#endif

// The cross term: with t = gray - 128 (int8, exact) the kernels compute
//   X = sum t * w = sum T w - 128 * sum w,
// so sum T w = X + 128 * S_w comes out exact with the window sum S_w that the denominator needs
// anyway. (A zero-mean template would not be integer; the 128 bias costs nothing and fits int8
// for any template, which is what AVX-VNNI's uint8 x int8 dot product wants.) With exact integer
// sums the Pearson numerator N sum T w - S_t S_w and the variances N sum w^2 - S_w^2 are exact
// in double, so there is no cancellation: the result is as accurate as a double can be.

namespace heli::vision {
namespace {

constexpr int kBias = 128;              // template stored as gray - kBias
constexpr int kChunkBytes = 32;         // one AVX2 register of template row
constexpr int kGroup = 8;               // positions per kernel step: 8 int32 accumulators
constexpr int kMaxTemplatePixels = 32768;  // keeps every sum of products inside int32

int RoundUp(int value, int multiple) { return (value + multiple - 1) / multiple * multiple; }

// The window in a zero-padded buffer, so that the kernels' 32-byte loads past the last
// position stay inside memory (the template's padding columns are zero, so they add nothing).
struct PackedWindow {
  int width{0};
  int height{0};
  int nx{0};         // positions across
  int ny{0};         // positions down
  int pitch{0};      // nx rounded up to kGroup: row pitch of every per-position array
  int stride{0};     // bytes per row of `pixels`
  std::vector<std::uint8_t> pixels;
};

PackedWindow Pack(const cv::Mat& window, const NccTemplate& t) {
  HELI_CHECK(window.type() == CV_8UC1, "search window must be CV_8UC1");
  HELI_CHECK(!t.pixels_minus_128.empty(), "template not made by MakeTemplate");
  HELI_CHECK(window.cols >= t.width_px && window.rows >= t.height_px,
             "window " << window.cols << "x" << window.rows << " smaller than template "
                       << t.width_px << "x" << t.height_px);
  PackedWindow p;
  p.width = window.cols;
  p.height = window.rows;
  p.nx = window.cols - t.width_px + 1;
  p.ny = window.rows - t.height_px + 1;
  p.pitch = RoundUp(p.nx, kGroup);
  p.stride = RoundUp(p.pitch + t.row_bytes, kChunkBytes);
  p.pixels.assign(static_cast<size_t>(p.stride) * p.height, 0);
  for (int y = 0; y < p.height; ++y) {
    std::memcpy(p.pixels.data() + static_cast<size_t>(y) * p.stride, window.ptr(y), p.width);
  }
  return p;
}

// ---- cross-term kernels: out[dy * pitch + dx] = sum t * w, identical integers from each ----

void CrossPortable(const NccTemplate& t, const PackedWindow& w, std::int32_t* out) {
  for (int dy = 0; dy < w.ny; ++dy) {
    for (int dx = 0; dx < w.nx; ++dx) {
      std::int32_t acc = 0;
      for (int r = 0; r < t.height_px; ++r) {
        const std::int8_t* tr = t.pixels_minus_128.data() + static_cast<size_t>(r) * t.row_bytes;
        const std::uint8_t* wr = w.pixels.data() + static_cast<size_t>(dy + r) * w.stride + dx;
        for (int c = 0; c < t.row_bytes; ++c) acc += tr[c] * wr[c];  // fixed length: vectorizes
      }
      out[dy * w.pitch + dx] = acc;
    }
  }
}

#ifdef HELI_NCC_X86
// The lane sums of eight accumulators, in order. Not inlined: when the hadd tree sits next to
// the dot-product loop, GCC 12 copies every accumulator between registers on each step.
__attribute__((target("avx2"), noinline)) __m256i SumEach(const __m256i* a) {
  const __m256i s0123 = _mm256_hadd_epi32(_mm256_hadd_epi32(a[0], a[1]), _mm256_hadd_epi32(a[2], a[3]));
  const __m256i s4567 = _mm256_hadd_epi32(_mm256_hadd_epi32(a[4], a[5]), _mm256_hadd_epi32(a[6], a[7]));
  return _mm256_add_epi32(_mm256_permute2x128_si256(s0123, s4567, 0x20),
                          _mm256_permute2x128_si256(s0123, s4567, 0x31));
}

__attribute__((target("avx2"))) inline __m256i Load(const void* p) {
  return _mm256_loadu_si256(static_cast<const __m256i*>(p));
}

__attribute__((target("avx2"))) inline void Store(std::int32_t* out, const __m256i acc[kGroup]) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), SumEach(acc));
}

// acc + the int16 pair products of w and t, summed pairwise into int32 lanes.
__attribute__((target("avx2"))) inline __m256i MaddAdd(__m256i acc, __m256i w, __m256i t) {
  return _mm256_add_epi32(acc, _mm256_madd_epi16(w, t));
}

// Eight positions at once, one named accumulator each: each template load serves eight
// dot products. `w` is the window at the first position's top-left.
#define HELI_NCC_GROUP(Elem, kLanes, Dot)                                              \
  __m256i a0 = _mm256_setzero_si256(), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0,    \
          a6 = a0, a7 = a0;                                                            \
  for (int r = 0; r < rows; ++r, t += row_elems, w += stride) {                        \
    for (int c = 0; c < row_elems; c += kLanes) {                                      \
      const __m256i tv = Load(t + c);                                                  \
      const Elem* p = w + c;                                                           \
      a0 = Dot(a0, Load(p + 0), tv);                                                   \
      a1 = Dot(a1, Load(p + 1), tv);                                                   \
      a2 = Dot(a2, Load(p + 2), tv);                                                   \
      a3 = Dot(a3, Load(p + 3), tv);                                                   \
      a4 = Dot(a4, Load(p + 4), tv);                                                   \
      a5 = Dot(a5, Load(p + 5), tv);                                                   \
      a6 = Dot(a6, Load(p + 6), tv);                                                   \
      a7 = Dot(a7, Load(p + 7), tv);                                                   \
    }                                                                                  \
  }                                                                                    \
  const __m256i acc[kGroup] = {a0, a1, a2, a3, a4, a5, a6, a7};                        \
  Store(out, acc)

// uint8 x int8 dot products, four per int32 lane: one instruction per 32 template bytes and
// position.
__attribute__((target("avx2,avxvnni"))) void GroupAvxVnni(const std::int8_t* t, int rows,
                                                           int row_elems, const std::uint8_t* w,
                                                           int stride, std::int32_t* out) {
  HELI_NCC_GROUP(std::uint8_t, kChunkBytes, _mm256_dpbusd_avx_epi32);
}

// Without VNNI: int16 pairs (vpmaddwd) on the window and template widened to int16.
__attribute__((target("avx2"))) void GroupAvx2(const std::int16_t* t, int rows, int row_elems,
                                                const std::int16_t* w, int stride, std::int32_t* out) {
  constexpr int kLanes16 = 16;
  HELI_NCC_GROUP(std::int16_t, kLanes16, MaddAdd);
}
#undef HELI_NCC_GROUP

void CrossAvxVnni(const NccTemplate& t, const PackedWindow& w, std::int32_t* out) {
  for (int dy = 0; dy < w.ny; ++dy) {
    for (int dx = 0; dx < w.pitch; dx += kGroup) {
      GroupAvxVnni(t.pixels_minus_128.data(), t.height_px, t.row_bytes,
                   w.pixels.data() + static_cast<size_t>(dy) * w.stride + dx, w.stride,
                   out + dy * w.pitch + dx);
    }
  }
}

void CrossAvx2(const NccTemplate& t, const PackedWindow& w, std::int32_t* out) {
  const std::vector<std::int16_t> win(w.pixels.begin(), w.pixels.end());
  const std::vector<std::int16_t> tmpl(t.pixels_minus_128.begin(), t.pixels_minus_128.end());
  for (int dy = 0; dy < w.ny; ++dy) {
    for (int dx = 0; dx < w.pitch; dx += kGroup) {
      GroupAvx2(tmpl.data(), t.height_px, t.row_bytes, win.data() + static_cast<size_t>(dy) * w.stride + dx,
                w.stride, out + dy * w.pitch + dx);
    }
  }
}
#endif

bool CpuHas(NccKernel kernel) {
#ifdef HELI_NCC_X86
  // The CPU does not change while we run: ask once.
  static const bool avx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2") != 0);
  static const bool vnni = avx2 && __builtin_cpu_supports("avxvnni") != 0;
  if (kernel == NccKernel::kAvx2) return avx2;
  if (kernel == NccKernel::kAvxVnni) return vnni;
#endif
  return kernel == NccKernel::kPortable || kernel == NccKernel::kAuto;
}

NccKernel Resolve(NccKernel kernel) {
  if (kernel != NccKernel::kAuto) {
    HELI_CHECK(CpuHas(kernel), "NCC kernel " << static_cast<int>(kernel) << " not supported here");
    return kernel;
  }
  if (CpuHas(NccKernel::kAvxVnni)) return NccKernel::kAvxVnni;
  if (CpuHas(NccKernel::kAvx2)) return NccKernel::kAvx2;
  return NccKernel::kPortable;
}

std::vector<std::int32_t> CrossTerms(const NccTemplate& t, const PackedWindow& w, NccKernel kernel) {
  std::vector<std::int32_t> out(static_cast<size_t>(w.pitch) * w.ny, 0);
  switch (Resolve(kernel)) {
#ifdef HELI_NCC_X86
    case NccKernel::kAvxVnni: CrossAvxVnni(t, w, out.data()); break;
    case NccKernel::kAvx2: CrossAvx2(t, w, out.data()); break;
#endif
    default: CrossPortable(t, w, out.data()); break;
  }
  return out;
}

// ---- window statistics at every position, laid out like the cross terms ----

struct WindowSums {
  std::vector<std::int32_t> sum;
  std::vector<std::int32_t> sum_sq;
};

// Column sums over the template height, slid down; row sums of those, slid across. (Sizes
// are copied to locals: stores through int32_t* could alias the struct's ints, which keeps GCC
// from vectorizing.)
WindowSums BoxSums(const PackedWindow& w, int tw, int th) {
  const int width = w.width, nx = w.nx, ny = w.ny, pitch = w.pitch, stride = w.stride;
  const std::uint8_t* px = w.pixels.data();
  WindowSums s{std::vector<std::int32_t>(static_cast<size_t>(pitch) * ny, 0),
               std::vector<std::int32_t>(static_cast<size_t>(pitch) * ny, 0)};
  std::vector<std::int32_t> col_v(width, 0), col_sq_v(width, 0);
  std::int32_t* col = col_v.data();
  std::int32_t* col_sq = col_sq_v.data();
  for (int y = 0; y < th; ++y) {
    const std::uint8_t* row = px + static_cast<size_t>(y) * stride;
    for (int x = 0; x < width; ++x) {
      col[x] += row[x];
      col_sq[x] += row[x] * row[x];
    }
  }
  for (int dy = 0; dy < ny; ++dy) {
    if (dy > 0) {
      const std::uint8_t* out_row = px + static_cast<size_t>(dy - 1) * stride;
      const std::uint8_t* in_row = px + static_cast<size_t>(dy + th - 1) * stride;
      for (int x = 0; x < width; ++x) {
        col[x] += in_row[x] - out_row[x];
        col_sq[x] += in_row[x] * in_row[x] - out_row[x] * out_row[x];
      }
    }
    std::int32_t* sum = s.sum.data() + static_cast<size_t>(dy) * pitch;
    std::int32_t* sum_sq = s.sum_sq.data() + static_cast<size_t>(dy) * pitch;
    sum[0] = std::accumulate(col, col + tw, 0);
    sum_sq[0] = std::accumulate(col_sq, col_sq + tw, 0);
    for (int dx = 1; dx < nx; ++dx) {
      sum[dx] = sum[dx - 1] + col[dx + tw - 1] - col[dx - 1];
      sum_sq[dx] = sum_sq[dx - 1] + col_sq[dx + tw - 1] - col_sq[dx - 1];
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

// What every position shares: N, the template sum, N^2 x its variance.
struct TemplateTerms {
  double n{0};
  double sum_t{0};
  double var_t{0};
  double range_t{0};
};

TemplateTerms TermsOf(const NccTemplate& t) {
  const double n = static_cast<double>(t.width_px) * t.height_px;
  const double sum_t = static_cast<double>(t.sum);
  return {n, sum_t, n * static_cast<double>(t.sum_sq) - sum_t * sum_t, static_cast<double>(t.range)};
}

// Correlation at every position from the exact integer sums: the numerator N sum T w - S_t S_w
// and the N^2 x variances are exact in double (every product is below 2^53).
//   euclidean: num / sqrt(var_t var_w)         linear: num / (var_t range_w) x range_t
// 0 where template or window has no contrast. The loops are branch-free so that they
// vectorize; the square roots go through cv::sqrt, which is vectorized where std::sqrt is not
// (it may set errno).
void Normalize(const NccTemplate& t, const PackedWindow& w, const std::vector<std::int32_t>& cross,
               cv::Mat& out) {
  const WindowSums s = BoxSums(w, t.width_px, t.height_px);
  const TemplateTerms k = TermsOf(t);
  const bool linear = t.standardization == Standardization::kLinear;
  const std::vector<std::int32_t> range = linear ? BoxRanges(w, t.width_px, t.height_px)
                                                 : std::vector<std::int32_t>();
  const int count = w.pitch * w.ny;  // padding positions have zero sums: they come out 0
  std::vector<double> num(count), denom(count);
  for (int i = 0; i < count; ++i) {
    const double sum_w = s.sum[i];
    num[i] = k.n * (cross[i] + kBias * sum_w) - k.sum_t * sum_w;
    denom[i] = k.var_t * (linear ? range[i] : k.n * s.sum_sq[i] - sum_w * sum_w);
  }
  const double scale = linear ? k.range_t : 1.0;
  const double bound = linear ? std::numeric_limits<double>::infinity() : 1.0;  // |r| <= 1 up to rounding
  if (!linear) {
    cv::Mat d(1, count, CV_64F, denom.data());
    cv::sqrt(d, d);
  }
  out.create(w.ny, w.nx, CV_32F);
  for (int dy = 0; dy < w.ny; ++dy) {
    float* row = out.ptr<float>(dy);
    const int base = dy * w.pitch;
    for (int dx = 0; dx < w.nx; ++dx) {
      const double d = denom[base + dx];
      // d >= 0 (exact non-negative integers, or a root of one). Arithmetic instead of a
      // select keeps the division finite where d = 0 and lets GCC vectorize the loop.
      const double contrast = d > 0 ? 1.0 : 0.0;
      const double r = num[base + dx] * contrast / (d + (1.0 - contrast)) * scale;
      row[dx] = static_cast<float>(std::min(bound, std::max(-bound, r)));
    }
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

double NeighbourMean(const cv::Mat& s, int x, int y) {
  double sum = 0;
  int count = 0;
  for (int j = std::max(0, y - 1); j <= std::min(s.rows - 1, y + 1); ++j) {
    for (int i = std::max(0, x - 1); i <= std::min(s.cols - 1, x + 1); ++i) {
      if (i == x && j == y) continue;
      sum += s.at<float>(j, i);
      ++count;
    }
  }
  return count > 0 ? sum / count : s.at<float>(y, x);
}

double BestOutside(const cv::Mat& s, int x, int y, int radius_px) {
  double best = -1;
  for (int j = 0; j < s.rows; ++j) {
    const float* row = s.ptr<float>(j);
    for (int i = 0; i < s.cols; ++i) {
      if (std::abs(i - x) > radius_px || std::abs(j - y) > radius_px) best = std::max(best, double(row[i]));
    }
  }
  return best;
}

}  // namespace

std::vector<std::string> NccParams::Validate() const {
  config::Problems p;
  p.Require(template_width_px >= 3, "template_width_px", "must be >= 3");
  p.Require(template_height_px >= 3, "template_height_px", "must be >= 3");
  p.Require(template_width_px * template_height_px <= kMaxTemplatePixels, "template_height_px",
            "template_width_px x template_height_px must be at most 32768 pixels");
  p.Require(window_width_px >= template_width_px, "window_width_px", "must be >= template_width_px");
  p.Require(window_height_px >= template_height_px, "window_height_px", "must be >= template_height_px");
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
  HELI_CHECK(patch_u8.cols >= 1 && patch_u8.rows >= 1 &&
                 patch_u8.cols * patch_u8.rows <= kMaxTemplatePixels,
             "template " << patch_u8.cols << "x" << patch_u8.rows << " out of range");
  NccTemplate t;
  t.width_px = patch_u8.cols;
  t.height_px = patch_u8.rows;
  t.standardization = standardization;
  t.row_bytes = RoundUp(t.width_px, kChunkBytes);
  t.pixels_minus_128.assign(static_cast<size_t>(t.row_bytes) * t.height_px, 0);
  int lo = 255, hi = 0;
  for (int y = 0; y < t.height_px; ++y) {
    const std::uint8_t* px = patch_u8.ptr<std::uint8_t>(y);
    for (int x = 0; x < t.width_px; ++x) {
      t.pixels_minus_128[static_cast<size_t>(y) * t.row_bytes + x] = static_cast<std::int8_t>(px[x] - kBias);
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
  double peak = 0;
  cv::Point at;
  cv::minMaxLoc(surface, nullptr, &peak, nullptr, &at);
  NccMatch m;
  m.peak = peak;
  m.offset_px = Eigen::Vector2d(at.x, at.y);
  m.second_peak = BestOutside(surface, at.x, at.y, peak_exclusion_px);
  m.sharpness = peak - NeighbourMean(surface, at.x, at.y);
  const bool interior = at.x > 0 && at.y > 0 && at.x < surface.cols - 1 && at.y < surface.rows - 1;
  m.valid = interior && peak > 0;  // 0 everywhere when template or every window lacks contrast
  if (interior) m.offset_px += SubPixel(surface, at.x, at.y);
  return m;
}

}  // namespace heli::vision
