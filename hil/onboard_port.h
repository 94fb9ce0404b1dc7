#pragma once
// The loop's side of the seam between the simulation computer and the on-board computer of the
// paper's rig. Whatever crosses it is a core/ signal: sensor samples and the fields the camera
// delivers go on board, commands and the vision sensor's estimates come back. Two ports: the
// on-board half in this process (fast, deterministic: the default), or heli-hil-onboard behind
// the link (hil/remote_onboard.h), in lockstep (the same bits) or in real time.
#include <memory>
#include <optional>
#include <string>

#include "control/position_hold.h"
#include "core/signals.h"
#include "hil/metrics.h"
#include "hil/run_config.h"
#include "hil/vision_pipeline.h"

namespace heli::hil {

class OnboardPort {
 public:
  virtual ~OnboardPort() = default;

  /// Sensor samples, in the loop's order.
  virtual void OnImu(const ImuSample& s) = 0;
  virtual void OnAhrs(const AhrsSample& s) = 0;
  virtual void OnAltimeter(const AltimeterSample& s) = 0;
  virtual void OnServo(const ServoSample& s) = 0;  ///< the servos' positions: the controller's monitor
  /// What to hold (the scenario's events).
  virtual void SetReference(const control::Reference& reference) = 0;
  virtual const control::Reference& reference() const = 0;

  /// A vision cycle at the loop's tick `cycle_us` on the field `job` (drawn by the port).
  virtual void Submit(const FieldJob& job, TimeUs cycle_us) = 0;
  /// Whether a vision cycle's result can be collected, and when the oldest's exposure began
  /// (its estimate cannot be due before that plus the latency).
  virtual bool Pending() const = 0;
  virtual TimeUs OldestExposureStartUs() const = 0;
  /// The oldest vision cycle's result (its estimate's available_us set).
  virtual VisionResult Collect() = 0;

  /// One controller cycle at `t_us`: the command to act from the next tick, if one is known
  /// by now (real time: it comes later, through Poll).
  virtual std::optional<Command> Control(TimeUs t_us) = 0;
  /// Every tick, after the others: a command that has come in since (real time), and what a
  /// port does between cycles.
  virtual std::optional<Command> Poll(TimeUs t_us) = 0;
  /// The latest estimate the controller has, and its state (for telemetry and the metrics).
  virtual const NavEstimate& estimate() const = 0;
  virtual const control::PositionHoldState& control_state() const = 0;

  /// The run is over (the loop has ended or diverged).
  virtual void Finish() {}
  /// The link's figures for metrics.json (none in this process).
  virtual Metrics LinkMetrics() const { return {}; }
  virtual const std::string& gl_renderer() const = 0;
  /// The view simulation's and the vision sensor's own wall time [s].
  virtual double render_s() const = 0;
  virtual double vision_s() const = 0;
  /// What the view simulation drew.
  virtual DrawStats draw_stats() const = 0;
};

/// What the controller holds at the start: the initial hold point, height and heading, and
/// flying unless the run starts on the ground.
control::Reference InitialReference(const RunConfig& config);

/// The on-board half in this process: the vision sensor beside the loop (hil/vision_pipeline.h)
/// and the controller, its estimates delivered a modelled latency after their images.
/// `paced`: the loop keeps deadlines, the vision thread yields to it. `drawing`: what of each
/// field is drawn.
std::unique_ptr<OnboardPort> MakeInProcessOnboard(const RunConfig& config, const control::DesignPoint& design,
                                                  bool threaded, bool paced = false,
                                                  FieldDrawing drawing = FieldDrawing::kWindowed);

/// The niceness of the drawing (and vision) thread beside a loop paced to the wall clock: it
/// has a vision cycle's slack, the loop's ticks have a millisecond.
inline constexpr int kPacedWorkerNice = 10;

}  // namespace heli::hil
