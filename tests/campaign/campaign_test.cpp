// heli-hil campaign on this machine's cores: the same summary whatever the number of workers, a
// resume that runs only what has no metrics, and bad campaign files refused by file and key
// before anything runs.
#include "campaign/campaign.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "../hil/cli_support.h"
#include "campaign/campaign_report.h"
#include "hil/run_config.h"

namespace heli::campaign {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using namespace heli::hil::testing;

constexpr int kExitBadInput = 2;

// A 2 s hover with a criterion, three runs of it with the wind, the turbulence and the heading
// dispersed.
class CampaignTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = TempDir("campaign");
    WriteText(dir_ / "hover.yaml",
              ShortScenario(2.0, "metrics: {settle_s: 1}  # the hold judged over the last second\ncriteria:\n  - {metric: hold_horizontal_error_max_m, max: 0.91}\n"));
    WriteText(dir_ / "dispersed.yaml", Campaign(""));
  }
  std::string Campaign(const std::string& extra_dispersion) const {
    return "scenario: hover.yaml\nruns: 3\nseed: 4\ndispersions:\n"
           "  - {key: plant.environment.wind_ned, wind: {speed_mps: {uniform: {low: 0, high: 5}}, "
           "from_deg: {uniform: {low: 0, high: 360}}}}\n"
           "  - {key: plant.environment.turbulence.w20_kt, uniform: {low: 0, high: 10}}\n"
           "  - {key: initial.heading_deg, normal: {mean: 0, sigma: 30, low: -90, high: 90}}\n" +
           extra_dispersion;
  }
  CliResult Run(const std::string& file, const fs::path& out, int jobs) const {
    return RunCli("campaign " + (dir_ / file).string() + " --out " + out.string() + " --jobs " + std::to_string(jobs));
  }
  fs::path dir_;
};

TEST_F(CampaignTest, OneWorkerOrTwoGiveTheSameSummaryAndAResumeRunsOnlyWhatIsMissing) {
  const CliResult one = Run("dispersed.yaml", dir_ / "one", 1);
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const CliResult two = Run("dispersed.yaml", dir_ / "two", 2);
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const std::string summary = ReadText(dir_ / "one" / "summary.csv");
  EXPECT_EQ(ReadText(dir_ / "two" / "summary.csv"), summary);
  EXPECT_EQ(ReadText(dir_ / "two" / "statistics.csv"), ReadText(dir_ / "one" / "statistics.csv"));
  EXPECT_THAT(summary, HasSubstr("run,seed,plant.environment.wind_ned,plant.environment.turbulence.w20_kt,"
                                 "initial.heading_deg,exit_code,pass,"));
  // Each run's drawn values are in its resolved configuration.
  EXPECT_THAT(ReadText(dir_ / "one" / "run_0002" / "config.yaml"), Not(HasSubstr("w20_kt: 0\n")));
  EXPECT_THAT(ReadText(dir_ / "one" / "statistics.csv"),
              HasSubstr("hold_horizontal_error_max_m,3,0,"));
  EXPECT_THAT(ReadText(dir_ / "one" / "statistics.csv"), HasSubstr(",max 0.91,3,3,1,0.29240177382128"));
  // The report: the figures the same bytes, the worst runs linked to their own reports.
  for (const char* file : {"criteria.png", "sensitivity.png", "index.html"}) {
    ASSERT_TRUE(fs::exists(dir_ / "one" / file)) << file;
    EXPECT_EQ(ReadText(dir_ / "two" / file), ReadText(dir_ / "one" / file)) << file;
  }
  const std::string index = ReadText(dir_ / "one" / "index.html");
  EXPECT_THAT(index, HasSubstr("3 of 3 runs passed every criterion: 1.000, 95 % interval [0.292, 1.000]"));
  EXPECT_THAT(index, HasSubstr("<a href=\"run_0000/index.html\">"));

  // WHEN one run is lost (a worker killed mid-run leaves only its .partial) and another never
  // finished writing its exit code, and the same command runs again
  const fs::path two_dir = dir_ / "two";
  const auto kept = fs::last_write_time(two_dir / "run_0000" / "metrics.json");
  fs::remove_all(two_dir / "run_0001");
  fs::create_directories(two_dir / "run_0001.partial");
  fs::remove(two_dir / "run_0001.exit");
  const CliResult resumed = Run("dispersed.yaml", two_dir, 2);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  // THEN only that run ran again, and the summary is the same bits
  EXPECT_THAT(resumed.output, HasSubstr("1 of 3 runs to do"));
  EXPECT_THAT(resumed.output, HasSubstr("run_0001: pass"));
  EXPECT_THAT(resumed.output, Not(HasSubstr("run_0000:")));
  EXPECT_EQ(fs::last_write_time(two_dir / "run_0000" / "metrics.json"), kept);
  EXPECT_EQ(ReadText(two_dir / "summary.csv"), summary);
}

