#include "scenes/ground_texture.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <set>
#include <vector>

#include "core/rng.h"
#include "scenes/procedural.h"

namespace heli::scenes {
namespace {

// A small ground, so the tests run fast; same generators as the default.
GroundParams SmallGround() {
  GroundParams g;
  g.fine.texture_px = 256;
  g.fine.tile_m = 5.0;
  g.mid.texture_px = 128;
  g.large.texture_px = 128;
  return g;
}

double MeanAbsDiff(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::mean(diff)[0];
}

TEST(GroundTextureTest, SameSeedSameTexturesOtherSeedOthers) {
  // GIVEN one ground  WHEN its textures are made twice with one seed and once with another
  const GroundTextures a = MakeGroundTextures(SmallGround(), 3);
  const GroundTextures b = MakeGroundTextures(SmallGround(), 3);
  const GroundTextures c = MakeGroundTextures(SmallGround(), 4);
  for (int i = 0; i < kGroundLayerCount; ++i) {
    // THEN the same seed gives the same texels, another seed clearly different ones
    constexpr double kMinMeanDiffDn = 10.0;  // independent textures of ~30 DN spread differ by ~30
    EXPECT_EQ(cv::norm(a.layers[i], b.layers[i], cv::NORM_INF), 0.0) << "layer " << i;
    EXPECT_GT(MeanAbsDiff(a.layers[i], c.layers[i]), kMinMeanDiffDn) << "layer " << i;
  }
}

TEST(GroundTextureTest, LayersTileWithoutASeam) {
  // GIVEN the fine layer  WHEN its edges are compared across the wrap
  const cv::Mat1b tex = MakeGroundTextures(SmallGround(), 5).layers[0];
  cv::Mat1f f;
  tex.convertTo(f, CV_32F);
  // THEN the step from the last column to the first is no larger than between neighbours
  // inside (a seam would be a jump of the texture's full spread, ~30 DN)
  const auto mean_step = [&](int c0, int c1, bool cols) {
    return cols ? MeanAbsDiff(f.col(c0), f.col(c1)) : MeanAbsDiff(f.row(c0), f.row(c1));
  };
  constexpr double kSeamFactor = 1.5;  // neighbour differences vary by ~20 % between lines
  const int n = f.cols;
  EXPECT_LT(mean_step(n - 1, 0, true), kSeamFactor * mean_step(n / 2, n / 2 + 1, true));
  EXPECT_LT(mean_step(n - 1, 0, false), kSeamFactor * mean_step(n / 2, n / 2 + 1, false));
}

TEST(GroundTextureTest, FineLayerHasSharpCornersInEveryTemplateFootprint) {
  // GIVEN the default fine layer (~2 cm texels), cut into the ground footprints of a 30x28
  // template at 20 m (0.9 m x 1.7 m: 45 x 85 texels)
  cv::Mat1f tex;
  MakeGroundTextures(GroundParams{}, 6).layers[0].convertTo(tex, CV_32F);
  cv::Mat1f strength;
  cv::cornerMinEigenVal(tex, strength, 5, 3);
  std::vector<double> best;
  for (int y = 0; y + 85 <= tex.rows; y += 85) {
    for (int x = 0; x + 45 <= tex.cols; x += 45) {
      double max = 0;
      cv::minMaxLoc(strength(cv::Rect(x, y, 45, 85)), nullptr, &max);
      best.push_back(max);
    }
  }
  std::nth_element(best.begin(), best.begin() + best.size() / 10, best.end());
  // WHEN the strongest corner of each is measured  THEN nine in ten hold a sharp one (edges
  // of two orientations meeting): the grass reads ~2200 at this percentile, smooth value noise
  // of the same contrast ~370
  constexpr double kMinCornerStrength = 1000.0;
  EXPECT_GT(best[best.size() / 10], kMinCornerStrength);
}

TEST(GroundTextureTest, AlbedoFollowsLayerContrastAroundTheMean) {
  // GIVEN a ground whose layers all have zero contrast  WHEN sampled anywhere
  GroundParams flat = SmallGround();
  flat.fine.contrast = flat.mid.contrast = flat.large.contrast = 0;
  const GroundTextures t = MakeGroundTextures(flat, 1);
  // THEN the albedo is the mean albedo
  EXPECT_DOUBLE_EQ(GroundAlbedo(flat, t, {12.3, -4.5}), flat.mean_albedo);
  // AND lighting scales it by brightness
  SceneParams scene;
  scene.ground = flat;
  scene.brightness = 1.5;
  EXPECT_DOUBLE_EQ(LitRadiance(scene, flat.mean_albedo), 0.75);
}

TEST(ProceduralTest, FbmIsNormalizedAndPosterizeGivesTheBands) {
  // GIVEN tileable noise  WHEN posterized into 4 bands
  Rng rng = Rng::ForStream(1, "test");
  const cv::Mat1f z = TileableFbm(128, 4, 0.5, rng);
  cv::Scalar mean, stddev;
  cv::meanStdDev(z, mean, stddev);
  constexpr double kNormTolerance = 1e-4;  // float rounding of the normalization
  EXPECT_NEAR(mean[0], 0.0, kNormTolerance);
  EXPECT_NEAR(stddev[0], 1.0, kNormTolerance);
  // THEN exactly the 4 levels 0, 1/3, 2/3, 1 appear
  const cv::Mat1f bands = Posterize(z, 4);
  std::set<float> levels(bands.begin(), bands.end());
  EXPECT_EQ(levels, (std::set<float>{0.0f, 1.0f / 3, 2.0f / 3, 1.0f}));
}

}  // namespace
}  // namespace heli::scenes
