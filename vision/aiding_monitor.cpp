#include "vision/aiding_monitor.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "core/check.h"
#include "core/config.h"
#include "core/rotation.h"
#include "vision/observer.h"

namespace heli::vision {
namespace {

// Drops what is older than `from_us` (the front is the oldest).
template <class T>
void TrimBefore(std::deque<T>& samples, TimeUs from_us) {
  while (!samples.empty() && samples.front().t_us < from_us) samples.pop_front();
}

// The sample at or just after t_us (the deque is in time order, not empty).
const AhrsSample& AtOrAfter(const std::deque<AhrsSample>& samples, TimeUs t_us) {
  for (const AhrsSample& s : samples) {
    if (s.t_us >= t_us) return s;
  }
  return samples.back();
}

}  // namespace

std::vector<std::string> MonitorParams::Validate() const {
  config::Problems p;
  p.Require(altimeter_timeout_s > 0 && altimeter_timeout_s <= 10, "altimeter_timeout_s", "must be in (0, 10] s");
  p.Require(stuck_samples >= 3 && stuck_samples <= 1000, "stuck_samples", "must be in 3..1000");
  p.Require(gate_chi2 > 0, "gate_chi2", "must be > 0");
  p.Require(inconsistent_samples >= 1 && inconsistent_samples <= 1000, "inconsistent_samples", "must be in 1..1000");
  p.Require(consistent_samples >= 1 && consistent_samples <= 10000, "consistent_samples", "must be in 1..10000");
  p.Require(gyro_window_s >= 0.2 && gyro_window_s <= 30, "gyro_window_s", "must be in 0.2..30 s");
  p.Require(gyro_bias_limit_dps > 0, "gyro_bias_limit_dps", "must be > 0");
  p.Require(accel_window_s >= 1 && accel_window_s <= 60, "accel_window_s", "must be in 1..60 s");
  p.Require(accel_bias_limit_mps2 > 0, "accel_bias_limit_mps2", "must be > 0");
  p.Require(imu_gap_ms > 0 && imu_gap_ms <= 1000, "imu_gap_ms", "must be in (0, 1000] ms");
  p.Require(brightness_min_matches >= 1 && brightness_min_matches <= 100, "brightness_min_matches",
            "must be in 1..100");
  p.Require(brightness_darkest_template_dn >= 0 && brightness_darkest_template_dn < 255,
            "brightness_darkest_template_dn", "must be in [0, 255)");
  p.Require(camera_window_cycles >= 1 && camera_window_cycles <= 1000, "camera_window_cycles", "must be in 1..1000");
  p.Require(camera_missing_cycles >= 1 && camera_missing_cycles <= camera_window_cycles, "camera_missing_cycles",
            "must be in 1..camera_window_cycles");
  p.Require(brightness_ratio_limit > 1 && brightness_ratio_limit <= 10, "brightness_ratio_limit", "must be in (1, 10]");
  p.Require(brightness_cycles >= 1 && brightness_cycles <= 100, "brightness_cycles", "must be in 1..100");
  return p.Take();
}

bool GateRecord::Judge(bool inside, const MonitorParams& p) {
  outside_ = inside ? 0 : outside_ + 1;
  inside_ = inside ? inside_ + 1 : 0;
  if (!inconsistent_ && outside_ >= p.inconsistent_samples) inconsistent_ = true;
  if (inconsistent_ && inside_ >= p.consistent_samples) inconsistent_ = false;
  return inside && !inconsistent_;
}

void RepeatRecord::Add(double value) {
  repeats_ = any_ && value == last_ ? repeats_ + 1 : 0;
  last_ = value;
  any_ = true;
}

void AidingMonitor::OnAltimeter(const AltimeterSample& s) {
  if (first_altimeter_us_ < 0) first_altimeter_us_ = s.t_us;
  if (!s.valid) return;
  last_valid_altimeter_us_ = s.t_us;
  altimeter_repeats_.Add(s.range);
}

void AidingMonitor::OnAhrs(const AhrsSample& s) {
  if (!s.valid) return;
  heading_repeats_.Add(s.psi);
  tilt_.push_back(s);
  TrimBefore(tilt_, s.t_us - UsFromSeconds(std::max(2 * p_.gyro_window_s, p_.accel_window_s + 1.0)));
}

void AidingMonitor::OnImu(const ImuSample& s) {
  if (!s.valid) return;
  gyro_.push_back(s);
  TrimBefore(gyro_, s.t_us - UsFromSeconds(std::max(2 * p_.gyro_window_s, p_.accel_window_s + 1.0)));
}

void AidingMonitor::OnHeadingEstimate(TimeUs t_us, double psi) {
  heading_.push_back({t_us, psi});
  TrimBefore(heading_, t_us - UsFromSeconds(p_.gyro_window_s));
  if (!SteadyYaw()) return;
  if (const auto biased = GyroBiased()) gyro_biased_ = *biased;
}

void AidingMonitor::OnVelocityEstimate(TimeUs t_us, const Eigen::Vector3d& v_ned, double psi, bool tracking) {
  if (!tracking) {  // the window starts again with the next tracked estimate; the finding holds
    velocity_.clear();
    return;
  }
  velocity_.push_back({t_us, v_ned, psi});
  TrimBefore(velocity_, t_us - UsFromSeconds(p_.accel_window_s));
  if (SecondsFromUs(t_us - velocity_.front().t_us) < 0.9 * p_.accel_window_s) return;
  if (const auto biased = AccelBiased()) accel_biased_ = *biased;
}

std::optional<bool> AidingMonitor::AccelBiased() const {
  // The accelerometers' velocity (specific force turned to NED by the AHRS roll and pitch and
  // the estimate's heading, gravity added) integrated from the window's start; its difference
  // from the estimate's velocity at each estimate: a bias makes it a ramp, noise and the
  // estimate's lag do not. Its slope by least squares.
  Eigen::Vector3d v_imu = Eigen::Vector3d::Zero();
  auto imu = std::find_if(gyro_.begin(), gyro_.end(), [&](const ImuSample& s) { return s.t_us > velocity_.front().t_us; });
  auto attitude = tilt_.begin();
  TimeUs last_us = velocity_.front().t_us;
  double st = 0, stt = 0;
  Eigen::Vector3d se = Eigen::Vector3d::Zero(), ste = Eigen::Vector3d::Zero();
  for (const Velocity& v : velocity_) {
    for (; imu != gyro_.end() && imu->t_us <= v.t_us; ++imu) {
      if (imu->t_us - last_us > MaxImuGapUs()) return std::nullopt;
      while (std::next(attitude) != tilt_.end() && attitude->t_us < imu->t_us) ++attitude;
      v_imu += NedAcceleration(imu->f_body, v.psi, {attitude->phi, attitude->theta}) *
               SecondsFromUs(imu->t_us - last_us);
      last_us = imu->t_us;
    }
    const double t = SecondsFromUs(v.t_us - velocity_.front().t_us);
    const Eigen::Vector3d e = v_imu - (v.v_ned - velocity_.front().v_ned);
    st += t, stt += t * t, se += e, ste += t * e;
  }
  const double n = static_cast<double>(velocity_.size()), denominator = n * stt - st * st;
  if (velocity_.size() < 3 || denominator <= 0 || velocity_.back().t_us - last_us > MaxImuGapUs()) return std::nullopt;
  const Eigen::Vector3d slope = (n * ste - st * se) / denominator;
  return (slope.cwiseAbs().array() > p_.accel_bias_limit_mps2).any();
}

bool AidingMonitor::SteadyYaw() const {
  if (heading_.size() < 3) return true;
  const Heading &first = heading_.front(), &mid = heading_[heading_.size() / 2], &last = heading_.back();
  if (mid.t_us <= first.t_us || last.t_us <= mid.t_us) return true;
  const double first_half = WrapPi(mid.psi - first.psi) / SecondsFromUs(mid.t_us - first.t_us);
  const double second_half = WrapPi(last.psi - mid.psi) / SecondsFromUs(last.t_us - mid.t_us);
  return std::abs(second_half - first_half) <= Rad(p_.gyro_bias_limit_dps);
}

bool AidingMonitor::AcceptHeight() const { return !altimeter_repeats_.Stuck(p_); }

bool AidingMonitor::AcceptHeading(double nis, bool gate) {
  if (heading_repeats_.Stuck(p_)) return false;
  return !gate || heading_gate_.Judge(nis <= p_.gate_chi2, p_);
}

std::optional<bool> AidingMonitor::GyroBiased() const {
  if (heading_.size() < 2 || tilt_.empty() || gyro_.empty()) return std::nullopt;
  const TimeUs t0 = heading_.front().t_us, t1 = heading_.back().t_us;
  const double span_s = SecondsFromUs(t1 - t0);
  if (span_s < 0.9 * p_.gyro_window_s) return std::nullopt;  // not a whole window yet
  // The gyros' rates turned into Euler angle rates (3-2-1 kinematics) at each sample's attitude
  // and integrated over the window, against the change of the AHRS roll and pitch and of the
  // estimate's heading: only a rate offset, not noise or a manoeuvre, survives.
  Eigen::Vector3d euler_change = Eigen::Vector3d::Zero();
  auto attitude = tilt_.begin();
  TimeUs last_us = t0;
  for (const ImuSample& s : gyro_) {
    if (s.t_us <= t0 || s.t_us > t1) continue;
    if (s.t_us - last_us > MaxImuGapUs()) return std::nullopt;
    while (std::next(attitude) != tilt_.end() && attitude->t_us < s.t_us) ++attitude;
    const double phi = attitude->phi, theta = attitude->theta;
    const Eigen::Vector3d& w = s.omega_body;
    const double psi_rate = HeadingRateOfBodyRates(w, {phi, theta});
    const Eigen::Vector3d euler_rate(w.x() + psi_rate * std::sin(theta), w.y() * std::cos(phi) - w.z() * std::sin(phi),
                                     psi_rate);
    euler_change += euler_rate * SecondsFromUs(s.t_us - last_us);
    last_us = s.t_us;
  }
  if (t1 - last_us > MaxImuGapUs()) return std::nullopt;
  const AhrsSample &a0 = AtOrAfter(tilt_, t0), &a1 = AtOrAfter(tilt_, t1);
  const Eigen::Vector3d measured(a1.phi - a0.phi, a1.theta - a0.theta, WrapPi(heading_.back().psi - heading_.front().psi));
  const Eigen::Vector3d rate_difference = (euler_change - measured) / SecondsFromUs(last_us - t0);
  return (rate_difference.cwiseAbs().array() > Rad(p_.gyro_bias_limit_dps)).any();
}

void AidingMonitor::OnField(FieldArrival arrival) {
  fields_.push_back(arrival);
  if (static_cast<int>(fields_.size()) > p_.camera_window_cycles) fields_.pop_front();
  const auto missing = std::count(fields_.begin(), fields_.end(), FieldArrival::kMissing);
  if (missing >= p_.camera_missing_cycles) camera_silent_ = true;
  if (missing == 0) camera_silent_ = false;
}

void AidingMonitor::OnBrightnessRatio(double ratio) {
  const bool beyond = std::abs(std::log(ratio)) > std::log(p_.brightness_ratio_limit);
  brightness_run_ = beyond != brightness_step_ ? brightness_run_ + 1 : 0;
  if (brightness_run_ >= p_.brightness_cycles) brightness_step_ = beyond, brightness_run_ = 0;
}

bool AidingMonitor::RecaptureTemplate(double ratio) const {
  return brightness_step_ && std::abs(std::log(ratio)) > std::log(p_.brightness_ratio_limit);
}

std::uint32_t AidingMonitor::Faults(TimeUs t_us) const {
  std::uint32_t bits = 0;
  const TimeUs since_us = last_valid_altimeter_us_ >= 0 ? last_valid_altimeter_us_ : first_altimeter_us_;
  if (since_us >= 0 && SecondsFromUs(t_us - since_us) > p_.altimeter_timeout_s) bits |= kAltimeterSilent;
  if (altimeter_repeats_.Stuck(p_)) bits |= kAltimeterStuck;
  if (heading_repeats_.Stuck(p_)) bits |= kHeadingFrozen;
  if (heading_gate_.inconsistent()) bits |= kHeadingInconsistent;
  if (gyro_biased_) bits |= kGyroBias;
  if (accel_biased_) bits |= kAccelBias;
  if (camera_silent_) bits |= kCameraSilent;
  if (std::count(fields_.begin(), fields_.end(), FieldArrival::kStale) > 0) bits |= kCameraFrozen;
  if (brightness_step_) bits |= kCameraBrightness;
  return bits;
}

}  // namespace heli::vision
