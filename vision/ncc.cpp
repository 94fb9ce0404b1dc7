#include "vision/ncc.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>

#include "core/check.h"
#include "core/config.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define HELI_NCC_X86 1
#endif

// Every kernel computes the raw cross term  sum T w  exactly in int32 (see kMaxTemplatePixels);
// with the window sums S_w, sum w^2 the Pearson numerator N sum T w - S_t S_w and the N^2 x
// variances are exact integers, held exactly in double (each product is below 2^53). So there is
// no cancellation, and no zero-mean template is needed: its values would not be integers. Only
// the last division and root are in float, the surface's own precision.

namespace heli::vision {
namespace {

constexpr int kChunkBytes = 32;            // one AVX2 register: template rows are padded to this
constexpr int kLanes = 8;                  // int32 lanes of an AVX2 register
constexpr int kBlockVectors = 7;           // position vectors a VNNI row kernel keeps in registers
constexpr int kBlock = kLanes * kBlockVectors;  // 56 positions: the 51 of an 80-wide window
constexpr int kMaxTemplatePixels = 32768;  // 32768 x 255 x 255 < 2^31: sums of products fit int32

int RoundUp(int value, int multiple) { return (value + multiple - 1) / multiple * multiple; }

// The window in a zero-padded buffer: kernels read whole registers past the last position
// (against zero template columns, or into positions that are never reported).
struct PackedWindow {
  int width{0};
  int height{0};
  int nx{0};      // positions across
  int ny{0};      // positions down
  int pitch{0};   // nx rounded up to kBlock: row pitch of every per-position array
  int stride{0};  // bytes per row of `pixels`
  std::vector<std::uint8_t> pixels;
};

PackedWindow Pack(const cv::Mat& window, const NccTemplate& t) {
  HELI_CHECK(window.type() == CV_8UC1, "search window must be CV_8UC1");
  HELI_CHECK(!t.pixels.empty(), "template not made by MakeTemplate");
  HELI_CHECK(window.cols >= t.width_px && window.rows >= t.height_px,
             "window " << window.cols << "x" << window.rows << " smaller than template "
                       << t.width_px << "x" << t.height_px);
  PackedWindow p;
  p.width = window.cols;
  p.height = window.rows;
  p.nx = window.cols - t.width_px + 1;
  p.ny = window.rows - t.height_px + 1;
  p.pitch = RoundUp(p.nx, kBlock);
  p.stride = RoundUp(p.pitch + t.row_bytes + 16, kChunkBytes);  // + 16: BuildQuads' last load
  p.pixels.assign(static_cast<size_t>(p.stride) * p.height, 0);
  for (int y = 0; y < p.height; ++y) {
    std::memcpy(p.pixels.data() + static_cast<size_t>(y) * p.stride, window.ptr(y), p.width);
  }
  return p;
}

// ---- cross-term kernels: out[dy * pitch + dx] = sum T w, the same integers from each ----

void CrossPortable(const NccTemplate& t, const PackedWindow& w, std::int32_t* out) {
  for (int dy = 0; dy < w.ny; ++dy) {
    for (int dx = 0; dx < w.nx; ++dx) {
      std::int32_t acc = 0;
      for (int r = 0; r < t.height_px; ++r) {
        const std::uint8_t* tr = t.pixels.data() + static_cast<size_t>(r) * t.row_bytes;
        const std::uint8_t* wr = w.pixels.data() + static_cast<size_t>(dy + r) * w.stride + dx;
        for (int c = 0; c < t.row_bytes; ++c) acc += tr[c] * wr[c];  // fixed length: vectorizes
      }
      out[dy * w.pitch + dx] = acc;
    }
  }
}

#ifdef HELI_NCC_X86
__attribute__((target("avx2"))) inline __m256i Load(const void* p) {
  return _mm256_loadu_si256(static_cast<const __m256i*>(p));
}

__attribute__((target("avx2"))) inline void Store(std::int32_t* out, __m256i v) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), v);
}

