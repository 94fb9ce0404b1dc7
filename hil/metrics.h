#pragma once
// Metrics of a run, computed against the simulation's truth, and the criteria judged on them.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/signals.h"
#include "core/truth.h"
#include "control/position_hold.h"
#include "hil/run_config.h"
#include "scenes/objects.h"
#include "scenes/occluder.h"

namespace heli::hil {

/// Metric name -> value, as written to metrics.json.
using Metrics = std::map<std::string, double>;

/// The metrics a criterion may name.
const std::vector<std::string>& KnownMetrics();

/// Accumulates the metrics over a run.
class MetricsAccumulator {
 public:
  MetricsAccumulator(const RunConfig& config);

  /// A vision cycle's estimate beside the truth at the estimate's image time.
  void OnEstimate(const NavEstimate& nav, const TruthState& truth_at_image);
  /// A controller cycle: the truth beside the reference being held, the command it gave and
  /// the mode it was in.
  void OnControl(TimeUs t_us, const TruthState& truth, const control::Reference& ref, const Command& command = {},
                 control::ControlMode mode = control::ControlMode::kPositionHold,
                 control::FlightPhase phase = control::FlightPhase::kFlying);
  Metrics Finish(bool diverged, TimeUs end_us) const;

 private:
  struct Stat {
    double sum_sq{0}, max{0};
    long n{0};
    void Add(double x);
    double Rms() const;
  };
  double settle_s_;
  Stat est_horizontal_, est_height_, est_heading_deg_;
  Stat est_horizontal_not_lost_;  ///< while the sensor offers the estimate (tracking or coasting, not lost)
  Stat hold_horizontal_, hold_height_, hold_heading_deg_;
  Stat stick_rate_[4];               ///< collective, lon, lat, pedal [1/s], after settling
  std::optional<Command> last_command_;
  double attitude_hold_s_{0};
  double clear_s_{0};                       ///< how long the skids have been clear of the ground
  bool airborne_seen_{false};               ///< for a second at least
  std::optional<double> touchdown_speed_mps_, touchdown_hold_error_m_;  ///< at the first contact after
  bool landed_{false};                      ///< the last cycle: on the skids, the controller says landed
  /// An outage: cycles after capture with no feature used; re-acquisition is timed from the
  /// later of its start and the end of a total cover of the image within it.
  void TrackOutage(double t_s, int used);

  int min_tracked_{1 << 30}, min_used_{1 << 30};  ///< after capture
  double capture_s_{-1};  ///< first estimate that used features
  double sum_tracked_{0};
  long cycles_{0};
  double no_feature_s_{0};
  double cycle_s_, control_cycle_s_;
  std::vector<scenes::ImageOccluderParams> occluders_;
  int field_width_px_, field_height_px_;
  bool in_outage_{false};
  double reacquire_from_s_{0};  ///< of the outage in progress
  double reacquisition_max_s_{0}, outage_max_s_{0}, outage_start_s_{0};
  int total_covers_{0};         ///< outages in which the image was wholly covered
  std::optional<scenes::FlatObjectParams> target_;  ///< moving-target mode: the scene's "target"
  Stat target_relative_;
  Stat target_hold_;  ///< following: true position relative to the target against the offset held
  /// Heading settling: from each change of the heading reference to the last control cycle
  /// after it (before the next) with the true heading more than kHeadingToleranceDeg off.
  static constexpr double kHeadingToleranceDeg = 2.0;
  std::optional<double> ref_psi_, heading_change_s_;
  double heading_last_off_s_{0}, heading_settling_max_s_{0};
  std::vector<std::pair<double, double>> horizontal_errors_;  ///< (image time [s], error [m]): the drift
  long target_fixes_{0};
  bool covered_in_outage_{false};
};

/// A criterion's verdict.
struct Verdict {
  Criterion criterion;
  double value{0};
  bool found{false};
  bool pass{false};
};

/// Judges every criterion against the metrics.
std::vector<Verdict> Judge(const std::vector<Criterion>& criteria, const Metrics& metrics);

/// metrics.json: the metrics and the verdicts.
std::string MetricsJson(const Metrics& metrics, const std::vector<Verdict>& verdicts);

}  // namespace heli::hil
