#pragma once
// A run's whole configuration: the scenario file layered over the modules' parameter files,
// with --set overrides. Written back, fully resolved, into every run folder.
#include <cstdint>
#include <optional>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "control/position_hold.h"
#include "core/camera_model.h"
#include "core/config.h"
#include "link/faults.h"
#include "scenes/camera_sensor.h"
#include "scenes/scene_params.h"
#include "sim/params.h"
#include "sim/plant.h"
#include "vision/vision_sensor.h"

namespace heli::hil {

/// Stage rates [Hz]; every period must be a whole number of dynamics ticks.
struct Rates {
  int dynamics_hz{1000};
  int imu_hz{200};
  int ahrs_hz{50};
  int altimeter_hz{25};
  int camera_fields_hz{50};  ///< interlaced PAL: 50 fields (half-images) per second
  int vision_hz{25};         ///< the paper's 40 ms vision cycle
  int control_hz{50};
  double vision_latency_ms{40};  ///< processing latency: an estimate reaches control this late
  double exposure_ms{2.0};       ///< each field's exposure time

  template <class V>
  void Visit(V& v) {
    v("dynamics_hz", dynamics_hz); v("imu_hz", imu_hz); v("ahrs_hz", ahrs_hz);
    v("altimeter_hz", altimeter_hz); v("camera_fields_hz", camera_fields_hz);
    v("vision_hz", vision_hz); v("control_hz", control_hz);
    v("vision_latency_ms", vision_latency_ms); v("exposure_ms", exposure_ms);
  }
  std::vector<std::string> Validate() const;
  TimeUs TickUs() const { return kUsPerSecond / dynamics_hz; }
  /// Period of a rate in dynamics ticks.
  int Ticks(int rate_hz) const { return dynamics_hz / rate_hz; }
};

/// The camera: geometry (core) and sensor effects (scenes), from scenes/camera.yaml.
struct CameraParams {
  CameraGeometry geometry;
  scenes::CameraEffects effects;

  template <class V>
  void Visit(V& v) { v("geometry", geometry); v("effects", effects); }
  std::vector<std::string> Validate() const;
};

/// A timed scenario event: new hold point, height or heading (unset fields keep theirs).
struct Event {
  double at_s{0};
  std::optional<double> north_m, east_m, altitude_m, heading_deg;
  std::optional<bool> follow_target;  ///< moving-target mode: follow the tracked target, or stop
  std::optional<Eigen::Vector2d> offset_from_target_ne_m;  ///< where to hold relative to it
  std::optional<bool> takeoff;  ///< from the ground to the held height (true only)
  std::optional<bool> land;     ///< descend at the landing rate, touch down, lower the collective (true only)

  template <class V>
  void Visit(V& v) {
    v("at_s", at_s); v("north_m", north_m); v("east_m", east_m);
    v("altitude_m", altitude_m); v("heading_deg", heading_deg);
    v("follow_target", follow_target); v("offset_from_target_ne_m", offset_from_target_ne_m);
    v("takeoff", takeoff); v("land", land);
  }
  std::vector<std::string> Validate() const;
};

/// A fault of the aircraft's own sensors, camera or servos the scenario schedules (`faults:`): one kind an entry,
/// from at_s to until_s (absent: to the end). The on-board side is not told: it must find it.
struct SensorFaultEvent {
  double at_s{0};
  std::optional<double> until_s;
  std::optional<Eigen::Vector3d> imu_gyro_bias_dps;    ///< a step of the gyros' bias, body x, y, z
  std::optional<Eigen::Vector3d> imu_accel_bias_mps2;  ///< a step of the accelerometers' bias
  std::optional<double> ahrs_heading_jump_deg;         ///< the AHRS heading offset by this
  std::optional<bool> ahrs_heading_freeze;             ///< its heading holds the value it had
  std::optional<bool> altimeter_dropout;               ///< no valid radio height
  std::optional<bool> altimeter_stuck;                 ///< the range it had, repeated to the bit
  std::optional<double> camera_fields_dropped;  ///< this share of the fields never delivered (1: none is)
  std::optional<bool> camera_frozen;            ///< the last field delivered again and again, its old time stamp too
  std::optional<double> camera_brightness_step; ///< the video gain multiplied by this
  std::optional<double> servo_rate_limit_share; ///< `servo`'s rate limit cut to this share of its own
  std::optional<bool> servo_stuck;              ///< `servo` holds where it is
  std::optional<std::string> servo;             ///< the servo of a servo fault: collective, lon_cyclic, lat_cyclic, pedal

  template <class V>
  void Visit(V& v) {
    v("at_s", at_s); v("until_s", until_s); v("imu_gyro_bias_dps", imu_gyro_bias_dps);
    v("imu_accel_bias_mps2", imu_accel_bias_mps2); v("ahrs_heading_jump_deg", ahrs_heading_jump_deg);
    v("ahrs_heading_freeze", ahrs_heading_freeze); v("altimeter_dropout", altimeter_dropout);
    v("altimeter_stuck", altimeter_stuck); v("camera_fields_dropped", camera_fields_dropped);
    v("camera_frozen", camera_frozen); v("camera_brightness_step", camera_brightness_step);
    v("servo_rate_limit_share", servo_rate_limit_share); v("servo_stuck", servo_stuck); v("servo", servo);
  }
  std::vector<std::string> Validate() const;
  /// Its kind: the key that is set ("altimeter_dropout", ...).
  std::string Kind() const;
  /// A servo fault's servo, in Command order (0 collective .. 3 pedal); -1 for other kinds.
  int ServoIndex() const;
  /// The SensorFault bits that find it (core/signals.h).
  std::uint32_t DetectedBy() const;
  bool ActiveAt(double t_s) const { return t_s >= at_s && (!until_s || t_s < *until_s); }
};

/// A pass criterion on a metric of metrics.json.
struct Criterion {
  std::string metric;
  std::optional<double> max, min;