// The four bytes at p in every int32 lane.
__attribute__((target("avx2"))) inline __m256i Broadcast4(const std::uint8_t* p) {
  std::int32_t v;
  std::memcpy(&v, p, sizeof v);
  return _mm256_set1_epi32(v);
}

// ---- AVX2 without VNNI: per position, int16 pair products (vpmaddwd) along template rows ----

// The lane sums of eight accumulators, in order. Not inlined: next to the dot-product loop,
// GCC 12 copies every accumulator between registers on each step.
__attribute__((target("avx2"), noinline)) __m256i SumEach(const __m256i* a) {
  const __m256i s0123 = _mm256_hadd_epi32(_mm256_hadd_epi32(a[0], a[1]), _mm256_hadd_epi32(a[2], a[3]));
  const __m256i s4567 = _mm256_hadd_epi32(_mm256_hadd_epi32(a[4], a[5]), _mm256_hadd_epi32(a[6], a[7]));
  return _mm256_add_epi32(_mm256_permute2x128_si256(s0123, s4567, 0x20),
                          _mm256_permute2x128_si256(s0123, s4567, 0x31));
}

__attribute__((target("avx2"))) inline __m256i MaddAdd(__m256i acc, const std::int16_t* w, __m256i t) {
  return _mm256_add_epi32(acc, _mm256_madd_epi16(Load(w), t));
}

// Eight neighbouring positions (one accumulator each) share every template load.
__attribute__((target("avx2"))) void GroupAvx2(const std::int16_t* t, int rows, int row_elems,
                                                const std::int16_t* w, int stride, std::int32_t* out) {
  constexpr int kLanes16 = 16;
  __m256i a0 = _mm256_setzero_si256(), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0, a7 = a0;
  for (int r = 0; r < rows; ++r, t += row_elems, w += stride) {
    for (int c = 0; c < row_elems; c += kLanes16) {
      const __m256i tv = Load(t + c);
      const std::int16_t* p = w + c;
      a0 = MaddAdd(a0, p + 0, tv);
      a1 = MaddAdd(a1, p + 1, tv);
      a2 = MaddAdd(a2, p + 2, tv);
      a3 = MaddAdd(a3, p + 3, tv);
      a4 = MaddAdd(a4, p + 4, tv);
      a5 = MaddAdd(a5, p + 5, tv);
      a6 = MaddAdd(a6, p + 6, tv);
      a7 = MaddAdd(a7, p + 7, tv);
    }
  }
  const __m256i acc[kLanes] = {a0, a1, a2, a3, a4, a5, a6, a7};
  Store(out, SumEach(acc));
}

void CrossAvx2(const NccTemplate& t, const PackedWindow& w, std::int32_t* out) {
  const std::vector<std::int16_t> win(w.pixels.begin(), w.pixels.end());
  const std::vector<std::int16_t> tmpl(t.pixels.begin(), t.pixels.end());
  for (int dy = 0; dy < w.ny; ++dy) {
    for (int dx = 0; dx < w.pitch; dx += kLanes) {
      GroupAvx2(tmpl.data(), t.height_px, t.row_bytes, win.data() + static_cast<size_t>(dy) * w.stride + dx,
                w.stride, out + dy * w.pitch + dx);
    }
  }
}

// ---- VNNI: positions in the lanes, uint8 x int8 dot products of four bytes per lane ----

// Quad x of a row: window bytes x..x+3 as int8 (gray - 128), so that a lane holding quad dx + 4g
// meets template bytes 4g..4g+3. Built once per window (one shuffle per eight quads).
struct Quads {
  int stride{0};  // bytes per row
  std::vector<std::int8_t> bytes;
};

