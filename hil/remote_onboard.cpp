#include "hil/remote_onboard.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <thread>

#include "hil/stop.h"
#include "link/endpoints.h"
#include "onboard/onboard_config.h"
#include "onboard/wire_convert.h"

namespace heli::hil {
namespace {

onboard::OnboardConfig OnboardConfigOf(const RunConfig& c) {
  onboard::OnboardConfig o;
  o.vision = c.vision;
  o.control = c.control;
  o.camera = c.camera.geometry;
  o.vision_latency_ms = c.rates.vision_latency_ms;
  o.estimate_timeout_ms = c.link.estimate_timeout_ms;
  o.aiding_height_rate_smoothing_s = c.link.aiding_height_rate_smoothing_s;
  o.field_wait_ms = c.link.field_wait_ms;
  o.lockstep_give_up_ms = c.link.LockstepGiveUpMs();
  o.start_ne = {c.initial.north_m, c.initial.east_m};
  return o;
}

// heli-hil-onboard as a child process; stopped, if it has not ended, when this goes. A first
// stop signal is not passed on: the run ends its link at the next tick; a second one is.
class Child {
 public:
  Child(const std::string& executable, const std::string& connect) {
    try {
      pid_ = SpawnChild({executable, "--connect", connect}, Forward::kSecondOnly);
    } catch (const std::runtime_error& e) {
      throw link::LinkError(e.what());
    }
  }
  ~Child() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
    ForgetChild(pid_);
  }
  /// LinkError if it has ended (it was to connect, and will not).
  void ThrowIfEnded(const std::string& executable) {
    int status = 0;
    if (pid_ <= 0 || waitpid(pid_, &status, WNOHANG) != pid_) return;
    ForgetChild(pid_);
    pid_ = 0;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw link::LinkError(executable + " ended (exit status " + std::to_string(code) +
                          (code == 127 ? ": could not be run" : "") + ") before it connected");
  }
  /// Waits up to `timeout_s` for it to end; its exit status (-1: it had to be stopped).
  int Wait(double timeout_s) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > deadline) return -1;  // the destructor stops it
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ForgetChild(pid_);
    pid_ = 0;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

 private:
  pid_t pid_{0};
};

class RemoteOnboard final : public OnboardPort {
 public:
  RemoteOnboard(const RunConfig& c, const control::DesignPoint& design, const RemoteOptions& options)
      : renderer_(c, /*threaded=*/true, /*with_vision=*/false, FieldDrawing::kWhole,
                  options.mode == link::LinkMode::kRealtime ? kPacedWorkerNice : 0),
        link_(c.link, options.mode, c.seed, link::ParseEndpoint(options.listen)),
        lockstep_(options.mode == link::LinkMode::kLockstep),
        give_up_ms_(c.link.LockstepGiveUpMs()),
        reference_(InitialReference(c)) {
    const std::string address = link_.listening().ToString();
    if (options.onboard_executable.empty()) {
      std::fprintf(stderr, "heli-hil: waiting for the on-board computer: heli-hil-onboard --connect %s\n",
                   address.c_str());
    } else {
      child_.emplace(options.onboard_executable, address);
    }
    link::Hello hello;
    hello.mode = options.mode;
    hello.config_yaml = onboard::OnboardConfigYaml(OnboardConfigOf(c));
    hello.design_point = onboard::ToWire(design);
    const std::string executable = options.onboard_executable;
    link_.Connect(std::move(hello), [this, &executable] {
      if (child_) child_->ThrowIfEnded(executable);
    });
  }

  void OnImu(const ImuSample& s) override { Add(frame_.imu, s); }
  void OnAhrs(const AhrsSample& s) override { Add(frame_.ahrs, s); }
  void OnAltimeter(const AltimeterSample& s) override { Add(frame_.altimeter, s); }
  void OnServo(const ServoSample& s) override { Add(frame_.servo, s); }
  void SetReference(const control::Reference& r) override { reference_ = r; }
  const control::Reference& reference() const override { return reference_; }

  void Submit(const FieldJob& job, TimeUs cycle_us) override {
    const std::uint32_t field_seq = next_field_++;
    renderer_.Submit(job, cycle_us);
    submitted_.push_back({field_seq, job.exposure_start_us, cycle_us});
    frame_.field_seq = field_seq;
    frame_.field_t_us = (job.exposure_start_us + job.tick_us) / 2;  // as Image::t_us()
    // Lockstep: the field goes before its frame (the on-board computer may need it to answer).
    if (lockstep_) SendField(renderer_.Collect());
  }

