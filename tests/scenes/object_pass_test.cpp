// The object pass's outlines promise the pixels they can reach (ObjectOutline::pixels): the
// renderer draws the object layer, and composites it, only there. Drawn one by one over the
// whole field (not cut to that promise) in views that cut the car and its shadow at the field's
// edges, every pixel an outline changes lies in its rectangle; and a draw within a rectangle
// changes nothing outside it and the same as a whole draw inside.
#include "scenes/object_pass.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "scene_test_util.h"
#include "scenes/egl_context.h"
#include "scenes/field_target.h"

namespace heli::scenes {
namespace {

using test_util::DownwardCamera;
using test_util::Pose;

class ObjectPassTest : public ::testing::Test {
 protected:
  void SetUp() override {
    try {
      context_ = std::make_unique<EglContext>(RenderBackend::kSoftware);
    } catch (const RenderError& e) {
      if (e.unavailable()) GTEST_SKIP() << "EGL unavailable: " << e.what();
      throw;
    }
    context_->MakeCurrent();
    const SceneParams scene = test_util::LoadSceneFile("moving_target");
    pass_ = std::make_unique<ObjectPass>(scene.objects, scene.boxes, world::SeaSurface(), scene.brightness, scene.lighting);
    target_ = std::make_unique<FieldTarget>(k_.width_px, k_.height_px, GL_RGBA8);
  }
  void TearDown() override {
    pass_.reset();
    target_.reset();
    context_.reset();
  }

  // The layer cleared as the renderer clears it, `outlines` drawn within `within`, read back.
  std::vector<std::uint8_t> DrawnLayer(const std::vector<ObjectOutline>& outlines, const PixelRect& within) {
    target_->Bind();
    glClearColor(0.0f, 1.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    pass_->Draw(outlines, k_, within);
    std::vector<std::uint8_t> rgba(static_cast<size_t>(4) * k_.width_px * k_.height_px);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, k_.width_px, k_.height_px, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    return rgba;
  }
  // Whether pixel (u, v) of a read-back layer holds anything: object radiance, or less ground seen.
  bool Touched(const std::vector<std::uint8_t>& rgba, int u, int v) const {
    const size_t i = 4 * (static_cast<size_t>(v) * k_.width_px + u);
    return rgba[i] != 0 || rgba[i + 1] != 255;
  }

  const FieldIntrinsics k_ = MakeFieldIntrinsics(CameraGeometry{}, FieldParity::kEven);
  std::unique_ptr<EglContext> context_;
  std::unique_ptr<ObjectPass> pass_;
  std::unique_ptr<FieldTarget> target_;
};

// At t = 0 the car is at the origin heading north; views over it, beside it and cutting it.
std::vector<CameraPose> Views() {
  return {Pose({0.0, 0.0, -20.0}, DownwardCamera(0.0)), Pose({3.0, -2.0, -12.0}, DownwardCamera(0.7)),
          Pose({-6.5, 1.0, -15.0}, DownwardCamera(-0.3)), Pose({1.0, 9.0, -20.0}, DownwardCamera(1.9))};
}

TEST_F(ObjectPassTest, EveryPixelAnOutlineChangesLiesInItsRectangle) {
  const PixelRect field{0, 0, k_.width_px, k_.height_px};
  int outlines_seen = 0;
  for (const CameraPose& pose : Views()) {
    for (const ObjectOutline& o : pass_->Outlines(pose, k_, 0.0)) {
      ObjectOutline unbounded = o;  // its quad alone says where its fragments go
      unbounded.pixels = field;
      const std::vector<std::uint8_t> layer = DrawnLayer({unbounded}, field);
      int touched = 0;
      for (int v = 0; v < k_.height_px; ++v) {
        for (int u = 0; u < k_.width_px; ++u) {
          if (!Touched(layer, u, v)) continue;
          ++touched;
          const bool inside = u >= o.pixels.x && u < o.pixels.x + o.pixels.width && v >= o.pixels.y &&
                              v < o.pixels.y + o.pixels.height;
          ASSERT_TRUE(inside) << "pixel " << u << "," << v << " outside " << o.pixels.x << "," << o.pixels.y << " "
                              << o.pixels.width << "x" << o.pixels.height << (o.shadow ? " (a shadow)" : "");
        }
      }
      outlines_seen += touched > 0 ? 1 : 0;
    }
  }
  EXPECT_GE(outlines_seen, 12) << "the views see the car's faces, its shadow and the target";
}

TEST_F(ObjectPassTest, ADrawWithinARectangleChangesNothingOutsideIt) {
  const CameraPose pose = Views()[0];
  const std::vector<ObjectOutline> outlines = pass_->Outlines(pose, k_, 0.0);
  const PixelRect reach = PixelsOf(outlines, k_);
  ASSERT_FALSE(reach.empty());
  const PixelRect within{reach.x + reach.width / 3, reach.y + reach.height / 4, reach.width / 3, reach.height / 2};
  const std::vector<std::uint8_t> whole = DrawnLayer(outlines, {0, 0, k_.width_px, k_.height_px});
  const std::vector<std::uint8_t> cut = DrawnLayer(outlines, within);
  int inside_touched = 0;
  for (int v = 0; v < k_.height_px; ++v) {
    for (int u = 0; u < k_.width_px; ++u) {
      const bool inside = u >= within.x && u < within.x + within.width && v >= within.y && v < within.y + within.height;
      const size_t i = 4 * (static_cast<size_t>(v) * k_.width_px + u);
      if (inside) {
        for (int c = 0; c < 4; ++c) ASSERT_EQ(cut[i + c], whole[i + c]) << u << "," << v;
        inside_touched += Touched(cut, u, v) ? 1 : 0;
      } else {
        ASSERT_FALSE(Touched(cut, u, v)) << u << "," << v;
      }
    }
  }
  EXPECT_GT(inside_touched, 100);
}

}  // namespace
}  // namespace heli::scenes
