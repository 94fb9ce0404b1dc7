// The photometric stability monitor against constructed correlation histories: nominal
// matches (the peak's and the second peak's scatter as a tracked feature shows it in hover)
// are never flagged, and each change it must catch is: a peak fallen below its own history
// though above the tracker's floor, and a margin over the second peak narrowed though short of
// the fixed ambiguity test.
#include "vision/photometric.h"

#include <gtest/gtest.h>

#include "core/rng.h"

namespace heli::vision {
namespace {

struct Feature {
  PeakHistory history;
  PhotometricParams params;
  /// Feeds a match; returns whether it was unstable (a stable one joins the history).
  bool Match(double peak, double second_peak) {
    const bool unstable = history.Unstable(params, peak, second_peak);
    if (!unstable) history.Add(params, peak, second_peak);
    return unstable;
  }
  void Nominal(Rng& rng, int n, double peak = 0.97, double peak_sigma = 0.005) {
    for (int i = 0; i < n; ++i) ASSERT_FALSE(Match(peak + peak_sigma * rng.Gaussian(), 0.6 + 0.03 * rng.Gaussian())) << i;
  }
};

TEST(PhotometricTest, NominalMatchesAreNeverFlagged) {
  Rng rng = Rng::ForStream(1, "tests.photometric");
  Feature f;
  f.Nominal(rng, 20000);
}

TEST(PhotometricTest, APeakFallenBelowItsOwnHistoryIsFlaggedAndStaysSo) {
  Rng rng = Rng::ForStream(2, "tests.photometric");
  Feature f;
  f.Nominal(rng, 100);
  // a shadow over part of the template: 0.90, above the tracker's floor of 0.8
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(f.Match(0.90, 0.6)) << i;
  // gone again: stable, as before
  f.Nominal(rng, 50);
}

TEST(PhotometricTest, EachFeatureIsItsOwnReference) {
  // GIVEN a soft feature whose peaks scatter about 0.88
  Rng rng = Rng::ForStream(3, "tests.photometric");
  Feature f;
  f.Nominal(rng, 200, 0.88, 0.01);
  // THEN 0.86 is its usual scatter, 0.82 is not
  EXPECT_FALSE(f.Match(0.86, 0.6));
  EXPECT_TRUE(f.Match(0.82, 0.6));
}

TEST(PhotometricTest, ANarrowingMarginOverTheSecondPeakIsFlagged) {
  Rng rng = Rng::ForStream(4, "tests.photometric");
  Feature f;
  f.Nominal(rng, 100);
  // a repeated texture in the window: 0.88 / 0.97 = 0.91, short of the fixed 0.95 ratio test
  EXPECT_TRUE(f.Match(0.97, 0.88));
  // no second peak in the window: only the peak is judged
  EXPECT_FALSE(f.Match(0.97, -1.0));
}

TEST(PhotometricTest, AYoungFeatureIsNotJudged) {
  Feature f;
  for (int i = 0; i < f.params.min_matches; ++i) EXPECT_FALSE(f.Match(i % 2 ? 0.99 : 0.85, 0.5)) << i;
}

}  // namespace
}  // namespace heli::vision
