// The on-board computer's own rules: its configuration and design point cross the link
// exactly; an estimate reaches the controller at its image time plus the latency; one too old
// is not flown on, and the controller holds attitude and height on the aiding sensors.
#include "onboard/computer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "onboard/onboard_config.h"
#include "onboard/wire_convert.h"
#include "core/config.h"

namespace heli::onboard {
namespace {

control::DesignPoint SomeDesign() {
  control::DesignPoint d;
  d.trim = Command{0, 0.45, 0.05, -0.02, 0.1};
  d.trim_theta = 0.05, d.trim_phi = -0.03;
  d.response.per_stick = Eigen::Matrix4d::Identity() * 2.5;
  d.response.per_stick(0, 3) = 1.0 / 3.0;
  d.response.per_rate = Eigen::Matrix4d::Identity() * -1.5;
  return d;
}

TEST(OnboardWireTest, TheConfigurationAndTheDesignPointCrossExactly) {
  OnboardConfig c;
  c.vision_latency_ms = 40.000000000000007;
  c.start_ne = {1.0 / 3.0, -2.0 / 7.0};
  c.control.position_gain = 0.1 + 0.2;  // 0.30000000000000004
  const OnboardConfig back = ParseOnboardConfig(OnboardConfigYaml(c), "test");
  EXPECT_EQ(back.vision_latency_ms, c.vision_latency_ms);
  EXPECT_EQ(back.start_ne, c.start_ne);
  EXPECT_EQ(back.control.position_gain, c.control.position_gain);
  EXPECT_EQ(OnboardConfigYaml(back), OnboardConfigYaml(c));

  const control::DesignPoint d = SomeDesign();
  const control::DesignPoint e = DesignPointFromWire(ToWire(d));
  EXPECT_EQ(e.trim.Sticks(), d.trim.Sticks());
  EXPECT_EQ(e.trim_theta, d.trim_theta);
  EXPECT_EQ(e.response.per_stick, d.response.per_stick);
  EXPECT_EQ(e.response.per_rate, d.response.per_rate);
  EXPECT_THROW(DesignPointFromWire({1.0, 2.0}), std::invalid_argument);
}

TEST(OnboardWireTest, AConfigurationWithAnUnknownKeyIsRefusedByName) {
  try {
    ParseOnboardConfig("vision_latency_ms: 40\nbogus: 1\n", "hello");
    FAIL() << "accepted";
  } catch (const heli::config::ConfigError& e) {
    ASSERT_FALSE(e.problems().empty());
    EXPECT_NE(e.problems()[0].find("bogus"), std::string::npos) << e.problems()[0];
  }
}

TEST(OnboardWireTest, TheReferenceStatusAndFeaturesComeBackAsTheyWent) {
  control::Reference r{1, 2, 25, 0.5};
  r.follow_target = true, r.fly = false, r.offset_from_target_ne = {3, -4};
  const control::Reference q = FromWire(ToWire(r));
  EXPECT_EQ(q.psi, r.psi);
  EXPECT_EQ(q.follow_target, true);
  EXPECT_EQ(q.fly, false);
  EXPECT_EQ(q.offset_from_target_ne, r.offset_from_target_ne);

  control::PositionHoldState s;
  s.mode = control::ControlMode::kPositionHold;
  s.phase = control::FlightPhase::kLanding;
  s.position_model_running = true;
  s.model_p_ne = {0.25, -0.5};
  s.inner.model = {0.1, 0.2, 0.3, 20.5};
  const control::PositionHoldState t = FromWire(ToWire(s));
  EXPECT_EQ(t.mode, s.mode);
  EXPECT_EQ(t.phase, s.phase);
  EXPECT_EQ(t.model_p_ne, s.model_p_ne);
  EXPECT_EQ(t.inner.model, s.inner.model);
  EXPECT_FALSE(FromWire(ToWire(control::PositionHoldState{})).phase.has_value());

  vision::FeatureReport f;
  f.id = 12, f.status = vision::FeatureStatus::kRecalled, f.measured_uv_px = {100.25, 50.5}, f.mean_nis = 2.5;
  const vision::FeatureReport g = FromWire(ToWire(f));
  EXPECT_EQ(g.id, 12);
  EXPECT_EQ(g.status, vision::FeatureStatus::kRecalled);
  EXPECT_EQ(g.measured_uv_px, f.measured_uv_px);
}

class OnboardComputerTest : public ::testing::Test {
 protected:
  OnboardComputerTest() : computer_(config_, SomeDesign(), control::Reference{0, 0, 20, 0}) {}