__attribute__((target("avx2"))) Quads BuildQuads(const PackedWindow& w, int row_bytes) {
  const int count = w.pitch + row_bytes;  // quads a row kernel reads
  Quads q{4 * count, std::vector<std::int8_t>(static_cast<size_t>(4) * count * w.height)};
  const __m256i spread = _mm256_setr_epi8(0, 1, 2, 3, 1, 2, 3, 4, 2, 3, 4, 5, 3, 4, 5, 6,
                                          0, 1, 2, 3, 1, 2, 3, 4, 2, 3, 4, 5, 3, 4, 5, 6);
  const __m256i to_signed = _mm256_set1_epi8(static_cast<char>(0x80));
  for (int y = 0; y < w.height; ++y) {
    const std::uint8_t* row = w.pixels.data() + static_cast<size_t>(y) * w.stride;
    std::int8_t* dst = q.bytes.data() + static_cast<size_t>(y) * q.stride;
    for (int x = 0; x < count; x += kLanes) {
      const __m256i v = _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(row + x + 4),
                                            reinterpret_cast<const __m128i*>(row + x));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + 4 * x),
                          _mm256_xor_si256(_mm256_shuffle_epi8(v, spread), to_signed));
    }
  }
  return q;
}

// One row of positions, kBlock at a time, fully in registers: 7 position vectors x 2 partial
// sums (even and odd quads), 14 independent chains to hide the dot product's latency. The same
// body for both VNNI encodings (AVX512-VL has 32 registers: no spills).
#define HELI_NCC_VNNI_ROW(Dot)                                                             \
  for (int b = 0; b < pitch; b += kBlock) {                                                \
    __m256i e0 = _mm256_setzero_si256(), e1 = e0, e2 = e0, e3 = e0, e4 = e0, e5 = e0, e6 = e0; \
    __m256i o0 = e0, o1 = e0, o2 = e0, o3 = e0, o4 = e0, o5 = e0, o6 = e0;                 \
    const std::uint8_t* t = tmpl;                                                          \
    const std::int8_t* q = quads + 4 * b;                                                  \
    for (int r = 0; r < rows; ++r, t += row_bytes, q += quad_stride) {                     \
      for (int g = 0; g < row_bytes / 4; g += 2) {                                         \
        const __m256i te = Broadcast4(t + 4 * g), to = Broadcast4(t + 4 * g + 4);          \
        const std::int8_t* pe = q + 16 * g;                                                \
        const std::int8_t* po = pe + 16;                                                   \
        e0 = Dot(e0, te, Load(pe)), o0 = Dot(o0, to, Load(po));                            \
        e1 = Dot(e1, te, Load(pe + 32)), o1 = Dot(o1, to, Load(po + 32));                  \
        e2 = Dot(e2, te, Load(pe + 64)), o2 = Dot(o2, to, Load(po + 64));                  \
        e3 = Dot(e3, te, Load(pe + 96)), o3 = Dot(o3, to, Load(po + 96));                  \
        e4 = Dot(e4, te, Load(pe + 128)), o4 = Dot(o4, to, Load(po + 128));                \
        e5 = Dot(e5, te, Load(pe + 160)), o5 = Dot(o5, to, Load(po + 160));                \
        e6 = Dot(e6, te, Load(pe + 192)), o6 = Dot(o6, to, Load(po + 192));                \
      }                                                                                    \
    }                                                                                      \
    Store(out + b + 0, _mm256_add_epi32(e0, o0));                                          \
    Store(out + b + 8, _mm256_add_epi32(e1, o1));                                          \
    Store(out + b + 16, _mm256_add_epi32(e2, o2));                                         \
    Store(out + b + 24, _mm256_add_epi32(e3, o3));                                         \
    Store(out + b + 32, _mm256_add_epi32(e4, o4));                                         \
    Store(out + b + 40, _mm256_add_epi32(e5, o5));                                         \
    Store(out + b + 48, _mm256_add_epi32(e6, o6));                                         \
  }

__attribute__((target("avx2,avxvnni"))) void RowAvxVnni(const std::uint8_t* tmpl, int rows, int row_bytes,
                                                         const std::int8_t* quads, int quad_stride,
                                                         int pitch, std::int32_t* out) {
  HELI_NCC_VNNI_ROW(_mm256_dpbusd_avx_epi32)
}

