// Same scenario and seed => byte-identical telemetry; another seed => other noise.
#include <gtest/gtest.h>

#include "cli_support.h"

namespace heli::hil {
namespace {

using namespace heli::hil::testing;

constexpr double kDurationS = 3.0;  // long enough for features to be placed, tracked and used

TEST(DeterminismTest, SameSeedSameBitsOtherSeedOtherNoise) {
  // GIVEN one short scenario
  const auto dir = TempDir("determinism");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(kDurationS));
  // WHEN it runs twice with seed 3 and once with seed 4
  const auto a = dir / "a", b = dir / "b", c = dir / "c";
  ASSERT_EQ(RunCli("run " + scenario.string() + " --quiet --out " + a.string()).exit_code, 0);
  ASSERT_EQ(RunCli("run " + scenario.string() + " --quiet --out " + b.string()).exit_code, 0);
  ASSERT_EQ(RunCli("run " + scenario.string() + " --quiet --seed 4 --out " + c.string()).exit_code, 0);
  const std::string ta = ReadText(a / "telemetry.csv");
  // THEN the same seed gives the same bytes, of a run that did something
  ASSERT_GT(ta.size(), 1000u);
  EXPECT_EQ(ta, ReadText(b / "telemetry.csv"));
  EXPECT_EQ(ReadText(a / "metrics.json"), ReadText(b / "metrics.json"));
  // and another seed other bytes
  EXPECT_NE(ta, ReadText(c / "telemetry.csv"));
}

}  // namespace
}  // namespace heli::hil