TEST_F(CampaignTest, AWorkerKilledMidRunIsTheOnlyRunTheSameCommandRunsAgain) {
  // GIVEN runs of 60 s (seconds of wall time), one at a time
  const fs::path out = dir_ / "killed";
  const std::string command = "campaign " + (dir_ / "dispersed.yaml").string() + " --out " + out.string() +
                              " --jobs 1 --set duration_s=60";
  CliResult first;
  std::thread campaign([&] { first = RunCli(command); });
  // WHEN the first run's process is killed while it flies
  for (int i = 0; i < 600 && !fs::exists(out / "run_0000.log"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const std::string kill = "pkill -9 -f -- '--out " + (out / "run_0000").string() + "( |$)'";
  EXPECT_EQ(std::system(kill.c_str()), 0);
  campaign.join();
  EXPECT_EQ(first.exit_code, 4) << first.output;  // a run without metrics
  EXPECT_THAT(first.output, HasSubstr("run_0000: error"));
  const auto kept = fs::last_write_time(out / "run_0001" / "metrics.json");
  // THEN the same command runs that one again, and only it
  const CliResult again = RunCli(command);
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_THAT(again.output, HasSubstr("1 of 3 runs to do"));
  EXPECT_EQ(fs::last_write_time(out / "run_0001" / "metrics.json"), kept);
  EXPECT_THAT(RunCli("campaign status " + out.string()).output, HasSubstr("3 done, 0 failed"));
}

TEST(CampaignReportTest, AMarginIsTheShareOfTheBoundLeft) {
  const hil::Criterion below{"m", 0.5, std::nullopt}, above{"m", std::nullopt, 4.0}, zero{"m", 0.0, std::nullopt};
  EXPECT_DOUBLE_EQ(*RelativeMargin(below, 0.4), 0.2);
  EXPECT_DOUBLE_EQ(*RelativeMargin(below, 0.6), -0.2);  // failed
  EXPECT_DOUBLE_EQ(*RelativeMargin(above, 5.0), 0.25);
  EXPECT_FALSE(RelativeMargin(zero, 0.0).has_value());   // no scale to share it by
  EXPECT_FALSE(RelativeMargin(below, std::nan("")).has_value());
}

TEST(CampaignFilesTest, EveryCampaignInTheRepositoryLoadsAndItsRunsConfigure) {
  // campaigns/*.yaml: strict, valid, and the first runs' drawn values accepted by the scenario.
  int files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(HELI_SOURCE_DIR) / "campaigns")) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    CampaignFile file = LoadCampaignFile(entry.path().string());
    file.runs = 5;
    for (const PlannedRun& r : PlanRuns(file, {})) {
      EXPECT_NO_THROW(hil::LoadRunConfig(r.scenario, r.sets)) << entry.path() << " " << RunFolderName(r.index);
    }
  }
  EXPECT_GE(files, 2);
}

TEST_F(CampaignTest, AnotherCampaignInTheSameFolderIsRefused) {
  ASSERT_EQ(Run("dispersed.yaml", dir_ / "out", 2).exit_code, 0);
  WriteText(dir_ / "other.yaml", Campaign("  - {key: initial.altitude_m, uniform: {low: 18, high: 22}}\n"));
  const CliResult r = Run("other.yaml", dir_ / "out", 2);
  EXPECT_EQ(r.exit_code, kExitBadInput);
  EXPECT_THAT(r.output, HasSubstr("holds another batch"));
}

