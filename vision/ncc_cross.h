#pragma once
// The NCC's cross term, sum T w at every position of a search window, computed exactly in int32
// by the fastest kernel this CPU runs (portable C++, AVX2, AVX-VNNI or AVX512-VNNI): every
// kernel gives the same integers. Internal to vision/ncc.cpp.
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "vision/ncc.h"

namespace heli::vision::ncc_detail {

constexpr int kChunkBytes = 32;   // one AVX2 register: template rows are padded to this
constexpr int kLanes = 8;         // int32 lanes of an AVX2 register
constexpr int kBlockVectors = 7;  // position vectors a VNNI row kernel keeps in registers
constexpr int kBlock = kLanes * kBlockVectors;  // 56 positions: the 51 of an 80-wide window
constexpr int kMaxTemplatePixels = 32768;  // 32768 x 255 x 255 < 2^31: sums of products fit int32
constexpr int kMaxTemplateSide = 255;      // 255 x 255 < 2^16: column sums fit uint16

inline int RoundUp(int value, int multiple) { return (value + multiple - 1) / multiple * multiple; }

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

/// The window copied into its zero-padded buffer for the kernels.
PackedWindow Pack(const cv::Mat& window, const NccTemplate& t);

/// out[dy * pitch + dx] = sum T w over the template at every position, by `kernel` (kAuto: the
/// fastest this CPU runs).
std::vector<std::int32_t> CrossTerms(const NccTemplate& t, const PackedWindow& w, NccKernel kernel);

/// Whether this CPU and OS run `kernel`.
bool CpuHas(NccKernel kernel);

}  // namespace heli::vision::ncc_detail