__attribute__((target("avx2,avx512f,avx512vl,avx512vnni"))) void RowAvx512Vnni(
    const std::uint8_t* tmpl, int rows, int row_bytes, const std::int8_t* quads, int quad_stride,
    int pitch, std::int32_t* out) {
  HELI_NCC_VNNI_ROW(_mm256_dpbusd_epi32)
}
#undef HELI_NCC_VNNI_ROW

// The quads hold w - 128, so the rows give sum T (w - 128); adding 128 S_t makes it sum T w.
void CrossVnni(const NccTemplate& t, const PackedWindow& w, bool avx512, std::int32_t* out) {
  const Quads q = BuildQuads(w, t.row_bytes);
  const auto row = avx512 ? RowAvx512Vnni : RowAvxVnni;
  for (int dy = 0; dy < w.ny; ++dy) {
    row(t.pixels.data(), t.height_px, t.row_bytes, q.bytes.data() + static_cast<size_t>(dy) * q.stride, q.stride,
        w.pitch, out + dy * w.pitch);
  }
  const std::int32_t bias = static_cast<std::int32_t>(128 * t.sum);
  for (int i = 0; i < w.pitch * w.ny; ++i) out[i] += bias;
}
#endif

bool CpuHas(NccKernel kernel) {
#ifdef HELI_NCC_X86
  // The CPU does not change while we run: ask once. (libgcc also checks that the OS saves the
  // registers.)
  static const bool avx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2") != 0);
  static const bool avx_vnni = avx2 && __builtin_cpu_supports("avxvnni") != 0;
  static const bool avx512_vnni = avx2 && __builtin_cpu_supports("avx512f") != 0 &&
                                  __builtin_cpu_supports("avx512vl") != 0 &&
                                  __builtin_cpu_supports("avx512vnni") != 0;
  if (kernel == NccKernel::kAvx2) return avx2;
  if (kernel == NccKernel::kAvxVnni) return avx_vnni;
  if (kernel == NccKernel::kAvx512Vnni) return avx512_vnni;
#endif
  return kernel == NccKernel::kPortable || kernel == NccKernel::kAuto;
}

NccKernel Resolve(NccKernel kernel) {
  if (kernel != NccKernel::kAuto) {
    HELI_CHECK(CpuHas(kernel), "NCC kernel " << static_cast<int>(kernel) << " not supported here");
    return kernel;
  }
  for (NccKernel k : {NccKernel::kAvx512Vnni, NccKernel::kAvxVnni, NccKernel::kAvx2}) {
    if (CpuHas(k)) return k;
  }
  return NccKernel::kPortable;
}

