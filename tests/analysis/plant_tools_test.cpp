// heli-hil trim and linearize: JSON keys, values against the reference, clear failures.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../hil/cli_support.h"

namespace heli::analysis {
namespace {

using ::testing::HasSubstr;
using namespace heli::hil::testing;

// The documented keys of `heli-hil trim --format json`.
constexpr const char* kTrimKeys[] = {"collective_deg", "lon_cyclic_deg", "lat_cyclic_deg", "tail_collective_deg",
                                     "pitch_deg",      "roll_deg",       "power_kw",       "rotor"};

TEST(PlantToolsTest, TrimJsonHasTheDocumentedKeys) {
  // WHEN the hover trim is printed as JSON
  const CliResult r = RunCli("trim --speed-kt 0 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  // THEN it carries the documented keys, with the flight test's collective within 1 deg
  for (const char* key : kTrimKeys) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  constexpr double kCollectiveTolDeg = 1.0;  // the acceptance band
  EXPECT_NEAR(j["collective_deg"].get<double>(), 14.26, kCollectiveTolDeg);
  EXPECT_NEAR(j["pitch_deg"].get<double>(), 2.71, kCollectiveTolDeg);
}

TEST(PlantToolsTest, ForwardFlightTrimHasTheSameKeys) {
  // WHEN an 80 kt level-flight trim is printed as JSON
  const CliResult r = RunCli("trim --speed-kt 80 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  // THEN it has the hover keys, and the nose is down against the drag
  for (const char* key : kTrimKeys) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_LT(j["pitch_deg"].get<double>(), 0.0);
  // AND a heavy helicopter at 140 kt, beyond the collective's travel, has no trim: exit 2, why
  const CliResult heavy_fast = RunCli("trim --speed-kt 140 --mass-kg 4000");
  EXPECT_EQ(heavy_fast.exit_code, 2);
  EXPECT_THAT(heavy_fast.output, HasSubstr("no trim"));
  EXPECT_THAT(heavy_fast.output, HasSubstr("beyond their travel"));
}

TEST(PlantToolsTest, HeavierHelicopterNeedsMoreCollective) {
  const auto light = nlohmann::json::parse(RunCli("trim --format json --mass-kg 2000").output);
  const auto heavy = nlohmann::json::parse(RunCli("trim --format json --mass-kg 2400").output);
  EXPECT_GT(heavy["collective_deg"].get<double>(), light["collective_deg"].get<double>());
  EXPECT_GT(heavy["power_kw"].get<double>(), light["power_kw"].get<double>());
}

TEST(PlantToolsTest, HoverInGroundEffectNeedsLessPower) {
  // GIVEN hover with the hub about one radius above the ground (CG 3.4 m) and out of ground effect
  const auto ige = nlohmann::json::parse(RunCli("trim --format json --height-agl-m 3.4").output);
  const auto oge = nlohmann::json::parse(RunCli("trim --format json").output);
  // THEN the same thrust takes less collective and less power in ground effect
  EXPECT_LT(ige["collective_deg"].get<double>(), oge["collective_deg"].get<double>());
  EXPECT_LT(ige["power_kw"].get<double>(), oge["power_kw"].get<double>());
}

TEST(PlantToolsTest, LinearizeJsonIsPadfieldLayout) {
  const CliResult r = RunCli("linearize --speed-kt 0 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["A"].size(), 8u);
  ASSERT_EQ(j["A"][0].size(), 8u);
  ASSERT_EQ(j["B"].size(), 8u);
  ASSERT_EQ(j["B"][0].size(), 4u);
  ASSERT_EQ(j["eigenvalues"].size(), 8u);
  EXPECT_EQ(j["states"][1], "w");
  constexpr double kRelativeTol = 0.10;  // Zw and Z_theta0 against Helisim (bo105.md)
  EXPECT_NEAR(j["A"][1][1].get<double>() / -0.322, 1.0, kRelativeTol);
  EXPECT_NEAR(j["B"][1][0].get<double>() / -93.0, 1.0, kRelativeTol);
}

TEST(PlantToolsTest, UnmodelledSpeedAndImpossibleMassFailClearly) {
  const CliResult speed = RunCli("trim --speed-kt 150");
  EXPECT_EQ(speed.exit_code, 2);
  EXPECT_THAT(speed.output, HasSubstr("--speed-kt"));
  const CliResult fast_linearization = RunCli("linearize --speed-kt 145");
  EXPECT_EQ(fast_linearization.exit_code, 2);
  EXPECT_THAT(fast_linearization.output, HasSubstr("--speed-kt"));
  const CliResult mass = RunCli("trim --mass-kg -3");
  EXPECT_EQ(mass.exit_code, 2);
  EXPECT_THAT(mass.output, HasSubstr("mass: must be > 0"));
  const CliResult heavy = RunCli("trim --mass-kg 9000");
  EXPECT_EQ(heavy.exit_code, 2);
  EXPECT_THAT(heavy.output, HasSubstr("no trim"));
}

}  // namespace
}  // namespace heli::analysis
