#include "control/servo_monitor.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"

namespace heli::control {
namespace {

constexpr TimeUs kStepUs = 1000;

}  // namespace

std::vector<std::string> ServoMonitorParams::Validate() const {
  config::Problems p;
  p.Include(ServoModel::Validate());
  p.Require(residual_limit > 0 && residual_limit < 1, "residual_limit", "must be in (0, 1)");
  p.Require(samples >= 1 && samples <= 1000, "samples", "must be in 1..1000");
  p.Require(degraded_gain_share > 0 && degraded_gain_share <= 1, "degraded_gain_share", "must be in (0, 1]");
  return p.Take();
}

void ServoMonitor::OnServo(const ServoSample& s) {
  if (!s.valid) return;
  if (!started_) {  // the nominal servos start where the real ones are
    nominal_ = s.position;
    command_ = s.command;
    started_ = true;
    last_us_ = s.t_us;
    return;
  }
  if (s.t_us <= last_us_) return;  // a repeated or older sample says nothing new
  // The nominal servos from the last sample to this one: on the command before until the
  // sample's took over, then on the sample's (a command arrives at any tick in real time).
  const TimeUs switch_us = std::clamp(s.command_since_us, last_us_, s.t_us);
  Advance(switch_us - last_us_, command_);
  Advance(s.t_us - switch_us, s.command);
  command_ = s.command;
  last_us_ = s.t_us;
  for (int i = 0; i < 4; ++i) {
    const auto n = static_cast<size_t>(i);
    const bool beyond = std::abs(s.position[i] - nominal_[i]) > p_.residual_limit;
    run_[n] = beyond ? run_[n] + 1 : 0;
    if (run_[n] >= p_.samples) failed_[n] = true;
  }
}

void ServoMonitor::Advance(TimeUs span_us, const Eigen::Vector4d& command) {
  // The servo model, semi-implicit Euler in steps of at most 1 ms (w dt <= 0.04 at 40 rad/s).
  if (span_us <= 0) return;
  const int steps = static_cast<int>((span_us + kStepUs - 1) / kStepUs);
  const double h = SecondsFromUs(span_us) / steps;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < 4; ++i) {
      nominal_rate_[i] += h * ServoRateDerivative(p_, command[i], nominal_[i], nominal_rate_[i]);
      nominal_[i] += h * ServoPistonRate(p_, nominal_rate_[i]);
    }
  }
}

std::uint32_t ServoMonitor::Faults() const {
  std::uint32_t bits = 0;
  for (int i = 0; i < 4; ++i) bits |= failed_[static_cast<size_t>(i)] ? kServoCollective << i : 0u;
  return bits;
}

}  // namespace heli::control
