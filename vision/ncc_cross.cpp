#include "vision/ncc_cross.h"

#include <algorithm>
#include <cstring>

#include "core/check.h"

#if defined(__x86_64__) || defined(__i386__)
#include <cpuid.h>
#include <immintrin.h>
#define HELI_NCC_X86 1
#endif

namespace heli::vision::ncc_detail {
namespace {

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
  const __m256i s0123 =
      _mm256_hadd_epi32(_mm256_hadd_epi32(a[0], a[1]), _mm256_hadd_epi32(a[2], a[3]));
  const __m256i s4567 =
      _mm256_hadd_epi32(_mm256_hadd_epi32(a[4], a[5]), _mm256_hadd_epi32(a[6], a[7]));
  return _mm256_add_epi32(_mm256_permute2x128_si256(s0123, s4567, 0x20),
                          _mm256_permute2x128_si256(s0123, s4567, 0x31));
}

__attribute__((target("avx2"))) inline __m256i MaddAdd(__m256i acc, const std::int16_t* w,
                                                       __m256i t) {
  return _mm256_add_epi32(acc, _mm256_madd_epi16(Load(w), t));
}

// Eight neighbouring positions (one accumulator each) share every template load.
__attribute__((target("avx2"))) void GroupAvx2(const std::int16_t* t, int rows, int row_elems,
                                               const std::int16_t* w, int stride,
                                               std::int32_t* out) {
  constexpr int kLanes16 = 16;
  __m256i a0 = _mm256_setzero_si256(), a1 = a0, a2 = a0, a3 = a0, a4 = a0, a5 = a0, a6 = a0,
          a7 = a0;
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
      GroupAvx2(tmpl.data(), t.height_px, t.row_bytes,
                win.data() + static_cast<size_t>(dy) * w.stride + dx, w.stride,
                out + dy * w.pitch + dx);
    }
  }
}

// ---- VNNI: positions in the lanes, uint8 x int8 dot products of four bytes per lane ----

// Quad x of a row: window bytes x..x+3 as int8 (gray - 128), so that a lane holding quad dx + 4g
// meets template bytes 4g..4g+3. Built once per window (one shuffle per eight quads).
struct Quads {
  int stride{0};                         // bytes per row
  std::unique_ptr<std::int8_t[]> bytes;  // every byte is written: no zero-filling
};

__attribute__((target("avx2"))) Quads BuildQuads(const PackedWindow& w, int row_bytes) {
  const int count = w.pitch + row_bytes;  // quads a row kernel reads
  Quads q{4 * count,
          std::make_unique_for_overwrite<std::int8_t[]>(static_cast<size_t>(4) * count * w.height)};
  const __m256i spread = _mm256_setr_epi8(0, 1, 2, 3, 1, 2, 3, 4, 2, 3, 4, 5, 3, 4, 5, 6, 0, 1, 2,
                                          3, 1, 2, 3, 4, 2, 3, 4, 5, 3, 4, 5, 6);
  const __m256i to_signed = _mm256_set1_epi8(static_cast<char>(0x80));
  for (int y = 0; y < w.height; ++y) {
    const std::uint8_t* row = w.pixels.data() + static_cast<size_t>(y) * w.stride;
    std::int8_t* dst = q.bytes.get() + static_cast<size_t>(y) * q.stride;
    for (int x = 0; x < count; x += kLanes) {
      const __m256i v = _mm256_loadu2_m128i(reinterpret_cast<const __m128i*>(row + x + 4),
                                            reinterpret_cast<const __m128i*>(row + x));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + 4 * x),
                          _mm256_xor_si256(_mm256_shuffle_epi8(v, spread), to_signed));
    }
  }
  return q;
}

