#pragma once
// Metrics of a run, computed against the simulation's truth, and the criteria judged on them.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/signals.h"
#include "core/truth.h"
#include "control/position_hold.h"
#include "hil/run_config.h"
#include "hil/integrity_tally.h"
#include "hil/sensor_faults.h"
#include "scenes/objects.h"
#include "scenes/occluder.h"

namespace heli::hil {

/// Metric name -> value, as written to metrics.json. None where the run could not measure it
/// (no estimate offered as usable, no target, no touchdown, no heading change): `null` in
/// metrics.json, and a criterion on it fails.
using Metrics = std::map<std::string, std::optional<double>>;

/// The nearest-rank percentile p (0..100] of `values`; 0 when there are none.
template <class T>
double NearestRankPercentile(std::vector<T> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(values.size())));
  return values[std::clamp<std::size_t>(rank, 1, values.size()) - 1];
}

/// The metrics a criterion may name.
const std::vector<std::string>& KnownMetrics();

/// Accumulates the metrics over a run.
class MetricsAccumulator {
 public:
  MetricsAccumulator(const RunConfig& config);

  /// A vision cycle's estimate beside the truth at the estimate's image time.
  void OnEstimate(const NavEstimate& nav, const TruthState& truth_at_image);
  /// The controller's servo monitor's findings at a control cycle.
  void OnServoFindings(TimeUs t_us, std::uint32_t servo_faults) { faults_.OnFindings(t_us, servo_faults, kServoTracking); }
  /// A controller cycle: the truth beside the reference being held, the command it gave, the
  /// mode it was in and whether its command models have reached the reference (no manoeuvre
  /// commanded: the ADS-33E hover clock runs).
  void OnControl(TimeUs t_us, const TruthState& truth, const control::Reference& ref, const Command& command = {},
                 control::ControlMode mode = control::ControlMode::kPositionHold,
                 control::FlightPhase phase = control::FlightPhase::kFlying, bool commanded_at_rest = true);
  Metrics Finish(bool diverged, TimeUs end_us) const;

 private:
  /// One ADS-33E hover box: how long it was judged and whether the helicopter stayed in it.
  struct Ads33Tally {
    double judged_s{0};   ///< the stabilized hover being judged now
    double longest_s{0};  ///< the longest one
    bool inside{true};
    double position_max_m{0}, height_max_m{0}, heading_max_deg{0};
  };
  /// A control cycle against the ADS-33E hover boxes: flying, holding a point over the ground.
  void JudgeAds33(double t_s, const TruthState& truth, const control::Reference& ref, bool flying, bool at_rest);
  static void Tally(const Ads33Box& box, double lon_m, double lat_m, double height_m, double heading_deg,
                    double cycle_s, Ads33Tally& tally);
  struct Stat {
    double sum_sq{0}, max_abs{0};
    long n{0};
    void Add(double x);
    std::optional<double> Rms() const;  ///< none without samples
    std::optional<double> Max() const;  ///< of the magnitudes; none without samples
  };
  /// The estimates' errors against the truth, apart for each status the on-board side gave
  /// them: tracking (offered as usable: what the estimate metrics score), coasting and lost.
  struct EstimateErrors {
    Stat horizontal, height, heading_deg;
  };
  static void AddEstimateErrors(Metrics& m, const std::string& infix, const EstimateErrors& errors);
  double settle_s_;
  std::array<EstimateErrors, 3> by_status_;  ///< NavStatus order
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
  world::SeaSurface sea_;                          ///< the scene's: the target may ride it
  Stat target_relative_;
  Stat target_hold_;  ///< following: true position relative to the target against the offset held
  /// Heading settling: from each change of the heading reference to the last control cycle
  /// after it (before the next) with the true heading more than kHeadingToleranceDeg off.
  static constexpr double kHeadingToleranceDeg = 2.0;
  std::optional<double> ref_psi_, heading_change_s_;
  double heading_last_off_s_{0}, heading_settling_max_s_{0};
  /// (image time [s], error [m]) of the tracking estimates: the drift
  std::vector<std::pair<double, double>> horizontal_errors_;
  long target_fixes_{0};
  bool covered_in_outage_{false};
  int reacquisitions_{0};
  /// The latest tracking estimate's errors [m, m, deg], none before the first.
  std::optional<std::array<double, 3>> final_errors_;
  Ads33Hover ads33_;
  Ads33Tally ads33_desired_, ads33_adequate_;
  std::optional<control::Reference> held_;  ///< the reference being held, and since when (flying)
  double held_since_s_{0};
  bool was_flying_{false};
  FaultDetectionTally faults_;  ///< the scheduled sensor faults found on board
  IntegrityTally integrity_;    ///< the estimates' protection levels against the truth
  IntegrityTally target_integrity_;  ///< moving-target mode: the relative position's
};

/// A criterion's verdict.
struct Verdict {
  Criterion criterion;
  std::optional<double> value;  ///< none: not measured (or not a metric of this run)
  bool found{false};            ///< the run has the metric (measured or not)
  bool pass{false};             ///< measured and within its bounds
};

/// ConfigError naming `file` and each criterion whose metric is not one of KnownMetrics().
void CheckCriteriaNames(const std::vector<Criterion>& criteria, const std::string& file);

/// Judges every criterion against the metrics.
std::vector<Verdict> Judge(const std::vector<Criterion>& criteria, const Metrics& metrics);

/// How a run ended: its whole duration flown, or why not.
struct RunEnding {
  std::string ended;   ///< empty when complete; else "stopped", "diverged" or "link_lost"
  std::string reason;  ///< in words, with the simulated time it ended at
  bool Complete() const { return ended.empty(); }
};

/// metrics.json: the metrics, the verdicts, and whether the run is complete ("complete"; when
/// not, "ended" and "reason": its metrics are those of the part flown).
std::string MetricsJson(const Metrics& metrics, const std::vector<Verdict>& verdicts, const RunEnding& ending = {});

/// A run folder's metrics.json, parsed; std::runtime_error naming the file when it cannot be
/// read or has no "metrics" object.
nlohmann::json ReadMetricsJson(const std::filesystem::path& run_dir);
/// The metrics of a metrics.json's "metrics" object (null: not measured); std::runtime_error on
/// a value that is neither a number nor null.
Metrics MetricsFromJson(const nlohmann::json& metrics_object);

}  // namespace heli::hil
