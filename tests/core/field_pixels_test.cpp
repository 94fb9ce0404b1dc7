// The rectangle arithmetic the lazily drawn field and the renderer cut their draws with,
// against a pixel-by-pixel count over a small grid.
#include "core/field_pixels.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/rng.h"

namespace heli {
namespace {

bool Contains(const PixelRect& r, int x, int y) {
  return x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height;
}

PixelRect RandomRect(Rng& rng) {
  const auto pick = [&](int lo, int hi) { return lo + static_cast<int>(rng.Uniform() * (hi - lo + 1)); };
  return {pick(-4, 20), pick(-4, 20), pick(0, 16), pick(0, 16)};
}

TEST(PixelRectTest, IntersectionHoldsThePixelsInBoth) {
  Rng rng = Rng::ForStream(1, "tests.field_pixels");
  for (int n = 0; n < 500; ++n) {
    const PixelRect a = RandomRect(rng), b = RandomRect(rng);
    const PixelRect both = a.IntersectedWith(b);
    for (int y = -6; y < 40; ++y) {
      for (int x = -6; x < 40; ++x) {
        ASSERT_EQ(Contains(both, x, y), Contains(a, x, y) && Contains(b, x, y)) << n << " at " << x << "," << y;
      }
    }
    EXPECT_EQ(both.empty(), both == PixelRect{}) << "an empty intersection is the empty rectangle";
  }
}

TEST(PixelRectTest, OutsideCoversWhatTheHoleLeavesOnceAndNothingElse) {
  Rng rng = Rng::ForStream(2, "tests.field_pixels");
  for (int n = 0; n < 500; ++n) {
    const PixelRect r = RandomRect(rng), hole = RandomRect(rng);
    const std::vector<PixelRect> pieces = Outside(r, hole);
    ASSERT_LE(pieces.size(), 4u);
    for (const PixelRect& p : pieces) EXPECT_FALSE(p.empty()) << n;
    for (int y = -6; y < 40; ++y) {
      for (int x = -6; x < 40; ++x) {
        int covered = 0;
        for (const PixelRect& p : pieces) covered += Contains(p, x, y) ? 1 : 0;
        ASSERT_EQ(covered, Contains(r, x, y) && !Contains(hole, x, y) ? 1 : 0) << n << " at " << x << "," << y;
      }
    }
  }
}

TEST(PixelRectTest, ClippingIsTheIntersectionWithTheImage) {
  EXPECT_EQ((PixelRect{-3, 5, 10, 10}.ClippedTo(6, 8)), (PixelRect{0, 5, 6, 3}));
  EXPECT_TRUE((PixelRect{7, 0, 3, 3}.ClippedTo(6, 8)).empty());
}

}  // namespace
}  // namespace heli
