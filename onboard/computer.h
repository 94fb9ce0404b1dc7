#pragma once
// The on-board computer of heli-hil-onboard: the vision sensor and the controller, fed only
// what crosses the link. An estimate reaches the controller when it is available: in
// lockstep its image time plus the modelled processing latency (as in the simulation's own
// process, so that the results are the same bits); in real time when its cycle is done. An
// estimate whose image is older than the timeout (fields lost, or the link out) is not flown
// on: the controller then holds attitude and height on the AHRS and the radio altimeter.
#include <deque>
#include <optional>
#include <vector>

#include "control/position_hold.h"
#include "core/signals.h"
#include "onboard/controller.h"
#include "onboard/onboard_config.h"
#include "vision/vision_sensor.h"

namespace heli::onboard {

/// A vision cycle's outcome.
struct VisionCycle {
  NavEstimate nav;
  std::vector<vision::FeatureReport> reports;
};

class OnboardComputer {
 public:
  OnboardComputer(const OnboardConfig& config, const control::DesignPoint& design, const control::Reference& reference);

  /// Sensor samples: the controller takes them now, the vision sensor those up to the tick of
  /// the field it processes next (so that its aiding is of the image's time, as in the
  /// simulation's own process, even when samples arrive ahead of their field).
  void OnImu(const ImuSample& s);
  void OnAhrs(const AhrsSample& s);
  void OnAltimeter(const AltimeterSample& s);
  void OnServo(const ServoSample& s) { controller_.OnServo(s); }
  void SetReference(const control::Reference& reference) { controller_.SetReference(reference); }

  /// The vision cycle of tick `cycle_us` on `field` (the samples up to that tick are the vision
  /// sensor's, whatever the field's own time stamp says); its estimate reaches the controller
  /// from `available_us` on (none: its time plus the modelled latency).
  VisionCycle ProcessField(const Image& field, TimeUs cycle_us, std::optional<TimeUs> available_us = std::nullopt);
  /// When the estimate of an image taken at `image_t_us` reaches the controller (modelled).
  TimeUs AvailableUs(TimeUs image_t_us) const;
  /// One controller cycle.
  Command Control(TimeUs t_us);

  const NavEstimate& estimate() const { return controller_.estimate(); }
  const control::PositionHoldState& control_state() const { return controller_.control_state(); }
  /// Controller cycles flown on the aiding sensors alone (the estimate too old).
  std::uint32_t estimate_timeouts() const { return estimate_timeouts_; }

 private:
  /// Height and heading from the AHRS and radio altimeter, the position unknown.
  NavEstimate AidingOnly(TimeUs t_us) const;
  /// The vision sensor's samples up to `t_us`.
  void FeedVision(TimeUs t_us);

  OnboardConfig config_;
  vision::VisionSensor vision_;
  Controller controller_;
  std::deque<ImuSample> imu_for_vision_;
  std::deque<AhrsSample> ahrs_for_vision_;
  std::deque<AltimeterSample> altimeter_for_vision_;
  std::deque<NavEstimate> in_flight_;
  std::optional<NavEstimate> delivered_;  ///< the latest estimate the controller got from vision
  ImuSample imu_;
  AhrsSample ahrs_;
  std::optional<AltimeterSample> altimeter_;
  double altimeter_height_m_{0};  ///< the latest radio height, levelled by the AHRS
  double height_rate_mps_{0};     ///< its smoothed change
  std::uint32_t estimate_timeouts_{0};
};

}  // namespace heli::onboard
