// Image-space occluders: their timing, coverage and blend, against hand computations.
#include "scenes/occluder.h"

#include <gtest/gtest.h>

#include <cmath>

#include "renderer_fixture.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

constexpr int kWidth = 756, kHeight = 288;

ImageOccluderParams Paper() {
  ImageOccluderParams o;
  o.side = "right";
  o.start_s = 10.0;
  o.ramp_s = 2.0;
  o.end_s = 30.0;
  o.fraction = 0.4;
  o.edge_softness_px = 20.0;
  o.radiance = 0.1;
  return o;
}

// Share of the field's pixels the occluder covers more than half.
double CoveredShare(const ImageOccluderParams& o, double t_s) {
  int covered = 0;
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) covered += o.Coverage(t_s, u, v, kWidth, kHeight) > 0.5 ? 1 : 0;
  }
  return static_cast<double>(covered) / (kWidth * kHeight);
}

TEST(ImageOccluderTest, SlidesInCoversItsFractionAndSlidesOut) {
  // GIVEN a shade from the right, 40 % of the width, in over 10..12 s, out over 28..30 s
  const ImageOccluderParams o = Paper();
  // THEN it covers nothing before and after, half its fraction mid-ramp, its fraction in between
  constexpr double kOnePixelColumn = 1.0 / kWidth;
  EXPECT_EQ(CoveredShare(o, 9.0), 0.0);
  EXPECT_NEAR(CoveredShare(o, 11.0), 0.2, kOnePixelColumn);
  EXPECT_NEAR(CoveredShare(o, 20.0), 0.4, kOnePixelColumn);
  EXPECT_NEAR(CoveredShare(o, 29.0), 0.2, kOnePixelColumn);
  EXPECT_EQ(CoveredShare(o, 30.5), 0.0);
  // AND from the right: the rightmost column is covered, the leftmost not
  EXPECT_EQ(o.Coverage(20.0, kWidth - 1, 100, kWidth, kHeight), 1.0);
  EXPECT_EQ(o.Coverage(20.0, 0, 100, kWidth, kHeight), 0.0);
}

TEST(ImageOccluderTest, EdgeIsSoftOverItsWidth) {
  // GIVEN the shade fully in: its edge at 60 % of the width from the left (0.4 from the right)
  const ImageOccluderParams o = Paper();
  const double edge_u = kWidth - 0.5 - 0.4 * kWidth;
  // THEN coverage is 1/2 at the edge, 1 and 0 half the softness to either side, monotonic between
  EXPECT_NEAR(o.Coverage(20.0, edge_u, 0, kWidth, kHeight), 0.5, 1e-12);
  EXPECT_NEAR(o.Coverage(20.0, edge_u + 10.0, 0, kWidth, kHeight), 1.0, 1e-12);
  EXPECT_NEAR(o.Coverage(20.0, edge_u - 10.0, 0, kWidth, kHeight), 0.0, 1e-12);
  double previous = 0;
  for (double u = edge_u - 12; u <= edge_u + 12; u += 0.5) {
    const double c = o.Coverage(20.0, u, 0, kWidth, kHeight);
    EXPECT_GE(c, previous);
    previous = c;
  }
}

TEST(ImageOccluderTest, ValidateNamesTheKey) {
  ImageOccluderParams o = Paper();
  o.side = "middle";
  o.fraction = 1.5;
  const auto problems = o.Validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("side"), std::string::npos);
  EXPECT_NE(problems[1].find("fraction"), std::string::npos);
}

class OccludedRendererTest : public test_util::RendererFixture {};

TEST_F(OccludedRendererTest, RendererDrawsTheShadeAtTheExposureTime) {
  // GIVEN a renderer whose scene has the shade from the right
  SceneParams scene;
  scene.image_occluders = {Paper()};
  const auto renderer = Renderer::Create(scene, CameraGeometry{}, test_util::kSeed, RenderBackend::kSoftware);
  // WHEN a field is exposed while it is in, and one before it comes
  const Image in = renderer->RenderField(test_util::kDown20m, FieldParity::kEven, 20'000'000, 20'002'000);
  const Image before = renderer->RenderField(test_util::kDown20m, FieldParity::kEven, 5'000'000, 5'002'000);
  // THEN the right 40 % is the shade's radiance in the first (25.5 DN: either neighbour, as GL
  // rounds the tie), the ground in the second
  EXPECT_NEAR(in.at(100, kWidth - 5), 25.5, 0.51);
  EXPECT_GT(std::abs(before.at(100, kWidth - 5) - 25.5), 1.0);
  EXPECT_EQ(in.at(100, 5), before.at(100, 5));
}

TEST_F(OccludedRendererTest, BlendsItsRadianceOverTheFieldAsItsCoverageSays) {
  // GIVEN a flat ground of 200 DN and the shade fully in, no camera effects
  SceneParams scene;
  scene.ground.fine.contrast = scene.ground.mid.contrast = scene.ground.large.contrast = 0.0;
  scene.ground.mean_albedo = 200.0 / 255.0;
  scene.image_occluders = {Paper()};
  const auto renderer = Renderer::Create(scene, CameraGeometry{}, test_util::kSeed, RenderBackend::kSoftware);
  const Image field = renderer->RenderField(test_util::kDown20m, FieldParity::kEven, 20'000'000, 20'002'000);
  // THEN every pixel of a row is (1 - c) 200 + c 25.5 for the coverage c of the closed form,
  // rounded: the shade where covered, the ground where not, the soft edge between
  const ImageOccluderParams o = Paper();
  const double mid_s = 20.001;
  int edge_pixels = 0;
  for (int u = 0; u < kWidth; ++u) {
    const double c = o.Coverage(mid_s, u, 50, kWidth, kHeight);
    EXPECT_NEAR(field.at(50, u), (1 - c) * 200.0 + c * 0.1 * 255.0, 0.51) << u;
    edge_pixels += c > 0.01 && c < 0.99 ? 1 : 0;
  }
  EXPECT_GE(edge_pixels, 15) << "a 20 px soft edge";
}

}  // namespace
}  // namespace heli::scenes
