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

TEST(DeterminismTest, VisionOnItsOwnThreadGivesTheBitsOfVisionInLine) {
  // GIVEN the moving-target scenario (a target to acquire and follow, gusts), shortened
  const auto dir = TempDir("determinism_thread");
  const std::string scenario = std::string(HELI_SOURCE_DIR) + "/scenarios/moving_target.yaml";
  // WHEN it runs with render and vision on their own thread, and in line with the loop
  const auto threaded = dir / "threaded", in_line = dir / "in_line";
  ASSERT_EQ(RunCli("run " + scenario + " --quiet --set duration_s=6 --out " + threaded.string()).exit_code, 0);
  ASSERT_EQ(RunCli("run " + scenario + " --quiet --set duration_s=6 --single-thread --out " + in_line.string()).exit_code,
            0);
  // THEN every result is the same bytes, the metrics judged while following included
  for (const char* file : {"telemetry.csv", "features.csv", "objects.csv", "metrics.json", "events.csv"}) {
    EXPECT_EQ(ReadText(threaded / file), ReadText(in_line / file)) << file;
  }
  const std::string metrics = ReadText(threaded / "metrics.json");
  EXPECT_NE(metrics.find("\"target_hold_error_rms_m\""), std::string::npos);
  EXPECT_EQ(metrics.find("\"target_hold_error_rms_m\": 1000000000.0"), std::string::npos);  // measured
}

}  // namespace
}  // namespace heli::hil
