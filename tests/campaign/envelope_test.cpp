// heli-hil envelope: a scenario over heights x winds x directions, judged by ADS-33E's boxes.
#include "campaign/envelope.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "../hil/cli_support.h"

namespace heli::campaign {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using namespace heli::hil::testing;

constexpr double kMpsPer35Kt = 35 * 1852.0 / 3600.0;

TEST(EnvelopeTest, TheWindBlowsFromItsDirectionOffTheNose) {
  // Heading north: from the nose the air moves south, from the right (90 deg) west.
  const std::vector<double> head = WindNed(35, 0, 0), right = WindNed(35, 90, 0), tail = WindNed(35, 180, 0);
  EXPECT_NEAR(head[0], -kMpsPer35Kt, 1e-12);
  EXPECT_NEAR(head[1], 0, 1e-12);
  EXPECT_NEAR(right[0], 0, 1e-12);
  EXPECT_NEAR(right[1], -kMpsPer35Kt, 1e-12);
  EXPECT_NEAR(tail[0], kMpsPer35Kt, 1e-12);
  // Heading east, from the nose is from the east.
  const std::vector<double> east_head = WindNed(35, 0, 90);
  EXPECT_NEAR(east_head[0], 0, 1e-12);
  EXPECT_NEAR(east_head[1], -kMpsPer35Kt, 1e-12);
  EXPECT_EQ(head[2], 0.0);
}

// A run's metrics as metrics.json has them (null: not measured).
std::optional<nlohmann::json> RunWith(double desired, double adequate, double diverged = 0,
                                      std::optional<double> position_m = std::nullopt,
                                      std::optional<double> height_m = std::nullopt) {
  const auto value = [](std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json j;
  j["metrics"]["ads33_hover_desired"] = desired;
  j["metrics"]["ads33_hover_adequate"] = adequate;
  j["metrics"]["diverged"] = diverged;
  j["metrics"]["ads33_hover_position_max_m"] = value(position_m);
  j["metrics"]["ads33_hover_height_max_m"] = value(height_m);
  j["metrics"]["ads33_hover_heading_max_deg"] = nullptr;
  return j;
}

TEST(EnvelopeTest, TheVerdictIsTheBestBoxMet) {
  EXPECT_EQ(VerdictOf(RunWith(1, 1)), Verdict::kDesired);
  EXPECT_EQ(VerdictOf(RunWith(0, 1)), Verdict::kAdequate);
  EXPECT_EQ(VerdictOf(RunWith(0, 0)), Verdict::kBeyond);
  EXPECT_EQ(VerdictOf(RunWith(-1, -1)), Verdict::kNotJudged);  // a hover too short to judge
  EXPECT_EQ(VerdictOf(RunWith(0, -1)), Verdict::kNotJudged);   // desired missed, adequate's box not yet stabilized
  EXPECT_EQ(VerdictOf(RunWith(1, 1, 1)), Verdict::kDiverged);
  EXPECT_EQ(VerdictOf(std::nullopt), Verdict::kNotJudged);
}

TEST(EnvelopeTest, ACellIsItsWorstDirectionAndAmongEqualsTheFurthestOut) {
  const hil::Ads33Box desired;  // 0.9144 m, 0.6096 m, 5 deg
  // the worst verdict wins, whatever the deviations ...
  EXPECT_EQ(JudgeDirections({RunWith(1, 1, 0, 0.8, 0.1), RunWith(0, 1, 0, 0.95, 0.1), RunWith(1, 1, 0, 0.2, 0.5)}, desired).worst, 1);
  // ... a crash above all, a hover too short to judge above adequate ...
  EXPECT_EQ(JudgeDirections({RunWith(0, 0, 0, 3.0, 2.0), RunWith(1, 1, 1)}, desired).verdict, Verdict::kDiverged);
  EXPECT_EQ(JudgeDirections({RunWith(0, 1, 0, 1.2, 0.1), RunWith(-1, -1)}, desired).verdict, Verdict::kNotJudged);
  // ... and among equal verdicts the largest share of its box (0.5 of 0.61 m over 0.8 of 0.91 m);
  // one not measured (null) counts as none
  const CellVerdict j = JudgeDirections({RunWith(1, 1, 0, 0.8, 0.1), RunWith(1, 1, 0, 0.2, 0.58), RunWith(1, 1, 0)}, desired);
  EXPECT_EQ(j.verdict, Verdict::kDesired);
  EXPECT_EQ(j.worst, 1);
}

TEST(EnvelopeTest, AGridOfHeightsAndWindsIsFlownChartedAndAHeightRefusedSaysWhy) {
  // GIVEN a short hover judged over its last 5 s, two heights (the second above the camera's
  // far limit) and two winds in two directions
  const auto dir = TempDir("envelope");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(12, "metrics: {settle_s: 1, ads33_hover: {min_hover_s: 5, adequate: {stabilize_s: 3}}}\n"));
  const auto out = dir / "envelope";
  const CliResult r = RunCli("envelope " + scenario.string() + " --altitudes 20,300 --winds 0,20 --directions 2 --out " +
                             out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // THEN the calm cell is one run and the windy one a run per direction, the refused height none
  const auto summary = Lines(ReadText(out / "summary.csv"));
  ASSERT_EQ(summary.size(), 4u) << ReadText(out / "summary.csv");
  EXPECT_THAT(summary[0], StartsWith("run,seed,altitude_m,wind_kt,wind_from_deg,"));
  EXPECT_THAT(summary[2], StartsWith("1,3,20,20,0,"));
  EXPECT_THAT(summary[3], StartsWith("2,3,20,20,180,"));
  // each run flew its wind (from behind: the air moving north) and the turbulence of that W20
  const std::string tailwind = ReadText(out / "run_0002" / "config.yaml");
  EXPECT_THAT(tailwind, HasSubstr("w20_kt: 20"));
  EXPECT_THAT(tailwind, HasSubstr("wind_ned: [10.28"));
  // AND the table has a row per cell, the refused ones with the loader's reason, and the chart is drawn
  const auto table = Lines(ReadText(out / "envelope.csv"));
  ASSERT_EQ(table.size(), 5u);
  EXPECT_EQ(table[0],
            "altitude_m,wind_kt,verdict,worst_from_deg,position_max_m,height_max_m,heading_max_deg,collective_max,"
            "lon_cyclic_max,lat_cyclic_max,pedal_max,power_max_kw,tightest,tightest_left,attitude_hold_s,runs,refused");
  EXPECT_THAT(table[1], StartsWith("20,0,desired,,"));
  EXPECT_THAT(table[2], StartsWith("20,20,"));
  EXPECT_THAT(table[2], HasSubstr(",2,"));
  EXPECT_THAT(table[3], StartsWith("300,0,refused,,,,,,,,,,,,,0,"));
  // a flown cell says what its worst run had least left: a stick's travel or the power rating
  EXPECT_THAT(table[2], ::testing::ContainsRegex(",(collective|lon_cyclic|lat_cyclic|pedal|power),0\\.[0-9]"));
  EXPECT_THAT(table[3], HasSubstr("above its far limit (scenes/camera.yaml geometry.far_limit_m: 120 m)"));
  EXPECT_TRUE(std::filesystem::exists(out / "envelope.png"));
}

}  // namespace
}  // namespace heli::campaign
