#pragma once
// The aiding sensors' and the camera's plausibility, judged on board from what they deliver: the
// vision sensor is never told of a fault. A radio altimeter that falls silent or repeats itself
// to the bit, an AHRS heading that freezes or leaves the estimate's gate sample after sample,
// gyros whose rates disagree with the attitude's and the heading's rates, a camera that delivers
// no field or an old one again, or whose image steps in brightness under the features: each is
// found, reported (NavEstimate::sensor_faults) and left out of the estimate while it lasts.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "core/signals.h"

namespace heli::vision {

/// vision/vision.yaml, `monitor`.
struct MonitorParams {
  double altimeter_timeout_s{0.5};  ///< no valid radio height for this long: silent
  /// This many samples in a row equal to the bit: stuck (a live sensor's noise never repeats).
  int stuck_samples{8};
  double gate_chi2{10.83};          ///< the AHRS heading's innovation gate, 1 dof (99.9 %)
  int inconsistent_samples{5};      ///< this many outside the gate in a row: inconsistent
  int consistent_samples{25};       ///< and this many inside in a row: usable again
  double gyro_window_s{2.0};        ///< the gyros' rates against the attitude's, over this window
  double gyro_bias_limit_dps{1.0};  ///< a mean difference beyond this on an axis: biased
  /// The accelerometers against the estimate's velocity over this window, while it tracks: the
  /// slope of their difference (a least-squares fit) beyond this on an axis: biased.
  double accel_window_s{5.0};
  double accel_bias_limit_mps2{0.15};
  /// IMU samples further apart than this (lost on the link) break the gyros' and the
  /// accelerometers' integrals: that window is not judged.
  double imu_gap_ms{20.0};
  /// Over the last `camera_window_cycles` vision cycles: this many without a field make the
  /// camera silent (until the window holds none); one field no newer than the one before, frozen.
  int camera_window_cycles{25};
  int camera_missing_cycles{5};
  /// The features' brightness against their templates' (the median ratio of their means) beyond
  /// this factor either way `brightness_cycles` cycles in a row: a brightness step (the templates
  /// are captured anew); within it as many in a row: steady again.
  double brightness_ratio_limit{1.3};
  int brightness_cycles{2};
  int brightness_min_matches{3};          ///< fewer matches in a cycle: no ratio (one feature's say)
  double brightness_darkest_template_dn{10};  ///< a darker template's ratio is not counted

  template <class V>
  void Visit(V& v) {
    v("altimeter_timeout_s", altimeter_timeout_s); v("stuck_samples", stuck_samples); v("gate_chi2", gate_chi2);
    v("inconsistent_samples", inconsistent_samples); v("consistent_samples", consistent_samples);
    v("gyro_window_s", gyro_window_s); v("gyro_bias_limit_dps", gyro_bias_limit_dps);
    v("accel_window_s", accel_window_s); v("accel_bias_limit_mps2", accel_bias_limit_mps2);
    v("imu_gap_ms", imu_gap_ms);
    v("camera_window_cycles", camera_window_cycles); v("camera_missing_cycles", camera_missing_cycles);
    v("brightness_ratio_limit", brightness_ratio_limit); v("brightness_cycles", brightness_cycles);
    v("brightness_min_matches", brightness_min_matches);
    v("brightness_darkest_template_dn", brightness_darkest_template_dn);
  }
  std::vector<std::string> Validate() const;
};

/// One aiding signal's gate record: outside the gate too often in a row, it is inconsistent
/// until it has been inside long enough again.
class GateRecord {
 public:
  /// Counts a sample in (true) or out of the gate; whether the sample may be used.
  bool Judge(bool inside, const MonitorParams& p);
  bool inconsistent() const { return inconsistent_; }

 private:
  int outside_{0}, inside_{0};
  bool inconsistent_{false};
};

/// The same value to the bit, sample after sample.
class RepeatRecord {
 public:
  void Add(double value);
  bool Stuck(const MonitorParams& p) const { return repeats_ + 1 >= p.stuck_samples; }

