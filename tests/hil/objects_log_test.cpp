// objects.csv: the true image position of the scene's objects, per field.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "cli_support.h"

namespace heli::hil::testing {
namespace {

TEST(ObjectLogTest, RecordsTheMovingTargetsTrueImagePositionPerField) {
  // GIVEN 1.2 s of hover above the moving-target scene (the car passes under the start point
  // at t = 0 heading north at 15 km/h)
  const auto dir = TempDir("objects");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, "seed: 3\nduration_s: 1.2\nscene: " + std::string(HELI_SOURCE_DIR) +
                          "/scenes/moving_target.yaml\ninitial: {altitude_m: 20}\n");
  const auto out = dir / "run";
  const CliResult r = RunCli("run " + scenario.string() + " --quiet --out " + out.string());
  ASSERT_NE(r.exit_code, 2) << r.output;
  // WHEN objects.csv is read
  std::istringstream in(ReadText(out / "objects.csv"));
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "image_t_s,parity,name,centre_u_px,centre_v_px,fully_in_view,partly_in_view");
  std::vector<std::pair<double, double>> target;  // (t, v) of the target
  int rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string item; std::getline(s, item, ',');) f.push_back(item);
    ASSERT_EQ(f.size(), 7u) << line;
    if (f[2] == "target") target.emplace_back(std::stod(f[0]), std::stod(f[4]));
  }
  // THEN each of the 60 fields has both objects, and the target moves up the image (north)
  // at speed x focal length / range: 4.17 m/s x 343 px / (19 - 1.46) m ~ 81 field rows per second
  EXPECT_EQ(rows, 2 * 60);
  ASSERT_EQ(target.size(), 60u);
  const double rate = (target.back().second - target.front().second) / (target.back().first - target.front().first);
  constexpr double kRateTol = 0.1;  // the hover's small motions and the lens's distortion
  EXPECT_NEAR(rate / -81.4, 1.0, kRateTol) << rate;
}

}  // namespace
}  // namespace heli::hil::testing