// One row of positions, kBlock at a time, fully in registers (7 vectors of 8 positions).
// HELI_NCC_QUADS adds quad `tv` of the template times the window quads at `p` to acc0..acc6.
#define HELI_NCC_QUADS(Dot, acc, tv, p)    \
  acc##0 = Dot(acc##0, tv, Load(p));       \
  acc##1 = Dot(acc##1, tv, Load(p + 32));  \
  acc##2 = Dot(acc##2, tv, Load(p + 64));  \
  acc##3 = Dot(acc##3, tv, Load(p + 96));  \
  acc##4 = Dot(acc##4, tv, Load(p + 128)); \
  acc##5 = Dot(acc##5, tv, Load(p + 160)); \
  acc##6 = Dot(acc##6, tv, Load(p + 192))

#define HELI_NCC_SEED(acc, value)                                                               \
  __m256i acc##0 = _mm256_set1_epi32(value), acc##1 = acc##0, acc##2 = acc##0, acc##3 = acc##0, \
          acc##4 = acc##0, acc##5 = acc##0, acc##6 = acc##0

#define HELI_NCC_STORE(out, acc) \
  Store(out + 0, acc##0);        \
  Store(out + 8, acc##1);        \
  Store(out + 16, acc##2);       \
  Store(out + 24, acc##3);       \
  Store(out + 32, acc##4);       \
  Store(out + 40, acc##5);       \
  Store(out + 48, acc##6)

// 7 dependency chains: what 16 registers hold without spilling.
__attribute__((target("avx2,avxvnni"))) void RowAvxVnni(const std::uint8_t* tmpl, int rows,
                                                        int row_bytes, const std::int8_t* quads,
                                                        int quad_stride, int pitch,
                                                        std::int32_t bias, std::int32_t* out) {
  for (int b = 0; b < pitch; b += kBlock) {
    HELI_NCC_SEED(e, bias);
    const std::uint8_t* t = tmpl;
    const std::int8_t* q = quads + 4 * b;
    for (int r = 0; r < rows; ++r, t += row_bytes, q += quad_stride) {
      for (int g = 0; g < row_bytes / 4; ++g) {
        const __m256i tv = Broadcast4(t + 4 * g);
        const std::int8_t* p = q + 16 * g;
        HELI_NCC_QUADS(_mm256_dpbusd_avx_epi32, e, tv, p);
      }
    }
    HELI_NCC_STORE(out + b, e);
  }
}

// 32 registers: even and odd quads into separate sums, 14 chains, enough to hide the dot
// product's latency.
__attribute__((target("avx2,avx512f,avx512vl,avx512vnni"))) void RowAvx512Vnni(
    const std::uint8_t* tmpl, int rows, int row_bytes, const std::int8_t* quads, int quad_stride,
    int pitch, std::int32_t bias, std::int32_t* out) {
  for (int b = 0; b < pitch; b += kBlock) {
    HELI_NCC_SEED(e, bias);
    HELI_NCC_SEED(o, 0);
    const std::uint8_t* t = tmpl;
    const std::int8_t* q = quads + 4 * b;
    for (int r = 0; r < rows; ++r, t += row_bytes, q += quad_stride) {
      for (int g = 0; g < row_bytes / 4; g += 2) {
        const __m256i te = Broadcast4(t + 4 * g), to = Broadcast4(t + 4 * g + 4);
        const std::int8_t* p = q + 16 * g;
        HELI_NCC_QUADS(_mm256_dpbusd_epi32, e, te, p);
        HELI_NCC_QUADS(_mm256_dpbusd_epi32, o, to, p + 16);
      }
    }
    e0 = _mm256_add_epi32(e0, o0), e1 = _mm256_add_epi32(e1, o1), e2 = _mm256_add_epi32(e2, o2);
    e3 = _mm256_add_epi32(e3, o3), e4 = _mm256_add_epi32(e4, o4), e5 = _mm256_add_epi32(e5, o5);
    e6 = _mm256_add_epi32(e6, o6);
    HELI_NCC_STORE(out + b, e);
  }
}
#undef HELI_NCC_QUADS
#undef HELI_NCC_SEED
#undef HELI_NCC_STORE

// The quads hold w - 128, so the dot products sum to sum T w - 128 S_t: the accumulators start
// at 128 S_t.
void CrossVnni(const NccTemplate& t, const PackedWindow& w, bool avx512, std::int32_t* out) {
  const Quads q = BuildQuads(w, t.row_bytes);
  const auto row = avx512 ? RowAvx512Vnni : RowAvxVnni;
  const std::int32_t bias = static_cast<std::int32_t>(128 * t.sum);
  for (int dy = 0; dy < w.ny; ++dy) {
    row(t.pixels.data(), t.height_px, t.row_bytes,
        q.bytes.get() + static_cast<size_t>(dy) * q.stride, q.stride, w.pitch, bias,
        out + dy * w.pitch);
  }
}

// What this CPU and OS can run, from CPUID and XGETBV (the OS must save the registers).
// Asked once: the CPU does not change while we run.
struct CpuFeatures {
  bool avx2{false};
  bool avx_vnni{false};
  bool avx512_vnni{false};  // with AVX512-F and -VL, as the EVEX ymm kernel needs
};

CpuFeatures DetectCpu() {
  constexpr unsigned kOsxsave = 1u << 27, kAvx = 1u << 28;                        // CPUID 1, ecx
  constexpr unsigned kAvx2 = 1u << 5, kAvx512F = 1u << 16, kAvx512Vl = 1u << 31;  // CPUID 7.0, ebx
  constexpr unsigned kAvx512Vnni = 1u << 11;                                      // CPUID 7.0, ecx
  constexpr unsigned kAvxVnni = 1u << 4;                                          // CPUID 7.1, eax
  constexpr unsigned kYmmState = 0x6, kZmmState = 0xe6;  // XCR0: SSE+AVX, + opmask and zmm
  unsigned a = 0, b = 0, c = 0, d = 0;
  if (!__get_cpuid(1, &a, &b, &c, &d) || (c & kOsxsave) == 0 || (c & kAvx) == 0) return {};
  unsigned xcr0 = 0, xcr0_high = 0;
  asm volatile("xgetbv" : "=a"(xcr0), "=d"(xcr0_high) : "c"(0));
  if ((xcr0 & kYmmState) != kYmmState || !__get_cpuid_count(7, 0, &a, &b, &c, &d)) return {};
  CpuFeatures f;
  f.avx2 = (b & kAvx2) != 0;
  f.avx512_vnni = f.avx2 && (xcr0 & kZmmState) == kZmmState && (b & kAvx512F) != 0 &&
                  (b & kAvx512Vl) != 0 && (c & kAvx512Vnni) != 0;
  if (__get_cpuid_count(7, 1, &a, &b, &c, &d)) f.avx_vnni = f.avx2 && (a & kAvxVnni) != 0;
  return f;
}
#endif

}  // namespace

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

bool CpuHas(NccKernel kernel) {
#ifdef HELI_NCC_X86
  static const CpuFeatures cpu = DetectCpu();
  if (kernel == NccKernel::kAvx2) return cpu.avx2;
  if (kernel == NccKernel::kAvxVnni) return cpu.avx_vnni;
  if (kernel == NccKernel::kAvx512Vnni) return cpu.avx512_vnni;
#endif
  return kernel == NccKernel::kPortable || kernel == NccKernel::kAuto;
}

namespace {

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

}  // namespace

std::vector<std::int32_t> CrossTerms(const NccTemplate& t, const PackedWindow& w, NccKernel kernel) {
  std::vector<std::int32_t> out(static_cast<size_t>(w.pitch) * w.ny, 0);
  switch (Resolve(kernel)) {
#ifdef HELI_NCC_X86
    case NccKernel::kAvx512Vnni:
      CrossVnni(t, w, true, out.data());
      break;
    case NccKernel::kAvxVnni:
      CrossVnni(t, w, false, out.data());
      break;
    case NccKernel::kAvx2:
      CrossAvx2(t, w, out.data());
      break;
#endif
    default:
      CrossPortable(t, w, out.data());
      break;
  }
  return out;
}

}  // namespace heli::vision::ncc_detail
