// Criteria decide the exit code: a criterion tightened beyond what a run achieves fails it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace heli::hil {
namespace {

using ::testing::HasSubstr;
using namespace heli::hil::testing;

constexpr int kExitCriteriaFailed = 1;

TEST(CriteriaTest, TightenedCriterionFailsTheRun) {
  // GIVEN the hover scenario, shortened, and its estimate-error criterion tightened to 1 mm
  const auto dir = TempDir("criteria");
  const std::string scenario = std::string(HELI_SOURCE_DIR) + "/scenarios/hover.yaml";
  const auto out = dir / "tight";
  // WHEN run
  const CliResult r = RunCli("run " + scenario + " --set duration_s=4 --set criteria.0.max=0.001 --out " + out.string());
  // THEN it exits 1, says which criterion failed, and metrics.json records the verdict
  EXPECT_EQ(r.exit_code, kExitCriteriaFailed) << r.output;
  EXPECT_THAT(r.output, HasSubstr("FAIL horizontal_estimate_error_rms_m"));
  const auto metrics = nlohmann::json::parse(ReadText(out / "metrics.json"));
  EXPECT_FALSE(metrics["pass"].get<bool>());
  EXPECT_FALSE(metrics["criteria"][0]["pass"].get<bool>());
  EXPECT_GT(metrics["criteria"][0]["value"].get<double>(), 0.001);
}

TEST(CriteriaTest, RunFolderHoldsResolvedConfigTelemetryAndMetrics) {
  const auto dir = TempDir("folder");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(2.0, "criteria: [{metric: diverged, max: 0}]\n"));
  const auto out = dir / "run";
  ASSERT_EQ(RunCli("run " + scenario.string() + " --quiet --out " + out.string()).exit_code, 0);
  // The resolved configuration is itself a scenario that runs to the same telemetry.
  const auto again = dir / "again";
  ASSERT_EQ(RunCli("run " + (out / "config.yaml").string() + " --quiet --out " + again.string()).exit_code, 0);
  EXPECT_EQ(ReadText(out / "telemetry.csv"), ReadText(again / "telemetry.csv"));
  const std::string header = ReadText(out / "telemetry.csv").substr(0, 300);
  for (const char* column : {"t_s", "x_true_m", "y_true_m", "h_true_m", "psi_true_deg", "theta_true_deg",
                             "phi_true_deg", "x_est_m", "y_est_m", "h_est_m", "psi_est_deg", "features_tracked",
                             "nav_status", "collective", "lon_cyclic", "lat_cyclic", "pedal"}) {
    EXPECT_THAT(header, HasSubstr(column));
  }
}

}  // namespace
}  // namespace heli::hil

namespace heli::hil {
namespace {

using ::testing::HasSubstr;
using namespace heli::hil::testing;

constexpr int kExitDiverged = 3;

TEST(DivergenceTest, StopsWithMessageAndKeepsTelemetry) {
  // GIVEN a 25 m/s side gust from the east at 1 s, against a 6 deg attitude envelope (the hover
  // trim rolls 3 deg): the roll it takes to hold position against the gust leaves the envelope
  const auto dir = TempDir("diverge");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(5.0, "plant: {max_angle_deg: 6, environment: {gusts: "
                                         "[{start_s: 1.0, duration_s: 2.0, amplitude_mps: 25, from_deg: 90}]}}\n"));
  const auto out = dir / "run";
  // WHEN run
  const CliResult r = RunCli("run " + scenario.string() + " --quiet --out " + out.string());
  // THEN it stops with the reason, exit 3, and keeps the telemetry recorded until then
  EXPECT_EQ(r.exit_code, kExitDiverged) << r.output;
  EXPECT_THAT(r.output, HasSubstr("simulation diverged at t = "));
  EXPECT_THAT(r.output, HasSubstr("beyond max_angle_deg"));
  const std::string telemetry = ReadText(out / "telemetry.csv");
  EXPECT_GT(std::count(telemetry.begin(), telemetry.end(), '\n'), 2);
  const auto metrics = nlohmann::json::parse(ReadText(out / "metrics.json"));
  EXPECT_EQ(metrics["metrics"]["diverged"].get<double>(), 1.0);
  EXPECT_GT(metrics["metrics"]["simulated_s"].get<double>(), 1.0);  // the gust, not the start, did it
  EXPECT_LT(metrics["metrics"]["simulated_s"].get<double>(), 5.0);
  // ... its metrics those of the part flown, marked so, with the reason
  EXPECT_EQ(metrics["complete"], false);
  EXPECT_EQ(metrics["ended"], "diverged");
  EXPECT_THAT(metrics["reason"].get<std::string>(), HasSubstr("beyond max_angle_deg"));
}

}  // namespace
}  // namespace heli::hil
