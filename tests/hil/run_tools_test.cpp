// A run folder's report, and the tools on finished runs: check re-judges, report redraws,
// compare tabulates.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace heli::hil {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using namespace heli::hil::testing;

constexpr int kExitCriteriaFailed = 1;
constexpr int kExitBadInput = 2;

// One short run shared by the tests of this file.
class RunToolsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = TempDir("run_tools");
    const auto scenario = dir_ / "scenario.yaml";
    WriteText(scenario, ShortScenario(2.0, "events: [{at_s: 1, heading_deg: 5}]\n"
                                           "criteria: [{metric: horizontal_estimate_error_rms_m, max: 0.5}]\n"));
    run_ = dir_ / "run";
    const CliResult r = RunCli("run " + scenario.string() + " --quiet --out " + run_.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static inline std::filesystem::path dir_, run_;
};

TEST_F(RunToolsTest, RunFolderHasThePlotsTheIndexTheEventsAndTheTiming) {
  for (const char* file : {"figure5.png", "estimate_errors.png", "integrity.png", "index.html", "events.csv", "timing.json"}) {
    EXPECT_TRUE(std::filesystem::exists(run_ / file)) << file;
  }
  const std::string html = ReadText(run_ / "index.html");
  EXPECT_THAT(html, HasSubstr("<h1>run: <span class=\"pass\">PASS"));  // the folder's name, not where it was written
  EXPECT_THAT(html, Not(HasSubstr(".partial")));
  EXPECT_THAT(html, HasSubstr("horizontal_estimate_error_rms_m"));
  EXPECT_THAT(html, HasSubstr("figure5.png"));
  EXPECT_THAT(html, HasSubstr("real-time factor"));
  EXPECT_THAT(html, HasSubstr("integrity.png"));
  // The scenario's event, and the estimate's integrity from capture on.
  EXPECT_EQ(ReadText(run_ / "events.csv"), "t_s,at_s,what\n0.119,0.119,integrity=usable\n1.000,1.000,heading_deg=5\n");
  const auto timing = nlohmann::json::parse(ReadText(run_ / "timing.json"));
  EXPECT_GT(timing["real_time_factor"].get<double>(), 0.0);
  EXPECT_GT(timing["vision_thread_s"]["render"].get<double>(), 0.0);
  EXPECT_GT(timing["stages_s"]["dynamics"].get<double>(), 0.0);
  // Drawn as the vision sensor asked: a part of each field, in a pass or two, the blur's
  // sub-exposures at least one a field drawn.
  const auto& fields = timing["fields"];
  EXPECT_EQ(fields["drawing"], "windowed");
  EXPECT_GT(fields["pixels_drawn_share"].get<double>(), 0.0);
  EXPECT_LT(fields["pixels_drawn_share"].get<double>(), 1.0);
  EXPECT_GT(fields["passes_per_field"].get<double>(), 0.5);
  EXPECT_LT(fields["passes_per_field"].get<double>(), 3.0);
  EXPECT_GE(fields["sub_exposures_per_field"].get<double>(), 1.0);
  EXPECT_THAT(html, HasSubstr("sub-exposures a field"));
}

TEST_F(RunToolsTest, ReportRedrawsTheSamePlots) {
  const std::string figure = ReadText(run_ / "figure5.png");
  std::filesystem::remove(run_ / "figure5.png");
  std::filesystem::remove(run_ / "index.html");
  const CliResult r = RunCli("report " + run_.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadText(run_ / "figure5.png"), figure);
  EXPECT_TRUE(std::filesystem::exists(run_ / "index.html"));
}

TEST_F(RunToolsTest, CheckRejudgesWithTighterCriteriaWithoutChangingTheRun) {
  const std::string metrics = ReadText(run_ / "metrics.json");
  const CliResult same = RunCli("check " + run_.string());
  EXPECT_EQ(same.exit_code, 0) << same.output;
  const CliResult tight = RunCli("check " + run_.string() + " --set criteria.0.max=0.0001");
  EXPECT_EQ(tight.exit_code, kExitCriteriaFailed) << tight.output;
  EXPECT_THAT(tight.output, HasSubstr("FAIL horizontal_estimate_error_rms_m"));
  // another scenario's criteria
  const auto other = dir_ / "other.yaml";
  WriteText(other, ShortScenario(2.0, "criteria: [{metric: min_features_tracked, min: 1000}]\n"));
  const CliResult elsewhere = RunCli("check " + run_.string() + " --criteria " + other.string());
  EXPECT_EQ(elsewhere.exit_code, kExitCriteriaFailed) << elsewhere.output;
  EXPECT_THAT(elsewhere.output, HasSubstr("FAIL min_features_tracked"));
  EXPECT_EQ(ReadText(run_ / "metrics.json"), metrics);
}

TEST_F(RunToolsTest, CompareTabulatesEveryMetricOfBothRuns) {
  const CliResult r = RunCli("compare " + run_.string() + " " + run_.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("horizontal_estimate_error_rms_m"));
  EXPECT_THAT(r.output, HasSubstr("PASS 1/1"));
  const CliResult csv = RunCli("compare " + run_.string() + " " + run_.string() + " --format csv");
  EXPECT_THAT(csv.output, HasSubstr("metric,a,b,difference\n"));
  EXPECT_THAT(csv.output, HasSubstr("diverged,0,0,=\n"));
}

TEST_F(RunToolsTest, ToolsOnAFolderThatIsNoRunExitTwo) {
  const auto empty = dir_ / "empty";
  std::filesystem::create_directories(empty);
  for (const std::string& command : {"check " + empty.string(), "report " + empty.string(),
                                     "compare " + empty.string() + " " + run_.string()}) {
    const CliResult r = RunCli(command);
    EXPECT_EQ(r.exit_code, kExitBadInput) << command << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr("not a finished heli-hil run folder"));
    EXPECT_THAT(r.output, Not(HasSubstr("terminate")));
  }
}

}  // namespace
}  // namespace heli::hil
