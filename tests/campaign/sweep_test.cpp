// heli-hil sweep: variants of a scenario in parallel processes and their summary.
#include "campaign/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "../hil/cli_support.h"
#include "core/config.h"

namespace heli::campaign {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using namespace heli::hil::testing;

constexpr int kExitBadInput = 2;

TEST(SweepTest, EveryCombinationIsAVariantTheFirstAxisSlowest) {
  const auto axes = ParseSweepAxes({"a.x=1,2", "b=p,q,r"});
  EXPECT_THAT(SweepVariants(axes)[0], ElementsAre("a.x=1", "b=p"));
  EXPECT_THAT(SweepVariants(axes)[1], ElementsAre("a.x=1", "b=q"));
  EXPECT_THAT(SweepVariants(axes)[5], ElementsAre("a.x=2", "b=r"));
  EXPECT_EQ(SweepVariants(axes).size(), 6u);
}

TEST(SweepTest, MalformedSetsAreRefusedByName) {
  for (const std::string bad : {"control.position_gain", "=1,2", "control.position_gain=", "a=1,,2"}) {
    EXPECT_THROW(ParseSweepAxes({bad}), config::ConfigError) << bad;
  }
}

TEST(SweepTest, ThreeGainVariantsRunInParallelAndAreSummarized) {
  // GIVEN a short scenario and three position gains, three processes at once (the folder named
  // with a trailing slash, as shells complete it)
  const auto dir = TempDir("sweep");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(2, "metrics: {settle_s: 1}  # the hold judged over the last second\ncriteria:\n  - {metric: hold_horizontal_error_max_m, max: 1.0}\n"));
  const auto out = dir / "sweep";
  const CliResult r =
      RunCli("sweep " + scenario.string() + " --set control.position_gain=0.25,0.35,0.45 --jobs 3 --out " + out.string() + "/");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // THEN summary.csv has one row per variant with its value and its verdict ...
  const auto lines = Lines(ReadText(out / "summary.csv"));
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_THAT(lines[0], HasSubstr("run,seed,control.position_gain,exit_code,pass,horizontal_estimate_error_rms_m"));
  EXPECT_THAT(lines[1], HasSubstr("0,3,0.25,0,1,"));
  EXPECT_THAT(lines[3], HasSubstr("2,3,0.45,0,1,"));
  // ... and each variant is the run `heli-hil run --set` gives, bit for bit
  const auto single = dir / "single";
  ASSERT_EQ(RunCli("run " + scenario.string() + " --quiet --set control.position_gain=0.35 --out " + single.string())
                .exit_code,
            0);
  EXPECT_EQ(ReadText(out / "run_0001" / "telemetry.csv"), ReadText(single / "telemetry.csv"));
  EXPECT_THAT(ReadText(out / "run_0001" / "config.yaml"), HasSubstr("position_gain: 0.35"));
  // AND it is a batch like a campaign's: the same command again runs nothing, `campaign status`
  // reads it, and another sweep in its folder is refused
  const CliResult again = RunCli("sweep " + scenario.string() + " --set control.position_gain=0.25,0.35,0.45 --out " + out.string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("0 of 3 runs to do"));
  EXPECT_THAT(RunCli("campaign status " + out.string()).output, HasSubstr("3 runs: 3 done, 0 failed"));
  EXPECT_EQ(RunCli("sweep " + scenario.string() + " --set control.position_gain=0.3 --out " + out.string()).exit_code,
            kExitBadInput);
}

TEST(SweepTest, ABadVariantStopsTheSweepBeforeItRuns) {
  const auto dir = TempDir("sweep_bad");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(2));
  const auto out = dir / "sweep";
  const CliResult r = RunCli("sweep " + scenario.string() + " --set control.position_gian=0.2,0.3 --out " + out.string());
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
  EXPECT_THAT(r.output, HasSubstr("scenario.yaml (with --set): control.position_gian: unknown key"));
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out.string() + ".partial"));
}

TEST(SweepTest, ASweepStoppedWithSigtermStopsItsRunsAndLeavesNothingRunning) {
  // GIVEN a sweep of two long hovers, two at once, both under way
  const auto dir = TempDir("sweep_stop");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(600));
  const auto out = dir / "sweep";
  const pid_t pid = StartCli({"sweep", scenario.string(), "--set", "seed=1,2", "--jobs", "2", "--out", out.string()},
                             dir / "log");
  ASSERT_GT(pid, 0);
  std::vector<pid_t> runs;
  for (int i = 0; i < 500 && runs.size() < 2; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    runs = ChildrenOf(pid);
  }
  ASSERT_EQ(runs.size(), 2u) << ReadText(dir / "log");
  std::this_thread::sleep_for(std::chrono::seconds(5));
  // WHEN the sweep is sent SIGTERM
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  // THEN it passes it on, waits for both runs to stop cleanly and exits 143, saying what is left
  ASSERT_EQ(WaitForExit(pid, 60), 143) << ReadText(dir / "log");
  for (const pid_t run : runs) EXPECT_FALSE(Alive(run)) << run;
  EXPECT_THAT(ReadText(dir / "log"), HasSubstr("stopped by SIGTERM: 2 of 2 runs still to do"));
  for (const char* run : {"run_0000", "run_0001"}) {
    EXPECT_EQ(ReadText(out / (std::string(run) + ".exit")), "143\n") << run;
    const auto metrics = ReadText(out / run / "metrics.json");
    EXPECT_THAT(metrics, HasSubstr("\"complete\": false")) << run;
    EXPECT_THAT(metrics, HasSubstr("\"ended\": \"stopped\"")) << run;
  }
  // ... and the batch knows its runs are still to do
  EXPECT_THAT(RunCli("campaign status " + out.string()).output, HasSubstr("2 runs: 0 done, 0 failed (no metrics: see run_NNNN.log), 2 stopped by a signal"));
}

}  // namespace
}  // namespace heli::campaign
