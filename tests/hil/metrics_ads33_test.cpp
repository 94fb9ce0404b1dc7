// The ADS-33E hover verdicts, the drift rate and the final errors on scripted sequences,
// against values worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "core/rotation.h"
#include "hil/metrics.h"

namespace heli::hil {
namespace {

constexpr TimeUs kControlUs = 20000;  // the default 50 Hz controller

// Control cycles up to end_s holding the point (0, 0) at 20 m and heading psi_ref, the
// helicopter displaced by offset(t) (north, east, up [m]) and heading error(t) [deg].
Metrics Hover(double end_s, double psi_ref_deg, const std::function<Eigen::Vector3d(double)>& offset,
              const std::function<double(double)>& heading_error_deg = [](double) { return 0.0; },
              const std::function<bool(double)>& at_rest = [](double) { return true; }) {
  MetricsAccumulator metrics{RunConfig{}};
  const control::Reference ref{0, 0, 20, Rad(psi_ref_deg)};
  for (TimeUs t = 0; t <= UsFromSeconds(end_s); t += kControlUs) {
    const double t_s = SecondsFromUs(t);
    TruthState truth;
    const Eigen::Vector3d d = offset(t_s);
    truth.p_ned = Eigen::Vector3d(d.x(), d.y(), -20.0 - d.z());
    truth.q_body_to_ned = QuatFromEuler321({Rad(psi_ref_deg + heading_error_deg(t_s)), 0, 0});
    Command command;
    command.t_us = t;
    metrics.OnControl(t, truth, ref, command, control::ControlMode::kPositionHold, control::FlightPhase::kFlying,
                      at_rest(t_s));
  }
  return metrics.Finish(false, UsFromSeconds(end_s));
}

Eigen::Vector3d Still(double) { return Eigen::Vector3d::Zero(); }

TEST(Ads33HoverTest, BoxIsPerAxisInTheHeldHeadingsAxes) {
  // GIVEN 0.85 m off both ways in the heading's axes (1.2 m from the point: outside a 0.91 m
  // circle, inside the +-3 ft box), heading 30 deg, for 40 s
  const double c = std::cos(Rad(30.0)), s = std::sin(Rad(30.0));
  const Eigen::Vector3d d(0.85 * c - 0.85 * s, 0.85 * s + 0.85 * c, 0.0);  // forward and right 0.85 m
  const Metrics m = Hover(40.0, 30.0, [&](double) { return d; });
  // THEN desired is met, the largest deviation is 0.85 m, and the hover judged 37 s
  EXPECT_EQ(m.at("ads33_hover_desired"), 1.0);
  EXPECT_EQ(m.at("ads33_hover_adequate"), 1.0);
  EXPECT_NEAR(m.at("ads33_hover_position_max_m").value(), 0.85, 1e-9);
  EXPECT_NEAR(m.at("ads33_hover_judged_s").value(), 37.0, 0.021);
}

TEST(Ads33HoverTest, OneExcursionAfterStabilizingFailsDesiredButNotAdequate) {
  // 0.7 m up (desired +-2 ft = 0.61 m, adequate 1.22 m) for one cycle at 20 s
  const Metrics m = Hover(40.0, 0.0, [](double t) {
    return Eigen::Vector3d(0, 0, std::abs(t - 20.0) < 0.01 ? 0.7 : 0.0);
  });
  EXPECT_EQ(m.at("ads33_hover_desired"), 0.0);
  EXPECT_EQ(m.at("ads33_hover_adequate"), 1.0);
  EXPECT_NEAR(m.at("ads33_hover_height_max_m").value(), 0.7, 1e-9);
}

TEST(Ads33HoverTest, DeviationsWhileStabilizingOrManoeuvringAreNotJudged) {
  // 3 m off in the first 2.9 s (inside desired's 3 s), 12 deg off while the models still move
  // (from 10 to 11 s), within the boxes otherwise
  const Metrics m = Hover(
      50.0, 0.0, [](double t) { return Eigen::Vector3d(t < 2.9 ? 3.0 : 0.0, 0, 0); },
      [](double t) { return t >= 10.0 && t < 11.0 ? 12.0 : 1.0; }, [](double t) { return t < 10.0 || t >= 11.0; });
  EXPECT_EQ(m.at("ads33_hover_desired"), 1.0);
  EXPECT_EQ(m.at("ads33_hover_adequate"), 1.0);
  EXPECT_NEAR(m.at("ads33_hover_heading_max_deg").value(), 1.0, 1e-6);
  // the longest stabilized hover: from the last cycle still manoeuvring (10.98 s) + 3 s to the end
  EXPECT_NEAR(m.at("ads33_hover_judged_s").value(), 36.04, 0.011);
}

TEST(Ads33HoverTest, AHoverShorterThanThirtySecondsIsNotJudged) {
  const Metrics m = Hover(25.0, 0.0, Still);
  EXPECT_EQ(m.at("ads33_hover_desired"), -1.0);
  EXPECT_EQ(m.at("ads33_hover_adequate"), -1.0);
}

TEST(EstimateMetricsTest, DriftRateIsTheErrorsSlopeAndFinalIsTheLastEstimates) {
  // GIVEN an estimate drifting north at 1 cm/s from 0.2 m, 0.1 m low and 0.5 deg off
  MetricsAccumulator metrics{RunConfig{}};
  for (TimeUs t = 40000; t <= UsFromSeconds(20.0); t += 40000) {
    NavEstimate nav;
    nav.t_us = t;
    nav.status = NavStatus::kTracking;
    nav.features_used = 5;
    nav.p_ne = Eigen::Vector2d(0.2 + 0.01 * SecondsFromUs(t), 0.0);
    nav.height = 19.9;
    nav.psi = Rad(0.5);
    TruthState truth;
    truth.p_ned = Eigen::Vector3d(0, 0, -20);
    metrics.OnEstimate(nav, truth);
  }
  const Metrics m = metrics.Finish(false, UsFromSeconds(20.0));
  // THEN the drift rate is 0.6 m/min and the final errors those of the last estimate
  EXPECT_NEAR(m.at("horizontal_estimate_drift_rate_m_per_min").value(), 0.6, 1e-9);
  EXPECT_NEAR(m.at("horizontal_estimate_error_final_m").value(), 0.4, 1e-9);
  EXPECT_NEAR(m.at("height_estimate_error_final_m").value(), 0.1, 1e-9);
  EXPECT_NEAR(m.at("heading_estimate_error_final_deg").value(), 0.5, 1e-9);
}

}  // namespace
}  // namespace heli::hil