std::vector<std::int32_t> CrossTerms(const NccTemplate& t, const PackedWindow& w, NccKernel kernel) {
  std::vector<std::int32_t> out(static_cast<size_t>(w.pitch) * w.ny, 0);
  switch (Resolve(kernel)) {
#ifdef HELI_NCC_X86
    case NccKernel::kAvx512Vnni: CrossVnni(t, w, true, out.data()); break;
    case NccKernel::kAvxVnni: CrossVnni(t, w, false, out.data()); break;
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

// Column sums over the template height, slid down; their row sums slid across in registers.
// (Sizes are copied to locals: int32 stores could alias the struct's ints, which would keep
// GCC from vectorizing.)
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
    std::int32_t run = 0, run_sq = 0;
    for (int x = 0; x < tw; ++x) {
      run += col[x];
      run_sq += col_sq[x];
    }
    for (int dx = 0; dx < nx; ++dx) {
      if (dx > 0) {
        run += col[dx + tw - 1] - col[dx - 1];
        run_sq += col_sq[dx + tw - 1] - col_sq[dx - 1];
      }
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
  return {n, sum_t, n * static_cast<double>(t.sum_sq) - sum_t * sum_t, static_cast<double>(t.range)};
}

// Correlation at every position:
//   euclidean: num / sqrt(var_t var_w)      linear: num / (var_t range_w) x range_t
// with num = N sum T w - S_t S_w (exact in double), 0 where template or window has no
// contrast. The loops are branch-free so that they vectorize; the roots go through cv::sqrt,
// which is vectorized where std::sqrt is not (it may set errno).
void Normalize(const NccTemplate& t, const PackedWindow& w, const std::vector<std::int32_t>& cross,
               cv::Mat& out) {
  const WindowSums s = BoxSums(w, t.width_px, t.height_px);
  const TemplateTerms k = TermsOf(t);
  const bool linear = t.standardization == Standardization::kLinear;
  const std::vector<std::int32_t> range = linear ? BoxRanges(w, t.width_px, t.height_px)
                                                 : std::vector<std::int32_t>();
  const int count = w.pitch * w.ny;  // padding positions have zero sums: they come out 0
  std::vector<float> num(count), denom(count);
  for (int i = 0; i < count; ++i) {
    const double sum_w = s.sum[i];
    num[i] = static_cast<float>(k.n * cross[i] - k.sum_t * sum_w);
    denom[i] = static_cast<float>(k.var_t * (linear ? range[i] : k.n * s.sum_sq[i] - sum_w * sum_w));
  }
  if (!linear) {
    cv::Mat d(1, count, CV_32F, denom.data());
    cv::sqrt(d, d);
  }
  const float scale = linear ? static_cast<float>(k.range_t) : 1.0f;
  const float bound = linear ? std::numeric_limits<float>::infinity() : 1.0f;  // |r| <= 1 but for rounding
  out.create(w.ny, w.nx, CV_32F);
  for (int dy = 0; dy < w.ny; ++dy) {
    float* row = out.ptr<float>(dy);
    const float* n_row = num.data() + static_cast<size_t>(dy) * w.pitch;
    const float* d_row = denom.data() + static_cast<size_t>(dy) * w.pitch;
    for (int dx = 0; dx < w.nx; ++dx) {
      // d is 0 or at least 1 (a non-negative integer or its root). Arithmetic instead of a
      // select keeps the division finite where d = 0 and lets GCC vectorize the loop.
      const float contrast = d_row[dx] > 0 ? 1.0f : 0.0f;
      const float r = n_row[dx] * contrast / (d_row[dx] + (1.0f - contrast)) * scale;
      row[dx] = std::min(bound, std::max(-bound, r));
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

// Best value outside the (2 radius + 1)^2 square around `at`: the rows above and below it, and
// the parts of its rows left and right of it.
double BestOutside(const cv::Mat& s, cv::Point at, int radius_px) {
  const int y0 = std::max(0, at.y - radius_px), y1 = std::min(s.rows, at.y + radius_px + 1);
  const int x0 = std::max(0, at.x - radius_px), x1 = std::min(s.cols, at.x + radius_px + 1);
  const cv::Rect parts[4] = {{0, 0, s.cols, y0}, {0, y1, s.cols, s.rows - y1},
                             {0, y0, x0, y1 - y0}, {x1, y0, s.cols - x1, y1 - y0}};
  double best = -1;
  for (const cv::Rect& part : parts) {
    if (part.area() == 0) continue;
    double m = 0;
    cv::minMaxLoc(s(part), nullptr, &m);
    best = std::max(best, m);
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
  HELI_CHECK(patch_u8.cols >= 1 && patch_u8.rows >= 1 && patch_u8.cols * patch_u8.rows <= kMaxTemplatePixels,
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
  double peak = 0;
  cv::Point at;
  cv::minMaxLoc(surface, nullptr, &peak, nullptr, &at);
  NccMatch m;
  m.peak = peak;
  m.offset_px = Eigen::Vector2d(at.x, at.y);
  m.second_peak = BestOutside(surface, at, peak_exclusion_px);
  m.sharpness = peak - NeighbourMean(surface, at);
  const bool interior = at.x > 0 && at.y > 0 && at.x < surface.cols - 1 && at.y < surface.rows - 1;
  m.valid = interior && peak > 0;  // 0 everywhere when template or every window lacks contrast
  if (interior) m.offset_px += SubPixel(surface, at.x, at.y);
  return m;
}

}  // namespace heli::vision
