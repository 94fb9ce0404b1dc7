#pragma once
// The camera and the vision sensor, on a worker thread of their own: a field is drawn and
// processed while the loop runs on, and its estimate is collected when the loop needs it (a
// processing latency later). The sensor samples the vision sensor gets are queued with each
// field, so it sees exactly what it would see in line with the loop: the same bits, on one
// core or two. (The paper's rig had the same split: the view simulation and the vision
// computer worked beside the helicopter model.)
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "core/signals.h"
#include "hil/run_config.h"
#include "scenes/renderer.h"
#include "vision/vision_sensor.h"

namespace heli::hil {

/// One field to draw and process.
struct FieldJob {
  TimeUs tick_us{0};  ///< the loop's tick: the exposure's end
  scenes::ExposureMotion motion;
  FieldParity parity{FieldParity::kEven};
  TimeUs exposure_start_us{0};
  /// The camera's faults: a field not delivered reaches the vision sensor as an image with no
  /// pixels (the frame grabber's timeout), drawn not at all; a brightness step's gain.
  bool delivered{true};
  double gain_factor{1.0};
};

/// How the fields are drawn: what the vision sensor asks for (scenes/lazy_field.h), or whole
/// (where a person or another process sees them: the video, the on-board computer elsewhere).
enum class FieldDrawing : std::uint8_t { kWindowed, kWhole };

/// What the view simulation drew.
struct DrawStats {
  FieldDrawing drawing{FieldDrawing::kWhole};
  long fields{0};             ///< fields drawn (in part or whole)
  double pixels{0};           ///< pixels drawn, all fields together
  double pixels_per_field{0}; ///< of a whole field
  long passes{0};             ///< renderer passes (batches of rectangles), all fields together
  long sub_exposures{0};      ///< motion blur's sub-exposures (1 a field: none) of the fields drawn at all
  long fields_with_pixels{0}; ///< fields of which anything was drawn
  /// The share of the fields' pixels drawn (1: whole fields; 0 when none was drawn).
  double Share() const { return fields > 0 ? pixels / (pixels_per_field * static_cast<double>(fields)) : 0.0; }
  /// A count's mean per field (0 when none was drawn).
  double PerField(long count) const {
    return fields > 0 ? static_cast<double>(count) / static_cast<double>(fields) : 0.0;
  }
  /// Sub-exposures a field that was drawn at all (0 when none was).
  double SubExposuresPerField() const {
    return fields_with_pixels > 0 ? static_cast<double>(sub_exposures) / static_cast<double>(fields_with_pixels) : 0.0;
  }
};

/// What a vision cycle gave.
struct VisionResult {
  TimeUs cycle_us{0};  ///< the loop's tick the cycle ran at
  NavEstimate nav;
  std::vector<vision::FeatureReport> reports;
  Image field;  ///< as drawn: whole, or what the vision sensor asked for (the rest 0)
};

class VisionPipeline {
 public:
  /// `threaded` false: each job is done at Submit, on the caller's thread. `with_vision`
  /// false: fields are drawn only, whole (for an on-board computer elsewhere). `drawing`: with
  /// vision, what of each field is drawn. `worker_nice`: the worker's (and the rasterizer
  /// threads' it starts) niceness, above the loop's when the loop has deadlines. Throws what
  /// creating the renderer throws (scenes::RenderError for a bad scene).
  VisionPipeline(const RunConfig& config, bool threaded, bool with_vision = true,
                 FieldDrawing drawing = FieldDrawing::kWindowed, int worker_nice = 0);
  ~VisionPipeline();
  VisionPipeline(const VisionPipeline&) = delete;
  VisionPipeline& operator=(const VisionPipeline&) = delete;

  /// Sensor samples for the vision sensor, in the loop's order: they reach it before the
  /// next submitted field is processed.
  void OnImu(const ImuSample& s) { pending_.emplace_back(s); }
  void OnAhrs(const AhrsSample& s) { pending_.emplace_back(s); }
  void OnAltimeter(const AltimeterSample& s) { pending_.emplace_back(s); }

  /// A vision cycle at the loop's tick `cycle_us` on the field `job`.
  void Submit(const FieldJob& job, TimeUs cycle_us);
  /// Whether a submitted cycle has not been collected yet, and when the oldest's exposure began.
  bool Pending() const { return !exposure_starts_us_.empty(); }
  TimeUs OldestExposureStartUs() const { return exposure_starts_us_.front(); }
  /// The oldest submitted field's result, waiting for it. Rethrows what the worker threw.
  VisionResult Collect();
  /// The same if it is done, without waiting.
  std::optional<VisionResult> TryCollect();

  const std::string& gl_renderer() const { return gl_renderer_; }
  /// Wall time drawing and processing [s] (the worker's own clock).
  double render_s() const { return render_s_; }
  double vision_s() const { return vision_s_; }
  /// What was drawn (the worker's count: read once the cycles are collected).
  DrawStats draw_stats() const;

 private:
  using Sample = std::variant<ImuSample, AhrsSample, AltimeterSample>;
  struct Work {
    FieldJob job;
    TimeUs cycle_us{0};
    std::vector<Sample> samples;
  };
  VisionResult Process(const Work& work);
  void WorkerLoop();

  const RunConfig& config_;
  std::unique_ptr<scenes::Renderer> renderer_;  ///< made and used on the worker's thread only
  std::unique_ptr<vision::VisionSensor> vision_;
  std::string gl_renderer_;
  FieldDrawing drawing_;
  double render_s_{0}, vision_s_{0};
  long fields_drawn_{0};
  double pixels_drawn_{0};
  long passes_{0}, sub_exposures_{0}, fields_with_pixels_{0};
  std::vector<Sample> pending_;
  std::deque<TimeUs> exposure_starts_us_;  ///< of the cycles submitted and not collected
  // The hand-over between the loop and the worker.
  bool threaded_;
  int worker_nice_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Work> work_;
  std::deque<VisionResult> done_;
  std::exception_ptr failure_;
  bool stop_{false}, started_{false};
  std::thread worker_;
};

}  // namespace heli::hil
