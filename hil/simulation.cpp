#include "hil/simulation.h"

#include <opencv2/core/utility.hpp>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>

#include "core/rotation.h"
#include "hil/design_point.h"
#include "hil/onboard_port.h"
#include "hil/realtime.h"
#include "hil/remote_onboard.h"
#include "hil/sensor_faults.h"
#include "hil/stop.h"
#include "hil/telemetry.h"
#include "hil/video.h"
#include "hil/vision_pipeline.h"
#include "link/net.h"
#include "scenes/camera_sensor.h"
#include "scenes/renderer.h"
#include "sim/atmosphere.h"
#include "sim/plant.h"
#include "sim/sensors.h"

namespace heli::hil {
namespace {

using Clock = std::chrono::steady_clock;

// Adds the wall time of a scope to a stage's account (and, paced to the wall clock, to its
// jitter record, against the tick's deadline).
class StageTimer {
 public:
  explicit StageTimer(double& account, RealtimePacer::Stage* realtime = nullptr)
      : account_(account), realtime_(realtime), start_(Clock::now()) {}
  ~StageTimer() {
    const auto end = Clock::now();
    account_ += std::chrono::duration<double>(end - start_).count();
    if (realtime_) realtime_->Record(start_, end);
  }

 private:
  double& account_;
  RealtimePacer::Stage* realtime_;
  Clock::time_point start_;
};


// The last truths, one per tick, so that a field is drawn from the pose at its mid-exposure
// and estimates are compared with the truth at their image time (in real time, over a link
// with delays, up to seconds after it).
class TruthHistory {
 public:
  void Push(const TruthState& t) {
    history_.push_back(t);
    if (history_.size() > kCapacity) history_.pop_front();
  }
  const TruthState& At(TimeUs t_us) const {
    for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
      if (it->t_us <= t_us) return *it;
    }
    return history_.front();
  }

 private:
  static constexpr size_t kCapacity = 8192;  // 8 s at 1 kHz
  std::deque<TruthState> history_;
};

void ApplyEvent(const Event& e, control::Reference& ref) {
  if (e.north_m) ref.north_m = *e.north_m;
  if (e.east_m) ref.east_m = *e.east_m;
  if (e.altitude_m) ref.height_m = *e.altitude_m;
  if (e.heading_deg) ref.psi = WrapPi(Rad(*e.heading_deg));
  if (e.follow_target) ref.follow_target = *e.follow_target;
  if (e.offset_from_target_ne_m) ref.offset_from_target_ne = *e.offset_from_target_ne_m;
  if (e.takeoff) ref.fly = true;
  if (e.land) ref.fly = false;
}

// The loop's thread at the lowest priority (Linux: nice is per thread), beside the vision
// thread and the rasterizer's threads: its dynamics then fill their idle moments instead of
// taking time slices from them, which would hold up a whole field (llvmpipe waits for its
// slowest tile). Measured on 2 cores (hover, 60 s): vision in line 5.6x real time; on its own
// thread, the loop's at normal priority 5.6x (no better: a rasterizer thread preempted holds up
// its field), at the lowest 6.0x; beside a busy process 3.6x, in line 3.7x. Results do not
// depend on it. (Two render threads with a context each gain nothing: llvmpipe's contexts in
// one process share one rasterizer.)
void GiveWayToVisionThread() { setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 19); }

// Whether the controller's command models have reached the reference: no manoeuvre is being
// commanded (a new hold point, height or heading flown to).
bool CommandAtRest(const control::PositionHoldState& s, const control::Reference& ref, const Ads33Hover& at_rest) {
  const double position_m = at_rest.model_at_rest_m, heading_rad = Rad(at_rest.model_at_rest_deg);
  const bool position = ref.follow_target || !s.position_model_running ||
                        (s.model_p_ne - Eigen::Vector2d(ref.north_m, ref.east_m)).norm() < position_m;
  return position && std::abs(s.inner.model[control::kHeave] - ref.height_m) < position_m &&
         std::abs(WrapPi(s.inner.model[control::kYaw] - ref.psi)) < heading_rad;
}

std::vector<Event> InOrder(const std::vector<Event>& events) {
  std::vector<Event> ordered;
  for (size_t i : EventOrder(events)) ordered.push_back(events[i]);
  return ordered;
}

