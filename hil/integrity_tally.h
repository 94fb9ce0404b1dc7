#pragma once
// The vision sensor's integrity judged against the truth, per run: availability, misleading
// and hazardously misleading estimates, and how long an alert took (the metrics of a
// satellite navigation system's integrity, RTCA DO-229 / ICAO Annex 10, for an optical one).
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/signals.h"

namespace heli::hil {

/// Counts each vision cycle's estimate from the first that used a measurement (capture) on: the
/// ground position's (features), or in moving-target mode the relative position's (the target's
/// fix), each in a tally of its own, its metrics' names under its prefix.
///  - available: not unusable (usable or degraded: the controller holds position on it); its
///    share is of the estimates taken in flight (on the skids, 1.5 m up, the features are out
///    of focus and too near: a sensor that says so there is right);
///  - misleading (MI): available, and the true horizontal error beyond the HPL;
///  - hazardously misleading (HMI): available, and the error beyond the alert limit;
///  - time to alert: from an estimate whose error is beyond the alert limit to the first one
///    marked unusable from then on (0 when it already was); the longest over the run, to its
///    end when none came.
class IntegrityTally {
 public:
  static constexpr const char* kGround = "integrity_";
  static constexpr const char* kTarget = "target_integrity_";

  explicit IntegrityTally(double alert_limit_m, std::string prefix = kGround)
      : alert_limit_m_(alert_limit_m), prefix_(std::move(prefix)) {}

  /// One estimate: its image time, protection level and status; `measured`: it used a
  /// measurement; `airborne`: the helicopter's skids clear of the ground at its image time.
  void OnEstimate(TimeUs t_us, double hpl_m, Integrity integrity, bool measured, double horizontal_error_m,
                  bool airborne);
  /// The ground position's.
  void OnEstimate(const NavEstimate& nav, double horizontal_error_m, bool airborne) {
    OnEstimate(nav.t_us, nav.hpl_m, nav.integrity, nav.features_used > 0, horizontal_error_m, airborne);
  }
  /// Adds its metrics (names in MetricNames(prefix)); `end_s`: the run's end.
  void AddTo(std::map<std::string, std::optional<double>>& metrics, double end_s) const;  ///< hil::Metrics
  static std::vector<std::string> MetricNames(const std::string& prefix = kGround);

 private:
  double alert_limit_m_;
  std::string prefix_;
  bool captured_{false};
  long estimates_{0}, misleading_{0}, hazardous_{0};
  long in_flight_{0}, available_in_flight_{0};
  double misleading_error_max_m_{0};
  std::vector<double> hpl_available_m_;
  std::optional<double> alert_pending_since_s_;  ///< an error beyond the limit, not yet alerted
  double time_to_alert_max_s_{0};
};

}  // namespace heli::hil
