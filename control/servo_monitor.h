#pragma once
// The servos' monitor, on board: each servo's measured position (its transducer) against where a
// nominal servo would have taken it on the commands it received (both reported by the servos'
// electronics: a command lost on the way is not the servo's fault). A servo whose rate limit was cut, or
// that is stuck, falls behind its commands; one that follows them never strays from the nominal
// servo by more than the difference of the two models and the transducer's noise. A servo found
// not following stays so (latched, as an actuator failure is until the crew resets it): flown
// gently on it, the commands no longer ask what would show the fault, so their staying within
// the limit would prove nothing.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/servo_model.h"
#include "core/signals.h"

namespace heli::control {

/// control/control.yaml, `servo_monitor`: the nominal servo (the actuator's design data, the
/// servo model's keys at this level: core/servo_model.h) and the test against it.
struct ServoMonitorParams : ServoModel {
  double residual_limit{0.03};    ///< a position this far from the nominal servo's (normalized) ...
  int samples{5};                 ///< ... this many samples in a row: not tracking, for good
  /// The loop of a servo found not following flies its gains scaled by this (the rate gain and
  /// the command model's; the attitude gain by its square, the integral's by its cube: the
  /// same loop, slower by this factor).
  double degraded_gain_share{0.3};

  template <class V>
  void Visit(V& v) {
    ServoModel::Visit(v);
    v("residual_limit", residual_limit); v("samples", samples);
    v("degraded_gain_share", degraded_gain_share);
  }
  std::vector<std::string> Validate() const;
};

class ServoMonitor {
 public:
  explicit ServoMonitor(const ServoMonitorParams& params) : p_(params) {}

  /// Every sample: the nominal servos are driven by the command before until its command took
  /// over, then by its command.
  void OnServo(const ServoSample& s);

  /// The bit of each servo found not tracking (kServoCollective ... kServoPedal).
  std::uint32_t Faults() const;
  /// Each servo's finding, Command order.
  const std::array<bool, 4>& failed() const { return failed_; }

 private:
  ServoMonitorParams p_;
  /// The nominal servos through span_us on `command`.
  void Advance(TimeUs span_us, const Eigen::Vector4d& command);

  Eigen::Vector4d command_{Eigen::Vector4d::Zero()};       ///< the last sample's
  Eigen::Vector4d nominal_{Eigen::Vector4d::Zero()};       ///< where the nominal servos are ...
  Eigen::Vector4d nominal_rate_{Eigen::Vector4d::Zero()};  ///< ... and their internal rates
  bool started_{false};
  TimeUs last_us_{0};
  std::array<int, 4> run_{};  ///< samples in a row beyond the limit
  std::array<bool, 4> failed_{};
};

}  // namespace heli::control