  bool Pending() const override {
    if (lockstep_) return !submitted_.empty();
    link_.Pump(0);
    return !arrived_.empty() || Arrived();
  }
  TimeUs OldestExposureStartUs() const override {
    // Real time: a cycle that has come is due (it is the on-board computer's by now).
    return lockstep_ ? submitted_.front().exposure_start_us : std::numeric_limits<TimeUs>::min() / 2;
  }
  VisionResult Collect() override {
    std::optional<link::VisionCycleMsg> cycle;
    if (lockstep_) {
      // Collected at its own tick (a frozen camera's old field is due at once): its frame goes
      // first, or the on-board computer would never be asked for it.
      if (frame_.field_seq == submitted_.front().field_seq) SendFrame(submitted_.front().cycle_us);
      cycle = link_.WaitVisionCycle(static_cast<int>(give_up_ms_));
      if (!cycle) throw link::LinkError("no vision cycle for field " + std::to_string(submitted_.front().field_seq));
      if (cycle->field_seq != submitted_.front().field_seq) throw link::LinkError("vision cycles out of order");
    } else {
      Arrived();
      cycle = std::move(arrived_.front());
      arrived_.pop_front();
    }
    // The fields submitted before this one were missed on board (real time).
    while (!submitted_.empty() && submitted_.front().field_seq <= cycle->field_seq) submitted_.pop_front();
    VisionResult r{cycle->cycle_us, cycle->nav, onboard::FromWire(cycle->features), {}};
    if (const auto it = fields_.find(cycle->field_seq); it != fields_.end()) r.field = it->second;
    return r;
  }

  std::optional<Command> Control(TimeUs t_us) override {
    frame_.control = true;
    return SendFrame(t_us);
  }

  std::optional<Command> Poll(TimeUs t_us) override {
    if (frame_.field_seq) SendFrame(t_us);  // a vision cycle with no controller cycle at its tick
    if (lockstep_) return std::nullopt;
    while (auto rendered = renderer_.TryCollect()) SendField(std::move(*rendered));
    link_.Pump(0);
    if (auto answer = link_.TakeCommand()) return Apply(std::move(*answer));
    return std::nullopt;
  }

  const NavEstimate& estimate() const override { return nav_; }
  const control::PositionHoldState& control_state() const override { return status_; }

  void Finish() override {
    link_.Bye();
    if (child_) child_exit_ = child_->Wait(5.0);
  }

  Metrics LinkMetrics() const override { return LinkMetricsOf(link_.stats(), link_.onboard(), child_exit_); }

  const std::string& gl_renderer() const override { return renderer_.gl_renderer(); }
  double render_s() const override { return renderer_.render_s(); }
  double vision_s() const override { return 0; }  // on board
  DrawStats draw_stats() const override { return renderer_.draw_stats(); }  // whole: the link carries them

 private:
  struct Submitted {
    std::uint32_t field_seq;
    TimeUs exposure_start_us;
    TimeUs cycle_us;
  };

  // A frame holds so many samples of a kind: a full one goes ahead of its cycle.
  template <class S>
  void Add(std::vector<S>& samples, const S& s) {
    samples.push_back(s);
    if (samples.size() < link::kMaxSamplesPerFrame / 2) return;  // the other half: the repeated ones
    SendFrame(s.t_us);
  }

  // The frame so far, as of `t_us`. Lockstep: its answer, waited for (and the command in it);
  // real time: nothing yet (answers come through Poll).
  std::optional<Command> SendFrame(TimeUs t_us) {
    frame_.t_us = t_us;
    Complete();
    std::optional<Command> command;
    if (lockstep_) {
      command = Apply(link_.Exchange(frame_, SecondsFromUs(t_us)));
    } else {
      link_.SendFrame(frame_, SecondsFromUs(t_us));
    }
    Next();
    return command;
  }
  // The reference, and the samples of the frame before ahead of this one's: a lost frame's
  // samples come with the next (docs/protocol.md).
  void Complete() {
    frame_.reference = onboard::ToWire(reference_);
    Prepend(repeat_.imu, frame_.imu);
    Prepend(repeat_.ahrs, frame_.ahrs);
    Prepend(repeat_.altimeter, frame_.altimeter);
    Prepend(repeat_.servo, frame_.servo);
  }
  template <class S>
  static void Prepend(const std::vector<S>& before, std::vector<S>& samples) {
    samples.insert(samples.begin(), before.begin(), before.end());
  }
  // What the next frame repeats: this one's newest samples, as many as leave room for its own.
  void Next() {
    static constexpr std::size_t kRepeated = link::kMaxSamplesPerFrame / 2;
    const auto newest = [](const auto& samples) {
      using V = std::decay_t<decltype(samples)>;
      return V(samples.end() - static_cast<std::ptrdiff_t>(std::min(samples.size(), kRepeated)), samples.end());
    };
    repeat_.imu = newest(frame_.imu);
    repeat_.ahrs = newest(frame_.ahrs);
    repeat_.altimeter = newest(frame_.altimeter);
    repeat_.servo = newest(frame_.servo);
    frame_ = {};
  }
  std::optional<Command> Apply(link::CommandMsg answer) {
    nav_ = answer.nav;
    status_ = onboard::FromWire(answer.status);
    return answer.command;
  }

