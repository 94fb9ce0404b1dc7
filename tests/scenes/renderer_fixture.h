#pragma once
// The renderer tests' fixture: one software renderer of the default scene shared by a suite,
// its textures for the CPU reference, and a skip (with the reason) only where EGL is missing.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "core/camera_model.h"
#include "scene_test_util.h"
#include "scenes/ground_texture.h"
#include "scenes/renderer.h"

namespace heli::scenes::test_util {

constexpr std::uint64_t kSeed = 7;
// The brief's bound on geometric error: well under what the tracker resolves, and well under
// the half pixel an off-by-half-pixel or parity mistake would cause.
constexpr double kGeometryTolerancePx = 0.3;
// Aligned, the render and its CPU reference correlate at ~0.999 (they differ by mipmap blur
// and 8-bit rounding); unrelated patterns at < 0.1.
constexpr double kMinMatchNcc = 0.9;
// Half a field line is what interlace puts between the fields; the shift fit is good to ~0.05.
constexpr double kInterlaceTolerancePx = 0.1;
constexpr double kHeight20m = 20.0;

class RendererFixture : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    try {
      renderer_ = Renderer::Create(scene_, geometry_, kSeed, RenderBackend::kSoftware);
      textures_ = MakeGroundTextures(scene_.ground, kSeed);
    } catch (const RenderError& e) {
      (e.unavailable() ? skip_reason_ : setup_error_) = e.what();
    }
  }
  static void TearDownTestSuite() { renderer_.reset(); }  // before EGL's own exit handlers

  void SetUp() override {
    if (!skip_reason_.empty()) GTEST_SKIP() << "EGL unavailable: " << skip_reason_;
    ASSERT_TRUE(setup_error_.empty()) << setup_error_;
  }

  static Image Render(const CameraPose& pose, FieldParity parity = FieldParity::kEven) {
    return renderer_->RenderField(pose, parity, 1000, 3000);
  }
  static cv::Mat1f Reference(const CameraPose& pose, FieldParity parity) {
    return test_util::ReferenceField(scene_, textures_, MakeFieldIntrinsics(geometry_, parity), pose);
  }
  static bool MatchesReference(const cv::Mat1f& reference, const Image& rendered) {
    const ShiftFit fit = MeasureShift(reference, ToFloat(rendered));
    return std::abs(fit.shift_px.x) < kGeometryTolerancePx && std::abs(fit.shift_px.y) < kGeometryTolerancePx &&
           fit.ncc > kMinMatchNcc;
  }

  static inline SceneParams scene_{};
  static inline CameraGeometry geometry_{};
  static inline std::unique_ptr<Renderer> renderer_;
  static inline GroundTextures textures_;
  static inline std::string skip_reason_;
  static inline std::string setup_error_;
};

/// A pose 20 m above the ground, looking straight down, image top to the north.
inline const CameraPose kDown20m = Pose({3.0, 4.0, -kHeight20m}, DownwardCamera(0.0));

}  // namespace heli::scenes::test_util