// The on-board half where the run puts it: in this process, or heli-hil-onboard behind the link.
std::unique_ptr<OnboardPort> MakeOnboard(const RunConfig& c, const control::DesignPoint& design,
                                         const LoopOptions& options) {
  // Whole fields where a person sees them (the video); else what the vision sensor reads.
  const FieldDrawing drawing = options.video || c.render == "full" ? FieldDrawing::kWhole : FieldDrawing::kWindowed;
  if (c.onboard == "in_process") {
    return MakeInProcessOnboard(c, design, !options.single_thread, options.realtime, drawing);
  }
  RemoteOptions remote = options.remote;
  remote.mode = c.onboard == "realtime" ? link::LinkMode::kRealtime : link::LinkMode::kLockstep;
  return MakeRemoteOnboard(c, design, remote);
}

// The loop's stages and state; Tick runs one dynamics tick in DESIGN.md's order.
class ClosedLoop {
 public:
  ClosedLoop(const RunConfig& c, const std::string& run_dir, const LoopOptions& options, RunOutcome& outcome,
             RealtimePacer* pacer)
      : c_(c), rates_(c.rates), tick_us_(rates_.TickUs()),
        exposure_us_(UsFromSeconds(rates_.exposure_ms * 1e-3)),
        latency_us_(UsFromSeconds(rates_.vision_latency_ms * 1e-3)),
        times_(outcome.times),
        pacer_(pacer),
        plant_(c.plant, c.initial, tick_us_, c.seed),
        imu_(plant_.params().imu, c.seed, rates_.imu_hz),  // its lever arm from the flown CG
        ahrs_(c.plant.ahrs, c.seed, rates_.ahrs_hz),
        altimeter_(c.plant.altimeter, c.seed),
        sea_(world::MakeSea(c.scene_params.waves, c.seed)),
        servo_sensor_(c.plant.actuators, c.seed),
        injector_(c.faults, c.seed),
        // The controller is designed around the model's trim at the start and its linearized
        // control response there.
        onboard_(MakeOnboard(c,
                             DesignPointAt(c.plant, plant_.trim(),
                                           sim::IsaDensity(c.plant.environment.ground_elevation_m + c.initial.altitude_m)),
                             options)),
        metrics_(c),
        telemetry_(run_dir + "/telemetry.csv", c.initial.north_m, c.initial.east_m),
        feature_log_(run_dir + "/features.csv"),
        object_log_(run_dir + "/objects.csv"),
        event_log_(run_dir + "/events.csv"),
        events_(InOrder(c.events)),
        command_(plant_.InitialCommand()) {
    outcome.gl_renderer = onboard_->gl_renderer();
    times_.threaded = !options.single_thread;
    if (options.video) video_.emplace(run_dir + "/camera.mp4", c);
  }

  long Ticks() const { return static_cast<long>(UsFromSeconds(c_.duration_s) / tick_us_); }

  /// The truth the records and the camera see: at the airframe's reference point, the one the
  /// configuration's positions are given from and the on-board side navigates (the dynamics
  /// fly the CG, which mass.cg_offset_m may move away from it).
  TruthState Truth() const { return sim::AtReferencePoint(plant_.truth(), c_.plant.mass.cg_offset_m); }
  TimeUs TickUs() const { return tick_us_; }

  /// One tick: events -> sensors -> render -> vision -> control -> actuators and dynamics.
  void Tick(long k) {
    const TimeUs t_us = k * tick_us_;
    history_.Push(Truth());
    ApplyEvents(t_us);
    Sense(k);
    if (Due(k, rates_.camera_fields_hz)) {
      LogObjects(k, t_us);
      if (FieldSeen(k)) field_ = Delivered(k, t_us);
    }
    if (Due(k, rates_.vision_hz)) onboard_->Submit(field_, t_us);
    std::optional<Command> next;
    if (Due(k, rates_.control_hz)) next = Control(t_us);
    {
      StageTimer timer(times_.link, Jitter(RealtimePacer::kLink));
      if (auto arrived = onboard_->Poll(t_us)) next = arrived;  // real time: a command as it comes
    }
    {
      StageTimer timer(times_.dynamics, Jitter(RealtimePacer::kDynamics));
      plant_.Step(command_);
    }
    if (next) {  // computed (or arrived) at tick k, acts from tick k + 1
      if (next->Sticks() != command_.Sticks()) command_since_us_ = t_us + tick_us_;
      command_ = *next;
    }
  }

