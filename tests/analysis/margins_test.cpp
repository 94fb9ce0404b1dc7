// Loop margins: the margin finder against closed forms, the broken-loop algebra against its
// 2x2 closed form, and the default gains against the requirement.
#include "analysis/margins.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

#include "../hil/cli_support.h"

namespace heli::analysis {
namespace {

using Complex = std::complex<double>;
using namespace heli::hil::testing;

TEST(MarginsTest, ThirdOrderLoopAgainstItsClosedForm) {
  // L(s) = 1 / (s (s + 1)^2): the phase is -180 deg at w = 1, where |L| = 1/2 (6.02 dB); the gain
  // crosses 1 where w (1 + w^2) = 1
  const auto l = [](double w) { const Complex s(0, w); return 1.0 / (s * (s + 1.0) * (s + 1.0)); };
  const LoopMargins m = MarginsOf(l, 0.01, 100.0);
  EXPECT_NEAR(m.phase_crossover_rad_s, 1.0, 1e-6);
  EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(2.0), 1e-6);
  const double wc = 0.6823278038280193;  // the real root of w^3 + w - 1
  EXPECT_NEAR(m.crossover_rad_s, wc, 1e-6);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - 2.0 * std::atan(wc) * 180.0 / std::numbers::pi, 1e-4);
  EXPECT_TRUE(std::isinf(m.gain_reduction_margin_db));
}

TEST(MarginsTest, IntegratorWithADelayAgainstItsClosedForm) {
  // L(s) = k e^(-s tau) / s: crossover at k, PM = 90 deg - k tau; -180 deg at pi / (2 tau)
  const double k = 1.5, tau = 0.1;
  const auto l = [&](double w) { const Complex s(0, w); return k * std::exp(-s * tau) / s; };
  const LoopMargins m = MarginsOf(l, 0.01, 100.0);
  EXPECT_NEAR(m.crossover_rad_s, k, 1e-6);
  EXPECT_NEAR(m.phase_margin_deg, 90.0 - k * tau * 180.0 / std::numbers::pi, 1e-4);
  const double w180 = std::numbers::pi / (2 * tau);
  EXPECT_NEAR(m.phase_crossover_rad_s, w180, 1e-6);
  EXPECT_NEAR(m.gain_margin_db, 20 * std::log10(w180 / k), 1e-6);
}

TEST(MarginsTest, ConditionallyStableLoopHasAGainReductionMargin) {
  // L(s) = 4 (s + 1)^2 / s^3: -270 deg at low frequency rising through -180 deg at w = 1
  // (|L| = 4 |1 + j|^2 = 8 there: the gain may fall 18 dB), crossing |L| = 1 above it
  const auto l = [](double w) { const Complex s(0, w); return 4.0 * (s + 1.0) * (s + 1.0) / (s * s * s); };
  const LoopMargins m = MarginsOf(l, 0.01, 100.0);
  EXPECT_NEAR(m.gain_reduction_margin_db, 20 * std::log10(8.0), 1e-6);
  EXPECT_TRUE(std::isinf(m.gain_margin_db));
}

TEST(MarginsTest, BrokenLoopOfATwoByTwoSystem) {
  // u = H u with loop 0 broken: u1 = h10 d + h11 u1 -> u0' = h00 d + h01 h10 d / (1 - h11)
  Eigen::MatrixXcd h(2, 2);
  h << Complex(-0.5, 0.2), Complex(0.3, -0.1), Complex(-0.2, 0.4), Complex(-0.7, -0.3);
  const Complex expected = -(h(0, 0) + h(0, 1) * h(1, 0) / (1.0 - h(1, 1)));
  EXPECT_NEAR(std::abs(BrokenLoopReturnRatio(h, 0) - expected), 0.0, 1e-12);
  Eigen::MatrixXcd diagonal = Eigen::MatrixXcd::Zero(2, 2);
  diagonal(1, 1) = Complex(-2.0, 1.0);
  EXPECT_NEAR(std::abs(BrokenLoopReturnRatio(diagonal, 1) - Complex(2.0, -1.0)), 0.0, 1e-12);
}

TEST(MarginsTest, DefaultGainsHave6dBAnd45DegOnEveryLoopAtHover) {
  const CliResult r = RunCli("tune margins --format json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json loops = nlohmann::json::parse(r.output);
  ASSERT_EQ(loops.size(), 4u);
  for (const auto& loop : loops) {
    const std::string name = loop.at("loop");
    // null: never reached (no crossing of that kind)
    if (!loop.at("gain_margin_db").is_null()) { EXPECT_GE(loop.at("gain_margin_db").get<double>(), 6.0) << name; }
    if (!loop.at("gain_reduction_margin_db").is_null()) {
      EXPECT_GE(loop.at("gain_reduction_margin_db").get<double>(), 6.0) << name;
    }
    ASSERT_FALSE(loop.at("phase_margin_deg").is_null()) << name << ": a loop without a gain crossover";
    EXPECT_GE(loop.at("phase_margin_deg").get<double>(), 45.0) << name;
    EXPECT_GT(loop.at("crossover_rad_s").get<double>(), 0.3) << name;
  }
}

TEST(MarginsTest, EveryPointOfTheGainScheduleHas6dBAnd45DegUpTo30Kt) {
  for (const char* speed : {"0", "30"}) {
    const CliResult r = RunCli(std::string("tune margins --schedule --format json --speed-kt ") + speed);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json points = nlohmann::json::parse(r.output);
    ASSERT_GE(points.size(), 2u) << "control/control.yaml schedules its gains";
    double last_height_m = -1;
    for (const auto& point : points) {
      const double height_m = point.at("height_m");
      EXPECT_GT(height_m, last_height_m);
      last_height_m = height_m;
      EXPECT_TRUE(point.at("stable").get<bool>()) << height_m;
      for (const auto& loop : point.at("loops")) {
        const std::string where = std::string(loop.at("loop")) + " at " + std::to_string(height_m) + " m, " + speed + " kt";
        for (const char* margin : {"gain_margin_db", "gain_reduction_margin_db"}) {
          if (!loop.at(margin).is_null()) { EXPECT_GE(loop.at(margin).get<double>(), 6.0) << where; }
        }
        ASSERT_FALSE(loop.at("phase_margin_deg").is_null()) << where;
        EXPECT_GE(loop.at("phase_margin_deg").get<double>(), 45.0) << where;
      }
    }
  }
}

TEST(MarginsTest, ClosedLoopEigenvaluesJudgeStability) {
  // Default gains: every closed-loop eigenvalue in the left half-plane, exit 0 ...
  const CliResult nominal = RunCli("tune margins");
  EXPECT_EQ(nominal.exit_code, 0) << nominal.output;
  EXPECT_NE(nominal.output.find("closed loop (delays as first-order Pade): stable"), std::string::npos) << nominal.output;
  // ... a roll attitude gain of 250 (four times the default) is not: exit 1
  const CliResult unstable = RunCli("tune margins --set control.inner.roll.gain=250");
  EXPECT_EQ(unstable.exit_code, 1) << unstable.output;
  EXPECT_NE(unstable.output.find("UNSTABLE"), std::string::npos) << unstable.output;
}

}  // namespace
}  // namespace heli::analysis
