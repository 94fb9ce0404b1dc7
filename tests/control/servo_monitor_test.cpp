// The servos' monitor against servos it must not flag (the plant's own second-order servo
// following hover's commands, with the transducer's noise) and ones it must: stuck, or their
// rate limit cut, as soon as the commands ask what they cannot do.
#include "control/servo_monitor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/rng.h"

namespace heli::control {
namespace {

constexpr TimeUs kSampleUs = 20'000;  // 50 Hz, with the controller
constexpr double kDtS = 1e-3;         // the servo integrated at the dynamics' rate

// The plant's servo (sim/bo105.yaml: 40 rad/s, damping 0.7, 2 /s; explicit Euler at 1 ms, the
// monitor's nominal servo is semi-implicit), with its rate limit scaled and a stuck flag. The
// plant's own (CVODE) servos against the monitor: the fault scenarios' false alarms.
struct SecondOrderServo {
  double piston{0}, rate{0}, rate_limit{2.0};
  bool stuck{false};
  void Step(double command) {
    if (stuck) return;
    constexpr double w = 40.0, zeta = 0.7;
    const double accel = w * w * (command - piston) - 2 * zeta * w * rate;
    rate += accel * kDtS;
    piston += std::clamp(rate, -rate_limit, rate_limit) * kDtS;
  }
};

// Flies `seconds` of commands `command(t)` on servo i (the others held at 0) through the monitor.
void Fly(ServoMonitor& m, std::array<SecondOrderServo, 4>& servos, double t0_s, double seconds,
         const std::function<double(double)>& command, int servo, Rng& rng, double noise = 0.002) {
  for (int k = 0; k < static_cast<int>(seconds / 0.02); ++k) {
    const double t_s = t0_s + k * 0.02;
    Command c;
    c.t_us = UsFromSeconds(t_s);
    double* sticks[4] = {&c.collective, &c.lon_cyclic, &c.lat_cyclic, &c.pedal};
    *sticks[servo] = command(t_s);
    for (int j = 0; j < 20; ++j) {
      for (int i = 0; i < 4; ++i) servos[static_cast<size_t>(i)].Step(*sticks[i]);
    }
    ServoSample s;
    s.t_us = UsFromSeconds(t_s) + kSampleUs;
    s.valid = true;
    s.command = c.Sticks();  // as the servos received it, at the interval's start
    s.command_since_us = UsFromSeconds(t_s);
    for (int i = 0; i < 4; ++i) s.position[i] = servos[static_cast<size_t>(i)].piston + noise * rng.Gaussian();
    m.OnServo(s);
  }
}

TEST(ServoMonitorTest, HealthyServosFollowingGustCommandsAndAStepOfAFifthOfTravelAreNeverFlagged) {
  ServoMonitor m{ServoMonitorParams{}};
  std::array<SecondOrderServo, 4> servos{};
  Rng rng(1);
  for (int servo = 0; servo < 4; ++servo) {
    // Five minutes of a 1 Hz and a 0.3 Hz stir of 0.05 and 0.1 of travel, then a 0.2 step.
    const double t0 = 304.0 * servo;
    Fly(m, servos, t0, 300, [](double t) { return 0.05 * std::sin(2 * M_PI * t) + 0.1 * std::sin(0.6 * M_PI * t); },
        servo, rng);
    Fly(m, servos, t0 + 300, 2, [](double) { return 0.2; }, servo, rng);
    Fly(m, servos, t0 + 302, 2, [](double) { return 0.0; }, servo, rng);
  }
  EXPECT_EQ(m.Faults(), 0u);
}

TEST(ServoMonitorTest, AStuckServoIsFoundOnceItsCommandMovesAwayAndStaysFound) {
  ServoMonitor m{ServoMonitorParams{}};
  std::array<SecondOrderServo, 4> servos{};
  Rng rng(2);
  Fly(m, servos, 0, 2, [](double) { return 0.0; }, 3, rng);
  servos[3].stuck = true;
  Fly(m, servos, 2, 1, [](double) { return 0.0; }, 3, rng);  // nothing asked of it: nothing seen
  EXPECT_EQ(m.Faults(), 0u);
  Fly(m, servos, 3, 0.2, [](double) { return 0.1; }, 3, rng);  // 0.1 of travel asked: 5 samples beyond 0.03
  EXPECT_EQ(m.Faults(), kServoPedal);
  servos[3].stuck = false;
  Fly(m, servos, 3.2, 5, [](double) { return 0.0; }, 3, rng);
  EXPECT_EQ(m.Faults(), kServoPedal);  // latched
}

TEST(ServoMonitorTest, ARateLimitCutIsFoundWhenTheCommandsOutrunItAndNotBefore) {
  ServoMonitor m{ServoMonitorParams{}};
  std::array<SecondOrderServo, 4> servos{};
  servos[2].rate_limit = 0.1;  // a twentieth of its own
  Rng rng(3);
  // A slow stir (0.05 of travel at 0.1 Hz: 0.03 /s at most) it still follows.
  Fly(m, servos, 0, 20, [](double t) { return 0.05 * std::sin(0.2 * M_PI * t); }, 2, rng);
  EXPECT_EQ(m.Faults(), 0u);
  Fly(m, servos, 20, 1, [](double) { return 0.3; }, 2, rng);  // 0.3 asked: 3 s at its rate
  EXPECT_EQ(m.Faults(), kServoLatCyclic);
}

TEST(ServoMonitorParamsTest, ImpossibleValuesAreRefusedByName) {
  ServoMonitorParams p;
  p.residual_limit = 0;
  p.degraded_gain_share = 1.5;
  const auto problems = p.Validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("residual_limit"), std::string::npos);
  EXPECT_NE(problems[1].find("degraded_gain_share"), std::string::npos);
}

}  // namespace
}  // namespace heli::control
