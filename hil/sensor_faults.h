#pragma once
// The scenario's faults of the aircraft's own sensors (`faults:`), applied to what the sensors
// deliver on its way to the on-board side, which is not told of them: a bias step of the gyros or
// the accelerometers, the AHRS heading jumping or freezing, the radar altimeter dropping out or
// sticking, the camera dropping fields, freezing or stepping in brightness. Each one's start and
// end go to events.csv (the truth of when it was there).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/signals.h"
#include "hil/run_config.h"
#include "sim/actuators.h"

namespace heli::hil {

/// What the camera makes of the field exposed up to some time.
struct CameraFaultState {
  bool frozen{false};       ///< the last field delivered is delivered again, its time stamp too
  bool dropped{false};      ///< none is delivered
  double gain_factor{1.0};  ///< the video gain's multiple of its own
};

class SensorFaultInjector {
 public:
  /// `seed`: which fields a share dropped are (a key of the seed and each field's time).
  SensorFaultInjector(const std::vector<SensorFaultEvent>& faults, std::uint64_t seed);

  ImuSample Apply(ImuSample s) const;
  AhrsSample Apply(AhrsSample s);
  AltimeterSample Apply(AltimeterSample s);
  /// The camera's faults for the field whose exposure ends at t_us.
  CameraFaultState CameraAt(TimeUs t_us) const;
  /// The servos' faults at t_us.
  sim::ServoHealths ServosAt(TimeUs t_us) const;

  /// The faults that start or end at or before t_us and have not been reported yet, in time
  /// order: "fault_start=KIND" or "fault_end=KIND" with the scheduled time.
  std::vector<std::pair<double, std::string>> Transitions(TimeUs t_us);

 private:
  std::vector<SensorFaultEvent> faults_;
  std::uint64_t drop_key_;
  /// Fault i's held value (a freeze's heading, a stuck altimeter's range): the first one given
  /// while it is active.
  double Held(size_t i, double value);

  std::vector<std::optional<double>> held_;  ///< reset while fault i is not active
  std::vector<int> reported_;                ///< 0 nothing, 1 its start, 2 its end too
};

/// How soon the on-board side found each scheduled fault (from its start to the first estimate,
/// by its image time, that reports it), and what it reported that no fault explains (a false
/// alarm: a fault bit rising while no fault of that sensor is there or ended within
/// kExplainedAfterS).
class FaultDetectionTally {
 public:
  explicit FaultDetectionTally(const std::vector<SensorFaultEvent>& faults);
  /// What one finder reported at t_us: the bits of `mask` in `bits` (the vision sensor's in its
  /// estimates, the servo monitor's in the controller's state).
  void OnFindings(TimeUs t_us, std::uint32_t bits, std::uint32_t mask);
  void OnEstimate(const NavEstimate& nav) { OnFindings(nav.t_us, nav.sensor_faults, ~kServoTracking); }
  /// fault_detection_time_max_s (a fault never found counts to the end), faults_undetected,
  /// fault_false_alarms.
  void AddTo(std::map<std::string, std::optional<double>>& metrics, double end_s) const;  ///< hil::Metrics

  static constexpr double kExplainedAfterS = 5.0;  ///< a monitor's own time to clear, and more

 private:
  std::vector<SensorFaultEvent> faults_;
  std::vector<std::optional<double>> found_s_;
  std::uint32_t last_bits_{0};
  int false_alarms_{0};
};

}  // namespace heli::hil
