#include "report/integrity_report.h"

#include <gtest/gtest.h>

namespace heli::report {
namespace {

TEST(StanfordDiagramTest, EachPointInItsRegion) {
  const std::vector<IntegrityPoint> points = {
      {0.0, 0.1, 0.5, true}, {0.1, 0.6, 0.5, true}, {0.2, 1.0, 0.8, true}, {0.3, 3.0, 1e300, false},
      {0.4, 0.2, 0.3, true}};
  const StanfordCounts c = CountRegions(points, 0.91);
  EXPECT_EQ(c.normal, 2);
  EXPECT_EQ(c.misleading, 1);
  EXPECT_EQ(c.hazardous, 1);
  EXPECT_EQ(c.unavailable, 1);
  // The chart: the diagonal, the alert limit and the four regions, the unusable point clipped
  const Chart chart = StanfordDiagram(points, 0.91, "run");
  ASSERT_EQ(chart.series.size(), 6u);
  EXPECT_EQ(chart.series[5].y, std::vector<double>{2.5 * 0.91});
  EXPECT_EQ(chart.series[2].label, "covered 2");
}

}  // namespace
}  // namespace heli::report
