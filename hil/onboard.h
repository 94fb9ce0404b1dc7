#pragma once
// The on-board computer of the paper's rig: vision sensor and controller. Everything it
// receives and sends is a core/ signal, so it can move to another process unchanged.
#include "control/position_hold.h"
#include "core/camera_model.h"
#include "core/signals.h"
#include "vision/vision_sensor.h"

namespace heli::hil {

/// Vision + control, fed only sensor signals, camera fields and delayed estimates.
class Onboard {
 public:
  Onboard(const vision::VisionParams& vision, const CameraGeometry& camera,
          const control::PositionHoldParams& control, const control::DesignPoint& design,
          const control::Reference& reference);

  void OnImu(const ImuSample& s) {
    imu_ = s;
    vision_.OnImu(s);
  }
  void OnAhrs(const AhrsSample& s);
  void OnAltimeter(const AltimeterSample& s) { vision_.OnAltimeter(s); }
  /// One vision cycle on the latest field; the estimate leaves with its image time.
  NavEstimate OnField(const Image& field) { return vision_.ProcessField(field); }
  /// An estimate arriving after the processing latency.
  void OnEstimate(const NavEstimate& nav) { nav_ = nav; }
  /// One controller cycle.
  Command Control(TimeUs t_us);

  void SetReference(const control::Reference& reference) { reference_ = reference; }
  const control::Reference& reference() const { return reference_; }
  const NavEstimate& estimate() const { return nav_; }
  const control::PositionHoldState& control_state() const { return control_state_; }
  const vision::VisionSensor& vision() const { return vision_; }

 private:
  vision::VisionSensor vision_;
  control::PositionHoldParams control_;
  control::DesignPoint design_;
  control::Reference reference_;
  control::PositionHoldState control_state_;
  ImuSample imu_;
  AhrsSample ahrs_;
  NavEstimate nav_;
};

}  // namespace heli::hil
