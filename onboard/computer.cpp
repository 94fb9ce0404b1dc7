#include "onboard/computer.h"

#include <cmath>

namespace heli::onboard {
OnboardComputer::OnboardComputer(const OnboardConfig& config, const control::DesignPoint& design,
                                 const control::Reference& reference)
    : config_(config),
      vision_(config.vision, config.camera, config.start_ne),
      controller_(config.control, design, reference) {}

void OnboardComputer::OnImu(const ImuSample& s) {
  imu_ = s;
  controller_.OnImu(s);
  imu_for_vision_.push_back(s);
}

void OnboardComputer::OnAhrs(const AhrsSample& s) {
  ahrs_ = s;
  controller_.OnAhrs(s);
  ahrs_for_vision_.push_back(s);
}

void OnboardComputer::OnAltimeter(const AltimeterSample& s) {
  if (s.valid) {
    const double h_m = s.range * std::cos(ahrs_.theta) * std::cos(ahrs_.phi);
    if (altimeter_ && s.t_us > altimeter_->t_us) {
      const double dt_s = SecondsFromUs(s.t_us - altimeter_->t_us);
      const double rate = (h_m - altimeter_height_m_) / dt_s;
      const double a = std::min(1.0, dt_s / config_.aiding_height_rate_smoothing_s);
      height_rate_mps_ += a * (rate - height_rate_mps_);
    }
    altimeter_ = s;
    altimeter_height_m_ = h_m;
  }
  altimeter_for_vision_.push_back(s);
}

void OnboardComputer::FeedVision(TimeUs t_us) {
  // Each kind in time order; between kinds the vision sensor does not care (it keeps the
  // latest AHRS and altimeter sample and queues the IMU's).
  const auto feed = [t_us](auto& queue, auto take) {
    while (!queue.empty() && queue.front().t_us <= t_us) {
      take(queue.front());
      queue.pop_front();
    }
  };
  feed(imu_for_vision_, [this](const ImuSample& s) { vision_.OnImu(s); });
  feed(ahrs_for_vision_, [this](const AhrsSample& s) { vision_.OnAhrs(s); });
  feed(altimeter_for_vision_, [this](const AltimeterSample& s) { vision_.OnAltimeter(s); });
}

TimeUs OnboardComputer::AvailableUs(TimeUs image_t_us) const {
  return image_t_us + UsFromSeconds(config_.vision_latency_ms * 1e-3);  // as the simulation's own loop rounds it
}

VisionCycle OnboardComputer::ProcessField(const Image& field, TimeUs cycle_us, std::optional<TimeUs> available_us) {
  FeedVision(cycle_us);  // the samples taken up to the cycle's tick, as in the simulation's own process
  VisionCycle cycle{vision_.ProcessField(field), vision_.reports()};
  cycle.nav.available_us = available_us.value_or(AvailableUs(cycle.nav.t_us));
  in_flight_.push_back(cycle.nav);
  return cycle;
}

Command OnboardComputer::Control(TimeUs t_us) {
  while (!in_flight_.empty() && in_flight_.front().available_us <= t_us) {
    delivered_ = in_flight_.front();
    controller_.OnEstimate(in_flight_.front());
    in_flight_.pop_front();
  }
  const TimeUs timeout_us = UsFromSeconds(config_.estimate_timeout_ms * 1e-3);
  if (delivered_ && t_us - delivered_->t_us > timeout_us) {
    ++estimate_timeouts_;
    controller_.OnEstimate(AidingOnly(t_us));
  }
  return controller_.Control(t_us);
}

NavEstimate OnboardComputer::AidingOnly(TimeUs t_us) const {
  NavEstimate nav = *delivered_;  // its position and covariance, no longer flown on
  nav.t_us = nav.available_us = t_us;
  nav.status = NavStatus::kLost;
  nav.features_used = 0;
  nav.target = {};
  nav.aided = altimeter_.has_value() && ahrs_.valid;
  if (altimeter_) nav.height = altimeter_height_m_, nav.height_rate = height_rate_mps_;
  if (ahrs_.valid) nav.psi = ahrs_.psi;
  nav.psi_rate = 0;
  return nav;
}

}  // namespace heli::onboard
