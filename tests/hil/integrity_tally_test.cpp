#include "hil/integrity_tally.h"

#include <gtest/gtest.h>

#include "hil/metrics.h"

namespace heli::hil {
namespace {

NavEstimate Estimate(double t_s, double hpl_m, Integrity integrity, int used = 8) {
  NavEstimate nav;
  nav.t_us = UsFromSeconds(t_s);
  nav.hpl_m = hpl_m;
  nav.integrity = integrity;
  nav.features_used = used;
  return nav;
}

TEST(IntegrityTallyTest, CountsMisleadingAndHazardousAgainstTheTruth) {
  // GIVEN a run of estimates: before capture, covered, misleading, hazardously misleading, and
  // an error beyond the alert limit alerted 0.2 s late
  IntegrityTally tally(0.91);
  tally.OnEstimate(Estimate(0.0, 5.0, Integrity::kUnusable, 0), 9.0, true);   // before capture: not counted
  tally.OnEstimate(Estimate(0.1, 0.5, Integrity::kUsable), 0.1, true);        // covered
  tally.OnEstimate(Estimate(0.2, 0.5, Integrity::kDegraded), 0.6, true);      // misleading
  tally.OnEstimate(Estimate(0.3, 0.8, Integrity::kUsable), 1.0, true);        // hazardously misleading
  tally.OnEstimate(Estimate(0.4, 0.8, Integrity::kUsable), 1.1, true);        // ... again
  tally.OnEstimate(Estimate(0.5, 2.0, Integrity::kUnusable), 1.2, true);      // alerted: 0.2 s after 0.3 s
  tally.OnEstimate(Estimate(0.6, 2.0, Integrity::kUnusable), 0.2, false);     // on the skids: not in the availability
  Metrics m;
  tally.AddTo(m, 1.0);
  // THEN each is counted where it belongs
  EXPECT_EQ(m["integrity_estimates"], 6);
  EXPECT_EQ(m["integrity_misleading"], 3);
  EXPECT_EQ(m["integrity_hazardous"], 2);
  EXPECT_DOUBLE_EQ(m["integrity_misleading_share"].value(), 0.5);
  EXPECT_DOUBLE_EQ(m["integrity_availability"].value(), 4.0 / 5.0);
  EXPECT_NEAR(m["integrity_time_to_alert_max_s"].value(), 0.2, 1e-9);
  EXPECT_DOUBLE_EQ(m["integrity_misleading_error_max_m"].value(), 1.1);
  EXPECT_DOUBLE_EQ(m["integrity_hpl_max_m"].value(), 0.8);
  for (const std::string& name : IntegrityTally::MetricNames()) EXPECT_TRUE(m.count(name)) << name;
}

TEST(IntegrityTallyTest, AnErrorNeverAlertedCountsToTheEnd) {
  IntegrityTally tally(0.91);
  tally.OnEstimate(Estimate(1.0, 0.5, Integrity::kUsable), 2.0, true);
  Metrics m;
  tally.AddTo(m, 10.0);
  EXPECT_NEAR(m["integrity_time_to_alert_max_s"].value(), 9.0, 1e-9);
}

}  // namespace
}  // namespace heli::hil