  /// The vision cycles still on their way: recorded as they would have been in line.
  void Drain() {
    while (onboard_->Pending()) Record(Collect());
    while (!control_records_.empty()) ApplyControlRecord();
  }
  /// Tells the on-board half the run is over; the link's figures join the metrics.
  void EndLink(Metrics& metrics) {
    onboard_->Finish();
    for (const auto& [name, value] : onboard_->LinkMetrics()) metrics[name] = value;
  }

  void Flush() {
    telemetry_.Flush();
    feature_log_.Flush();
    object_log_.Flush();
    event_log_.Flush();
  }
  Metrics Finish(bool diverged, TimeUs end_us) const { return metrics_.Finish(diverged, end_us); }
  /// The vision thread's own wall time drawing and processing.
  void AddVisionTimes() {
    times_.render += onboard_->render_s();
    times_.vision += onboard_->vision_s();
    times_.drawn = onboard_->draw_stats();
  }

 private:
  bool Due(long k, int rate_hz) const { return k % rates_.Ticks(rate_hz) == 0; }

  // Whether the field exposed up to tick k is one a vision cycle takes: it is the latest field
  // at every vision tick before the next field. The camera delivers every field; one that no
  // cycle looks at (every other one at 50 fields/s and a 25 Hz vision) is not drawn, which
  // changes nothing: each field's noise is keyed by its exposure time, not by a running count.
  bool FieldSeen(long k) const {
    const long field_ticks = rates_.Ticks(rates_.camera_fields_hz), vision_ticks = rates_.Ticks(rates_.vision_hz);
    const long next_vision = (k + vision_ticks - 1) / vision_ticks * vision_ticks;
    return next_vision < k + field_ticks;
  }

  void ApplyEvents(TimeUs t_us) {
    for (const auto& [at_s, what] : injector_.Transitions(t_us)) event_log_.WriteNote(t_us, at_s, what);
    plant_.SetServoHealth(injector_.ServosAt(t_us));
    control::Reference reference = onboard_->reference();
    bool changed = false;
    while (next_event_ < events_.size() && UsFromSeconds(events_[next_event_].at_s) <= t_us) {
      event_log_.Write(t_us, events_[next_event_]);
      ApplyEvent(events_[next_event_++], reference);
      changed = true;
    }
    if (changed) onboard_->SetReference(reference);
  }

  void Sense(long k) {
    StageTimer timer(times_.sensors, Jitter(RealtimePacer::kSensors));
    const TruthState& truth = plant_.truth();
    // What the sensors deliver, with the scenario's faults (the on-board side is not told).
    if (Due(k, rates_.imu_hz)) onboard_->OnImu(injector_.Apply(imu_.Sample(truth)));
    if (Due(k, rates_.ahrs_hz)) onboard_->OnAhrs(last_ahrs_ = injector_.Apply(ahrs_.Sample(truth)));
    if (Due(k, rates_.altimeter_hz)) onboard_->OnAltimeter(last_altimeter_ = injector_.Apply(altimeter_.Sample(truth, sea_)));
    if (Due(k, rates_.control_hz)) onboard_->OnServo(servo_sensor_.Sample(truth, command_, command_since_us_));
  }

  // The field exposed over [t - exposure, t] while the camera moves from its pose at the start
  // to its pose at the end (motion blur); fields alternate in parity. Drawn (the camera's
  // effects included: the field program applies them) with the vision cycle that takes it.
  FieldJob FieldAt(long k, TimeUs t_us) const {
    const TimeUs start_us = t_us - exposure_us_;
    return {t_us,
            {CameraPoseOf(history_.At(start_us), c_.camera.geometry), CameraPoseOf(history_.At(t_us), c_.camera.geometry)},
            ParityOf(k),
            start_us};
  }

  // What the camera delivers of the field exposed up to tick k, with the scenario's faults: a
  // frozen camera the last field again (the same job: the same pixels, its old time stamp).
  FieldJob Delivered(long k, TimeUs t_us) {
    const CameraFaultState fault = injector_.CameraAt(t_us);
    if (fault.frozen && last_delivered_) return *last_delivered_;
    FieldJob job = FieldAt(k, t_us);
    job.delivered = !fault.dropped;
    job.gain_factor = fault.gain_factor;
    if (job.delivered) last_delivered_ = job;
    return job;
  }