TEST_F(CampaignTest, SeveralScenariosFlyTheSameDrawsAndAreJudgedEachByItsOwnCriteria) {
  // GIVEN the hover and a copy of it with a tighter bound, two runs each
  WriteText(dir_ / "tight.yaml",
            ShortScenario(2.0, "metrics: {settle_s: 1}  # the hold judged over the last second\ncriteria:\n  - {metric: hold_horizontal_error_max_m, max: 0.5}\n"));
  std::string text = Campaign("");
  text.replace(text.find("scenario: hover.yaml"), 20, "scenarios: [hover.yaml, tight.yaml]");
  text.replace(text.find("runs: 3"), 7, "runs: 2");
  WriteText(dir_ / "both.yaml", text);
  const CliResult r = Run("both.yaml", dir_ / "both", 2);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // THEN four runs, the scenario the first value that sets a run apart; tight's runs have the
  // hover's draws and seeds (common random numbers)
  const std::string summary = ReadText(dir_ / "both" / "summary.csv");
  EXPECT_THAT(summary, HasSubstr("run,seed,scenario,plant.environment.wind_ned,"));
  std::istringstream lines(summary);
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), 5u);
  const auto drawn = [](const std::string& row) {  // seed and drawn values: after the index, up to the exit code
    const size_t from = row.find(','), to = row.find(",0,1,");
    return row.substr(from, to - from);
  };
  EXPECT_EQ(drawn(rows[3]), drawn(rows[1]).replace(drawn(rows[1]).find(",hover,"), 7, ",tight,"));
  // AND each scenario's statistics are judged by its own bound
  const std::string statistics = ReadText(dir_ / "both" / "statistics.csv");
  const auto row = [&](const std::string& start) {
    const size_t at = statistics.find("\n" + start);
    return at == std::string::npos ? std::string() : statistics.substr(at + 1, statistics.find('\n', at + 1) - at - 1);
  };
  EXPECT_THAT(row("hover,hold_horizontal_error_max_m,2,0,"), HasSubstr(",max 0.91,2,2,"));
  EXPECT_THAT(row("tight,hold_horizontal_error_max_m,2,0,"), HasSubstr(",max 0.5,2,2,"));
}

TEST_F(CampaignTest, BadCampaignFilesAreRefusedByFileAndKeyBeforeAnythingRuns) {
  const auto refused = [&](const std::string& name, const std::string& text, const std::string& expected) {
    WriteText(dir_ / name, text);
    const CliResult r = Run(name, dir_ / ("out_" + name), 2);
    EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
    EXPECT_THAT(r.output, HasSubstr(expected)) << name;
    EXPECT_FALSE(fs::exists(dir_ / ("out_" + name))) << name;  // nothing written, nothing run
  };
  refused("unknown.yaml", Campaign("") + "repeats: 2\n", "unknown.yaml: repeats");
  refused("both.yaml", Campaign("") + "scenarios: [hover.yaml]\n", "both.yaml: scenario|scenarios: give exactly one");
  refused("same.yaml", "scenarios: [hover.yaml, ./hover.yaml]\nruns: 1\n", "same.yaml: scenarios.1: 'hover' is named twice");
  refused("sigma.yaml", Campaign("  - {key: initial.altitude_m, normal: {mean: 20, sigma: -1}}\n"),
          "sigma.yaml: dispersions.3.normal.sigma: must be >= 0");
  refused("truncation.yaml", Campaign("  - {key: initial.altitude_m, normal: {mean: 20, sigma: 1, high: 19}}\n"),
          "dispersions.3.normal.high: must be >= mean: the truncation excludes the mean");
  refused("no_such_key.yaml", Campaign("  - {key: plant.main_rotor.no_such_gain, uniform: {low: 0, high: 1}}\n"),
          "plant.main_rotor.no_such_gain: unknown key");
  refused("twice.yaml", Campaign("  - {key: initial.heading_deg, uniform: {low: 0, high: 1}}\n"), "dispersed twice");
  refused("impossible.yaml", Campaign("  - {key: initial.altitude_m, uniform: {low: 900, high: 1000}}\n"),
          "initial.altitude_m");
}

}  // namespace
}  // namespace heli::campaign
