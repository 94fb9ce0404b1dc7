#include "hil/onboard_port.h"

#include <deque>

#include "core/rotation.h"
#include "onboard/controller.h"

namespace heli::hil {

control::Reference InitialReference(const RunConfig& c) {
  control::Reference ref{c.initial.north_m, c.initial.east_m, c.initial.altitude_m, Rad(c.initial.heading_deg)};
  ref.fly = !c.initial.on_ground;  // standing on the skids until a takeoff event
  return ref;
}

namespace {

class InProcessOnboard final : public OnboardPort {
 public:
  InProcessOnboard(const RunConfig& c, const control::DesignPoint& design, bool threaded, bool paced,
                   FieldDrawing drawing)
      : vision_(c, threaded, /*with_vision=*/true, drawing, paced ? kPacedWorkerNice : 0),
        controller_(c.control, design, InitialReference(c)),
        latency_us_(UsFromSeconds(c.rates.vision_latency_ms * 1e-3)) {}

  void OnImu(const ImuSample& s) override {
    controller_.OnImu(s);
    vision_.OnImu(s);
  }
  void OnAhrs(const AhrsSample& s) override {
    controller_.OnAhrs(s);
    vision_.OnAhrs(s);
  }
  void OnAltimeter(const AltimeterSample& s) override { vision_.OnAltimeter(s); }
  void OnServo(const ServoSample& s) override { controller_.OnServo(s); }
  void SetReference(const control::Reference& r) override { controller_.SetReference(r); }
  const control::Reference& reference() const override { return controller_.reference(); }

  void Submit(const FieldJob& job, TimeUs cycle_us) override { vision_.Submit(job, cycle_us); }
  bool Pending() const override { return vision_.Pending(); }
  TimeUs OldestExposureStartUs() const override { return vision_.OldestExposureStartUs(); }
  // The estimate leaves for the controller with the modelled latency.
  VisionResult Collect() override {
    VisionResult r = vision_.Collect();
    r.nav.available_us = r.nav.t_us + latency_us_;
    in_flight_.push_back(r.nav);
    return r;
  }

  std::optional<Command> Control(TimeUs t_us) override {
    while (!in_flight_.empty() && in_flight_.front().available_us <= t_us) {
      controller_.OnEstimate(in_flight_.front());
      in_flight_.pop_front();
    }
    return controller_.Control(t_us);
  }
  std::optional<Command> Poll(TimeUs) override { return std::nullopt; }
  const NavEstimate& estimate() const override { return controller_.estimate(); }
  const control::PositionHoldState& control_state() const override { return controller_.control_state(); }

  const std::string& gl_renderer() const override { return vision_.gl_renderer(); }
  double render_s() const override { return vision_.render_s(); }
  double vision_s() const override { return vision_.vision_s(); }
  DrawStats draw_stats() const override { return vision_.draw_stats(); }

 private:
  VisionPipeline vision_;
  onboard::Controller controller_;
  TimeUs latency_us_;
  std::deque<NavEstimate> in_flight_;  ///< estimates on their way to the controller
};

}  // namespace

std::unique_ptr<OnboardPort> MakeInProcessOnboard(const RunConfig& config, const control::DesignPoint& design,
                                                  bool threaded, bool paced, FieldDrawing drawing) {
  return std::make_unique<InProcessOnboard>(config, design, threaded, paced, drawing);
}

}  // namespace heli::hil