  // Where the scene's objects truly are in every field, drawn or not.
  void LogObjects(long k, TimeUs t_us) {
    if (c_.scene_params.objects.empty() && c_.scene_params.boxes.empty()) return;
    const FieldParity parity = ParityOf(k);
    const TimeUs mid_us = t_us - exposure_us_ / 2;
    const FieldIntrinsics intrinsics = MakeFieldIntrinsics(c_.camera.geometry, parity);
    const CameraPose pose = CameraPoseOf(history_.At(mid_us), c_.camera.geometry);
    const double mid_s = SecondsFromUs(mid_us);
    std::vector<scenes::VisibleObject> seen = scenes::VisibleBoxes(c_.scene_params.boxes, sea_, intrinsics, pose, mid_s);
    for (scenes::VisibleObject& v : scenes::VisibleObjects(c_.scene_params.objects, sea_, intrinsics, pose, mid_s)) {
      seen.push_back(std::move(v));
    }
    object_log_.Write(mid_us, parity, seen);
  }

  // Fields alternate in parity, the first even.
  FieldParity ParityOf(long k) const {
    const long field_index = k / rates_.Ticks(rates_.camera_fields_hz);
    return field_index % 2 == 0 ? FieldParity::kEven : FieldParity::kOdd;
  }

  // A control cycle's metrics inputs.
  struct ControlRecord {
    TimeUs t_us;
    TruthState truth;
    control::Reference ref;
    Command command;
    control::ControlMode mode;
    control::FlightPhase phase;
    bool at_rest;
    std::uint32_t servo_faults;
  };
  void ApplyControlRecord() {
    const ControlRecord& c = control_records_.front();
    metrics_.OnControl(c.t_us, c.truth, c.ref, c.command, c.mode, c.phase, c.at_rest);
    metrics_.OnServoFindings(c.t_us, c.servo_faults);
    control_records_.pop_front();
  }

  VisionResult Collect() {
    StageTimer timer(times_.vision_wait, Jitter(RealtimePacer::kVisionWait));
    return onboard_->Collect();
  }

  // A vision cycle's estimate, judged against the truth at its image time.
  void Record(const VisionResult& r) {
    StageTimer timer(times_.telemetry);  // the records, the video included
    // The metrics take their inputs in the loop's order: the control cycles before this vision
    // cycle first.
    while (!control_records_.empty() && control_records_.front().t_us < r.cycle_us) ApplyControlRecord();
    metrics_.OnEstimate(r.nav, history_.At(r.nav.t_us));
    LogFindings(r.nav.t_us, r.nav.sensor_faults, reported_faults_);
    LogIntegrity(r.nav);
    feature_log_.Write(r.nav.t_us, r.reports);
    if (video_) video_->Write(r.field, r.nav, r.reports);
  }

  // What one of the on-board side's finders reports faulty at t_us, as it changes (events.csv).
  void LogFindings(TimeUs t_us, std::uint32_t bits, std::uint32_t& reported) {
    const std::uint32_t changed = bits ^ reported;
    for (int b = 0; b < kSensorFaultCount; ++b) {
      if (!(changed & (1u << b))) continue;
      const bool found = bits & (1u << b);
      event_log_.WriteNote(t_us, SecondsFromUs(t_us),
                           std::string(found ? "fault_detected=" : "fault_cleared=") + kSensorFaultNames[b]);
    }
    reported = bits;
  }

  // The estimate's integrity status as it changes from capture on, with its reasons then
  // (events.csv); the moving target's relative position's too, from its first fix on (none without
  // the mode).
  void LogIntegrity(const NavEstimate& nav) {
    LogIntegrityOf("integrity=", nav.t_us, nav.integrity, nav.integrity_reasons, nav.features_used > 0,
                   reported_integrity_);
    LogIntegrityOf("target_integrity=", nav.t_us, nav.target.integrity, nav.target.integrity_reasons,
                   nav.target.status == TargetStatus::kTracking, reported_target_integrity_);
  }
  void LogIntegrityOf(const char* key, TimeUs t_us, Integrity integrity, std::uint32_t bits, bool measured,
                      std::optional<Integrity>& reported) {
    if (!reported && !measured) return;  // not captured yet
    if (reported && *reported == integrity) return;
    static constexpr const char* kStatus[] = {"usable", "degraded", "unusable"};
    std::string what = key + std::string(kStatus[static_cast<int>(integrity)]);
    std::string reasons;
    for (int b = 0; b < kIntegrityReasonCount; ++b) {
      if (bits & (1u << b)) reasons.append(reasons.empty() ? "" : " ").append(kIntegrityReasonNames[b]);
    }
    if (!reasons.empty()) what.append(" (").append(reasons).append(")");
    event_log_.WriteNote(t_us, SecondsFromUs(t_us), what);
    reported = integrity;
  }

