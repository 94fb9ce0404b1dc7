#pragma once
// The on-board controller of the paper's rig. Everything it receives and sends is a core/
// signal: the same class runs in the simulation's process (hil/simulation.cpp, the vision
// sensor beside it in hil/vision_pipeline.h) and in heli-hil-onboard (onboard/computer.h).
#include "control/position_hold.h"
#include "core/signals.h"

namespace heli::onboard {

/// The controller, fed only sensor signals and delayed estimates.
class Controller {
 public:
  Controller(const control::PositionHoldParams& control, const control::DesignPoint& design,
          const control::Reference& reference)
      : control_(control), design_(design), reference_(reference), servo_monitor_(control.servo_monitor) {}

  void OnImu(const ImuSample& s) { imu_ = s; }
  void OnAhrs(const AhrsSample& s) { ahrs_ = s; }
  void OnServo(const ServoSample& s) { servo_monitor_.OnServo(s); }
  /// An estimate arriving after the processing latency.
  void OnEstimate(const NavEstimate& nav) { nav_ = nav; }
  /// One controller cycle.
  Command Control(TimeUs t_us) {
    const auto integrals = control_state_.inner.integral;
    const control::ControlInputs inputs{t_us, nav_, imu_, ahrs_};
    const Command command = control::StepPositionHold(Flown(inputs), design_, reference_, inputs, control_state_);
    // A servo that does not follow its commands: its axis' integrator is held (it would wind up
    // against a stuck servo and throw the helicopter about when it comes free).
    for (int servo = 0; servo < 4; ++servo) {
      if (!servo_monitor_.failed()[static_cast<size_t>(servo)]) continue;
      const auto axis = static_cast<size_t>(kAxisOfServo[servo]);
      control_state_.inner.integral[axis] = integrals[axis];
    }
    control_state_.servo_faults = servo_monitor_.Faults();
    return command;
  }

  void SetReference(const control::Reference& reference) { reference_ = reference; }
  const control::Reference& reference() const { return reference_; }
  const NavEstimate& estimate() const { return nav_; }
  const control::PositionHoldState& control_state() const { return control_state_; }

 private:
  /// The gains flown: as scheduled for this cycle's height, and on the axis of a servo found
  /// not following, its loop's feedback and command model slowed (a rate-limited servo
  /// saturates under the full gains and the loop turns into a limit cycle).
  control::PositionHoldParams Flown(const control::ControlInputs& inputs) const {
    control::PositionHoldParams p = control_.At(control::ScheduleHeight(reference_, inputs));
    control::FollowingLoop* loops[4] = {&p.inner.height, &p.inner.pitch, &p.inner.roll, &p.inner.heading};
    for (int servo = 0; servo < 4; ++servo) {
      if (!servo_monitor_.failed()[static_cast<size_t>(servo)]) continue;
      control::FollowingLoop& l = *loops[servo];
      const double k = control_.servo_monitor.degraded_gain_share;
      l.model_gain *= k, l.rate_gain *= k, l.gain *= k * k, l.integral_gain *= k * k * k;
    }
    return p;
  }
  /// The inner loop's axis each servo mostly acts on (Command order).
  static constexpr control::Axis kAxisOfServo[4] = {control::kHeave, control::kPitch, control::kRoll, control::kYaw};

  control::PositionHoldParams control_;
  control::DesignPoint design_;
  control::Reference reference_;
  control::PositionHoldState control_state_;
  control::ServoMonitor servo_monitor_;  ///< the servos against the commands sent
  ImuSample imu_;
  AhrsSample ahrs_;
  NavEstimate nav_;
};

}  // namespace heli::onboard