  void SendField(VisionResult rendered) {
    const std::uint32_t field_seq = next_sent_field_++;
    link_.SendField({field_seq, rendered.cycle_us, rendered.field}, SecondsFromUs(rendered.cycle_us));
    fields_[field_seq] = std::move(rendered.field);  // for the video
    constexpr std::size_t kFieldsKept = 8;
    while (fields_.size() > kFieldsKept) fields_.erase(fields_.begin());
  }

  // Real time: the vision cycles that have come, in order.
  bool Arrived() const {
    while (auto cycle = link_.TakeVisionCycle()) arrived_.push_back(std::move(*cycle));
    return !arrived_.empty();
  }

  VisionPipeline renderer_;  ///< draws only: the vision sensor is on board
  mutable link::SimLink link_;
  std::optional<Child> child_;
  bool lockstep_;
  double give_up_ms_;  ///< lockstep: a vision cycle not come in this time is given up
  control::Reference reference_;
  link::SensorFrame frame_;  ///< the samples since the last frame, and what this one asks for
  link::SensorFrame repeat_; ///< the samples the next frame repeats
  std::uint32_t next_field_{1}, next_sent_field_{1};
  std::deque<Submitted> submitted_;
  std::map<std::uint32_t, Image> fields_;
  mutable std::deque<link::VisionCycleMsg> arrived_;
  NavEstimate nav_;
  control::PositionHoldState status_;
  double child_exit_{0};
};

}  // namespace

Metrics LinkMetricsOf(const link::SimLinkStats& s, const link::OnboardCounters& o, double onboard_exit_status) {
  double latency_sum = 0;
  for (double x : s.latency_ms) latency_sum += x;
  const auto n = static_cast<double>(s.latency_ms.size());
  const auto f = [](std::uint64_t x) { return static_cast<double>(x); };
  return {{"link_frames_sent", f(s.frames_sent)},
          {"link_frames_resent", f(s.frames_resent)},
          {"link_fields_sent", f(s.fields_sent)},
          {"link_commands", f(s.commands)},
          {"link_commands_stale", f(s.commands_stale)},
          {"link_commands_missing", f(s.commands_missing)},
          {"link_commands_late", f(s.commands_late)},
          {"link_vision_cycles", f(s.vision_cycles)},
          {"link_rejected", f(s.rejected)},
          {"link_latency_mean_ms", n > 0 ? std::optional(latency_sum / n) : std::nullopt},
          {"link_latency_p95_ms", n > 0 ? std::optional(NearestRankPercentile(s.latency_ms, 95)) : std::nullopt},
          {"link_latency_max_ms", n > 0 ? std::optional(NearestRankPercentile(s.latency_ms, 100)) : std::nullopt},
          {"link_faults_lost", f(s.uplink.lost + s.downlink.lost)},
          {"link_faults_duplicated", f(s.uplink.duplicated + s.downlink.duplicated)},
          {"link_faults_corrupted", f(s.uplink.corrupted + s.downlink.corrupted)},
          {"link_faults_in_outage", f(s.uplink.in_outage + s.downlink.in_outage)},
          {"onboard_frames", f(o.frames)},
          {"onboard_frames_lost", f(o.frames_lost)},
          {"onboard_frames_stale", f(o.frames_stale)},
          {"onboard_rejected", f(o.rejected)},
          {"onboard_fields", f(o.fields)},
          {"onboard_fields_missed", f(o.fields_missed)},
          {"onboard_estimate_timeouts", f(o.estimate_timeouts)},
          {"onboard_vision_cycles", f(o.vision_cycles)},
          {"onboard_exit_status", onboard_exit_status}};
}

std::unique_ptr<OnboardPort> MakeRemoteOnboard(const RunConfig& config, const control::DesignPoint& design,
                                               const RemoteOptions& options) {
  return std::make_unique<RemoteOnboard>(config, design, options);
}

}  // namespace heli::hil