  // The hold's mode as it changes, once it has first held position (events.csv): a drop to
  // attitude hold is never silent; the integrity rows before it say why.
  void LogControlMode(TimeUs t_us, control::ControlMode mode) {
    const bool holding = mode == control::ControlMode::kPositionHold;
    if (!mode_seen_) {
      if (holding) mode_seen_ = mode;  // the first hold is the run's start, not a change
      return;
    }
    if (*mode_seen_ == mode) return;
    mode_seen_ = mode;
    event_log_.WriteNote(t_us, SecondsFromUs(t_us), holding ? "control_mode=position_hold" : "control_mode=attitude_hold");
  }

  // One controller cycle. Real time, its command comes later: the record has the one acting.
  std::optional<Command> Control(TimeUs t_us) {
    // A vision cycle is collected once its estimate could be due: it cannot be before its
    // exposure started plus the latency. Until then it is drawn and processed beside the loop.
    while (onboard_->Pending() && onboard_->OldestExposureStartUs() + latency_us_ <= t_us) Record(Collect());
    std::optional<Command> next;
    {
      StageTimer timer(times_.control, Jitter(RealtimePacer::kControl));
      next = onboard_->Control(t_us);
    }
    const Command recorded = next.value_or(command_);
    const TruthState truth = Truth();
    const control::Reference& ref = onboard_->reference();
    const control::PositionHoldState& control_state = onboard_->control_state();
    control_records_.push_back({t_us, truth, ref, recorded, control_state.mode,
                                control_state.phase.value_or(control::FlightPhase::kFlying),
                                CommandAtRest(control_state, ref, c_.metrics.ads33_hover), control_state.servo_faults});
    LogFindings(t_us, control_state.servo_faults, reported_servo_faults_);
    LogControlMode(t_us, control_state.mode);
    // Held while an earlier vision cycle is still on its way.
    while (!onboard_->Pending() && !control_records_.empty()) ApplyControlRecord();
    StageTimer timer(times_.telemetry, Jitter(RealtimePacer::kTelemetry));
    const NavEstimate& nav = onboard_->estimate();
    telemetry_.Write({t_us, truth, nav, history_.At(nav.t_us), recorded, last_altimeter_, last_ahrs_,
                      &onboard_->control_state()});
    return next;
  }

  RealtimePacer::Stage* Jitter(RealtimePacer::StageId stage) { return pacer_ ? &pacer_->stage(stage) : nullptr; }

  const RunConfig& c_;
  const Rates& rates_;
  const TimeUs tick_us_, exposure_us_, latency_us_;
  StageTimes& times_;
  RealtimePacer* pacer_;  ///< paced to the wall clock (none: as fast as it goes)
  // The simulation half.
  sim::Plant plant_;
  sim::ImuModel imu_;
  sim::AhrsModel ahrs_;
  sim::AltimeterModel altimeter_;
  world::SeaSurface sea_;  ///< the scene's: the altimeter sees it, the boats ride it
  sim::ServoPositionModel servo_sensor_;
  SensorFaultInjector injector_;      ///< the scenario's sensor faults
  std::uint32_t reported_faults_{0};  ///< the vision sensor's findings as last logged
  std::uint32_t reported_servo_faults_{0};  ///< the servo monitor's
  std::optional<Integrity> reported_integrity_;  ///< the estimate's integrity status as last logged
  std::optional<control::ControlMode> mode_seen_;  ///< the controller's, as last logged, once it first held position
  std::optional<Integrity> reported_target_integrity_;  ///< the relative position's
  // The view simulation, the vision sensor and the controller, here or behind the link.
  std::unique_ptr<OnboardPort> onboard_;
  // The organizer's records.
  MetricsAccumulator metrics_;
  std::deque<ControlRecord> control_records_;  ///< not yet taken by the metrics
  TelemetryWriter telemetry_;
  FeatureLogWriter feature_log_;
  ObjectLogWriter object_log_;
  EventLogWriter event_log_;
  std::optional<CameraVideoWriter> video_;
  TruthHistory history_;
  std::vector<Event> events_;
  size_t next_event_{0};
  Command command_;  ///< acting on the current tick ...
  TimeUs command_since_us_{0};  ///< ... since this tick
  FieldJob field_;  ///< the latest field (drawn when a vision cycle takes it)
  std::optional<FieldJob> last_delivered_;  ///< the camera's last field delivered
  AltimeterSample last_altimeter_;
  AhrsSample last_ahrs_;
};

}  // namespace

