#pragma once
// The scenario's faults of the aircraft's own sensors (`faults:`), applied to what the sensors
// deliver on its way to the on-board side, which is not told of them: a bias step of the gyros or
// the accelerometers, the AHRS heading jumping or freezing, the radar altimeter dropping out or
// sticking. Each one's start and end go to events.csv (the truth of when it was there).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/signals.h"
#include "hil/run_config.h"

namespace heli::hil {

class SensorFaultInjector {
 public:
  explicit SensorFaultInjector(const std::vector<SensorFaultEvent>& faults);

  ImuSample Apply(ImuSample s) const;
  AhrsSample Apply(AhrsSample s);
  AltimeterSample Apply(AltimeterSample s);

  /// The faults that start or end at or before t_us and have not been reported yet, in time
  /// order: "fault_start=KIND" or "fault_end=KIND" with the scheduled time.
  std::vector<std::pair<double, std::string>> Transitions(TimeUs t_us);

 private:
  std::vector<SensorFaultEvent> faults_;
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
  void OnEstimate(const NavEstimate& nav);
  /// fault_detection_time_max_s (a fault never found counts to the end), faults_undetected,
  /// fault_false_alarms.
  void AddTo(std::map<std::string, double>& metrics, double end_s) const;

  static constexpr double kExplainedAfterS = 5.0;  ///< a monitor's own time to clear, and more

 private:
  std::vector<SensorFaultEvent> faults_;
  std::vector<std::optional<double>> found_s_;
  std::uint32_t last_bits_{0};
  int false_alarms_{0};
};

}  // namespace heli::hil
