#include "hil/simulation.h"

#include <opencv2/core/utility.hpp>

#include <chrono>
#include <deque>
#include <optional>

#include "core/rotation.h"
#include "hil/onboard.h"
#include "hil/telemetry.h"
#include "scenes/camera_sensor.h"
#include "scenes/renderer.h"
#include "sim/atmosphere.h"
#include "sim/plant.h"
#include "sim/sensors.h"

namespace heli::hil {
namespace {

using Clock = std::chrono::steady_clock;

// Adds the wall time of a scope to a stage's account.
class StageTimer {
 public:
  explicit StageTimer(double& account) : account_(account), start_(Clock::now()) {}
  ~StageTimer() { account_ += std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  double& account_;
  Clock::time_point start_;
};

CameraPose CameraPoseOf(const TruthState& truth, const CameraGeometry& camera) {
  CameraPose pose;
  pose.t_us = truth.t_us;
  pose.p_cam_ned = truth.p_ned + truth.q_body_to_ned * camera.p_cam_in_body;
  pose.q_cam_to_ned = (truth.q_body_to_ned * CameraToBody(camera)).normalized();
  return pose;
}

// The last truths, one per tick, so that a field is drawn from the pose at its mid-exposure
// and estimates are compared with the truth at their image time.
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
  static constexpr size_t kCapacity = 256;
  std::deque<TruthState> history_;
};

control::Reference InitialReference(const RunConfig& c) {
  return {c.initial.north_m, c.initial.east_m, c.initial.altitude_m, Rad(c.initial.heading_deg)};
}

void ApplyEvent(const Event& e, control::Reference& ref) {
  if (e.north_m) ref.north_m = *e.north_m;
  if (e.east_m) ref.east_m = *e.east_m;
  if (e.altitude_m) ref.height_m = *e.altitude_m;
  if (e.heading_deg) ref.psi = WrapPi(Rad(*e.heading_deg));
}

scenes::RenderBackend Backend(const std::string& name) {
  return name == "device" ? scenes::RenderBackend::kDevice : scenes::RenderBackend::kSoftware;
}

}  // namespace

RunOutcome RunClosedLoop(const RunConfig& c, const std::string& run_dir) {
  cv::setNumThreads(1);  // bit-exact results whatever the machine's core count
  RunOutcome outcome;
  const Rates& rates = c.rates;
  const TimeUs tick_us = rates.TickUs();
  const long n_ticks = static_cast<long>(UsFromSeconds(c.duration_s) / tick_us);
  const TimeUs exposure_us = UsFromSeconds(c.rates.exposure_ms * 1e-3);
  const TimeUs latency_us = UsFromSeconds(c.rates.vision_latency_ms * 1e-3);

  // The simulation half.
  sim::Plant plant(c.plant, c.initial, tick_us);
  sim::ImuModel imu(c.plant.imu, c.seed, rates.imu_hz);
  sim::AhrsModel ahrs(c.plant.ahrs, c.seed);
  sim::AltimeterModel altimeter(c.plant.altimeter, c.seed);
  auto renderer = scenes::Renderer::Create(c.scene_params, c.camera.geometry, c.seed, Backend(c.render_backend));
  outcome.gl_renderer = renderer->gl_renderer();
  scenes::CameraSensor camera(c.camera.effects, c.camera.geometry, c.seed);

  // The on-board half, designed around the model's hover trim.
  const sim::TrimResult& trim = plant.trim();
  const control::DesignPoint design{plant.TrimCommand(), trim.theta, trim.phi};
  Onboard onboard(c.vision, c.camera.geometry, c.control, design, InitialReference(c));

  MetricsAccumulator metrics(c);
  TelemetryWriter telemetry(run_dir + "/telemetry.csv", c.initial.north_m, c.initial.east_m);
  FeatureLogWriter feature_log(run_dir + "/features.csv");
  TruthHistory history;
  std::deque<NavEstimate> in_flight;  // estimates on their way to the controller
  std::vector<Event> events = c.events;
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.at_s < b.at_s; });
  size_t next_event = 0;
  Command command = plant.TrimCommand();  // acts on the current tick
  Image field;
  AltimeterSample last_altimeter;
  AhrsSample last_ahrs;
  StageTimes& times = outcome.times;
  const auto wall_start = Clock::now();

  long k = 0;
  try {
    for (; k < n_ticks; ++k) {
      const TimeUs t_us = k * tick_us;
      const TruthState& truth = plant.truth();
      history.Push(truth);
      control::Reference reference = onboard.reference();
      while (next_event < events.size() && UsFromSeconds(events[next_event].at_s) <= t_us) {
        ApplyEvent(events[next_event++], reference);
        onboard.SetReference(reference);
      }
      {
        StageTimer timer(times.sensors);
        if (k % rates.Ticks(rates.imu_hz) == 0) onboard.OnImu(imu.Sample(truth));
        if (k % rates.Ticks(rates.ahrs_hz) == 0) onboard.OnAhrs(last_ahrs = ahrs.Sample(truth));
        if (k % rates.Ticks(rates.altimeter_hz) == 0) onboard.OnAltimeter(last_altimeter = altimeter.Sample(truth));
      }
      if (k % rates.Ticks(rates.camera_fields_hz) == 0) {
        // The field exposed over [t - exposure, t], drawn at the pose of its mid-exposure.
        const long field_index = k / rates.Ticks(rates.camera_fields_hz);
        const FieldParity parity = field_index % 2 == 0 ? FieldParity::kEven : FieldParity::kOdd;
        const TimeUs mid_us = t_us - exposure_us / 2;
        Image radiance;
        {
          StageTimer timer(times.render);
          radiance = renderer->RenderField(CameraPoseOf(history.At(mid_us), c.camera.geometry), parity,
                                           t_us - exposure_us, t_us);
        }
        StageTimer timer(times.camera);
        field = camera.Expose(std::move(radiance));
      }
      if (k % rates.Ticks(rates.vision_hz) == 0) {
        StageTimer timer(times.vision);
        NavEstimate nav = onboard.OnField(field);
        nav.available_us = nav.t_us + latency_us;
        metrics.OnEstimate(nav, history.At(nav.t_us));
        feature_log.Write(nav.t_us, onboard.vision().reports());
        in_flight.push_back(nav);
      }
      std::optional<Command> next;
      if (k % rates.Ticks(rates.control_hz) == 0) {
        {
          StageTimer timer(times.control);
          while (!in_flight.empty() && in_flight.front().available_us <= t_us) {
            onboard.OnEstimate(in_flight.front());
            in_flight.pop_front();
          }
          next = onboard.Control(t_us);
        }
        metrics.OnControl(t_us, truth, reference.north_m, reference.east_m, reference.height_m, reference.psi);
        StageTimer timer(times.telemetry);
        telemetry.Write({t_us, truth, onboard.estimate(), *next, last_altimeter, last_ahrs});
      }
      {
        StageTimer timer(times.dynamics);
        plant.Step(command);
      }
      if (next) command = *next;  // computed at tick k, acts from tick k + 1
    }
  } catch (const sim::DivergenceError& e) {
    outcome.diverged = true;
    outcome.divergence = e.what();
  }
  telemetry.Flush();
  feature_log.Flush();
  times.total = std::chrono::duration<double>(Clock::now() - wall_start).count();
  outcome.metrics = metrics.Finish(outcome.diverged, k * tick_us);
  return outcome;
}

}  // namespace heli::hil
