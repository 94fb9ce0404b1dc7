#include "report/plot.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "../hil/cli_support.h"

namespace heli::report {
namespace {

using namespace heli::hil::testing;

TEST(PlotTest, NiceTicksUseOneTwoFiveSteps) {
  const std::vector<double> t = NiceTicks(0.0, 120.0);
  ASSERT_GE(t.size(), 4u);
  EXPECT_DOUBLE_EQ(t[1] - t[0], 20.0);
  EXPECT_LE(t.front(), 0.0);
  EXPECT_GE(t.back(), 120.0);
  const std::vector<double> small = NiceTicks(-2.0, 0.9);
  EXPECT_DOUBLE_EQ(small[1] - small[0], 0.5);
}

TEST(PlotTest, SameDataSameBytesAndTheLineIsDrawn) {
  // GIVEN a chart of a rising line
  const Chart chart{"rising", "x", "y", {{"line", {0, 1, 2, 3}, {0, 1, 4, 9}}}};
  const auto dir = TempDir("plot");
  WritePng({chart}, (dir / "a.png").string(), 1);
  WritePng({chart}, (dir / "b.png").string(), 1);
  // THEN the files are identical and the line's colour is in the image
  EXPECT_EQ(ReadText(dir / "a.png"), ReadText(dir / "b.png"));
  const cv::Mat image = cv::imread((dir / "a.png").string());
  ASSERT_FALSE(image.empty());
  int coloured = 0;
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
      coloured += p[0] > 150 && p[2] < 80;  // the first series' blue
    }
  }
  EXPECT_GT(coloured, 200);
}

TEST(TrimSweepTest, CurvesShowThePowerBucketAndCollectiveMinimum) {
  // WHEN the trim is swept 0..120 kt in 10 kt steps
  const auto dir = TempDir("sweep");
  const CliResult r = RunCli("trim-sweep --to-kt 120 --step-kt 10 --csv " + (dir / "t.csv").string() + " --plot " +
                             (dir / "t.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // THEN there are 13 trims, and the minima of power and collective lie inside the airspeed
  // bands the issue names (power bucket; collective minimum between 50 and 90 kt)
  std::stringstream csv(ReadText(dir / "t.csv"));
  std::string line;
  std::getline(csv, line);
  double best_power = 1e9, best_collective = 1e9, power_kt = -1, collective_kt = -1;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) v.push_back(std::stod(cell));
    ++rows;
    if (v[7] < best_power) best_power = v[7], power_kt = v[0];
    if (v[1] < best_collective) best_collective = v[1], collective_kt = v[0];
  }
  EXPECT_EQ(rows, 13);
  EXPECT_GE(power_kt, 40);
  EXPECT_LE(power_kt, 90);
  EXPECT_GE(collective_kt, 50);
  EXPECT_LE(collective_kt, 90);
  EXPECT_TRUE(std::filesystem::exists(dir / "t.png"));
}

}  // namespace
}  // namespace heli::report
