#pragma once
// The organizer: owns time, runs the stages in DESIGN.md's fixed order at their rates
// (events -> sensors -> render -> vision -> control -> actuators -> dynamics), applies
// scenario events, records telemetry and computes metrics.
#include <functional>
#include <string>

#include "core/signals.h"
#include "core/truth.h"
#include "hil/metrics.h"
#include "hil/remote_onboard.h"
#include "hil/run_config.h"
#include "hil/vision_pipeline.h"

namespace heli::hil {

/// Wall-clock time spent per stage [s] (for --timing; never part of results).
struct StageTimes {
  double sensors{0}, render{0}, vision{0}, control{0}, link{0}, dynamics{0}, telemetry{0};
  double vision_wait{0};  ///< the loop waiting for a vision cycle (threaded)
  double total{0};
  bool threaded{false};   ///< render and vision ran on their own thread, beside the others
  DrawStats drawn;        ///< what of the fields was drawn
};

/// How a run ended.
struct RunOutcome {
  Metrics metrics;
  bool diverged{false};
  std::string divergence;  ///< the reason, when diverged
  bool link_lost{false};   ///< the on-board computer stopped answering (or its link broke)
  std::string link_error;
  int stop_signal{0};      ///< stopped at a tick by this signal (LoopOptions::stop_signal)
  double end_s{0};         ///< the simulated time it ended at
  StageTimes times;
  std::string gl_renderer;
  std::string realtime_stages_json;  ///< paced to the wall clock: per stage jitter and misses
  std::string realtime_scheduling;   ///< and the loop thread's scheduling: SCHED_FIFO, or normal
};

/// Called every simulated second with the simulated and the wall-clock time so far (for a
/// progress line; it cannot change the run).
using ProgressCallback = std::function<void(double simulated_s, double wall_s)>;

/// What a run writes besides its results.
struct LoopOptions {
  ProgressCallback progress;  ///< none: no progress reports
  bool video{false};          ///< camera.mp4 (hil/video.h): whole fields drawn
  bool single_thread{false};  ///< render and vision in line with the loop (the same bits, slower)
  bool realtime{false};       ///< paced to the wall clock (always so with the on-board computer in real time)
  RemoteOptions remote;       ///< where heli-hil-onboard is (config.onboard lockstep or realtime)
  /// Asked before every tick: a signal number stops the run there (its part flown recorded).
  std::function<int()> stop_signal;
};

/// complete, or why not (for metrics.json).
RunEnding EndingOf(const RunOutcome& outcome);

/// Runs the closed loop, streaming telemetry.csv into `run_dir` (which must exist).
RunOutcome RunClosedLoop(const RunConfig& config, const std::string& run_dir, const LoopOptions& options = {});

/// The camera's pose for the helicopter's true pose (the mounting in `camera`).
CameraPose CameraPoseOf(const TruthState& truth, const CameraGeometry& camera);

}  // namespace heli::hil
