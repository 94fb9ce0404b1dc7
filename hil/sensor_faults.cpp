#include "hil/sensor_faults.h"

#include <algorithm>

#include "core/rng.h"
#include "core/rotation.h"

namespace heli::hil {

SensorFaultInjector::SensorFaultInjector(const std::vector<SensorFaultEvent>& faults, std::uint64_t seed)
    : faults_(faults), drop_key_(SplitMix64(seed ^ 0x6669656c64732dULL)), held_(faults.size()), reported_(faults.size(), 0) {}

ImuSample SensorFaultInjector::Apply(ImuSample s) const {
  const double t_s = SecondsFromUs(s.t_us);
  for (const SensorFaultEvent& f : faults_) {
    if (!f.ActiveAt(t_s)) continue;
    if (f.imu_gyro_bias_dps) s.omega_body += *f.imu_gyro_bias_dps / kDegPerRad;
    if (f.imu_accel_bias_mps2) s.f_body += *f.imu_accel_bias_mps2;
  }
  return s;
}

CameraFaultState SensorFaultInjector::CameraAt(TimeUs t_us) const {
  const double t_s = SecondsFromUs(t_us);
  // A field's lot is keyed by its time: the same fields drop whatever else is drawn.
  const double lot = static_cast<double>(SplitMix64(drop_key_ ^ static_cast<std::uint64_t>(t_us)) >> 11) * 0x1.0p-53;
  CameraFaultState state;
  for (const SensorFaultEvent& f : faults_) {
    if (!f.ActiveAt(t_s)) continue;
    if (f.camera_frozen) state.frozen = true;
    if (f.camera_fields_dropped && lot < *f.camera_fields_dropped) state.dropped = true;
    if (f.camera_brightness_step) state.gain_factor *= *f.camera_brightness_step;
  }
  return state;
}

sim::ServoHealths SensorFaultInjector::ServosAt(TimeUs t_us) const {
  const double t_s = SecondsFromUs(t_us);
  sim::ServoHealths servos;
  for (const SensorFaultEvent& f : faults_) {
    const int i = f.ServoIndex();
    if (i < 0 || !f.ActiveAt(t_s)) continue;
    sim::ServoHealth& h = servos[static_cast<size_t>(i)];
    if (f.servo_rate_limit_share) h.rate_limit_share = std::min(h.rate_limit_share, *f.servo_rate_limit_share);
    if (f.servo_stuck) h.stuck = true;
  }
  return servos;
}

double SensorFaultInjector::Held(size_t i, double value) {
  if (!held_[i]) held_[i] = value;  // the value it had when the fault began
  return *held_[i];
}

AhrsSample SensorFaultInjector::Apply(AhrsSample s) {
  const double t_s = SecondsFromUs(s.t_us);
  for (size_t i = 0; i < faults_.size(); ++i) {
    const SensorFaultEvent& f = faults_[i];
    if (!f.ActiveAt(t_s)) {
      held_[i].reset();
      continue;
    }
    if (f.ahrs_heading_jump_deg) s.psi = WrapPi(s.psi + Rad(*f.ahrs_heading_jump_deg));
    if (f.ahrs_heading_freeze) s.psi = Held(i, s.psi);
  }
  return s;
}

AltimeterSample SensorFaultInjector::Apply(AltimeterSample s) {
  const double t_s = SecondsFromUs(s.t_us);
  for (size_t i = 0; i < faults_.size(); ++i) {
    const SensorFaultEvent& f = faults_[i];
    if (!f.ActiveAt(t_s)) {
      held_[i].reset();
      continue;
    }
    if (f.altimeter_dropout) s.valid = false;
    if (f.altimeter_stuck && (held_[i] || s.valid)) s.range = Held(i, s.range), s.valid = true;
  }
  return s;
}

std::vector<std::pair<double, std::string>> SensorFaultInjector::Transitions(TimeUs t_us) {
  const double t_s = SecondsFromUs(t_us);
  std::vector<std::pair<double, std::string>> out;
  for (size_t i = 0; i < faults_.size(); ++i) {
    const SensorFaultEvent& f = faults_[i];
    if (reported_[i] == 0 && f.at_s <= t_s) {
      out.emplace_back(f.at_s, "fault_start=" + f.Kind());
      reported_[i] = 1;
    }
    if (reported_[i] == 1 && f.until_s && *f.until_s <= t_s) {
      out.emplace_back(*f.until_s, "fault_end=" + f.Kind());
      reported_[i] = 2;
    }
  }
  return out;
}

namespace {

// Which sensor a fault bit, or a scheduled fault, belongs to: a fault explains any finding of
// its sensor (a dropout's return may well trip the altimeter's gate once).
enum class Sensor { kAltimeter, kHeading, kImu, kCamera, kServo };

Sensor SensorOfBit(std::uint32_t bit) {
  if (bit & (kAltimeterSilent | kAltimeterStuck)) return Sensor::kAltimeter;
  if (bit & (kHeadingFrozen | kHeadingInconsistent)) return Sensor::kHeading;
  if (bit & (kCameraSilent | kCameraFrozen | kCameraBrightness)) return Sensor::kCamera;
  if (bit & kServoTracking) return Sensor::kServo;  // the gyros' and accelerometers' bits: the IMU
  return Sensor::kImu;
}

Sensor SensorOf(const SensorFaultEvent& f) {
  if (f.altimeter_dropout || f.altimeter_stuck) return Sensor::kAltimeter;
  if (f.ahrs_heading_jump_deg || f.ahrs_heading_freeze) return Sensor::kHeading;
  if (f.camera_fields_dropped || f.camera_frozen || f.camera_brightness_step) return Sensor::kCamera;
  if (f.ServoIndex() >= 0) return Sensor::kServo;
  return Sensor::kImu;
}

}  // namespace

FaultDetectionTally::FaultDetectionTally(const std::vector<SensorFaultEvent>& faults)
    : faults_(faults), found_s_(faults.size()) {}

void FaultDetectionTally::OnFindings(TimeUs t_us, std::uint32_t bits, std::uint32_t mask) {
  const double t_s = SecondsFromUs(t_us);
  bits &= mask;
  for (size_t i = 0; i < faults_.size(); ++i) {
    if (!found_s_[i] && t_s >= faults_[i].at_s && (bits & faults_[i].DetectedBy())) found_s_[i] = t_s;
  }
  const std::uint32_t risen = bits & ~last_bits_;
  last_bits_ = (last_bits_ & ~mask) | bits;
  for (int b = 0; b < kSensorFaultCount; ++b) {
    const std::uint32_t bit = 1u << b;
    if (!(risen & bit)) continue;
    const bool explained = std::any_of(faults_.begin(), faults_.end(), [&](const SensorFaultEvent& f) {
      return SensorOf(f) == SensorOfBit(bit) && t_s >= f.at_s && (!f.until_s || t_s < *f.until_s + kExplainedAfterS);
    });
    false_alarms_ += explained ? 0 : 1;
  }
}

void FaultDetectionTally::AddTo(std::map<std::string, std::optional<double>>& metrics, double end_s) const {
  std::optional<double> worst_s;  // none: no fault a monitor looks for began
  int undetected = 0;
  for (size_t i = 0; i < faults_.size(); ++i) {
    if (!faults_[i].DetectedBy() || faults_[i].at_s >= end_s) continue;  // none looks for it; not yet begun
    worst_s = std::max(worst_s.value_or(0.0), found_s_[i].value_or(end_s) - faults_[i].at_s);
    undetected += found_s_[i] ? 0 : 1;
  }
  metrics["fault_detection_time_max_s"] = worst_s;
  metrics["faults_undetected"] = undetected;
  metrics["fault_false_alarms"] = false_alarms_;
}

}  // namespace heli::hil