  // Level flight at 20 m: the aiding sensors at t.
  void Sense(TimeUs t_us, double range_m = 20.0) {
    ImuSample imu;
    imu.t_us = t_us, imu.f_body = {0, 0, -9.80665}, imu.valid = true;
    computer_.OnImu(imu);
    AhrsSample ahrs;
    ahrs.t_us = t_us, ahrs.psi = 0.2, ahrs.valid = true;
    computer_.OnAhrs(ahrs);
    AltimeterSample alt;
    alt.t_us = t_us, alt.range = range_m, alt.valid = true;
    computer_.OnAltimeter(alt);
  }
  // A featureless gray field ending at t.
  static Image Field(TimeUs t_us) {
    Image f;
    f.width = f.stride = 756, f.height = 288;
    f.exposure_start_us = t_us - 2000, f.exposure_end_us = t_us;
    f.pixels.assign(756 * 288, 100);
    return f;
  }

  OnboardConfig config_;
  OnboardComputer computer_;
};

TEST_F(OnboardComputerTest, AnEstimateReachesTheControllerAtItsImageTimePlusTheLatency) {
  Sense(40'000);
  const VisionCycle cycle = computer_.ProcessField(Field(40'000), 40'000);
  const TimeUs image_us = 39'000, latency_us = 40'000;
  EXPECT_EQ(cycle.nav.t_us, image_us);
  EXPECT_EQ(cycle.nav.available_us, image_us + latency_us);
  EXPECT_EQ(computer_.AvailableUs(image_us), image_us + latency_us);
  computer_.Control(60'000);
  EXPECT_NE(computer_.estimate().t_us, image_us);  // not yet
  computer_.Control(image_us + latency_us);
  EXPECT_EQ(computer_.estimate().t_us, image_us);
  EXPECT_EQ(computer_.estimate_timeouts(), 0u);
}

TEST_F(OnboardComputerTest, AnEstimateTooOldGivesWayToAttitudeAndHeightOnTheAidingSensors) {
  Sense(40'000);
  computer_.ProcessField(Field(40'000), 40'000);
  computer_.Control(100'000);
  // No field for a while (a camera outage); the aiding sensors go on, the radio height 22 m.
  const TimeUs late_us = 39'000 + UsFromSeconds(config_.estimate_timeout_ms * 1e-3) + 20'000;
  for (TimeUs t = 120'000; t <= late_us; t += 20'000) Sense(t, 22.0);
  computer_.Control(late_us);
  EXPECT_EQ(computer_.estimate_timeouts(), 1u);
  const NavEstimate& nav = computer_.estimate();
  EXPECT_EQ(nav.status, NavStatus::kLost);
  EXPECT_TRUE(nav.aided);
  EXPECT_DOUBLE_EQ(nav.height, 22.0);  // level: the range is the height
  EXPECT_DOUBLE_EQ(nav.psi, 0.2);      // the AHRS's heading
  EXPECT_GT(nav.height_rate, 0.0);     // the range grew
  EXPECT_EQ(computer_.control_state().mode, control::ControlMode::kAttitudeHold);
}

TEST_F(OnboardComputerTest, TheVisionSensorTakesOnlyTheSamplesUpToItsFieldsTick) {
  // Samples ahead of the field (they came first, over the link) wait for the next one: two
  // computers, one fed a later AHRS before the field, agree on the field's estimate.
  OnboardComputer other(config_, SomeDesign(), control::Reference{0, 0, 20, 0});
  Sense(40'000);
  for (OnboardComputer* c : {&other}) {
    ImuSample imu;
    imu.t_us = 40'000, imu.f_body = {0, 0, -9.80665}, imu.valid = true;
    c->OnImu(imu);
    AhrsSample ahrs;
    ahrs.t_us = 40'000, ahrs.psi = 0.2, ahrs.valid = true;
    c->OnAhrs(ahrs);
    AltimeterSample alt;
    alt.t_us = 40'000, alt.range = 20.0, alt.valid = true;
    c->OnAltimeter(alt);
    ahrs.t_us = 60'000, ahrs.phi = 0.3, ahrs.psi = 1.0;  // after the field: not its aiding
    c->OnAhrs(ahrs);
    alt.t_us = 60'000, alt.range = 30.0;
    c->OnAltimeter(alt);
  }
  const NavEstimate a = computer_.ProcessField(Field(40'000), 40'000).nav;
  const NavEstimate b = other.ProcessField(Field(40'000), 40'000).nav;
  EXPECT_EQ(a.height, b.height);
  EXPECT_EQ(a.psi, b.psi);
  EXPECT_EQ(a.aided, b.aided);
}

}  // namespace
}  // namespace heli::onboard
