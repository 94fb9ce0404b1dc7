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
      : control_(control), design_(design), reference_(reference) {}

  void OnImu(const ImuSample& s) { imu_ = s; }
  void OnAhrs(const AhrsSample& s) { ahrs_ = s; }
  /// An estimate arriving after the processing latency.
  void OnEstimate(const NavEstimate& nav) { nav_ = nav; }
  /// One controller cycle.
  Command Control(TimeUs t_us) {
    return control::StepPositionHold(control_, design_, reference_, {t_us, nav_, imu_, ahrs_}, control_state_);
  }

  void SetReference(const control::Reference& reference) { reference_ = reference; }
  const control::Reference& reference() const { return reference_; }
  const NavEstimate& estimate() const { return nav_; }
  const control::PositionHoldState& control_state() const { return control_state_; }

 private:
  control::PositionHoldParams control_;
  control::DesignPoint design_;
  control::Reference reference_;
  control::PositionHoldState control_state_;
  ImuSample imu_;
  AhrsSample ahrs_;
  NavEstimate nav_;
};

}  // namespace heli::onboard