RunOutcome RunClosedLoop(const RunConfig& config, const std::string& run_dir, const LoopOptions& options) {
  cv::setNumThreads(1);  // bit-exact results whatever the machine's core count
  RunOutcome outcome;
  std::optional<RealtimePacer> pacer;
  if (options.realtime || config.onboard == "realtime") pacer.emplace(config.rates.TickUs());
  ClosedLoop loop(config, run_dir, options, outcome, pacer ? &*pacer : nullptr);
  // Paced, the loop keeps its priority: its ticks have deadlines.
  if (!options.single_thread && !pacer) GiveWayToVisionThread();
  if (pacer) outcome.realtime_scheduling = pacer->RaiseCallingThread() ? "SCHED_FIFO" : "normal";
  const ProgressCallback& progress = options.progress;
  const auto wall_start = Clock::now();
  long k = 0;
  const auto stop_on_link_error = [&outcome](const link::LinkError& e) {
    outcome.link_lost = true;
    if (outcome.link_error.empty()) outcome.link_error = e.what();
  };
  try {
    const long ticks_per_second = UsFromSeconds(1.0) / loop.TickUs();
    for (; k < loop.Ticks(); ++k) {
      if (options.stop_signal && (outcome.stop_signal = options.stop_signal()) != 0) break;
      if (pacer) pacer->BeginTick(k);
      loop.Tick(k);
      if (pacer) pacer->EndTick();
      if (progress && (k + 1) % ticks_per_second == 0) {
        progress(SecondsFromUs((k + 1) * loop.TickUs()), std::chrono::duration<double>(Clock::now() - wall_start).count());
      }
    }
  } catch (const sim::DivergenceError& e) {
    outcome.diverged = true;
    outcome.divergence = e.what();
  } catch (const link::LinkError& e) {
    stop_on_link_error(e);
  }
  try {
    if (!outcome.link_lost) loop.Drain();
  } catch (const link::LinkError& e) {
    stop_on_link_error(e);
  }
  loop.Flush();
  loop.AddVisionTimes();
  outcome.times.total = std::chrono::duration<double>(Clock::now() - wall_start).count();
  outcome.end_s = SecondsFromUs(k * loop.TickUs());
  outcome.metrics = loop.Finish(outcome.diverged, k * loop.TickUs());
  loop.EndLink(outcome.metrics);
  if (pacer) {
    for (const auto& [name, value] : pacer->ToMetrics()) outcome.metrics[name] = value;
    outcome.realtime_stages_json = pacer->StagesJson();
  }
  return outcome;
}

RunEnding EndingOf(const RunOutcome& outcome) {
  char at[32];
  std::snprintf(at, sizeof at, "%.3f", outcome.end_s);
  if (outcome.diverged) return {"diverged", outcome.divergence};
  if (outcome.link_lost) return {"link_lost", "link lost at t = " + std::string(at) + " s: " + outcome.link_error};
  if (outcome.stop_signal) return {"stopped", "stopped by " + SignalName(outcome.stop_signal) + " at t = " + at + " s"};
  return {};
}

CameraPose CameraPoseOf(const TruthState& truth, const CameraGeometry& camera) {
  CameraPose pose;
  pose.t_us = truth.t_us;
  pose.p_cam_ned = truth.p_ned + truth.q_body_to_ned * camera.p_cam_in_body;
  pose.q_cam_to_ned = (truth.q_body_to_ned * CameraToBody(camera)).normalized();
  return pose;
}

}  // namespace heli::hil
