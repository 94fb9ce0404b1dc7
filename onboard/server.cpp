#include "onboard/server.h"

#include <opencv2/core/utility.hpp>

#include <optional>

#include "onboard/computer.h"
#include "onboard/wire_convert.h"

namespace heli::onboard {
namespace {

// Each frame repeats the samples of the one before (a lost frame's come with the next): only
// those newer than the newest taken of their kind are new.
template <class S, class F>
void TakeNew(const std::vector<S>& samples, std::optional<TimeUs>& newest_us, F take) {
  for (const S& s : samples) {
    if (newest_us && s.t_us <= *newest_us) continue;
    newest_us = s.t_us;
    take(s);
  }
}

class Server {
 public:
  Server(link::OnboardLink& link, const OnboardConfig& config, const control::DesignPoint& design)
      : link_(link), config_(config), computer_(config, design, control::Reference{}),
        lockstep_(link.hello().mode == link::LinkMode::kLockstep) {}

  void Run() {
    while (!link_.closed()) {
      link_.Pump(lockstep_ ? 100 : 1);
      while (auto frame = link_.TakeFrame()) Take(frame->first, frame->second);
      if (!lockstep_) VisionWhenSynchronized();
    }
  }

 private:
  void Take(std::uint32_t seq, const link::SensorFrame& frame) {
    now_us_ = frame.t_us;
    computer_.SetReference(FromWire(frame.reference));
    TakeNew(frame.imu, imu_us_, [this](const ImuSample& s) { computer_.OnImu(s); });
    TakeNew(frame.ahrs, ahrs_us_, [this](const AhrsSample& s) { computer_.OnAhrs(s); });
    TakeNew(frame.altimeter, altimeter_us_, [this](const AltimeterSample& s) { computer_.OnAltimeter(s); });
    TakeNew(frame.servo, servo_us_, [this](const ServoSample& s) { computer_.OnServo(s); });
    if (!lockstep_) {
      if (frame.control) Answer(seq, frame);
      return;
    }
    // The cycle's estimate is needed by this frame's controller cycle only if it is due by then.
    const bool vision_first = frame.field_seq && computer_.AvailableUs(frame.field_t_us) <= frame.t_us;
    if (vision_first) Vision(WaitField(*frame.field_seq));
    Answer(seq, frame);
    if (frame.field_seq && !vision_first) Vision(WaitField(*frame.field_seq));
  }

  // Real time: the newest field, once the samples of its time are in (or it has waited long enough).
  void VisionWhenSynchronized() {
    if (auto field = link_.TakeNewestField()) {
      if (waiting_) ++link_.counters().fields_missed;  // overtaken before it was processed
      waiting_ = std::move(field);
      waiting_since_s_ = link::WallSeconds();
    }
    if (!waiting_) return;
    if (now_us_ < waiting_->cycle_us && link::WallSeconds() - waiting_since_s_ < config_.field_wait_ms * 1e-3) return;
    Vision(*waiting_);
    waiting_.reset();
  }

  link::FieldMsg WaitField(std::uint32_t field_seq) {
    const double deadline_s = link::WallSeconds() + config_.lockstep_give_up_ms * 1e-3;
    while (true) {
      if (auto field = link_.TakeField(field_seq)) return std::move(*field);
      if (link_.closed()) throw link::LinkError("the simulation closed the link");
      if (link::WallSeconds() > deadline_s) throw link::LinkError("field " + std::to_string(field_seq) + " never came");
      link_.Pump(10);
    }
  }

  void Vision(const link::FieldMsg& field) {
    // Real time: the estimate is the controller's as soon as it is done.
    const VisionCycle cycle = computer_.ProcessField(field.image, field.cycle_us, lockstep_ ? std::nullopt : std::optional(now_us_));
    ++link_.counters().vision_cycles;
    link_.SendVisionCycle({field.field_seq, field.cycle_us, cycle.nav, ToWire(cycle.reports)});
  }

  void Answer(std::uint32_t seq, const link::SensorFrame& frame) {
    link::CommandMsg answer;
    answer.ack_seq = seq;
    answer.t_us = frame.t_us;
    if (frame.control) answer.command = computer_.Control(frame.t_us);
    answer.nav = computer_.estimate();
    answer.status = ToWire(computer_.control_state());
    link_.counters().estimate_timeouts = computer_.estimate_timeouts();
    link_.SendCommand(std::move(answer));
  }

  link::OnboardLink& link_;
  const OnboardConfig& config_;
  OnboardComputer computer_;
  bool lockstep_;
  TimeUs now_us_{0};  ///< the latest frame's tick: the on-board computer's idea of the time
  std::optional<TimeUs> imu_us_, ahrs_us_, altimeter_us_, servo_us_;  ///< the newest sample taken of each kind
  std::optional<link::FieldMsg> waiting_;  ///< real time: a field waiting for its samples
  double waiting_since_s_{0};
};

}  // namespace

void Serve(link::OnboardLink& link) {
  cv::setNumThreads(1);  // bit-exact whatever the core count, as the simulation's own vision
  const OnboardConfig config = ParseOnboardConfig(link.hello().config_yaml, "the simulation's hello");
  control::DesignPoint design;
  try {
    design = DesignPointFromWire(link.hello().design_point);
  } catch (const std::invalid_argument& e) {
    throw link::LinkError(std::string("hello: ") + e.what());
  }
  link.SendHelloAck(kSoftware);
  Server(link, config, design).Run();
}

}  // namespace heli::onboard
