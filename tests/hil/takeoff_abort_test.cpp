// A takeoff called off while the helicopter rises through 2 m: it lands on the spot and the
// collective comes down on the skids. Before the touchdown test asked for a real stop near
// where it stood, the top of a bounce 0.6 m up counted as one: the collective was lowered in
// the air and the drop ended the run (CVODE failed on the impact).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_support.h"

namespace heli::hil {
namespace {

using namespace heli::hil::testing;

TEST(TakeoffAbortTest, CalledOffWhileRisingItLandsGently) {
  const auto dir = TempDir("takeoff_abort");
  const std::string scenario = std::string(HELI_SOURCE_DIR) + "/scenarios/takeoff_landing.yaml";
  const CliResult r = RunCli(
      "run " + scenario + " --quiet --out " + (dir / "run").string() + " --set duration_s=16" +
      " --set \"events=[{at_s: 2, takeoff: true, altitude_m: 20}, {at_s: 5, land: true}]\"" +
      " --set \"criteria=[{metric: diverged, max: 0}, {metric: landed, min: 1}, {metric: touchdown_speed_mps, max: 0.6}]\"");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace heli::hil
