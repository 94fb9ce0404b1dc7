// The pass rate's Clopper-Pearson interval against its closed forms at the ends, a published
// value in the middle, its symmetry, and the binomial tail against a direct sum; a metric's
// statistics against hand-computed values.
#include "campaign/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace heli::campaign {
namespace {

TEST(BinomialCdfTest, IsTheSumOfTheProbabilities) {
  // n = 10, p = 0.3: C(10, i) 0.3^i 0.7^(10 - i) summed over i = 0..3.
  const double c[] = {1, 10, 45, 120};
  double direct = 0;
  for (int i = 0; i <= 3; ++i) direct += c[i] * std::pow(0.3, i) * std::pow(0.7, 10 - i);
  EXPECT_NEAR(BinomialCdf(3, 10, 0.3), direct, 1e-12);
  EXPECT_NEAR(direct, 0.6496107184, 1e-9);
  EXPECT_EQ(BinomialCdf(10, 10, 0.3), 1.0);
  EXPECT_EQ(BinomialCdf(-1, 10, 0.3), 0.0);
}

TEST(ClopperPearsonTest, AtTheEndsItIsTheClosedForm) {
  // None in n: [0, 1 - (alpha / 2)^(1/n)]; all in n: [(alpha / 2)^(1/n), 1].
  for (const long n : {1L, 10L, 200L}) {
    const Interval none = ClopperPearson(0, n), all = ClopperPearson(n, n);
    EXPECT_EQ(none.low, 0.0);
    EXPECT_NEAR(none.high, 1.0 - std::pow(0.025, 1.0 / n), 1e-9) << n;
    EXPECT_NEAR(all.low, std::pow(0.025, 1.0 / n), 1e-9) << n;
    EXPECT_EQ(all.high, 1.0);
  }
}

TEST(ClopperPearsonTest, InTheMiddleItIsThePublishedIntervalAndSymmetric) {
  // 5 in 10 at 95 %: [0.1871, 0.8129] (Clopper and Pearson's exact interval, as tabulated).
  const Interval half = ClopperPearson(5, 10);
  EXPECT_NEAR(half.low, 0.187086, 1e-6);
  EXPECT_NEAR(half.high, 0.812914, 1e-6);
  // k in n and n - k in n mirror each other; a wider confidence is a wider interval.
  const Interval a = ClopperPearson(190, 200), b = ClopperPearson(10, 200);
  EXPECT_NEAR(a.low, 1.0 - b.high, 1e-9);
  EXPECT_NEAR(a.high, 1.0 - b.low, 1e-9);
  EXPECT_LT(a.low, 0.95);
  EXPECT_GT(a.high, 0.95);
  const Interval wide = ClopperPearson(190, 200, 0.99);
  EXPECT_LT(wide.low, a.low);
  EXPECT_GT(wide.high, a.high);
  // Each bound puts alpha / 2 in its tail.
  EXPECT_NEAR(1.0 - BinomialCdf(189, 200, a.low), 0.025, 1e-9);
  EXPECT_NEAR(BinomialCdf(190, 200, a.high), 0.025, 1e-9);
}

TEST(SummarizeTest, MeanDeviationNearestRankPercentilesAndWorstOnTheBoundedSide) {
  // GIVEN the values 1..20 (shuffled) and one unmeasured run, under a max and a min bound
  std::vector<std::optional<double>> v;
  for (int i = 0; i < 20; ++i) v.push_back(static_cast<double>((i * 7) % 20 + 1));
  v.push_back(std::nullopt);
  const MetricStatistics high = Summarize("hold_horizontal_error_max_m", v, hil::Criterion{"m", 15.0, std::nullopt});
  const MetricStatistics low = Summarize("min_features_tracked", v, hil::Criterion{"m", std::nullopt, 4.0});
  // THEN the high side: mean 10.5, sd sqrt(35) (n - 1: 20 * 21 / 12), p50 the 10th, p95 the
  // 19th, p99 the 20th of 20, worst 20; 15 of the 21 runs within the bound (the unmeasured
  // one did not pass)
  EXPECT_EQ(high.runs, 20);
  EXPECT_EQ(high.unmeasured, 1);
  EXPECT_DOUBLE_EQ(high.mean, 10.5);
  EXPECT_NEAR(high.sd, std::sqrt(35.0), 1e-12);
  EXPECT_EQ(high.p50, 10.0);
  EXPECT_EQ(high.p95, 19.0);
  EXPECT_EQ(high.p99, 20.0);
  EXPECT_EQ(high.worst, 20.0);
  EXPECT_EQ(high.passed, 15);
  EXPECT_EQ(high.Judged(), 21);
  // AND the low side: p95 is the 5th percentile (the 1st of 20), p50 the 10th, worst 1; 17 pass
  EXPECT_TRUE(low.low_side);
  EXPECT_EQ(low.p95, 1.0);
  EXPECT_EQ(low.p50, 10.0);
  EXPECT_EQ(low.worst, 1.0);
  EXPECT_EQ(low.passed, 17);
  // AND a metric no run measured has none of them
  EXPECT_EQ(Summarize("m", {std::nullopt}, std::nullopt).runs, 0);
}

}  // namespace
}  // namespace heli::campaign
