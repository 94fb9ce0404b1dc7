#pragma once
// What the on-board computer needs to know, sent by the simulation in its hello (as YAML): the
// vision sensor's and the controller's parameters, the camera's geometry, the modelled
// processing latency, where the estimate starts, and when the controller gives up waiting for
// an estimate. The controller's design point (trim, control response) travels beside it as
// numbers (onboard/wire_convert.h), exactly.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "control/position_hold.h"
#include "core/camera_model.h"
#include "vision/vision_sensor.h"

namespace heli::onboard {

struct OnboardConfig {
  vision::VisionParams vision;
  control::PositionHoldParams control;
  CameraGeometry camera;
  double vision_latency_ms{40};    ///< lockstep: an estimate reaches the controller this long after its image
  double estimate_timeout_ms{250}; ///< then the controller holds attitude and height on the aiding sensors ...
  double aiding_height_rate_smoothing_s{0.3};  ///< ... its height rate the radio height's, smoothed so
  double field_wait_ms{100};       ///< real time: a field waits this long at most for the samples of its time
  double lockstep_give_up_ms{5000};  ///< lockstep: a field named by a frame is given up after this
  Eigen::Vector2d start_ne{Eigen::Vector2d::Zero()};  ///< the estimate's reference point [m]

  template <class V>
  void Visit(V& v) {
    v("vision", vision); v("control", control); v("camera", camera);
    v("vision_latency_ms", vision_latency_ms); v("estimate_timeout_ms", estimate_timeout_ms);
    v("aiding_height_rate_smoothing_s", aiding_height_rate_smoothing_s); v("field_wait_ms", field_wait_ms);
    v("lockstep_give_up_ms", lockstep_give_up_ms); v("start_ne_m", start_ne);
  }
  std::vector<std::string> Validate() const;
};

/// The YAML text of a configuration, and back (config::ConfigError naming `name` and the key).
std::string OnboardConfigYaml(const OnboardConfig& config);
OnboardConfig ParseOnboardConfig(const std::string& yaml, const std::string& name);

}  // namespace heli::onboard