 private:
  bool any_{false};
  double last_{0};
  int repeats_{0};
};

/// How a vision cycle's field came.
enum class FieldArrival : std::uint8_t { kNew, kMissing, kStale };

/// The plausibility monitors of the altimeter, the AHRS heading, the gyros and the camera.
class AidingMonitor {
 public:
  explicit AidingMonitor(const MonitorParams& params) : p_(params) {}

  /// Every radio height sample, valid or not.
  void OnAltimeter(const AltimeterSample& s);
  /// Every AHRS sample (its heading is judged; roll and pitch feed the gyro check).
  void OnAhrs(const AhrsSample& s);
  /// Every gyro sample.
  void OnImu(const ImuSample& s);
  /// The estimate's heading at a vision cycle (the gyros' yaw is judged against it, not the
  /// AHRS's, which may be the faulty one).
  void OnHeadingEstimate(TimeUs t_us, double psi);
  /// The estimate's velocity (NED) and heading at a vision cycle whose features updated it
  /// (`tracking`; a coasted velocity is the accelerometers' own or a held one).
  void OnVelocityEstimate(TimeUs t_us, const Eigen::Vector3d& v_ned, double psi, bool tracking);

  /// Whether the latest radio height may be used (not stuck). Its innovation is not gated: the
  /// seed observer's height lags a climb by more than its own sigma (0.6 m at 2 m/s in the
  /// takeoff), and a gate would then leave out the one sensor that is right.
  bool AcceptHeight() const;
  /// Whether the latest AHRS heading may be used, given its normalized innovation (judged
  /// against the gate only with `gate`; not frozen in any case).
  bool AcceptHeading(double nis, bool gate);

  /// Every vision cycle's field.
  void OnField(FieldArrival arrival);
  /// A cycle's median ratio of its matched features' mean brightness to their templates'.
  void OnBrightnessRatio(double ratio);
  /// Whether a template of this brightness ratio should be captured anew (a step found).
  bool RecaptureTemplate(double ratio) const;

  /// SensorFault bits at t_us.
  std::uint32_t Faults(TimeUs t_us) const;

 private:
  /// The gyros' mean rates against the body rates from the attitude's change over the window;
  /// none where it cannot tell (not a whole window yet, or the IMU's samples have a gap in it:
  /// samples lost on the link).
  std::optional<bool> GyroBiased() const;
  /// Whether the estimate's heading turned at one rate through the window (its two halves'
  /// rates within the bias limit): judged in a yaw acceleration, the estimate's lag behind the
  /// turn, which changes through it, would read as a gyro bias.
  bool SteadyYaw() const;
  /// The slope of the estimate's velocity less the accelerometers' integral, over the window.
  std::optional<bool> AccelBiased() const;
  TimeUs MaxImuGapUs() const { return UsFromSeconds(p_.imu_gap_ms * 1e-3); }

  MonitorParams p_;
  TimeUs last_valid_altimeter_us_{-1}, first_altimeter_us_{-1};
  RepeatRecord altimeter_repeats_, heading_repeats_;
  GateRecord heading_gate_;
  struct Heading {
    TimeUs t_us;
    double psi;
  };
  struct Velocity {
    TimeUs t_us;
    Eigen::Vector3d v_ned;
    double psi;
  };
  std::deque<Velocity> velocity_;  ///< the estimate's while tracking, over the accelerometers' window
  bool accel_biased_{false};       ///< the last judgement (held while the estimate does not track)
  std::deque<ImuSample> gyro_;     ///< over the windows
  std::deque<AhrsSample> tilt_;    ///< roll and pitch over the window
  std::deque<Heading> heading_;    ///< the estimate's heading over the window
  bool gyro_biased_{false};        ///< the last judgement (held while the yaw is not steady)
  std::deque<FieldArrival> fields_;  ///< the last camera_window_cycles cycles'
  bool camera_silent_{false};  ///< from camera_missing_cycles in the window until none is
  int brightness_run_{0};          ///< cycles in a row on the other side of the limit
  bool brightness_step_{false};
};

}  // namespace heli::vision
