#pragma once
// The aiding sensors' plausibility, judged on board from what they deliver: the vision sensor is
// never told of a fault. A radio altimeter that falls silent or repeats itself to the bit, an
// AHRS heading that freezes or leaves the estimate's gate sample after sample, gyros whose rates
// disagree with the attitude's and the heading's rates: each is found, reported
// (NavEstimate::sensor_faults) and left out of the estimate while it lasts.
#include <cstdint>
#include <deque>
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

  template <class V>
  void Visit(V& v) {
    v("altimeter_timeout_s", altimeter_timeout_s); v("stuck_samples", stuck_samples); v("gate_chi2", gate_chi2);
    v("inconsistent_samples", inconsistent_samples); v("consistent_samples", consistent_samples);
    v("gyro_window_s", gyro_window_s); v("gyro_bias_limit_dps", gyro_bias_limit_dps);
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

/// The plausibility monitors of the altimeter, the AHRS heading and the gyros.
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

  /// Whether the latest radio height may be used (not stuck). Its innovation is not gated: the
  /// seed observer's height lags a climb by more than its own sigma (0.6 m at 2 m/s in the
  /// takeoff), and a gate would then leave out the one sensor that is right.
  bool AcceptHeight() const;
  /// Whether the latest AHRS heading may be used, given its normalized innovation.
  bool AcceptHeading(double nis);

  /// SensorFault bits at t_us.
  std::uint32_t Faults(TimeUs t_us) const;

 private:
  /// The gyros' mean rates against the body rates from the attitude's change over the window.
  bool GyroBiased() const;

  MonitorParams p_;
  TimeUs last_valid_altimeter_us_{-1}, first_altimeter_us_{-1};
  RepeatRecord altimeter_repeats_, heading_repeats_;
  GateRecord heading_gate_;
  struct Heading {
    TimeUs t_us;
    double psi;
  };
  std::deque<ImuSample> gyro_;     ///< over the window
  std::deque<AhrsSample> tilt_;    ///< roll and pitch over the window
  std::deque<Heading> heading_;    ///< the estimate's heading over the window
};

}  // namespace heli::vision
