// heli-hil montecarlo: the statistics against hand-computed values, and a small batch run.
#include "campaign/montecarlo.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../hil/cli_support.h"
#include "hil/metrics.h"

namespace heli::campaign {
namespace {

using ::testing::HasSubstr;
using hil::Criterion;
using hil::kUnmeasured;
using namespace heli::hil::testing;

TEST(MonteCarloSpreadTest, MeanNearestRankPercentileAndWorstInTheBoundsDirection) {
  // GIVEN the values 1..20 (shuffled) and one unmeasured run, for a max-bounded and a
  // min-bounded metric
  std::vector<double> v;
  for (int i = 0; i < 20; ++i) v.push_back(static_cast<double>((i * 7) % 20 + 1));
  v.push_back(kUnmeasured);
  const std::vector<Criterion> criteria = {{"hold_horizontal_error_max_m", 1.0, std::nullopt},
                                           {"min_features_tracked", std::nullopt, 4.0}};
  const auto s = Spreads({{"hold_horizontal_error_max_m", v}, {"min_features_tracked", v}}, criteria);
  // THEN the high side: mean 10.5, p95 the 19th of 20, worst 20; the low side: p95 is the
  // 5th percentile (the 1st of 20), worst 1; the unmeasured run counted apart
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].runs, 20);
  EXPECT_EQ(s[0].unmeasured, 1);
  EXPECT_DOUBLE_EQ(s[0].mean, 10.5);
  EXPECT_EQ(s[0].p95, 19.0);
  EXPECT_EQ(s[0].worst, 20.0);
  EXPECT_TRUE(s[1].lower_is_worse);
  EXPECT_EQ(s[1].p95, 1.0);
  EXPECT_EQ(s[1].worst, 1.0);
}

TEST(MonteCarloTest, RunsOneSeedEachAndTabulatesThem) {
  // GIVEN a 1 s scenario
  const auto dir = TempDir("montecarlo");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(1.0, "criteria: [{metric: diverged, max: 0}]\n"));
  // WHEN run with 3 seeds from 11
  const auto out = dir / "mc";
  const CliResult r = RunCli("montecarlo " + scenario.string() + " --runs 3 --seed 11 --jobs 2 --out " + out.string());
  // THEN every run passed, one row per seed, a row per metric, and run 2 is seed 13's run
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("3 runs (seeds 11..13): 3 passed every criterion"));
  const std::string summary = ReadText(out / "summary.csv");
  EXPECT_THAT(summary, HasSubstr("\nvariant_002,13,0,1,"));
  EXPECT_THAT(ReadText(out / "statistics.csv"), HasSubstr("\ndiverged,3,0,0,0,0,0,0,high\n"));
  const auto single = dir / "single";
  ASSERT_EQ(RunCli("run " + scenario.string() + " --quiet --seed 13 --out " + single.string()).exit_code, 0);
  EXPECT_EQ(ReadText(out / "variant_002" / "metrics.json"), ReadText(single / "metrics.json"));
}

}  // namespace
}  // namespace heli::campaign
