#pragma once
// The on-board controller of the paper's rig. Everything it receives and sends is a core/
// signal, so it can move to another process unchanged. (The vision sensor, the rig's other
// on-board computer, runs beside the loop: hil/vision_pipeline.h.)
#include "control/position_hold.h"
#include "core/signals.h"

namespace heli::hil {

/// The controller, fed only sensor signals and delayed estimates.
class Onboard {
 public:
  Onboard(const control::PositionHoldParams& control, const control::DesignPoint& design,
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

}  // namespace heli::hil
