// The outage metrics on a scripted sequence of estimates: a total cover of the image between
// known times, features lost before it and found again after it.
#include "hil/metrics.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "core/rotation.h"

namespace heli::hil {
namespace {

constexpr TimeUs kCycleUs = 40000;  // the default 25 Hz vision

// Estimates every cycle up to end_s, using 5 features except in [lost_s, back_s).
Metrics RunEstimates(const RunConfig& config, double lost_s, double back_s, double end_s, bool ever_used = true) {
  MetricsAccumulator metrics(config);
  TruthState truth;
  for (TimeUs t = kCycleUs; t <= UsFromSeconds(end_s); t += kCycleUs) {
    NavEstimate nav;
    nav.t_us = t;
    const double t_s = SecondsFromUs(t);
    nav.features_used = ever_used && (t_s < lost_s || t_s >= back_s) ? 5 : 0;
    metrics.OnEstimate(nav, truth);
  }
  return metrics.Finish(false, UsFromSeconds(end_s));
}

RunConfig WithTotalCover(double from_s, double to_s) {
  // a hard-edged shade: fully over the image from from_s to to_s, 50 ms ramps either side
  scenes::ImageOccluderParams o;
  o.side = "right";
  o.fraction = 1.0;
  o.edge_softness_px = 0.0;
  o.ramp_s = 0.05;
  o.start_s = from_s - o.ramp_s;
  o.end_s = to_s + o.ramp_s;
  RunConfig config;
  config.scene_params.image_occluders = {o};
  return config;
}

TEST(MetricsTest, ReacquisitionIsTimedFromTheEndOfATotalCover) {
  // wholly covered over [0.95, 1.55] s: the last covered image at 1.52 s, features back at 2.0 s
  const Metrics m = RunEstimates(WithTotalCover(0.95, 1.55), 1.0, 2.0, 3.0);
  EXPECT_NEAR(m.at("longest_outage_s").value(), 1.0, 1e-9);
  EXPECT_NEAR(m.at("reacquisition_time_max_s").value(), 2.0 - 1.56, 1e-9);
  EXPECT_EQ(m.at("total_covers"), 1.0);
}

TEST(MetricsTest, ALossWithNothingCoveringIsTimedFromTheLoss) {
  const Metrics m = RunEstimates(RunConfig{}, 1.0, 1.4, 3.0);
  EXPECT_NEAR(m.at("reacquisition_time_max_s").value(), 0.4, 1e-9);
  EXPECT_EQ(m.at("total_covers"), 0.0);
}

TEST(MetricsTest, AnOutageOpenAtTheEndCountsToTheEnd) {
  const Metrics m = RunEstimates(RunConfig{}, 2.0, 10.0, 3.0);
  EXPECT_NEAR(m.at("longest_outage_s").value(), 1.0, 1e-9);
  EXPECT_NEAR(m.at("reacquisition_time_max_s").value(), 1.0, 1e-9);
}

TEST(MetricsTest, ARunNeverCapturedPassesNoOutageOrDriftBound) {
  const Metrics m = RunEstimates(RunConfig{}, 0.0, 0.0, 3.0, /*ever_used=*/false);
  EXPECT_EQ(m.at("longest_outage_s"), 3.0);
  EXPECT_EQ(m.at("reacquisition_time_max_s"), 3.0);
  EXPECT_FALSE(m.at("horizontal_estimate_drift_ratio").has_value());  // not measured ...
  EXPECT_FALSE(m.at("capture_time_s").has_value());
  EXPECT_FALSE(Judge({Criterion{"horizontal_estimate_drift_ratio", 2.0, std::nullopt}}, m).front().pass);  // ... so no bound passes
}

// Estimates at the origin's truth, `n` of them with `status` and a horizontal error of `error_m`.
void Estimates(MetricsAccumulator& metrics, NavStatus status, double error_m, int n, TimeUs& t) {
  const TruthState truth;
  for (int i = 0; i < n; ++i, t += kCycleUs) {
    NavEstimate nav;
    nav.t_us = t;
    nav.status = status;
    nav.features_used = status == NavStatus::kTracking ? 5 : 0;
    nav.p_ne = {error_m, 0.0};
    metrics.OnEstimate(nav, truth);
  }
}

TEST(MetricsTest, EstimateErrorsScoreWhatWasOfferedAsUsableAndTheCoastedAndLostApart) {
  // GIVEN 10 tracking estimates 0.1 m off, then 5 coasted 1 m off and 5 lost 5 m off
  MetricsAccumulator metrics{RunConfig{}};
  TimeUs t = kCycleUs;
  Estimates(metrics, NavStatus::kTracking, 0.1, 10, t);
  Estimates(metrics, NavStatus::kCoasting, 1.0, 5, t);
  Estimates(metrics, NavStatus::kLost, 5.0, 5, t);
  const Metrics m = metrics.Finish(false, t);
  // THEN the estimate metrics are the tracking ones'; the coasted and the lost have their own
  EXPECT_NEAR(m.at("horizontal_estimate_error_rms_m").value(), 0.1, 1e-12);
  EXPECT_NEAR(m.at("horizontal_estimate_error_max_m").value(), 0.1, 1e-12);
  EXPECT_NEAR(m.at("horizontal_estimate_error_coasting_max_m").value(), 1.0, 1e-12);
  EXPECT_NEAR(m.at("horizontal_estimate_error_lost_rms_m").value(), 5.0, 1e-12);
  EXPECT_NEAR(m.at("horizontal_estimate_error_max_not_lost_m").value(), 1.0, 1e-12);
  EXPECT_NEAR(m.at("horizontal_estimate_error_final_m").value(), 0.1, 1e-12);  // the last one offered
  EXPECT_DOUBLE_EQ(m.at("estimate_tracking_share").value(), 0.5);
  EXPECT_DOUBLE_EQ(m.at("estimate_coasting_share").value(), 0.25);
  EXPECT_DOUBLE_EQ(m.at("estimate_lost_share").value(), 0.25);
}

TEST(MetricsTest, ARunOfferingNoUsableEstimateFailsItsEstimateCriterionAndSaysNull) {
  // GIVEN an on-board side whose every estimate is lost, near the truth all the same, no target
  MetricsAccumulator metrics{RunConfig{}};
  TimeUs t = kCycleUs;
  Estimates(metrics, NavStatus::kLost, 0.05, 50, t);
  const Metrics m = metrics.Finish(false, t);
  // THEN its estimate errors are not measured, and the hover's estimate criterion fails
  EXPECT_FALSE(m.at("horizontal_estimate_error_rms_m").has_value());
  EXPECT_NEAR(m.at("horizontal_estimate_error_lost_max_m").value(), 0.05, 1e-12);
  const std::vector<Verdict> verdicts = Judge({Criterion{"horizontal_estimate_error_rms_m", 0.3, std::nullopt}}, m);
  EXPECT_TRUE(verdicts.front().found);
  EXPECT_FALSE(verdicts.front().value.has_value());
  EXPECT_FALSE(verdicts.front().pass);
  // AND metrics.json says null for what was not measured, never a stand-in number
  const std::string json = MetricsJson(m, verdicts);
  EXPECT_NE(json.find("\"horizontal_estimate_error_rms_m\": null"), std::string::npos);
  EXPECT_NE(json.find("\"target_integrity_availability\": null"), std::string::npos);
  EXPECT_EQ(json.find("e+09"), std::string::npos);
  EXPECT_EQ(json.find("1000000000"), std::string::npos);
  // AND it reads back as it was written
  EXPECT_EQ(MetricsFromJson(nlohmann::json::parse(json)["metrics"]), m);
}

TEST(MetricsTest, HeadingSettlingRunsFromTheCommandToTheLastCycleOutside2Deg) {
  // the heading reference steps to 90 deg at 1 s; the helicopter turns at 15 deg/s and holds
  MetricsAccumulator metrics{RunConfig{}};
  for (TimeUs t = 0; t <= UsFromSeconds(10.0); t += 20000) {
    const double t_s = SecondsFromUs(t);
    TruthState truth;
    truth.q_body_to_ned = QuatFromEuler321({Rad(std::clamp(15.0 * (t_s - 1.0), 0.0, 90.0)), 0.0, 0.0});
    metrics.OnControl(t, truth, control::Reference{0, 0, 20, t_s < 1.0 ? 0.0 : Rad(90.0)});
  }
  // 88 deg is reached at 6.867 s: the last cycle outside is 6.86 s
  EXPECT_NEAR(metrics.Finish(false, UsFromSeconds(10.0)).at("heading_settling_time_s").value(), 5.86, 1e-9);
}

TEST(MetricsTest, FollowingATargetStillJudgesHeightAndHeading) {
  // GIVEN a run following a fixed target at the origin, seen once
  RunConfig config;
  config.vision.target.enabled = true;
  config.scene_params.objects = {scenes::FlatObjectParams{}};  // named "target", fixed at (0, 0)
  config.metrics.settle_s = 0;
  MetricsAccumulator metrics(config);
  NavEstimate nav;
  nav.target.status = TargetStatus::kTracking;
  metrics.OnEstimate(nav, TruthState{});
  // WHEN the helicopter holds 1 m east of it, 0.5 m below the reference height, 3 deg off heading
  control::Reference follow{0, 0, 20, 0};
  follow.follow_target = true;
  TruthState truth;
  truth.p_ned = Eigen::Vector3d(0, 1, -19.5);
  truth.q_body_to_ned = QuatFromEuler321({Rad(3.0), 0.0, 0.0});
  metrics.OnControl(20000, truth, follow);
  // THEN the offset from the target is judged horizontally, height and heading as ever
  const Metrics m = metrics.Finish(false, 20000);
  EXPECT_NEAR(m.at("target_hold_error_max_m").value(), 1.0, 1e-9);
  EXPECT_NEAR(m.at("hold_height_error_max_m").value(), 0.5, 1e-9);
  EXPECT_NEAR(m.at("hold_heading_error_max_deg").value(), 3.0, 1e-9);
}

TEST(MetricsTest, StickRateAndAttitudeHoldTimeAfterSettling) {
  // GIVEN 10 s of 50 Hz cycles: the lateral stick alternates +-0.01 (a 1/s rate each cycle),
  // the others ramp slowly, and the controller holds attitude for the last 2 s
  RunConfig config;
  config.metrics.settle_s = 5;
  MetricsAccumulator metrics(config);
  for (int k = 0; k <= 500; ++k) {
    const TimeUs t = k * 20000;
    Command c;
    c.t_us = t;
    c.lat_cyclic = (k % 2 ? 0.01 : -0.01);
    c.lon_cyclic = c.collective = c.pedal = 0.1 * SecondsFromUs(t);
    metrics.OnControl(t, TruthState{}, control::Reference{0, 0, 0, 0}, c,
                      k > 400 ? control::ControlMode::kAttitudeHold : control::ControlMode::kPositionHold);
  }
  const Metrics m = metrics.Finish(false, UsFromSeconds(10.0));
  // THEN the largest stick's RMS rate is the lateral one's 1/s; 100 cycles in attitude hold
  EXPECT_NEAR(m.at("stick_rate_rms_per_s").value(), 1.0, 1e-9);
  EXPECT_NEAR(m.at("attitude_hold_s").value(), 2.0, 1e-9);
}

}  // namespace
}  // namespace heli::hil