  template <class V>
  void Visit(V& v) { v("metric", metric); v("max", max); v("min", min); }
  std::vector<std::string> Validate() const;
};

/// One of ADS-33E-PRF's hover performance boxes: the true deviation from the hold point
/// (longitudinal and lateral each, in the held heading's axes), height and heading, judged
/// from `stabilize_s` after each change of the reference.
struct Ads33Box {
  double position_m{0.9144}, height_m{0.6096}, heading_deg{5.0}, stabilize_s{3.0};

  template <class V>
  void Visit(V& v) {
    v("position_m", position_m); v("height_m", height_m); v("heading_deg", heading_deg);
    v("stabilize_s", stabilize_s);
  }
  std::vector<std::string> Validate() const;
};

/// The ADS-33E-PRF hover mission task element's desired and adequate performance.
struct Ads33Hover {
  double min_hover_s{30.0};  ///< a stabilized hover shorter than this is not judged
  /// The controller's command models this near the reference: no manoeuvre commanded.
  double model_at_rest_m{0.01}, model_at_rest_deg{0.1};
  Ads33Box desired;
  Ads33Box adequate{1.8288, 1.2192, 10.0, 8.0};

  template <class V>
  void Visit(V& v) {
    v("min_hover_s", min_hover_s); v("model_at_rest_m", model_at_rest_m);
    v("model_at_rest_deg", model_at_rest_deg); v("desired", desired); v("adequate", adequate);
  }
  std::vector<std::string> Validate() const;
};

/// How metrics are windowed.
struct MetricsParams {
  double settle_s{5.0};  ///< hold errors are judged from this time on
  Ads33Hover ads33_hover;

  template <class V>
  void Visit(V& v) { v("settle_s", settle_s); v("ads33_hover", ads33_hover); }
  std::vector<std::string> Validate() const;
};

/// Everything a run needs.
struct RunConfig {
  std::uint64_t seed{1};
  double duration_s{60};
  std::string scene;  ///< scene file, relative to the scenario file; "" when inline
  std::string render_backend{"software"};  ///< "software" (Mesa surfaceless) or "device" (GPU)
  /// What of each field is drawn: "windowed" (the pixels the vision sensor reads: the same
  /// results, faster) or "full" (every field whole). The video and the link draw whole fields.
  std::string render{"windowed"};
  /// Where the on-board computer runs: "in_process" (here: fast, deterministic), or as
  /// heli-hil-onboard behind the link in "lockstep" (the same results) or "realtime".
  std::string onboard{"in_process"};
  link::LinkParams link;  ///< the link to heli-hil-onboard and its faults
  sim::InitialCondition initial;
  Rates rates;
  sim::PlantParams plant;
  CameraParams camera;
  vision::VisionParams vision;
  control::PositionHoldParams control;
  scenes::SceneParams scene_params;
  MetricsParams metrics;
  std::vector<Event> events;
  std::vector<SensorFaultEvent> faults;
  std::vector<Criterion> criteria;

  template <class V>
  void Visit(V& v) {
    v("seed", seed); v("duration_s", duration_s); v("scene", scene);
    v("render_backend", render_backend); v("render", render); v("onboard", onboard); v("link", link);
    v("initial", initial); v("rates", rates);
    v("plant", plant); v("camera", camera); v("vision", vision); v("control", control);
    v("scene_params", scene_params); v("metrics", metrics); v("events", events); v("faults", faults);
    v("criteria", criteria);
  }
  std::vector<std::string> Validate() const;
};

/// The events' indices in the order the loop applies them: by time, ties in the file's order.
std::vector<size_t> EventOrder(const std::vector<Event>& events);

/// Loads a scenario: module defaults, the scenario, `--set` overrides (path=value), the scene
/// file. Throws config::ConfigError naming the file and key of every problem.
RunConfig LoadRunConfig(const std::string& scenario_path, const std::vector<std::string>& overrides);

/// The same from a parsed scenario whose scene file is relative to `scenario_dir`.
RunConfig LoadRunConfig(config::Document scenario, const std::string& scenario_dir,
                        const std::vector<std::string>& overrides);

/// The fully resolved configuration as YAML (scene inlined), loadable as a scenario.
std::string ResolvedYaml(const RunConfig& config);

/// A run (or sweep, or step) folder named on the command line, without a trailing slash, and
/// the folder beside it that is written first and renamed into place at the end.
std::filesystem::path OutputFolder(const std::string& out);
std::filesystem::path PartialFolder(const std::filesystem::path& out);

/// Writes a tool's output folder whole or not at all. An existing `out` without `marker` (not
/// one of this tool's folders) is refused and left untouched (config::ConfigError: "--out OUT:
/// exists and is not a heli-hil KIND folder"); `write` fills a fresh partial folder, which then
/// takes out's place; when `write` throws, the partial folder is removed and the error passed on.
void WriteFolderWhole(const std::filesystem::path& out, const std::string& marker, const std::string& kind,
                      const std::function<void(const std::filesystem::path& partial)>& write);

/// Root of the data files (parameter files, scenes, scenarios): $HELI_DATA_DIR, else
/// share/heli-hil in the program's folder's parent or the folder itself (an install prefix, the
/// build tree); ConfigError naming where it looked when neither holds them.
std::string DataDir();

}  // namespace heli::hil
