#include "onboard/onboard_config.h"

#include <cmath>

#include "core/config.h"

namespace heli::onboard {

std::vector<std::string> OnboardConfig::Validate() const {
  config::Problems p;
  p.Nest("vision", vision.Validate());
  p.Nest("control", control.Validate());
  p.Nest("camera", camera.Validate());
  p.Require(std::isfinite(vision_latency_ms) && vision_latency_ms >= 0, "vision_latency_ms", "must be >= 0");
  p.Require(std::isfinite(estimate_timeout_ms) && estimate_timeout_ms > 0, "estimate_timeout_ms", "must be > 0");
  p.Require(std::isfinite(aiding_height_rate_smoothing_s) && aiding_height_rate_smoothing_s > 0,
            "aiding_height_rate_smoothing_s", "must be > 0");
  p.Require(std::isfinite(field_wait_ms) && field_wait_ms >= 0, "field_wait_ms", "must be >= 0");
  p.Require(std::isfinite(lockstep_give_up_ms) && lockstep_give_up_ms > 0, "lockstep_give_up_ms", "must be > 0");
  p.Require(start_ne.allFinite(), "start_ne_m", "must be finite");
  return p.Take();
}

std::string OnboardConfigYaml(const OnboardConfig& config) { return config::Writer::ToYaml(config); }

OnboardConfig ParseOnboardConfig(const std::string& yaml, const std::string& name) {
  OnboardConfig config;
  config::Load(config::Document::Parse(yaml, name), config);
  return config;
}

}  // namespace heli::onboard
